"""Triangles, 12.6: edges, area, barycentric coordinates (both methods of 12.6.3), special points.

Vertices ``v1, v2, v3`` (..., 3) (or (..., 2) for the 2D functions) are listed clockwise seen
from the front.  Edges ``e1 = v3 - v2``, ``e2 = v1 - v3``, ``e3 = v2 - v1``: ``e_i`` is opposite
``v_i``.  Barycentric coordinates are returned as (..., 3) arrays ``(b1, b2, b3)``.

Degenerate (zero-area) triangles have no barycentric coordinates: the barycentric functions
return ``ok = False`` there and ``b = (0, 0, 0)`` (never NaN), as listing 12.3 returns false.
"""

import numpy as np

from ._arrays import as_float, as_vectors, dot, pad_to_3d, safe_divide

__all__ = [
    "triangle_edges",
    "perimeter",
    "area",
    "area_base_height",
    "base_and_height",
    "area_heron",
    "signed_area_2d",
    "barycentric_2d",
    "barycentric_3d",
    "barycentric_3d_projected",
    "from_barycentric",
    "centroid",
    "incenter",
    "inradius",
    "circumcenter",
    "circumradius",
]


def _dim(v1):
    """2 or 3: the dimension of the first vertex (the others must match)."""
    shape = np.shape(v1)
    return shape[-1] if shape and shape[-1] in (2, 3) else 3


def _vertices(v1, v2, v3, dim=3):
    return tuple(as_vectors(n, v, dim) for n, v in (("v1", v1), ("v2", v2), ("v3", v3)))


def triangle_edges(v1, v2, v3):
    """``(e1, e2, e3) = (v3 - v2, v1 - v3, v2 - v1)`` (12.6.1); works in 2D and 3D."""
    return v3 - v2, v1 - v3, v2 - v1


def _edge_lengths(v1, v2, v3):
    return tuple(np.linalg.norm(e, axis=-1) for e in triangle_edges(v1, v2, v3))


def perimeter(v1, v2, v3):
    """Eq. 12.17: ``p = l1 + l2 + l3``."""
    v1, v2, v3 = _vertices(v1, v2, v3, _dim(v1))
    l1, l2, l3 = _edge_lengths(v1, v2, v3)
    return l1 + l2 + l3


def area(v1, v2, v3):
    """Area ``|e1 x e2|/2`` (12.6.2); 2D vertices are taken in the plane z = 0."""
    v1, v2, v3 = (pad_to_3d(v) for v in _vertices(v1, v2, v3, _dim(v1)))
    e1, e2, _ = triangle_edges(v1, v2, v3)
    return 0.5 * np.linalg.norm(np.cross(e1, e2), axis=-1)


def area_base_height(base, height):
    """Eq. 12.18: ``A = b h / 2``."""
    return 0.5 * as_float("base", base) * as_float("height", height)


def base_and_height(v1, v2, v3):
    """A base and its height for eq. 12.18: the base is edge e1 (v2 -> v3, opposite v1, length
    l1) and the height the distance from v1 to the line through it; 2D or 3D vertices."""
    v1, v2, v3 = (pad_to_3d(v) for v in _vertices(v1, v2, v3, _dim(v1)))
    e1 = v3 - v2
    base = np.linalg.norm(e1, axis=-1)
    height = safe_divide(np.linalg.norm(np.cross(e1, v1 - v2), axis=-1), base)
    return base, height


def area_heron(v1, v2, v3):
    """Eq. 12.19 (Heron): ``s = p/2``, ``A = sqrt(s(s - l1)(s - l2)(s - l3))``; the radicand is
    clamped at 0 so that round-off on a degenerate triangle gives 0, not NaN."""
    l1, l2, l3 = _edge_lengths(*_vertices(v1, v2, v3, _dim(v1)))
    s = 0.5 * (l1 + l2 + l3)
    return np.sqrt(np.maximum(s * (s - l1) * (s - l2) * (s - l3), 0.0))


