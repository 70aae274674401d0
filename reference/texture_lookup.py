"""Texture lookups (15.6, the impl/__init__.py conventions), in numpy: uv origin top-left (v = 0 is row 0), and the
barycentric tiling pattern of fig. 12.20.

nearest: texel (floor(u·W), floor(v·H)); bilinear: at uv·res - 0.5 with texel centres at
(i + 0.5)/W (as Mitsuba's ``bitmap``); wrap modes act on integer texel indices:
repeat (i mod W), clamp (0..W-1), mirror (period 2W, reflected: W..2W-1 -> W-1..0).
"""
from __future__ import annotations

import numpy as np

from impl.scene import BARYCENTRIC_COLOURS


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


def barycentric_pattern(triangle: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Fig. 12.20 colours (N, 3) of world points p (N, 3): the barycentric coordinates of p's
    orthogonal projection onto the triangle's plane (least squares in the edge basis:
    p - v1 = b2 (v2 - v1) + b3 (v3 - v1), b1 = 1 - b2 - b3), then the cell's colour from
    BARYCENTRIC_COLOURS[parity of the floor sum < 0, 4 [b1 >= 0] + 2 [b2 >= 0] + [b3 >= 0]]."""
    v1, v2, v3 = np.asarray(triangle, np.float64)
    e1, e2 = v2 - v1, v3 - v1
    d = np.asarray(p, np.float64) - v1
    g11, g12, g22 = e1 @ e1, e1 @ e2, e2 @ e2
    r1, r2 = d @ e1, d @ e2
    det = g11 * g22 - g12 * g12
    b2 = (g22 * r1 - g12 * r2) / det
    b3 = (g11 * r2 - g12 * r1) / det
    b = np.stack([1.0 - b2 - b3, b2, b3], axis=-1)
    code = (b >= 0) @ np.array([4, 2, 1])
    parity = (np.floor(b).sum(axis=-1) < 0).astype(np.int64)
    return BARYCENTRIC_COLOURS[parity, code]


def material_albedo_alpha(material, uv: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """m_diff (*) (texture RGB at uv, or the barycentric pattern at world points p) and
    alpha = opacity · texture alpha (the blending row of the impl/__init__.py conventions)."""
    diffuse = np.asarray(material.diffuse, np.float64)
    n = uv.shape[:-1]
    tex = material.texture
    if material.pattern is not None:
        return barycentric_pattern(material.pattern.triangle, p) * diffuse, np.full(n, float(material.opacity))
    if tex is None:
        return np.broadcast_to(diffuse, n + (3,)).copy(), np.full(n, float(material.opacity))
    texel = sample(tex.texels, uv, tex.filter, tex.wrap)
    alpha = texel[..., 3] if texel.shape[-1] == 4 else np.ones(n)
    return texel[..., :3] * diffuse, alpha * float(material.opacity)
