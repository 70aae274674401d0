"""Complex numbers as 2D rotations (10.4.2, eq. 10.1-10.3), batched on pairs ``(..., 2)`` = (a, b)
for a + bi.

Eq. 10.1: (a + bi)(c + di) = (ac - bd) + (ad + bc)i; eq. 10.2: the conjugate a - bi; eq. 10.3:
|p| = sqrt(p p*) = sqrt(a^2 + b^2). A point (x, y) is the number x + yi, and multiplying it by
cos t + i sin t rotates it counter-clockwise by t: (x cos t - y sin t) + (x sin t + y cos t)i,
the same as ``v @ rotation_2d(t)`` (eq. 8.1). This is the 2D model of the quaternion (10.4).
"""
from __future__ import annotations

import numpy as np

from ._arrays import as_float, check_trailing

__all__ = ["product", "conjugate", "magnitude", "rotor", "rotate"]


def _pair(p, name):
    return check_trailing(as_float(p), (2,), name)


def product(p, q):
    """Eq. 10.1: (a + bi)(c + di) = (ac - bd) + (ad + bc)i."""
    p, q = _pair(p, "p"), _pair(q, "q")
    a, b, c, d = p[..., 0], p[..., 1], q[..., 0], q[..., 1]
    return np.stack([a * c - b * d, a * d + b * c], -1)


def conjugate(p):
    """Eq. 10.2: (a + bi)* = a - bi."""
    p = _pair(p, "p")
    return np.stack([p[..., 0], -p[..., 1]], -1)


def magnitude(p):
    """Eq. 10.3: |p| = sqrt(p p*) = sqrt(a^2 + b^2) (p p* is real)."""
    return np.sqrt(product(p, conjugate(p))[..., 0])


def rotor(theta):
    """The unit complex number cos theta + i sin theta that rotates by theta (radians)."""
    theta = as_float(theta)
    return np.stack([np.cos(theta), np.sin(theta)], -1)


def rotate(points, theta):
    """Rotate 2D points (..., 2) counter-clockwise by theta: p' = p (cos theta + i sin theta)."""
    return product(_pair(points, "points"), rotor(theta))
