"""Backface culling (15.9.1).

Screen space (what the pipeline uses): with y down, a triangle is clockwise, hence front-facing, iff
its signed area ``(x1-x0)(y2-y0) - (x2-x0)(y1-y0)`` is positive. The book's y-up formula (12.20)
gives the opposite sign. Modes: "back" keeps front faces, "front" (reverse) keeps back faces, "none"
keeps both; objects placed with a mirroring transform have their index order reversed beforehand
(the mirroring row of the impl/__init__.py conventions), so this test stays right under mirroring.

The 3D test (before projection) is given for comparison: back-facing iff n . (p - eye) > 0 for
any vertex p of the triangle. Looking only at the sign of the camera-space normal's z is wrong
(fig. 15.24).
"""
from __future__ import annotations

import numpy as np

from impl.render.layout import CULL_MODES

__all__ = ["CULL_MODES", "is_backfacing_3d", "keep_screen", "screen_signed_area"]


def screen_signed_area(screen) -> np.ndarray:
    """Twice the signed area of screen triangles ``(..., 3, 2+)`` in y-down pixel coordinates;
    > 0 means clockwise on screen = front-facing."""
    s = np.asarray(screen, dtype=np.float64)
    d1, d2 = s[..., 1, :2] - s[..., 0, :2], s[..., 2, :2] - s[..., 0, :2]
    return d1[..., 0] * d2[..., 1] - d2[..., 0] * d1[..., 1]


def keep_screen(screen, mode: str = "back") -> np.ndarray:
    """Mask of the screen triangles (..., 3, 2+) that survive culling ``mode``."""
    if mode not in CULL_MODES:
        raise ValueError(f"cull mode: expected one of {sorted(CULL_MODES)}, got {mode!r}")
    area = screen_signed_area(screen)
    if mode == "back":
        return area > 0
    if mode == "front":
        return area < 0
    return area != 0


def is_backfacing_3d(triangles, eye) -> np.ndarray:
    """The 3D test of 15.9.1 on world (or camera) triangles ``(..., 3, 3)`` listed clockwise from
    the front: back-facing iff n . (p0 - eye) > 0 with n = (p1 - p0) x (p2 - p0)."""
    t = np.asarray(triangles, dtype=np.float64)
    n = np.cross(t[..., 1, :] - t[..., 0, :], t[..., 2, :] - t[..., 0, :])
    return np.einsum("...i,...i->...", n, t[..., 0, :] - np.asarray(eye, dtype=np.float64)) > 0
