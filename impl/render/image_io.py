"""Writing a render to disk with OpenImageIO (imported lazily): EXR keeps float32 values
(raw passes: depth with inf on the background, normals, uv, ids), PNG gets 8-bit images.

PNG colour is the linear colour clamped to [0, 1] and quantised as ``round(255 c)``, *without*
sRGB encoding: the book's lighting model works directly on display values, and textures are read
the same raw way (byte / 255), so a texture round-trips. Other passes are visualised in PNG:
depth as 1 (near) .. 0.1 (far) grey over black, normals as ``0.5 n + 0.5``, uv as (u, v, 0)
clamped, ids as a distinct colour per object id.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import atomic
from ..optional import require

PASSES = ("color", "depth", "normal", "uv", "id")


def _id_colors(ids: np.ndarray) -> np.ndarray:
    """A distinct, deterministic colour per id (golden-ratio hue walk); id 0 is black."""
    hue = (ids * 0.61803398875) % 1.0
    rgb = np.clip(np.abs(((hue[..., None] * 6.0 + np.array([0.0, 4.0, 2.0])) % 6.0) - 3.0) - 1.0, 0, 1)
    return np.where(ids[..., None] > 0, 0.25 + 0.75 * rgb, 0.0)


def pass_image(result, pass_name: str = "color", display: bool = False) -> tuple[np.ndarray, tuple[str, ...]]:
    """(H, W, C) float32 image and channel names of one pass of a ``RenderResult``; ``display``
    gives the [0, 1] visualisation used for PNG."""
    if pass_name not in PASSES:
        raise ValueError(f"pass: expected one of {PASSES}, got {pass_name!r}")
    g = result.gbuffer
    if pass_name == "color":
        img = np.clip(result.color, 0.0, 1.0) if display else result.color
        return img.astype(np.float32), ("R", "G", "B")
    if pass_name == "depth":
        z = g["depth"]
        if not display:
            return z[..., None].astype(np.float32), ("Z",)
        hit = np.isfinite(z)
        shade = np.zeros_like(z)
        if hit.any():
            lo, hi = z[hit].min(), z[hit].max()
            shade[hit] = 1.0 - 0.9 * (z[hit] - lo) / (hi - lo) if hi > lo else 1.0
        return np.repeat(shade[..., None], 3, axis=2).astype(np.float32), ("R", "G", "B")
    if pass_name == "normal":
        n = g["normal"]
        if not display:
            return n.astype(np.float32), ("X", "Y", "Z")
        hit = (g["object_id"] > 0)[..., None]
        return np.where(hit, 0.5 * n + 0.5, 0.0).astype(np.float32), ("R", "G", "B")
    if pass_name == "uv":
        uv = g["uv"]
        if not display:
            return uv.astype(np.float32), ("U", "V")
        return np.concatenate([np.clip(uv, 0, 1), np.zeros(uv.shape[:2] + (1,))], axis=2).astype(np.float32), \
            ("R", "G", "B")
    ids = g["object_id"]
    if not display:
        return np.stack([ids, g["triangle_id"]], axis=-1).astype(np.float32), ("object_id", "triangle_id")
    return _id_colors(ids).astype(np.float32), ("R", "G", "B")


def write_image(path, result, pass_name: str = "color") -> Path:
    """Write one pass of ``result`` to ``path`` (.exr: raw float32; .png: 8-bit, see module doc),
    atomically (:func:`impl.atomic.write_image`: a failed write raises ``WriteError`` and leaves
    any previous file intact)."""
    require("OpenImageIO", "writing PNG/EXR images")
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".exr", ".png"):
        raise ValueError(f"write_image: expected an output file ending in .png or .exr, got {str(path)!r}")
    img, names = pass_image(result, pass_name, display=suffix == ".png")
    if suffix == ".png":
        data = np.round(np.clip(img, 0.0, 1.0) * 255.0).astype(np.uint8)
    else:
        data = np.ascontiguousarray(img, dtype=np.float32)
    return atomic.write_image(path, data, names)
