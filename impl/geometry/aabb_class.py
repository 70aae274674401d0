"""The book's ``AABB3`` class (13.20, listings 13.3/13.4), method by method, in snake_case.

A thin wrapper over the batched functions of :mod:`.aabb` and :mod:`.intersect_aabb`; ``min``
and ``max`` are float64 3-vectors.  Misses return ``inf`` where the book returns 1e30.  The
printed ``add()`` overloads compare y and z against ``min.x``/``max.x`` (and the box version
mixes up bounds); both are fixed here.
"""

import numpy as np

from . import _kernels
from ._arrays import as_vectors
from .aabb import aabb_contains, aabb_from_points, transform_aabb
from .batched import intersect_rays_aabbs
from .closest import closest_point_on_aabb
from .intersect_aabb import aabbs_intersect, classify_aabb_plane, intersect_moving_aabb_plane, intersect_moving_aabbs
from .intersect_sphere import sphere_intersects_aabb

__all__ = ["AABB3", "intersect_aabbs", "intersect_moving_aabb", "BIG_NUMBER"]

# listing 13.4 ``empty()``: kBigNumber = 1e37f
BIG_NUMBER = 1e37


def _vector(name, value):
    array = as_vectors(name, value).astype(np.float64)
    if array.shape != (3,):
        raise ValueError(f"Expected `{name}` to be one 3-vector, got shape {array.shape}.")
    return array


class AABB3:
    """Axis-aligned bounding box ``[min, max]`` (13.20).  ``AABB3()`` is the empty box."""

    def __init__(self, min=None, max=None):  # noqa: A002  (the book's member names)
        if (min is None) != (max is None):
            raise ValueError("Pass both `min` and `max`, or neither (the empty box).")
        if min is None:
            self.min, self.max = np.full(3, BIG_NUMBER), np.full(3, -BIG_NUMBER)
        else:
            self.min, self.max = _vector("min", min), _vector("max", max)

    @classmethod
    def from_points(cls, points):
        """The result of ``empty()`` then ``add(p)`` for every point (listing 12.1), computed as
        the component-wise min/max; no points give the empty box."""
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[-1] != 3:
            raise ValueError(f"Expected `points` of shape (N, 3), got {points.shape}.")
        box = cls()
        if len(points):
            box.min, box.max = aabb_from_points(points)
        return box

    def __repr__(self):
        return f"AABB3(min={self.min.tolist()}, max={self.max.tolist()})"

    # -- dimensions ---------------------------------------------------------------------
    def size(self):
        """``max - min``."""
        return self.max - self.min

    def x_size(self):
        return float(self.max[0] - self.min[0])

    def y_size(self):
        return float(self.max[1] - self.min[1])

    def z_size(self):
        return float(self.max[2] - self.min[2])

    def center(self):
        """``(min + max)·0.5``."""
        return (self.min + self.max) * 0.5

    def corner(self, i):
        """Corner ``i`` in 0..7: bit 0 -> max.x, bit 1 -> max.y, bit 2 -> max.z."""
        if not (isinstance(i, (int, np.integer)) and 0 <= i <= 7):
            raise ValueError(f"Expected a corner index 0..7, got {i!r}.")
        return np.array([(self.max if i & bit else self.min)[axis] for axis, bit in enumerate((1, 2, 4))])

    # -- building ---------------------------------------------------------------------------
    def empty(self):
        """min = (1e37, 1e37, 1e37), max = -min: every ``add`` then sets both bounds."""
        self.min[:] = BIG_NUMBER
        self.max[:] = -BIG_NUMBER

    def add(self, item):
        """Grow to include a point or another ``AABB3`` (corrected: each axis against its own
        bounds)."""
        if isinstance(item, AABB3):
            lo, hi = item.min, item.max
        else:
            lo = hi = _vector("point", item)
        np.minimum(self.min, lo, out=self.min)
        np.maximum(self.max, hi, out=self.max)

    def set_to_transformed_box(self, box, m):
        """The AABB of ``box`` transformed by ``v @ m`` (12.4.4); ``m`` is 4x3, 4x4 or 3x3.
        An empty box stays empty."""
        if box.is_empty():
            self.empty()
            return
        self.min, self.max = (np.asarray(v, dtype=np.float64) for v in transform_aabb(box.min, box.max, m))

    # -- queries ----------------------------------------------------------------------------
    def is_empty(self):
        """True iff min > max on some axis."""
        return bool(np.any(self.min > self.max))

    def contains(self, p):
        """Inclusive on all six bounds."""
        return bool(aabb_contains(self.min, self.max, _vector("p", p)))

    def closest_point_to(self, p):
        """Per-axis clamp of ``p`` onto the box (13.5)."""
        return closest_point_on_aabb(_vector("p", p), self.min, self.max)

    def intersects_sphere(self, center, radius):
        """Arvo (13.14): ``|closest_point_to(c) - c|² < r²``, so a tangent sphere is False."""
        return bool(sphere_intersects_aabb(_vector("center", center), radius, self.min, self.max))

    def ray_intersect(self, ray_org, ray_delta, return_normal=False):
        """Woo (13.17): the parametric ``t`` in [0, 1] where ``ray_org + t·ray_delta`` enters
        the box, ``inf`` on a miss, 0 if the origin is inside.  With ``return_normal`` returns
        ``(t, normal)``: the entered face's outward normal, ``-delta`` normalised when inside,
        0 on a miss."""
        org, delta = _vector("ray_org", ray_org), _vector("ray_delta", ray_delta)
        if return_normal:
            hits = intersect_rays_aabbs(org, delta, self.min, self.max)
            return float(hits.t), hits.normal
        t, _, _ = _kernels.woo_ray_box(*org.tolist(), *delta.tolist(), *self.min.tolist(), *self.max.tolist())
        return t

    def classify_plane(self, n, d):
        """+1 if entirely in front of ``p·n = d``, -1 if entirely behind, 0 if straddling."""
        return int(classify_aabb_plane(self.min, self.max, _vector("n", n), d))

    def intersect_plane(self, n, plane_d, direction):
        """Distance the box travels along unit ``direction`` before it touches the front of the
        plane (unit ``n``): 0 if already penetrating, ``inf`` if it never does."""
        t, _ = intersect_moving_aabb_plane(self.min, self.max, _vector("n", n), plane_d, _vector("direction", direction))
        return float(t)


def intersect_aabbs(box1, box2, return_intersection=False):
    """``intersectAABBs``: True unless separated on some axis (touching intersects).  With
    ``return_intersection`` returns ``(hit, AABB3 of the overlap or None)``."""
    hit, lo, hi = aabbs_intersect(box1.min, box1.max, box2.min, box2.max)
    hit = bool(hit)
    if not return_intersection:
        return hit
    return hit, (AABB3(lo, hi) if hit else None)


def intersect_moving_aabb(stationary_box, moving_box, d):
    """``intersectMovingAABB``: first contact ``t`` in [0, 1] of ``moving_box`` displaced by
    ``d``, ``inf`` if none (13.18)."""
    t, _ = intersect_moving_aabbs(stationary_box.min, stationary_box.max, moving_box.min, moving_box.max, _vector("d", d))
    return float(t)

