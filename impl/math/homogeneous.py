"""4x4 homogeneous matrices for row vectors (9.4): ``[x y z w] @ M``, translation in the last row.

Affine matrices have the last column [0, 0, 0, 1]^T; ``perspective_projection`` (Eq 9.13) does
not. Points carry w = 1 and directions w = 0; ``from_homogeneous`` divides by w (9.4.1).
"""

import numpy as np

from ._arrays import as_float, check_trailing

__all__ = [
    "translation", "from_linear", "linear_part", "translation_part", "to_homogeneous",
    "from_homogeneous", "transform_points", "transform_directions", "about_point",
    "perspective_projection", "project_points", "project_points_pinhole", "affine_inverse",
]


def translation(d):
    """T(d) (Eq 9.10): identity with the last row [dx dy dz 1], (..., 4, 4)."""
    d = check_trailing(as_float(d), (3,), "d")
    m = np.broadcast_to(np.eye(4, dtype=d.dtype), d.shape[:-1] + (4, 4)).copy()
    m[..., 3, :3] = d
    return m


def from_linear(m, t=None):
    """[[M, 0], [t, 1]]: a 3x3 linear part M then the translation t (default 0) (9.4.2)."""
    m = check_trailing(as_float(m), (3, 3), "m")
    if t is None:
        t = np.zeros(3, dtype=m.dtype)
    m, t = as_float(m, t)
    check_trailing(t, (3,), "t")
    lead = np.broadcast_shapes(m.shape[:-2], t.shape[:-1])
    out = np.zeros(lead + (4, 4), dtype=m.dtype)
    out[..., :3, :3] = m
    out[..., 3, :3] = t
    out[..., 3, 3] = 1
    return out


def linear_part(m):
    """The upper-left 3x3 of a 4x4 matrix."""
    return check_trailing(as_float(m), (4, 4), "m")[..., :3, :3]


def translation_part(m):
    """The translation row [tx ty tz] of a 4x4 affine matrix."""
    return check_trailing(as_float(m), (4, 4), "m")[..., 3, :3]


def to_homogeneous(p, w=1.0):
    """[x y z] -> [x y z w] (w = 1 for points, 0 for directions)."""
    p = check_trailing(as_float(p), (3,), "p")
    out = np.empty(p.shape[:-1] + (4,), dtype=p.dtype)
    out[..., :3] = p
    out[..., 3] = w
    return out


def from_homogeneous(h):
    """[x y z w] -> (x/w, y/w, z/w) (9.4.1); w = 0 (a point at infinity) gives inf/nan."""
    h = check_trailing(as_float(h), (4,), "h")
    with np.errstate(divide="ignore", invalid="ignore"):
        return h[..., :3] / h[..., 3:4]


def transform_points(p, m):
    """Points p (..., 3) through the 4x4 m as [p 1] @ m, divided by w."""
    p, m = as_float(p, m)
    check_trailing(m, (4, 4), "m")
    return from_homogeneous(np.einsum("...i,...ij->...j", to_homogeneous(p, 1.0), m))


def transform_directions(d, m):
    """Directions d (..., 3) as [d 0] @ m: the translation is ignored (9.4.2)."""
    d, m = as_float(d, m)
    check_trailing(m, (4, 4), "m")
    return np.einsum("...i,...ij->...j", check_trailing(d, (3,), "d"), m[..., :3, :3])


def about_point(m, p):
    """T(-p) [[M, 0], [0, 1]] T(p) = [[M, 0], [p - p M, 1]]: the linear transform M about the
    point p instead of the origin (9.4.3; the printed T row [-px -px -px 1] is [-px -py -pz 1])."""
    m, p = as_float(m, p)
    check_trailing(m, (3, 3), "m")
    check_trailing(p, (3,), "p")
    return from_linear(m, p - np.einsum("...i,...ij->...j", p, m))


def perspective_projection(d, axis=2):
    """Eq 9.13: projection onto the plane (axis coordinate) = d through the origin.

    [x y z 1] @ M = [x y z z/d] for axis 2 (the plane z = d), so dividing by w gives
    (dx/z, dy/z, d) (Eq 9.12); ``axis`` 0 or 1 projects onto x = d or y = d. The last row is 0.
    """
    if axis not in (0, 1, 2):
        raise ValueError(f"perspective_projection: axis must be 0, 1 or 2, got {axis!r}")
    d = as_float(d)
    if np.any(d == 0):
        raise ValueError("perspective_projection: the plane distance d must be nonzero, got 0")
    m = np.broadcast_to(np.eye(4, dtype=d.dtype), d.shape + (4, 4)).copy()
    m[..., 3, 3] = 0
    m[..., axis, 3] = 1 / d
    return m


def project_points(p, d, axis=2):
    """Perspective-project points p (..., 3) onto the plane (axis coordinate) = d (Eq 9.12)."""
    return transform_points(p, perspective_projection(d, axis))


def project_points_pinhole(p, d):
    """Eq 9.11, the pinhole camera (9.4.4): project points p (..., 3) through the origin onto the
    plane z = -d behind it, p' = [-dx/z, -dy/z, -d] -- the inverted image. d > 0 is the distance
    from the pinhole to the image plane; points with z = 0 have no image (inf/nan, as 9.4.1)."""
    p = check_trailing(as_float(p), (3,), "p")
    d = as_float(d)
    if np.any(d <= 0):
        raise ValueError(f"project_points_pinhole: d is the distance to the image plane z = -d and "
                         f"must be > 0, got {d}")
    with np.errstate(divide="ignore", invalid="ignore"):
        k = -d / p[..., 2]
    return np.stack([k * p[..., 0], k * p[..., 1], np.broadcast_to(-d, k.shape)], -1)


def affine_inverse(m):
    """Inverse of an affine 4x4 [[A, 0], [t, 1]]: [[A^-1, 0], [-t A^-1, 1]] (9.2, 9.4).

    Raises ValueError for a non-affine matrix (last column not [0 0 0 1]) or a singular A.
    """
    from .matrix import inverse

    m = check_trailing(as_float(m), (4, 4), "m")
    col = m[..., :, 3]
    if not np.allclose(col, [0, 0, 0, 1]):
        raise ValueError(f"affine_inverse: expected the last column [0, 0, 0, 1], got "
                         f"{np.asarray(col).reshape(-1, 4)[0].tolist()}; use matrix.inverse for "
                         f"a general 4x4")
    a_inv = inverse(m[..., :3, :3])
    return from_linear(a_inv, -np.einsum("...i,...ij->...j", m[..., 3, :3], a_inv))
