"""Closest-point tests, 13.1-13.5 (batched; each returns the closest point on the primitive)."""

import numpy as np

from ._arrays import as_float, as_vectors, dot, safe_divide

__all__ = [
    "closest_point_on_line",
    "closest_point_on_ray",
    "closest_point_on_unit_ray",
    "closest_point_on_plane",
    "closest_point_on_sphere",
    "closest_point_on_aabb",
]


def closest_point_on_line(q, n, d):
    """Eq. 13.1: ``q' = q + (d - q·n)·n`` for the 2D line ``p·n = d`` with unit ``n``.

    Works in any dimension (in 3D it is eq. 13.3, the plane).  The distance is ``|d - q·n|``.
    """
    q, n = as_float("q", q), as_float("n", n)
    return q + (as_float("d", d) - dot(q, n))[..., None] * n


def closest_point_on_plane(q, n, d):
    """Eq. 13.3: ``q' = q + (d - q·n)·n`` for the plane ``p·n = d`` with unit ``n``."""
    return closest_point_on_line(as_vectors("q", q), as_vectors("n", n), d)


def closest_point_on_ray(q, p_org, delta):
    """13.2 for the book's ray ``p_org + t·delta``, t in [0, 1] (any length of ``delta``)
    -> ``(point, t)``.

    ``t = delta·(q - p_org)/(delta·delta)``, clamped to [0, 1].  (The book prints ``/|delta|``,
    which is right only for unit ``delta``.)  A zero-length ray returns its origin, ``t = 0``.
    """
    q, p_org, delta = as_float("q", q), as_float("p_org", p_org), as_float("delta", delta)
    t = np.clip(safe_divide(dot(delta, q - p_org), dot(delta, delta)), 0.0, 1.0)
    return p_org + t[..., None] * delta, t


def closest_point_on_unit_ray(q, p_org, direction, length):
    """Eq. 13.2 for a unit ``direction`` and t in [0, length] -> ``(point, t)``.

    ``t = direction·(q - p_org)``; ``t < 0`` gives the origin, ``t > length`` the end point.
    """
    q, p_org, direction = as_float("q", q), as_float("p_org", p_org), as_float("direction", direction)
    t = np.clip(dot(direction, q - p_org), 0.0, as_float("length", length))
    return p_org + t[..., None] * direction, t


def closest_point_on_sphere(q, center, radius):
    """Eq. 13.4: ``d = c - q``, ``q' = q + ((|d| - r)/|d|)·d`` (circle or sphere).

    Points inside are projected onto the surface too.  For ``q = c`` every surface point is
    equally close; the answer is then ``c + r·[1, 0, ...]`` (documented choice, never NaN).
    """
    q, center = as_float("q", q), as_float("center", center)
    radius = as_float("radius", radius)
    d = center - q
    length = np.linalg.norm(d, axis=-1)
    point = q + safe_divide(length - radius, length)[..., None] * d
    axis = np.zeros(q.shape[-1])
    axis[0] = 1.0
    at_center = (length == 0)[..., None]
    return np.where(at_center, center + radius[..., None] * axis, point)


def closest_point_on_aabb(q, box_min, box_max):
    """13.5 / listing 13.1: clamp each coordinate to [min, max] ("push q onto the box").

    A point inside the box returns itself.
    """
    return np.clip(as_vectors("q", q), as_vectors("box_min", box_min), as_vectors("box_max", box_max))
