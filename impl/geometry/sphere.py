"""Spheres and circles, 12.3: measures (eq. 12.8-12.10), containment (eq. 12.6), bounding spheres;
the parametric circle of 12.1."""

import numpy as np

from ._arrays import as_float, as_point_list, dot

__all__ = [
    "diameter",
    "circumference",
    "circle_area",
    "sphere_surface_area",
    "sphere_volume",
    "sphere_contains",
    "bounding_sphere",
    "circle_point",
    "circle_point_at_length",
]


def diameter(radius):
    """Eq. 12.8: ``D = 2r``."""
    return 2.0 * as_float("radius", radius)


def circumference(radius):
    """Eq. 12.8: ``C = 2πr = πD``."""
    return 2.0 * np.pi * as_float("radius", radius)


def circle_area(radius):
    """Eq. 12.9: ``A = πr²``."""
    return np.pi * as_float("radius", radius) ** 2


def sphere_surface_area(radius):
    """Eq. 12.10: ``S = 4πr²``."""
    return 4.0 * np.pi * as_float("radius", radius) ** 2


def sphere_volume(radius):
    """Eq. 12.10: ``V = (4/3)πr³``."""
    return 4.0 / 3.0 * np.pi * as_float("radius", radius) ** 3


def circle_point(t, center=(0.0, 0.0), radius=1.0):
    """12.1's parametric circle: ``x(t) = cx + r cos 2πt``, ``y(t) = cy + r sin 2πt``, one turn
    counter-clockwise (y up) from +x as t goes 0 -> 1; t (...,) gives points (..., 2)."""
    t = as_float("t", t)
    c = as_float("center", center)
    r = as_float("radius", radius)
    a = 2.0 * np.pi * t
    return c + r[..., None] * np.stack([np.cos(a), np.sin(a)], axis=-1)


def circle_point_at_length(s, center=(0.0, 0.0), radius=1.0):
    """The same circle with 12.1's alternative range: the parameter is the arc length s in
    [0, l], l = 2πr (eq. 12.8), so equal steps of s are equal distances along the curve."""
    s, r = as_float("s", s), as_float("radius", radius)
    if np.any(r <= 0):
        raise ValueError(f"circle_point_at_length: expected radius > 0, got {radius}")
    return circle_point(s / circumference(r), center, r)


def sphere_contains(center, radius, p):
    """Eq. 12.6 with ``<=``: is ``p`` inside the solid ball (or disc) ``|p - c| <= r``?

    Works in 2D and 3D; the boundary counts as inside.
    """
    center, p = as_float("center", center), as_float("p", p)
    e = p - center
    return dot(e, e) <= as_float("radius", radius) ** 2


def bounding_sphere(points):
    """A bounding sphere of points (..., N, D): the centre of their AABB and the largest
    distance from it (12.4.3; not the minimal sphere, which the book leaves to refs [4], [16])."""
    points = as_point_list("points", points)
    center = 0.5 * (points.min(axis=-2) + points.max(axis=-2))
    offsets = points - center[..., None, :]
    radius = np.sqrt(np.max(dot(offsets, offsets), axis=-1))
    return center, radius
