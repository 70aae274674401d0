"""The barycentric tiling pattern (fig. 12.20) as a procedural texture: a surface point is
coloured by the cell of the plane's tiling by copies of a triangle that holds it.

The barycentric coordinates of eq. 12.24 are an affine function of the point (an off-plane point
is projected onto the triangle's plane), so each patterned object carries the (4, 3) matrix A
with ``(b1, b2, b3) = [x, y, z, 1] @ A``, fitted once per frame from
:func:`impl.geometry.triangle.barycentric_3d`; the compiled fragment kernel then evaluates it per
fragment and looks the colour up in ``impl.scene.BARYCENTRIC_COLOURS`` (the fixture format's
table: sign code and cell parity).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from impl.geometry.triangle import barycentric_3d
from impl.scene.model import BARYCENTRIC_COLOURS

__all__ = ["BARYCENTRIC_COLOURS", "barycentric_affine", "pattern_rgb"]


def barycentric_affine(triangle: np.ndarray) -> np.ndarray:
    """A (4, 3) with ``barycentric_3d(p, *triangle) == [p, 1] @ A`` for every point p: fitted on
    the three vertices and a point off the plane (eq. 12.24 is affine in p)."""
    v1, v2, v3 = np.asarray(triangle, np.float64)
    n = np.cross(v2 - v1, v3 - v1)
    length = float(np.linalg.norm(n))
    if not length > 0.0:
        raise ValueError(f"barycentric pattern: expected a triangle of non-zero area, got "
                         f"{np.asarray(triangle).tolist()}")
    points = np.stack([v1, v2, v3, v1 + n / length])
    b, _ = barycentric_3d(points, v1, v2, v3)
    return np.linalg.solve(np.c_[points, np.ones(4)], b)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def pattern_rgb(patterns, obj, px, py, pz, colours, out):
    """Write into ``out[:3]`` the fig. 12.20 colour of world point (px, py, pz) for the pattern
    ``patterns[obj]`` (a (4, 3) affine barycentric map); ``colours`` = BARYCENTRIC_COLOURS."""
    code = 0
    floors = 0.0
    for i in range(3):
        b = (px * patterns[obj, 0, i] + py * patterns[obj, 1, i] + pz * patterns[obj, 2, i]
             + patterns[obj, 3, i])
        if b >= 0.0:
            code += 4 >> i
        floors += math.floor(b)
    parity = 1 if floors < 0.0 else 0
    for c in range(3):
        out[c] = colours[parity, code, c]
