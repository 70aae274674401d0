"""Planes ``p·n = d``, 12.5: from three points, best-fit plane of n points, signed distance.

A plane is the pair ``(n, d)``, ``n`` of shape (..., 3), ``d`` of shape (...).  The front side is
the side ``n`` points to; three points listed clockwise seen from the front (left-handed) give
the front-facing normal.
"""

import numpy as np

from ._arrays import as_float, as_point_list, as_vectors, dot

__all__ = ["plane_from_points", "best_fit_normal", "raw_best_fit_normal", "best_fit_plane", "signed_distance"]

# Relative size of |e3 x e1| (against |e3|·|e1|) below which three points count as collinear.
COLLINEAR_TOLERANCE = 1e-12


def plane_from_points(p1, p2, p3):
    """Eq. 12.12: ``e3 = p2 - p1``, ``e1 = p3 - p2``, ``n = (e3 x e1)/|e3 x e1|``, ``d = n·p1``.

    Collinear (or coincident) points define no plane: ValueError naming the first such triple.
    """
    p1, p2, p3 = (as_vectors(name, v) for name, v in (("p1", p1), ("p2", p2), ("p3", p3)))
    e3, e1 = p2 - p1, p3 - p2
    raw = np.cross(e3, e1)
    length = np.linalg.norm(raw, axis=-1)
    scale = np.linalg.norm(e3, axis=-1) * np.linalg.norm(e1, axis=-1)
    bad = ~(length > COLLINEAR_TOLERANCE * scale) | (scale == 0)
    if np.any(bad):
        index = tuple(int(i) for i in np.argwhere(np.atleast_1d(bad))[0])
        raise ValueError(
            f"The three points at index {index} are collinear or coincident (|e3 x e1| = "
            f"{float(np.atleast_1d(length)[index]):.3g}): they do not define a plane. Pick three "
            "non-collinear points, or use best_fit_plane for many points."
        )
    n = raw / length[..., None]
    return n, dot(n, p1)


def best_fit_normal(points):
    """Eq. 12.13 / listing 12.2: unit normal of the best-fit plane of a polygon (..., N, 3)
    whose vertices are listed clockwise seen from the front.

    ``n_x = Σ (z_i + z_{i+1})(y_i - y_{i+1})`` and cyclically, ``p_{N+1} = p_1``.  The raw
    sum's length is twice the area of a planar polygon.  A zero sum (all points collinear or
    coincident) raises ValueError.
    """
    points = as_point_list("points", points, dim=3, minimum=3)
    raw = raw_best_fit_normal(points)
    length = np.linalg.norm(raw, axis=-1)
    if np.any(length == 0):
        raise ValueError(
            "The polygon's best-fit normal is zero (all vertices collinear or coincident): "
            "it has no plane. Check the vertex list."
        )
    return raw / length[..., None]


def raw_best_fit_normal(points):
    """The unnormalised sum of eq. 12.13 (length = 2 x area for a planar polygon)."""
    points = as_point_list("points", points, dim=3, minimum=1)
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    xn, yn, zn = (np.roll(c, -1, axis=-1) for c in (x, y, z))
    return np.stack(
        [
            np.sum((z + zn) * (y - yn), axis=-1),
            np.sum((x + xn) * (z - zn), axis=-1),
            np.sum((y + yn) * (x - xn), axis=-1),
        ],
        axis=-1,
    )


def best_fit_plane(points):
    """Best-fit plane of n points (12.5.3): ``n`` from eq. 12.13, ``d`` = mean of ``p_i·n``."""
    points = as_point_list("points", points, dim=3, minimum=3)
    n = best_fit_normal(points)
    return n, dot(points.mean(axis=-2), n)


def signed_distance(q, n, d):
    """Eq. 12.14: ``a = q·n - d`` for a unit ``n``: positive in front, negative behind.

    Also the signed distance to a 2D line ``p·n = d`` with unit ``n``.  With a non-unit ``n``
    the value is scaled by ``|n|``.
    """
    return dot(as_float("q", q), as_float("n", n)) - as_float("d", d)
