"""Texture images for fixtures (15.6): built-in test patterns generated in code and image
files read raw with OpenImageIO.

All texels are linear float32 ``(H, W, C)``, C = 3 or 4 (alpha last), row 0 = v = 0 = the top.
Built-ins are deterministic; :data:`BUILTIN_VERSION` enters ``Scene.sha256`` so that a change
of a pattern makes the goldens that use it stale.
"""
from __future__ import annotations

import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..optional import require

BUILTIN_VERSION = "1"

# Quadrant colours of builtin:quadrants, as seen on the texture (top-left origin).
QUADRANT_COLORS = {
    "top_left": (0.9, 0.1, 0.1),      # red
    "top_right": (0.1, 0.8, 0.1),     # green
    "bottom_left": (0.1, 0.2, 0.9),   # blue
    "bottom_right": (0.9, 0.9, 0.1),  # yellow
}
MARKER_COLOR = (1.0, 1.0, 1.0)        # white square in the top-left quadrant, off its centre


def quadrants(size: int = 64) -> np.ndarray:
    """Four coloured quadrants (red TL, green TR, blue BL, yellow BR) and a white square
    marker inside the top-left quadrant touching neither its centre nor its diagonal
    (rows [size/16, 3size/16), columns [size/16, 5size/16)), so that a mirror in u, a flip in v
    and a transpose (u <-> v swap) all move it visibly."""
    h = size // 2
    img = np.empty((size, size, 3), np.float32)
    img[:h, :h] = QUADRANT_COLORS["top_left"]
    img[:h, h:] = QUADRANT_COLORS["top_right"]
    img[h:, :h] = QUADRANT_COLORS["bottom_left"]
    img[h:, h:] = QUADRANT_COLORS["bottom_right"]
    s = size // 16
    img[s:3 * s, s:5 * s] = MARKER_COLOR
    return img


def checker(size: int = 64, cells: int = 8) -> np.ndarray:
    """A ``cells`` x ``cells`` checkerboard, light (0.9) where (row + column) is even, dark (0.1)."""
    idx = np.arange(size) * cells // size
    light = (idx[:, None] + idx[None, :]) % 2 == 0
    return np.repeat(np.where(light, 0.9, 0.1).astype(np.float32)[..., None], 3, axis=2)


def uvgrid(size: int = 64, lines: int = 8) -> np.ndarray:
    """red = u and green = v at each texel centre, blue 0.2, with white lines on every
    ``size/lines``-th texel row and column: reads uv directly off an image."""
    c = (np.arange(size, dtype=np.float32) + 0.5) / size
    img = np.empty((size, size, 3), np.float32)
    img[..., 0] = c[None, :]
    img[..., 1] = c[:, None]
    img[..., 2] = 0.2
    on_line = np.arange(size) % (size // lines) == 0
    img[on_line, :] = 1.0
    img[:, on_line] = 1.0
    return img


def cutout(size: int = 64, cells: int = 4) -> np.ndarray:
    """RGBA: an orange checkerboard whose dark cells are almost transparent (alpha 0.1) and
    light cells opaque (alpha 1): the alpha test (alpha_cutoff) punches holes in it."""
    idx = np.arange(size) * cells // size
    light = (idx[:, None] + idx[None, :]) % 2 == 0
    img = np.empty((size, size, 4), np.float32)
    img[..., :3] = (1.0, 0.55, 0.1)
    img[..., 3] = np.where(light, 1.0, 0.1)
    return img


BUILTINS = {"quadrants": quadrants, "checker": checker, "uvgrid": uvgrid, "cutout": cutout}


def builtin(name: str) -> np.ndarray:
    """The built-in texture ``name`` (a key of :data:`BUILTINS`)."""
    return BUILTINS[name]()


class TexturePixelsError(ValueError):
    """An image larger than the caller's ``max_pixels`` (found from its header, not decoded)."""

    def __init__(self, path, width: int, height: int, limit: int):
        self.width, self.height, self.pixels = width, height, width * height
        super().__init__(f"{path}: {width} x {height} = {self.pixels} pixels, more than {limit}")


@contextmanager
def native_stderr(into: list):
    """Collect into ``into`` what native code writes to file descriptor 2 during the block, so
    that a message printed by a C library becomes part of one error line instead of a stray one."""
    sys.stderr.flush()
    with tempfile.TemporaryFile() as capture:
        saved = os.dup(2)
        os.dup2(capture.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            capture.seek(0)
            into.append(capture.read().decode("utf-8", "replace"))


def read_texture(path: Path, max_pixels: int | None = None) -> np.ndarray:
    """Read an image file raw (no sRGB decoding): 8-bit -> byte/255, 16-bit -> value/65535,
    float kept; colour and alpha exactly as stored (straight alpha: OpenImageIO would otherwise
    premultiply PNG colours by alpha). Grey becomes RGB, grey+alpha becomes RGBA.
    Returns float32 (H, W, 3|4). An image of more than ``max_pixels`` pixels (per its header)
    raises :class:`TexturePixelsError` before anything is decoded."""
    oiio = require("OpenImageIO", f"reading the image texture {path}")

    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    printed = []
    with native_stderr(printed):              # libpng prints a damaged header's error itself
        inp = oiio.ImageInput.open(str(path), config)
    if inp is None:                      # one line: libpng's reasons come with newlines
        reason = " ".join((oiio.geterror() or "".join(printed)).split()) or "not a readable image"
        raise ValueError(f"cannot read image {path}: {reason}")
    try:
        spec = inp.spec()
        if max_pixels is not None and spec.width * spec.height > max_pixels:
            raise TexturePixelsError(path, spec.width, spec.height, max_pixels)
        if spec.width < 1 or spec.height < 1 or spec.nchannels < 1 or spec.depth > 1:
            raise ValueError(f"cannot read image {path}: {spec.width} x {spec.height} x "
                             f"{spec.nchannels} channels, depth {spec.depth}")
        base = str(spec.format)
        fmt, scale = {"uint8": ("uint8", 255.0), "uint16": ("uint16", 65535.0)}.get(base, ("float", 1.0))
        with native_stderr(printed):          # and a damaged body's
            data = inp.read_image(0, 0, 0, spec.nchannels, fmt)
        errors = inp.geterror()
    finally:
        inp.close()
    if data is None or errors:
        errors = errors or oiio.geterror() or "".join(printed)
        reason = next((line.strip() for line in errors.splitlines() if line.strip()), "truncated or corrupt")
        raise ValueError(f"cannot read image {path}: {reason}")
    texels = (np.asarray(data, np.float64) / scale).astype(np.float32).reshape(
        spec.height, spec.width, spec.nchannels)
    if spec.nchannels in (1, 2):
        grey = np.repeat(texels[..., :1], 3, axis=2)
        texels = grey if spec.nchannels == 1 else np.concatenate([grey, texels[..., 1:]], axis=2)
    elif spec.nchannels > 4:
        texels = texels[..., :4]
    return np.ascontiguousarray(texels)