def signed_area_2d(v1, v2, v3):
    """Eq. 12.20: ``A = [(y1 - y3)(x2 - x3) + (y2 - y3)(x3 - x1)]/2``.

    Positive for clockwise vertices in a y-up frame, negative for counterclockwise ones (and so
    negative for a clockwise triangle in y-down screen coordinates).
    """
    v1, v2, v3 = _vertices(v1, v2, v3, 2)
    (x1, y1), (x2, y2), (x3, y3) = (np.moveaxis(v, -1, 0) for v in (v1, v2, v3))
    return 0.5 * ((y1 - y3) * (x2 - x3) + (y2 - y3) * (x3 - x1))


def barycentric_2d(p, v1, v2, v3):
    """Eq. 12.22: barycentric coordinates of a 2D point -> ``(b, ok)``.

    ``D = (y1 - y3)(x2 - x3) + (y2 - y3)(x3 - x1)``; ``ok`` is False where ``D = 0``.
    """
    v1, v2, v3 = _vertices(v1, v2, v3, 2)
    p = as_vectors("p", p, 2)
    (x1, y1), (x2, y2), (x3, y3), (px, py) = (np.moveaxis(v, -1, 0) for v in (v1, v2, v3, p))
    denominator = (y1 - y3) * (x2 - x3) + (y2 - y3) * (x3 - x1)
    b1 = (py - y3) * (x2 - x3) + (y2 - y3) * (x3 - px)
    b2 = (py - y1) * (x3 - x1) + (y3 - y1) * (x1 - px)
    b3 = (py - y2) * (x1 - x2) + (y1 - y2) * (x2 - px)
    b = np.stack(np.broadcast_arrays(b1, b2, b3), axis=-1)
    return safe_divide(b, denominator[..., None]), np.broadcast_to(denominator != 0, b.shape[:-1])


def barycentric_3d(p, v1, v2, v3):
    """Eq. 12.24 (branch-free): ``b_i = ((e_i x d_j)·n) / ((e1 x e2)·n)`` with ``d_i = p - v_i``
    and ``n = e1 x e2`` -> ``(b, ok)``.

    An off-plane ``p`` is projected orthogonally onto the plane.  ``ok`` is False for a
    zero-area triangle.
    """
    v1, v2, v3 = _vertices(v1, v2, v3)
    p = as_vectors("p", p)
    e1, e2, e3 = triangle_edges(v1, v2, v3)
    n = np.cross(e1, e2)
    denominator = dot(n, n)
    b1 = dot(np.cross(e1, p - v3), n)
    b2 = dot(np.cross(e2, p - v1), n)
    b3 = dot(np.cross(e3, p - v2), n)
    b = np.stack(np.broadcast_arrays(b1, b2, b3), axis=-1)
    return safe_divide(b, denominator[..., None]), np.broadcast_to(denominator > 0, b.shape[:-1])


def barycentric_3d_projected(p, v1, v2, v3):
    """Listing 12.3 ``computeBarycentricCoords3d``: drop the axis of the largest ``|n|``
    component (ties: x, then y, with ``>=``) and solve in 2D -> ``(b, ok)``.

    ``n = (v2 - v1) x (v3 - v2)``.  Drop x: (u, v) = (y, z); drop y: (z, x); drop z: (x, y).
    An off-plane ``p`` is projected along the dropped axis, so this differs from
    :func:`barycentric_3d` off the plane.
    """
    v1, v2, v3 = _vertices(v1, v2, v3)
    p = as_vectors("p", p)
    n = np.abs(np.cross(v2 - v1, v3 - v2))
    drop_x = (n[..., 0] >= n[..., 1]) & (n[..., 0] >= n[..., 2])
    drop_y = ~drop_x & (n[..., 1] >= n[..., 2])
    u_axis = np.where(drop_x, 1, np.where(drop_y, 2, 0))
    v_axis = np.where(drop_x, 2, np.where(drop_y, 0, 1))
    shape = np.broadcast_shapes(p.shape, v1.shape, v2.shape, v3.shape)[:-1]

    def pick(v, axis):
        return np.take_along_axis(np.broadcast_to(v, shape + (3,)), np.broadcast_to(axis, shape)[..., None], -1)[..., 0]

    u = [pick(v, u_axis) for v in (v1, v2, v3, p)]
    w = [pick(v, v_axis) for v in (v1, v2, v3, p)]
    u1, u2, u3, u4 = u[0] - u[2], u[1] - u[2], u[3] - u[0], u[3] - u[2]
    w1, w2, w3, w4 = w[0] - w[2], w[1] - w[2], w[3] - w[0], w[3] - w[2]
    denominator = w1 * u2 - w2 * u1
    b1 = safe_divide(w4 * u2 - w2 * u4, denominator)
    b2 = safe_divide(w1 * u3 - w3 * u1, denominator)
    ok = denominator != 0
    b3 = np.where(ok, 1.0 - b1 - b2, 0.0)
    return np.stack([b1, b2, b3], axis=-1), ok


