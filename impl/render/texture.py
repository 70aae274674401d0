"""Texture mapping (15.6): uv origin top-left (v = 0 is row 0), texel centres at
((i + 0.5)/W, (j + 0.5)/H); nearest = texel (floor(u W), floor(v H)); bilinear at
``uv * res - 0.5`` between the four nearest texel centres; wrap repeat / clamp / mirror applied to
integer texel indices (as Mitsuba's bitmap texture). Texels are linear RGBA float32.

All textures of a frame are packed into one flat RGBA array plus a table
``info[t] = (offset, width, height, filter, wrap)`` (columns ``T_*`` of
:mod:`impl.render.layout`) so a single compiled kernel reads them all.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from impl.render.layout import (FILTER_NEAREST, FILTERS, T_FILTER, T_HEIGHT, T_OFFSET, T_WIDTH, T_WRAP,
                                TEX_INFO_COLUMNS, WRAP_CLAMP, WRAP_REPEAT, WRAPS)

__all__ = ["FILTERS", "WRAPS", "pack_textures", "sample_rgba", "sample_texture", "wrap_index"]


def pack_textures(textures) -> tuple[np.ndarray, np.ndarray]:
    """(texels (N, 4) float32 RGBA, info (T, 5) int64) for a sequence of ``Texture`` objects;
    3-channel texels get alpha 1. An empty sequence gives a 1-texel dummy table."""
    chunks, info, offset = [], [], 0
    for tex in textures:
        t = np.asarray(tex.texels, dtype=np.float32)
        if t.ndim != 3 or t.shape[2] not in (1, 3, 4) or t.shape[0] < 1 or t.shape[1] < 1:
            raise ValueError(f"texture {tex.path}: expected (H, W, 1|3|4) texels, got {t.shape}")
        if t.shape[2] == 1:
            t = np.repeat(t, 3, axis=2)
        if t.shape[2] == 3:
            t = np.concatenate([t, np.ones(t.shape[:2] + (1,), np.float32)], axis=2)
        chunks.append(t.reshape(-1, 4))
        row = np.zeros(TEX_INFO_COLUMNS, np.int64)
        row[T_OFFSET], row[T_WIDTH], row[T_HEIGHT] = offset, t.shape[1], t.shape[0]
        row[T_FILTER], row[T_WRAP] = FILTERS[tex.filter], WRAPS[tex.wrap]
        info.append(row)
        offset += t.shape[0] * t.shape[1]
    if not chunks:
        return np.zeros((1, 4), np.float32), np.zeros((1, TEX_INFO_COLUMNS), np.int64)
    return np.concatenate(chunks), np.asarray(info, dtype=np.int64)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def wrap_index(i, size, wrap):
    """Integer texel index i wrapped into [0, size): repeat, clamp or mirror."""
    if wrap == WRAP_REPEAT:
        return i % size
    if wrap == WRAP_CLAMP:
        return min(max(i, 0), size - 1)
    m = i % (2 * size)
    return 2 * size - 1 - m if m >= size else m


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def sample_rgba(texels, info, tex, u, v, out):
    """Write the RGBA of texture ``tex`` at (u, v) into ``out`` (4,). Non-finite or absurdly
    large uv (beyond 1e12 texels) read as transparent black instead of overflowing."""
    off, w, h = info[tex, T_OFFSET], info[tex, T_WIDTH], info[tex, T_HEIGHT]
    filt, wrap = info[tex, T_FILTER], info[tex, T_WRAP]
    x, y = u * w, v * h
    if not (abs(x) < 1e12 and abs(y) < 1e12):
        for c in range(4):
            out[c] = 0.0
        return
    if filt == FILTER_NEAREST:
        i = wrap_index(math.floor(x), w, wrap)
        j = wrap_index(math.floor(y), h, wrap)
        for c in range(4):
            out[c] = texels[off + j * w + i, c]
        return
    x -= 0.5
    y -= 0.5
    fx, fy = math.floor(x), math.floor(y)     # int64, as in Python
    tx, ty = x - fx, y - fy
    i0 = wrap_index(fx, w, wrap)
    i1 = wrap_index(fx + 1, w, wrap)
    j0 = wrap_index(fy, h, wrap)
    j1 = wrap_index(fy + 1, h, wrap)
    for c in range(4):
        top = (1.0 - tx) * texels[off + j0 * w + i0, c] + tx * texels[off + j0 * w + i1, c]
        bottom = (1.0 - tx) * texels[off + j1 * w + i0, c] + tx * texels[off + j1 * w + i1, c]
        out[c] = (1.0 - ty) * top + ty * bottom


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def _sample_many(texels, info, uv, out):
    px = np.empty(4)
    for k in range(uv.shape[0]):
        sample_rgba(texels, info, 0, uv[k, 0], uv[k, 1], px)
        out[k, :] = px


def sample_texture(texture, uv) -> np.ndarray:
    """RGBA (..., 4) float64 of one ``Texture`` at uv (..., 2), as the renderer samples it."""
    texels, info = pack_textures([texture])
    uv = np.asarray(uv, dtype=np.float64)
    flat = np.ascontiguousarray(uv.reshape(-1, 2))
    out = np.empty((len(flat), 4))
    _sample_many(texels, info, flat, out)
    return out.reshape(uv.shape[:-1] + (4,))
