"""Axis-aligned bounding boxes, 12.4, as batched ``(box_min, box_max)`` arrays of shape (..., 3).

A box is empty when ``min > max`` on some axis (12.4.2, 13.20 ``isEmpty``).  The book's class
``AABB3`` (13.20) is :class:`impl.geometry.aabb_class.AABB3`, which wraps these functions.
"""

import numpy as np

from ._arrays import as_float, as_point_list, as_vectors

__all__ = [
    "aabb_from_points",
    "aabb_is_empty",
    "aabb_center",
    "aabb_size",
    "aabb_radius",
    "aabb_corners",
    "aabb_contains",
    "aabb_bounding_sphere",
    "split_affine",
    "transform_aabb",
]


def aabb_from_points(points):
    """AABB of points (..., N, 3) (listing 12.1: ``empty()`` then ``add(p)`` for each point)."""
    points = as_point_list("points", points, dim=3)
    return points.min(axis=-2), points.max(axis=-2)


def aabb_is_empty(box_min, box_max):
    """True where ``min > max`` on any axis (13.20 ``isEmpty``)."""
    return np.any(as_vectors("box_min", box_min) > as_vectors("box_max", box_max), axis=-1)


def aabb_center(box_min, box_max):
    """``c = (p_min + p_max)/2`` (12.4.1)."""
    return 0.5 * (as_vectors("box_min", box_min) + as_vectors("box_max", box_max))


def aabb_size(box_min, box_max):
    """``s = p_max - p_min`` (12.4.1)."""
    return as_vectors("box_max", box_max) - as_vectors("box_min", box_min)


def aabb_radius(box_min, box_max):
    """Radius vector ``r = p_max - c = s/2`` (12.4.1)."""
    return 0.5 * aabb_size(box_min, box_max)


def aabb_corners(box_min, box_max):
    """The 8 corners (..., 8, 3) in the order of 13.20 ``corner(i)``: bit 0 picks max.x,
    bit 1 max.y, bit 2 max.z."""
    box_min, box_max = as_vectors("box_min", box_min), as_vectors("box_max", box_max)
    bits = (np.arange(8)[:, None] >> np.arange(3)[None, :]) & 1
    return np.where(bits == 1, box_max[..., None, :], box_min[..., None, :])


def aabb_contains(box_min, box_max, p):
    """Inclusive containment on all six bounds (12.4.1, 13.20 ``contains``)."""
    box_min, box_max, p = (as_vectors(n, v) for n, v in (("box_min", box_min), ("box_max", box_max), ("p", p)))
    return np.all((p >= box_min) & (p <= box_max), axis=-1)


def aabb_bounding_sphere(box_min, box_max):
    """The sphere around an AABB: centre ``c`` and radius ``|r|`` (12.4.3)."""
    return aabb_center(box_min, box_max), np.linalg.norm(aabb_radius(box_min, box_max), axis=-1)


def split_affine(matrix):
    """A row-vector affine matrix -> ``(M3 (...,3,3), translation (...,3))``.

    Accepts (..., 3, 3) (no translation), (..., 4, 3) (the book's Matrix4x3: translation in the
    last row) and (..., 4, 4) homogeneous matrices whose last column is [0, 0, 0, 1].
    """
    matrix = as_float("matrix", matrix)
    if matrix.ndim < 2 or matrix.shape[-2:] not in ((3, 3), (4, 3), (4, 4)):
        raise ValueError(
            f"Expected `matrix` to have shape (..., 3, 3), (..., 4, 3) or (..., 4, 4), got {matrix.shape}."
        )
    if matrix.shape[-2:] == (3, 3):
        return matrix, np.zeros(matrix.shape[:-2] + (3,), matrix.dtype)
    if matrix.shape[-1] == 4 and not np.allclose(matrix[..., :, 3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(
            "Expected an affine 4x4 matrix with last column [0, 0, 0, 1] (row vectors, translation "
            f"in the last row), got last column {matrix[..., :, 3].tolist()}. A projection does not map "
            "boxes to boxes: transform the 8 corners instead."
        )
    return matrix[..., :3, :3], matrix[..., 3, :3]


def transform_aabb(box_min, box_max, matrix):
    """AABB of a box transformed by ``v @ M`` (12.4.4, listing 13.4 ``setToTransformedBox``).

    Starting from the translation, each element ``m_ij`` adds ``m_ij·min_i`` to ``min_j`` if
    ``m_ij > 0`` (else ``m_ij·max_i``), and the other bound to ``max_j``.  The result equals the
    AABB of the 8 transformed corners.  Empty boxes stay empty (``+inf`` / ``-inf``).
    """
    box_min, box_max = as_vectors("box_min", box_min), as_vectors("box_max", box_max)
    m3, translation = split_affine(matrix)
    positive = m3 > 0
    lo_i, hi_i = box_min[..., :, None], box_max[..., :, None]
    with np.errstate(invalid="ignore"):  # 0 * inf of an empty box; replaced below
        new_min = translation + np.sum(np.where(positive, m3 * lo_i, m3 * hi_i), axis=-2)
        new_max = translation + np.sum(np.where(positive, m3 * hi_i, m3 * lo_i), axis=-2)
    empty = aabb_is_empty(box_min, box_max)[..., None]
    return np.where(empty, np.inf, new_min), np.where(empty, -np.inf, new_max)
