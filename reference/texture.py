"""Texture lookups (15.6, contract D), in numpy: uv origin top-left (v = 0 is row 0).

nearest: texel (floor(u·W), floor(v·H)); bilinear: at uv·res - 0.5 with texel centres at
(i + 0.5)/W (as Mitsuba's ``bitmap``); wrap modes act on integer texel indices:
repeat (i mod W), clamp (0..W-1), mirror (period 2W, reflected: W..2W-1 -> W-1..0).
"""
from __future__ import annotations

import numpy as np


def wrap_index(i: np.ndarray, size: int, mode: str) -> np.ndarray:
    if mode == "repeat":
        return np.mod(i, size)
    if mode == "clamp":
        return np.clip(i, 0, size - 1)
    if mode == "mirror":
        m = np.mod(i, 2 * size)
        return np.where(m >= size, 2 * size - 1 - m, m)
    raise ValueError(f"texture wrap: expected 'repeat', 'clamp' or 'mirror', got {mode!r}")


def sample(texels: np.ndarray, uv: np.ndarray, filter: str = "bilinear", wrap: str = "repeat") -> np.ndarray:
    """Texels (H, W, C) looked up at uv (..., 2) -> (..., C) float64."""
    tex = np.asarray(texels, np.float64)
    h, w = tex.shape[:2]
    u = np.asarray(uv, np.float64)[..., 0] * w
    v = np.asarray(uv, np.float64)[..., 1] * h
    if filter == "nearest":
        x = wrap_index(np.floor(u).astype(np.int64), w, wrap)
        y = wrap_index(np.floor(v).astype(np.int64), h, wrap)
        return tex[y, x]
    if filter != "bilinear":
        raise ValueError(f"texture filter: expected 'nearest' or 'bilinear', got {filter!r}")
    u, v = u - 0.5, v - 0.5
    x0, y0 = np.floor(u), np.floor(v)
    fx, fy = (u - x0)[..., None], (v - y0)[..., None]
    x0, y0 = x0.astype(np.int64), y0.astype(np.int64)
    xa, xb = wrap_index(x0, w, wrap), wrap_index(x0 + 1, w, wrap)
    ya, yb = wrap_index(y0, h, wrap), wrap_index(y0 + 1, h, wrap)
    top = tex[ya, xa] * (1 - fx) + tex[ya, xb] * fx
    bottom = tex[yb, xa] * (1 - fx) + tex[yb, xb] * fx
    return top * (1 - fy) + bottom * fy


def material_albedo_alpha(material, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """m_diff (*) texture RGB and alpha = opacity · texture alpha at uv (contract D)."""
    diffuse = np.asarray(material.diffuse, np.float64)
    n = uv.shape[:-1]
    tex = material.texture
    if tex is None:
        return np.broadcast_to(diffuse, n + (3,)).copy(), np.full(n, float(material.opacity))
    texel = sample(tex.texels, uv, tex.filter, tex.wrap)
    alpha = texel[..., 3] if texel.shape[-1] == 4 else np.ones(n)
    return texel[..., :3] * diffuse, alpha * float(material.opacity)
