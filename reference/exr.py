"""Float32 OpenEXR and 8-bit PNG files through OpenImageIO (named channels). Every write goes
through :func:`impl.atomic.write_image` (temp file, read-back check, rename): a failure raises
``WriteError`` (an ``OSError``) naming the path and leaves the previous file intact.

Channels are written as ``float`` (never the float16 default of many writers) and read back
by name, so the order OpenEXR stores them in (alphabetical) does not matter.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from impl.atomic import write_image

# OpenImageIO stamps EXRs with the current time unless told otherwise; a fixed stamp makes
# identical renders byte-identical files (git stores an unchanged golden once).
FIXED_DATETIME = "2000:01:01 00:00:00"


def _oiio():
    import OpenImageIO as oiio
    return oiio


def write_exr(path: Path | str, channels: dict[str, np.ndarray]) -> None:
    """Write ``{name: (H, W) array}`` as one float32 EXR with those channel names (zip)."""
    if not channels:
        raise ValueError(f"write_exr({path}): expected at least one channel, got none")
    shapes = {name: np.shape(a) for name, a in channels.items()}
    first = next(iter(shapes.values()))
    if len(first) != 2 or any(s != first for s in shapes.values()):
        raise ValueError(f"write_exr({path}): expected channels of one (H, W) shape, got {shapes}")
    names = list(channels)
    pixels = np.stack([np.asarray(channels[n], np.float32) for n in names], axis=-1)
    write_image(path, pixels, names, {"compression": "zip", "DateTime": FIXED_DATETIME})


def read_exr(path: Path | str) -> dict[str, np.ndarray]:
    """Read an EXR as ``{channel name: (H, W) float32 array}``."""
    oiio = _oiio()
    inp = oiio.ImageInput.open(str(path))
    if inp is None:
        raise OSError(f"cannot read {path}: {_first_line(oiio.geterror())}")
    try:
        spec = inp.spec()
        pixels = inp.read_image(0, 0, 0, spec.nchannels, "float")
        errors = inp.geterror()
    finally:
        inp.close()
    if pixels is None or errors:
        raise OSError(f"cannot read {path}: {_first_line(errors or oiio.geterror())}")
    pixels = np.asarray(pixels, np.float32).reshape(spec.height, spec.width, spec.nchannels)
    return {name: pixels[..., k].copy() for k, name in enumerate(spec.channelnames)}


def _first_line(error: str) -> str:
    """OpenImageIO's first error line, or a reason when it gave none (it often does not)."""
    lines = [line.strip() for line in (error or "").splitlines() if line.strip()]
    return lines[0] if lines else "not a complete image file (truncated or corrupt)"


def write_rgb_exr(path: Path | str, rgb: np.ndarray) -> None:
    """Write an ``(H, W, 3)`` linear RGB image as float32 R, G, B channels."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"write_rgb_exr({path}): expected an (H, W, 3) image, got shape {rgb.shape}")
    write_exr(path, {"R": rgb[..., 0], "G": rgb[..., 1], "B": rgb[..., 2]})


def read_rgb_exr(path: Path | str) -> np.ndarray:
    """Read the R, G, B channels of an EXR as ``(H, W, 3)`` float32."""
    channels = read_exr(path)
    missing = {"R", "G", "B"} - set(channels)
    if missing:
        raise ValueError(f"{path}: expected channels R, G, B, got {sorted(channels)}")
    return np.stack([channels["R"], channels["G"], channels["B"]], axis=-1)


def linear_to_srgb8(rgb: np.ndarray) -> np.ndarray:
    """Clamp linear RGB to [0, 1] and encode it as 8-bit sRGB (for previews only)."""
    c = np.clip(np.nan_to_num(np.asarray(rgb, np.float64)), 0.0, 1.0)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.round(s * 255.0).astype(np.uint8)


def write_png(path: Path | str, rgb8: np.ndarray) -> None:
    """Write an ``(H, W, 3)`` uint8 image as PNG."""
    write_image(path, np.ascontiguousarray(rgb8, np.uint8))
