"""Simple, complex and self-intersecting polygons (12.7.1, 12.7.2), 2D, y up.

12.7.1: a simple polygon is one boundary listed clockwise (seen from the front); a complex one
may have holes, and becomes simple by adding, per hole, a pair of coincident, opposite *seam*
edges that join the hole to the outside boundary (fig. 12.27). ``bridge_holes`` does that: the
result walks the outer boundary clockwise, runs along a seam to a hole, around the hole the other
way and back along the same seam, so its signed area (12.6.2's trapezoid sum) is the outer area
minus the holes' and its interior (even-odd) is the outer region less the holes.
12.7.2: a polygon is self-intersecting when its edges cross; ``is_self_intersecting`` reports two
non-adjacent edges meeting anywhere except at a common endpoint, a seam pair (an edge and its
exact reverse) excepted.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._arrays import as_point_list
from .polygon import polygon_signed_area_2d

__all__ = ["BridgedPolygon", "bridge_holes", "self_intersections", "is_self_intersecting", "point_in_polygon"]


class BridgedPolygon(NamedTuple):
    """``vertices`` (N, 2) of the simple polygon; ``seams`` (K, 2) index pairs (a, b) of its
    vertices joined by a seam: the polygon has both edges a -> a+1 and b -> b+1 along it."""
    vertices: np.ndarray
    seams: np.ndarray


def _cross(o, a, b):
    """z of (a - o) x (b - o), broadcast."""
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def _segments_meet(p1, p2, q1, q2):
    """Do closed segments p1p2 and q1q2 share a point (exact orientation tests, broadcast)?"""
    d1, d2 = _cross(q1, q2, p1), _cross(q1, q2, p2)
    d3, d4 = _cross(p1, p2, q1), _cross(p1, p2, q2)
    proper = (d1 * d2 < 0) & (d3 * d4 < 0)

    def on(a, b, c, d):           # c collinear with ab (d == 0) and inside its box
        return (d == 0) & (np.minimum(a[..., 0], b[..., 0]) <= c[..., 0]) & (c[..., 0] <= np.maximum(a[..., 0], b[..., 0])) \
            & (np.minimum(a[..., 1], b[..., 1]) <= c[..., 1]) & (c[..., 1] <= np.maximum(a[..., 1], b[..., 1]))
    return proper | on(q1, q2, p1, d1) | on(q1, q2, p2, d2) | on(p1, p2, q1, d3) | on(p1, p2, q2, d4)


def self_intersections(vertices) -> list[tuple[int, int]]:
    """Pairs (i, j), i < j, of edges (edge i runs v_i -> v_i+1) that cross or touch (12.7.2).
    Adjacent edges may share their common vertex; any two edges may meet at an endpoint they
    both have (same coordinates, as at a seam's ends); an edge and its exact reverse (a seam pair,
    12.7.1) do not count. A zero-length edge is ignored."""
    v = as_point_list("vertices", vertices, dim=2, minimum=3)
    if v.ndim != 2:
        raise ValueError(f"self_intersections: expected one polygon (N, 2), got shape {v.shape}")
    n = len(v)
    a, b = v, np.roll(v, -1, axis=0)
    i, j = np.triu_indices(n, 1)
    meet = _segments_meet(a[i], b[i], a[j], b[j])
    out = []
    for ii, jj in zip(i[meet], j[meet]):
        ai, bi, aj, bj = a[ii], b[ii], a[jj], b[jj]
        if (ai == bi).all() or (aj == bj).all():
            continue
        if (ai == bj).all() and (bi == aj).all():
            continue                                     # a seam pair
        shared = [p for p in (ai, bi) if (p == aj).all() or (p == bj).all()]
        if shared and not _meet_elsewhere(ai, bi, aj, bj, shared[0]):
            continue                                     # they only touch at a common endpoint
        out.append((int(ii), int(jj)))
    return out


def _meet_elsewhere(ai, bi, aj, bj, shared):
    """Do two segments with the common endpoint ``shared`` also overlap beyond it (collinear and
    pointing the same way from it)?"""
    u = (bi if (ai == shared).all() else ai) - shared
    w = (bj if (aj == shared).all() else aj) - shared
    return u[0] * w[1] - u[1] * w[0] == 0 and float(np.dot(u, w)) > 0


def is_self_intersecting(vertices) -> bool:
    """12.7.2: do any two edges of the polygon cross (see :func:`self_intersections`)?"""
    return bool(self_intersections(vertices))


def point_in_polygon(vertices, points) -> np.ndarray:
    """Even-odd rule: is each point (..., 2) inside the polygon (a horizontal ray crosses its
    boundary an odd number of times)? Seam pairs cross twice and cancel."""
    v = as_point_list("vertices", vertices, dim=2, minimum=3)
    p = np.asarray(points, float)[..., None, :]
    a, b = v, np.roll(v, -1, axis=0)
    straddle = (a[:, 1] > p[..., 1]) != (b[:, 1] > p[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        x = a[:, 0] + (p[..., 1] - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.sum(straddle & (p[..., 0] < x), axis=-1) % 2) == 1


def _in_wedge(prev, v, nxt, t):
    """Is the direction v -> t inside the interior angle at v of a clockwise (y-up) boundary
    prev -> v -> nxt (the interior is on the right of each edge)?"""
    right_in = _cross(prev, v, t) < 0
    right_out = _cross(v, nxt, t) < 0
    convex = _cross(prev, v, nxt) < 0
    return (right_in & right_out) if convex else (right_in | right_out)


def bridge_holes(outer, holes=()) -> BridgedPolygon:
    """12.7.1, fig. 12.27: the simple polygon of ``outer`` (clockwise, y up) with ``holes`` cut
    out by seam edges. Holes are re-wound counter-clockwise if needed; each is joined by the
    shortest seam from one of its vertices to a vertex of the boundary built so far that crosses
    no edge and enters the boundary's interior angle. ValueError if a hole is not inside the
    outer boundary or no seam exists (holes touching or overlapping)."""
    poly = as_point_list("outer", outer, dim=2, minimum=3)
    if poly.ndim != 2:
        raise ValueError(f"bridge_holes: expected one outer boundary (N, 2), got shape {poly.shape}")
    if polygon_signed_area_2d(poly) <= 0:
        raise ValueError("bridge_holes: the outer boundary must be listed clockwise (y up; positive "
                         "signed area, 12.6.2); reverse its vertices")
    rings = []
    for k, h in enumerate(holes):
        h = as_point_list(f"holes[{k}]", h, dim=2, minimum=3)
        if not point_in_polygon(poly, h).all():
            raise ValueError(f"bridge_holes: holes[{k}] is not inside the outer boundary")
        rings.append(h[::-1] if polygon_signed_area_2d(h) > 0 else h)
    seams = []
    # bridge the hole reaching farthest right first; later seams see earlier ones as edges
    order = sorted(range(len(rings)), key=lambda k: -rings[k][:, 0].max())
    for pos, k in enumerate(order):
        others = [rings[m] for m in order[pos + 1:]]
        poly, (i, b), shift = _bridge_one(poly, rings[k], others, k)
        seams = [(a + shift if a >= i else a, c + shift if c >= i else c) for a, c in seams]
        seams.append((i, b))
    return BridgedPolygon(poly, np.array(seams, dtype=np.int64).reshape(-1, 2))


def _bridge_one(poly, hole, others, k):
    edges_a = [poly, hole] + others
    ea = np.concatenate([r for r in edges_a])
    eb = np.concatenate([np.roll(r, -1, axis=0) for r in edges_a])
    n, m = len(poly), len(hole)
    d = np.linalg.norm(poly[:, None, :] - hole[None, :, :], axis=-1)
    for flat in np.argsort(d, axis=None, kind="stable"):
        i, j = divmod(int(flat), m)
        o, h = poly[i], hole[j]
        if not _in_wedge(poly[i - 1], o, poly[(i + 1) % n], h[None])[0]:
            continue
        hits = _segments_meet(o[None], h[None], ea, eb)
        # edges touching the seam only at o or h are fine
        at_end = ((ea == o).all(-1) | (eb == o).all(-1) | (ea == h).all(-1) | (eb == h).all(-1))
        if np.any(hits & ~at_end):
            continue
        ring = np.concatenate([hole[j:], hole[:j + 1]])          # h_j ... h_j (closed)
        new = np.concatenate([poly[:i + 1], ring, poly[i:]])
        return new, (i, i + len(ring)), len(ring) + 1            # seam edges i -> i+1, i+m+1 -> i+m+2
    raise ValueError(f"bridge_holes: holes[{k}] cannot be joined to the boundary by a seam that crosses no "
                     "edge; holes must lie strictly inside the outer boundary and apart from each other")