def from_barycentric(b, v1, v2, v3):
    """Eq. 12.21: ``b1·v1 + b2·v2 + b3·v3``."""
    b = as_vectors("b", b)
    return b[..., 0:1] * v1 + b[..., 1:2] * v2 + b[..., 2:3] * v3


def centroid(v1, v2, v3):
    """Centroid ``(v1 + v2 + v3)/3``, barycentric (1/3, 1/3, 1/3) (12.6.4)."""
    return (np.asarray(v1) + np.asarray(v2) + np.asarray(v3)) / 3.0


def incenter(v1, v2, v3):
    """Incentre ``(l1·v1 + l2·v2 + l3·v3)/p`` (12.6.4); equidistant (the inradius) from the
    three edge lines.  Three coincident vertices (``p = 0``) raise ValueError."""
    v1, v2, v3 = _vertices(v1, v2, v3, _dim(v1))
    l1, l2, l3 = _edge_lengths(v1, v2, v3)
    p = l1 + l2 + l3
    if np.any(p == 0):
        raise ValueError("The incentre of three coincident vertices is undefined (perimeter 0).")
    return (l1[..., None] * v1 + l2[..., None] * v2 + l3[..., None] * v3) / p[..., None]


def inradius(v1, v2, v3):
    """Inradius ``r_in = A/s = 2A/p`` (s the semi-perimeter), corrected form of 12.6.4.

    The book prints ``A/p``, half the true value.  Zero for a degenerate (collinear) triangle;
    three coincident vertices raise ValueError.
    """
    v1, v2, v3 = _vertices(v1, v2, v3, _dim(v1))
    l1, l2, l3 = _edge_lengths(v1, v2, v3)
    p = l1 + l2 + l3
    if np.any(p == 0):
        raise ValueError("The inradius of three coincident vertices is undefined (perimeter 0).")
    return 2.0 * area(v1, v2, v3) / p


def _circum_weights(v1, v2, v3):
    e1, e2, e3 = triangle_edges(v1, v2, v3)
    d1, d2, d3 = -dot(e2, e3), -dot(e3, e1), -dot(e1, e2)
    c1, c2, c3 = d2 * d3, d3 * d1, d1 * d2
    c = c1 + c2 + c3
    if np.any(c == 0):
        raise ValueError(
            "Collinear (or coincident) vertices have no circumcentre: the circle through them "
            "has infinite radius. Check the triangle for zero area first."
        )
    return (d1, d2, d3), (c1, c2, c3), c


def circumcenter(v1, v2, v3):
    """Circumcentre (12.6.4, Goldman): ``d1 = -e2·e3``, ``d2 = -e3·e1``, ``d3 = -e1·e2``,
    ``c_i = d_j·d_k``, ``c = c1 + c2 + c3``;
    ``[(c2 + c3)v1 + (c3 + c1)v2 + (c1 + c2)v3]/(2c)``.  Collinear vertices raise ValueError."""
    v1, v2, v3 = _vertices(v1, v2, v3, _dim(v1))
    _, (c1, c2, c3), c = _circum_weights(v1, v2, v3)
    weights = np.stack([c2 + c3, c3 + c1, c1 + c2], axis=-1) / (2.0 * c)[..., None]
    return from_barycentric(weights, v1, v2, v3)


def circumradius(v1, v2, v3):
    """``r_circ = sqrt((d1 + d2)(d2 + d3)(d3 + d1)/c)/2`` (12.6.4, correct as printed)."""
    v1, v2, v3 = _vertices(v1, v2, v3, _dim(v1))
    (d1, d2, d3), _, c = _circum_weights(v1, v2, v3)
    return 0.5 * np.sqrt((d1 + d2) * (d2 + d3) * (d3 + d1) / c)
