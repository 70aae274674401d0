"""2D lines, 12.2.3-12.2.4: implicit ``p·n = d``, slope-intercept, normal + distance, bisector.

An implicit line is the pair ``(n, d)`` with ``n = [a, b]`` of shape (..., 2) and ``d`` of
shape (...): the points with ``a·x + b·y = d`` (eq. 12.3/12.4, the book's sign of ``d``).
The front side is the side ``n`` points to.
"""

import numpy as np

from ._arrays import as_float, as_vectors, dot

__all__ = [
    "ray_to_implicit",
    "implicit_to_slope_intercept",
    "slope_intercept_to_implicit",
    "normalize_line",
    "line_from_normal_point",
    "perpendicular_bisector",
]


def ray_to_implicit(p_org, d):
    """Parametric 2D ray -> implicit line (12.2.4): ``a = d_y``, ``b = -d_x``,
    ``dist = p_org.x·d_y - p_org.y·d_x``; ``n`` is ``d`` rotated 90° clockwise."""
    p_org, d = as_vectors("p_org", p_org, 2), as_vectors("d", d, 2)
    n = np.stack([d[..., 1], -d[..., 0]], axis=-1)
    return n, p_org[..., 0] * d[..., 1] - p_org[..., 1] * d[..., 0]


def implicit_to_slope_intercept(n, d):
    """Implicit line -> ``(m, b)`` with ``y = m·x + b`` (eq. 12.5): ``m = -a/b``, ``b_int = d/b``.

    Vertical lines (``b = 0``) have no slope-intercept form: ValueError.
    """
    n = as_vectors("n", n, 2)
    d = as_float("d", d)
    b = n[..., 1]
    if np.any(b == 0):
        raise ValueError(
            "A vertical line (n = [a, 0]) has no slope-intercept form y = m·x + b; "
            "keep it in implicit form (x = d/a)."
        )
    return -n[..., 0] / b, d / b


def slope_intercept_to_implicit(m, b):
    """``y = m·x + b`` -> implicit ``[-m, 1]·p = b``."""
    m, b = np.broadcast_arrays(as_float("m", m), as_float("b", b))
    return np.stack([-m, np.ones_like(m)], axis=-1), b.copy()


def normalize_line(n, d):
    """Implicit line -> unit normal and signed distance from the origin (12.2.4):
    ``n/|n|``, ``d/|n|``.  Scaling ``(n, d)`` by ``k > 0`` gives the same result.

    Works for any dimension (a 3D ``(n, d)`` is a plane).  A zero normal raises ValueError.
    """
    n = as_float("n", n)
    length = np.linalg.norm(n, axis=-1)
    if np.any(length == 0):
        raise ValueError("Expected a nonzero normal n, got n = 0 (no line/plane has a zero normal).")
    return n / length[..., None], as_float("d", d) / length


def line_from_normal_point(n, q):
    """Normal ``n`` and a point ``q`` on the line -> ``(n, n·q)`` (12.2.4)."""
    n, q = as_float("n", n), as_float("q", q)
    return np.broadcast_to(n, np.broadcast_shapes(n.shape, q.shape)).copy(), dot(n, q)


def perpendicular_bisector(q, r):
    """Perpendicular bisector of q and r as an implicit line, corrected form of 12.2.4.

    ``a = r_x - q_x``, ``b = r_y - q_y``, ``d = (r·r - q·q)/2``: every point of the line is
    equidistant from q and r.  (The book prints ``a = q_y - r_y``, ``b = r_x - q_x``,
    ``d = r_x·q_y - r_y·q_x``, which is the line *through* q and r.)
    Coincident q = r give ``n = 0, d = 0``: the equation ``0 = 0`` holds everywhere, which is
    exactly the set of points equidistant from q and itself.
    """
    q, r = as_vectors("q", q, 2), as_vectors("r", r, 2)
    return r - q, 0.5 * (dot(r, r) - dot(q, q))
