"""Intersections of lines, rays and planes with each other: 13.7 (two 2D lines), 13.8 (two 3D
rays) and 13.11 (three planes).  Batched; degenerate configurations are reported, never NaN."""

from enum import IntEnum
from typing import NamedTuple

import numpy as np

from ._arrays import as_float, as_vectors, dot, safe_divide

__all__ = [
    "LineRelation",
    "RayPair",
    "intersect_lines_2d",
    "intersect_rays_3d",
    "intersect_three_planes",
]

# Relative size of a determinant (against the product of the vector lengths) below which two
# directions count as parallel.
PARALLEL_TOLERANCE = 1e-12


class LineRelation(IntEnum):
    """How two lines relate (13.7, 13.8): the four cases of the book."""

    INTERSECTING = 0  # one common point
    PARALLEL = 1  # no common point, same direction
    COINCIDENT = 2  # the same line: infinitely many common points
    SKEW = 3  # 3D only: not parallel and no common point


def intersect_lines_2d(n1, d1, n2, d2):
    """Eq. 13.5: intersection of ``p·n1 = d1`` and ``p·n2 = d2`` -> ``(point, relation)``.

    ``x = (b2·d1 - b1·d2)/(a1·b2 - a2·b1)``, ``y = (a1·d2 - a2·d1)/(a1·b2 - a2·b1)``.
    For parallel and coincident lines (zero denominator) ``point`` is the point of line 1
    nearest the origin, ``d1·n1/|n1|²``, which lies on both lines when they coincide.
    """
    n1, n2 = as_vectors("n1", n1, 2), as_vectors("n2", n2, 2)
    d1, d2 = as_float("d1", d1), as_float("d2", d2)
    (a1, b1), (a2, b2) = np.moveaxis(n1, -1, 0), np.moveaxis(n2, -1, 0)
    det = a1 * b2 - a2 * b1
    length1, length2 = np.linalg.norm(n1, axis=-1), np.linalg.norm(n2, axis=-1)
    parallel = np.abs(det) <= PARALLEL_TOLERANCE * length1 * length2
    x = safe_divide(b2 * d1 - b1 * d2, det)
    y = safe_divide(a1 * d2 - a2 * d1, det)
    point = np.stack(np.broadcast_arrays(x, y), axis=-1)
    foot = safe_divide(d1, length1**2)[..., None] * n1
    residual = np.abs(dot(foot, n2) - d2)
    coincident = parallel & (residual <= 1e-9 * np.maximum(np.abs(d2), length2))
    relation = np.where(
        parallel, np.where(coincident, LineRelation.COINCIDENT, LineRelation.PARALLEL), LineRelation.INTERSECTING
    ).astype(np.int8)
    return np.where(parallel[..., None], foot, point), relation


class RayPair(NamedTuple):
    """Result of :func:`intersect_rays_3d` (13.8)."""

    t1: np.ndarray  # parameter of the closest point on ray 1
    t2: np.ndarray  # parameter of the closest point on ray 2
    point1: np.ndarray  # p1 + t1·d1
    point2: np.ndarray  # p2 + t2·d2
    gap: np.ndarray  # |point1 - point2|
    relation: np.ndarray  # LineRelation per pair (int8)


def intersect_rays_3d(p1, d1, p2, d2, tolerance=1e-9):
    """13.8: closest points of the lines ``p1 + t1·d1`` and ``p2 + t2·d2`` (any ``d`` lengths).

    ``t1 = ((p2 - p1) x d2)·(d1 x d2)/|d1 x d2|²``, ``t2 = ((p2 - p1) x d1)·(d1 x d2)/|d1 x d2|²``.
    The ``t`` are not clamped: check or clamp them for finite rays.  ``gap <= tolerance`` means
    the lines meet (INTERSECTING, or COINCIDENT when parallel); otherwise SKEW or PARALLEL.
    For parallel lines ``t1 = 0`` and ``t2`` is the foot of ``p1`` on line 2; a zero-length
    direction is treated as a line through its origin parallel to the other one.
    """
    p1, d1, p2, d2 = (as_vectors(n, v) for n, v in (("p1", p1), ("d1", d1), ("p2", p2), ("d2", d2)))
    cross = np.cross(d1, d2)
    denominator = dot(cross, cross)
    d11, d22 = dot(d1, d1), dot(d2, d2)
    scale = d11 * d22
    parallel = ~(denominator > PARALLEL_TOLERANCE**2 * scale) | (scale == 0)
    offset = p2 - p1
    t1 = np.where(parallel, 0.0, safe_divide(dot(np.cross(offset, d2), cross), denominator))
    t2_parallel = np.where(d22 > 0, safe_divide(dot(-offset, d2), d22), safe_divide(dot(offset, d1), d11))
    # For a zero-length d2 the "foot" moves along d1 instead: put t1 there and keep t2 = 0.
    zero_d2 = d22 == 0
    t1 = np.where(parallel & zero_d2, t2_parallel, t1)
    t2 = np.where(parallel, np.where(zero_d2, 0.0, t2_parallel), safe_divide(dot(np.cross(offset, d1), cross), denominator))
    point1 = p1 + t1[..., None] * d1
    point2 = p2 + t2[..., None] * d2
    gap = np.linalg.norm(point1 - point2, axis=-1)
    meets = gap <= tolerance
    relation = np.where(
        parallel,
        np.where(meets, LineRelation.COINCIDENT, LineRelation.PARALLEL),
        np.where(meets, LineRelation.INTERSECTING, LineRelation.SKEW),
    ).astype(np.int8)
    return RayPair(t1, t2, point1, point2, gap, relation)


def intersect_three_planes(n1, d1, n2, d2, n3, d3):
    """Eq. 13.7, corrected (Goldman, ref [11]) -> ``(point, ok)``:

    ``p = [d1(n2 x n3) + d2(n3 x n1) + d3(n1 x n2)] / ((n1 x n2)·n3)``.

    The book prints ``d1(n3 x n2)`` for the first term, which fails plane 1.  A zero
    denominator (two planes parallel, or all three through one line) gives ``ok = False`` and
    ``point = 0``.  The normals need not be unit.
    """
    n1, n2, n3 = (as_vectors(n, v) for n, v in (("n1", n1), ("n2", n2), ("n3", n3)))
    d1, d2, d3 = (as_float(n, v) for n, v in (("d1", d1), ("d2", d2), ("d3", d3)))
    n12 = np.cross(n1, n2)
    denominator = dot(n12, n3)
    scale = np.linalg.norm(n1, axis=-1) * np.linalg.norm(n2, axis=-1) * np.linalg.norm(n3, axis=-1)
    ok = np.abs(denominator) > PARALLEL_TOLERANCE * scale
    numerator = d1[..., None] * np.cross(n2, n3) + d2[..., None] * np.cross(n3, n1) + d3[..., None] * n12
    point = safe_divide(numerator, np.where(ok, denominator, 0.0)[..., None])
    return point, ok
