"""AABB tests: AABB-plane static and moving (13.10), AABB-AABB static and moving (13.18).

Batched over ``(box_min, box_max)`` arrays (..., 3); these are the loops of the book's
``AABB3::classifyPlane``, ``AABB3::intersectPlane``, ``intersectAABBs`` and
``intersectMovingAABB`` (13.20), with ``inf`` for the book's 1e30.
"""

import numpy as np

from ._arrays import as_float, as_vectors

__all__ = [
    "aabb_plane_extent",
    "classify_aabb_plane",
    "intersect_moving_aabb_plane",
    "aabbs_intersect",
    "intersect_moving_aabbs",
]


def aabb_plane_extent(box_min, box_max, n):
    """13.10: ``(minD, maxD)``, the least and greatest ``p·n`` over the box's corners
    (``n_i > 0`` pairs min_i with minD, otherwise max_i)."""
    box_min, box_max, n = as_vectors("box_min", box_min), as_vectors("box_max", box_max), as_vectors("n", n)
    positive = n > 0
    min_d = np.sum(n * np.where(positive, box_min, box_max), axis=-1)
    max_d = np.sum(n * np.where(positive, box_max, box_min), axis=-1)
    return min_d, max_d


def classify_aabb_plane(box_min, box_max, n, d):
    """``AABB3::classifyPlane``: +1 if ``minD >= d`` (entirely in front), -1 if ``maxD <= d``
    (entirely behind), 0 if the box straddles the plane; int8.  A box touching the plane
    from one side counts as being on that side."""
    min_d, max_d = aabb_plane_extent(box_min, box_max, n)
    d = as_float("d", d)
    return np.where(min_d >= d, 1, np.where(max_d <= d, -1, 0)).astype(np.int8)


def intersect_moving_aabb_plane(box_min, box_max, n, d, direction):
    """``AABB3::intersectPlane``: the box moves along the unit ``direction`` toward the front
    of the fixed plane (unit ``n``) -> ``(distance, hit)``.

    ``dot = n·direction >= 0`` (not approaching the front) or ``maxD <= d`` (already wholly
    behind) is a miss.  Otherwise the leading corner (the minD one) touches after
    ``(d - minD)/dot``; a box already penetrating gives 0.  The result is a distance
    travelled: compare it with the length of the motion.  Non-unit vectors raise ValueError.
    """
    n, direction = as_vectors("n", n), as_vectors("direction", direction)
    for name, v in (("n", n), ("direction", direction)):
        if np.any(np.abs(np.sum(v * v, axis=-1) - 1.0) >= 0.01):
            raise ValueError(f"Expected a unit `{name}` (|{name}·{name} - 1| < 0.01, as the book asserts), got {v.tolist()}.")
    d = as_float("d", d)
    approach = np.sum(n * direction, axis=-1)
    min_d, max_d = aabb_plane_extent(box_min, box_max, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.maximum((d - min_d) / approach, 0.0)
    hit = (approach < 0) & (max_d > d)
    return np.where(hit, t, np.inf), hit


def aabbs_intersect(min1, max1, min2, max2):
    """``intersectAABBs``: -> ``(hit, overlap_min, overlap_max)``.

    Separated iff on **any** axis ``min1 > max2`` or ``max1 < min2`` (touching counts as
    intersecting).  The overlap box is (max of the mins, min of the maxes); it is empty
    (min > max) where there is no hit.
    """
    min1, max1, min2, max2 = (as_vectors(n, v) for n, v in (("min1", min1), ("max1", max1), ("min2", min2), ("max2", max2)))
    separated = np.any((min1 > max2) | (max1 < min2), axis=-1)
    return ~separated, np.maximum(min1, min2), np.minimum(max1, max2)


def intersect_moving_aabbs(stationary_min, stationary_max, moving_min, moving_max, d):
    """``intersectMovingAABB`` (13.18): the moving box is displaced by ``d`` over t in [0, 1]
    -> ``(t_enter, hit)``.

    Per axis: ``enter = (s_min - m_max)/d_i``, ``leave = (s_max - m_min)/d_i``, swapped when
    ``enter > leave``; the intervals are intersected with [0, 1].  An axis with ``d_i = 0``
    must overlap strictly (touching faces there count as no contact, as the book's code).
    Returns the start of the contact interval (0 if the boxes overlap from the start).
    """
    s_min, s_max, m_min, m_max, d = (
        as_vectors(n, v)
        for n, v in (("stationary_min", stationary_min), ("stationary_max", stationary_max),
                     ("moving_min", moving_min), ("moving_max", moving_max), ("d", d))
    )
    moving = d != 0
    with np.errstate(divide="ignore", invalid="ignore"):
        enter = (s_min - m_max) / d
        leave = (s_max - m_min) / d
    first, last = np.minimum(enter, leave), np.maximum(enter, leave)
    first = np.where(moving, first, -np.inf)
    last = np.where(moving, last, np.inf)
    still_ok = np.all(moving | ((s_min < m_max) & (s_max > m_min)), axis=-1)
    t_enter = np.maximum(np.max(first, axis=-1), 0.0)
    t_leave = np.minimum(np.min(last, axis=-1), 1.0)
    hit = still_ok & (t_enter <= t_leave)
    return np.where(hit, t_enter, np.inf), hit
