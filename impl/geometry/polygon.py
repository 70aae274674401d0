"""Polygons, 12.7: signed area, convexity tests (12.7.3) and triangulation (12.7.4: fanning and
the max-min-angle diagonal split).

A polygon is an (N, 2) or (N, 3) vertex array listed clockwise seen from the front; 2D polygons
lie in the plane z = 0 with the front normal [0, 0, -1] (the book's 2D convention, 12.7.3).
"""

import numpy as np

from impl.math.vector import normalize
from ._arrays import as_point_list, dot, pad_to_3d
from .plane import raw_best_fit_normal

__all__ = [
    "polygon_signed_area_2d",
    "angle_sum",
    "is_convex",
    "concave_vertices",
    "fan_indices",
    "fan_triangles",
    "triangulate_max_min_angle",
]

# Listing 12.4: the angle sum may fall short of (n - 2)π by this much per vertex and still count
# as convex (round-off in acos).
ANGLE_TOLERANCE = 1e-4


def polygon_signed_area_2d(vertices):
    """Sum of the signed trapezoids under each edge (12.6.2): positive for clockwise vertices
    in a y-up frame, like eq. 12.20, of which it is the n-gon generalisation."""
    vertices = as_point_list("vertices", vertices, dim=2, minimum=3)
    x, y = vertices[..., 0], vertices[..., 1]
    xn, yn = np.roll(x, -1, axis=-1), np.roll(y, -1, axis=-1)
    return 0.5 * np.sum((yn + y) * (xn - x), axis=-1)


def angle_sum(vertices):
    """Listing 12.4's sum over the vertices of the smaller angle between the two edges
    ``e1 = v[i-1] - v[i]`` and ``e2 = v[i+1] - v[i]`` (``safeAcos`` of the unit dot product).

    A zero-length edge (a repeated vertex) contributes π/2 (its unit vector is taken as 0).
    """
    vertices = pad_to_3d(as_point_list("vertices", vertices, minimum=3))
    here = vertices
    e1 = normalize(np.roll(vertices, 1, axis=-2) - here)
    e2 = normalize(np.roll(vertices, -1, axis=-2) - here)
    return np.sum(np.arccos(np.clip(dot(e1, e2), -1.0, 1.0)), axis=-1)


def is_convex(vertices):
    """Listing 12.4 ``isConvex``: convex iff the angle sum is at least ``(n - 2)π - n·1e-4``.

    A convex polygon's angles sum to ``(n - 2)π``; at a concave vertex acos returns the
    exterior angle, so the sum falls short.
    """
    vertices = as_point_list("vertices", vertices, minimum=3)
    n = vertices.shape[-2]
    return angle_sum(vertices) >= (n - 2) * np.pi - n * ANGLE_TOLERANCE


def concave_vertices(vertices, normal=None):
    """The vertex-normal test of 12.7.3: a mask of the concave (reflex) vertices.

    Each vertex normal ``(v_i - v_{i-1}) x (v_{i+1} - v_i)`` is dotted with the polygon normal
    (``normal``, default the best-fit normal of eq. 12.13; 2D polygons use [0, 0, -1]); a
    negative dot marks a concave vertex.  Collinear vertices (dot 0) are not concave.
    """
    points = as_point_list("vertices", vertices, minimum=3)
    planar = points.shape[-1] == 2
    points = pad_to_3d(points)
    if normal is None:
        normal = np.array([0.0, 0.0, -1.0]) if planar else raw_best_fit_normal(points)
    normal = np.asarray(normal, dtype=np.float64)
    incoming = points - np.roll(points, 1, axis=-2)
    outgoing = np.roll(points, -1, axis=-2) - points
    return dot(np.cross(incoming, outgoing), normal[..., None, :]) < 0


def fan_indices(n):
    """Fan triangulation from the first vertex (12.7.4): triangles ``(0, i-1, i)`` for
    ``i = 2..n-1`` (the book's ``{v1, v_{i-1}, v_i}``, i = 3..n), n - 2 of them, (n-2, 3) int32.
    The winding of the polygon is kept."""
    if int(n) != n or n < 3:
        raise ValueError(f"Expected a polygon with n >= 3 vertices, got n = {n}.")
    i = np.arange(2, int(n), dtype=np.int32)
    return np.stack([np.zeros_like(i), i - 1, i], axis=-1)


def fan_triangles(vertices):
    """The fan of :func:`fan_indices` as vertex triples (..., n-2, 3, D)."""
    vertices = as_point_list("vertices", vertices, minimum=3)
    return vertices[..., fan_indices(vertices.shape[-2]), :]


def _angle(a, b):
    """Angle between two vectors (0 if either is zero)."""
    return float(np.arccos(np.clip(dot(normalize(a), normalize(b)), -1.0, 1.0)))


def triangulate_max_min_angle(vertices):
    """12.7.4's "smarter" triangulation of a convex polygon (N, 2|3) -> (N-2, 3) int32.

    Split along the diagonal that maximises the smallest of the four angles it makes at its
    two endpoints, then recurse on both halves (greedy, as the book describes; it avoids the
    fan's slivers but is not a global optimum).  The winding of the polygon is kept.  Concave
    polygons are out of scope (the book refers to [4], [19]): check :func:`is_convex` first.
    """
    points = pad_to_3d(as_point_list("vertices", vertices, minimum=3))
    if points.ndim != 2:
        raise ValueError(f"Expected one polygon of shape (N, 2|3), got {points.shape}.")
    triangles, pending = [], [list(range(len(points)))]
    while pending:
        ring = pending.pop()
        if len(ring) == 3:
            triangles.append(ring)
            continue
        best, split = -1.0, None
        m = len(ring)
        for a in range(m):
            for b in range(a + 2, m if a else m - 1):  # non-adjacent pairs only
                i, j = ring[a], ring[b]
                diagonal = points[j] - points[i]
                worst = min(
                    _angle(points[ring[a - 1]] - points[i], diagonal),
                    _angle(diagonal, points[ring[a + 1]] - points[i]),
                    _angle(points[ring[b - 1]] - points[j], -diagonal),
                    _angle(-diagonal, points[ring[(b + 1) % m]] - points[j]),
                )
                if worst > best:
                    best, split = worst, (a, b)
        a, b = split
        pending.append(ring[a : b + 1])
        pending.append(ring[b:] + ring[: a + 1])
    return np.array(sorted(triangles), dtype=np.int32)
