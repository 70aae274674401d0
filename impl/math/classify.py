"""The classification of transforms (8.8) as batched predicates on matrices.

A transform is given as a square ``(..., n, n)`` linear matrix (row vectors, always linear) or
as a ``(..., 4, 4)`` homogeneous matrix with ``homogeneous=True`` (affine when its last column
is [0, 0, 0, 1]^T; its linear part is the upper 3x3 and its translation the last row).
Tolerances default to sqrt(eps) of the dtype, relative to the matrix scale.
"""

import numpy as np

from ._arrays import as_float
from .matrix import determinant, orthogonality_error

__all__ = [
    "is_linear", "is_affine", "is_invertible", "is_angle_preserving", "is_orthogonal",
    "is_rigid", "is_length_preserving", "is_volume_preserving", "classify",
]


def _split(m, homogeneous, tol=None):
    m = as_float(m)
    if m.ndim < 2 or m.shape[-1] != m.shape[-2]:
        raise ValueError(f"classify: expected a square matrix (..., n, n), got shape {m.shape}")
    if homogeneous:
        if m.shape[-1] != 4:
            raise ValueError(f"classify: homogeneous=True needs (..., 4, 4), got shape {m.shape}")
        col = m[..., :, 3]
        affine = np.all(np.abs(col - np.array([0, 0, 0, 1], dtype=m.dtype)) <= _tol(m, tol), axis=-1)
        return m[..., :3, :3], m[..., 3, :3], affine
    lead = m.shape[:-2]
    return m, np.zeros(lead + (m.shape[-1],), dtype=m.dtype), np.ones(lead, dtype=bool)


def _tol(m, tol=None):
    return float(np.sqrt(np.finfo(m.dtype).eps)) if tol is None else tol


def _gram(a):
    return a @ np.swapaxes(a, -1, -2)


def is_linear(m, homogeneous=False, tol=None):
    """F(a + b) = F(a) + F(b), F(ka) = kF(a) (8.8.1): no translation, affine."""
    a, t, affine = _split(m, homogeneous, tol)
    return affine & np.all(np.abs(t) <= _tol(a, tol), axis=-1)


def is_affine(m, homogeneous=False, tol=None):
    """v' = v M + b (8.8.2): every n x n matrix; a 4x4 one with last column [0 0 0 1]."""
    return _split(m, homogeneous, tol)[2]


def is_invertible(m, homogeneous=False, tol=None):
    """det != 0 (8.8.3): everything except projections (relative to the row scale)."""
    a, _, affine = _split(m, homogeneous, tol)
    rows = np.prod(np.sqrt(np.sum(a * a, axis=-1)), axis=-1)
    return affine & (np.abs(determinant(a)) > _tol(a, tol) * rows)


def _scale_orthogonal(a, tol):
    """M M^T = s^2 I for some s > 0: returns (mask, s^2)."""
    n = a.shape[-1]
    g = _gram(a)
    s2 = np.trace(g, axis1=-2, axis2=-1) / n
    err = np.max(np.abs(g - s2[..., None, None] * np.eye(n, dtype=a.dtype)), axis=(-1, -2))
    return (err <= tol * np.maximum(s2, 1)) & (s2 > tol), s2


def is_angle_preserving(m, homogeneous=False, tol=None):
    """Angles and their sense kept (8.8.4): rotation, uniform scale, translation; det > 0
    (a reflection flips the sense of angles)."""
    a, _, affine = _split(m, homogeneous, tol)
    ok, _ = _scale_orthogonal(a, _tol(a, tol))
    return affine & ok & (determinant(a) > 0)


def is_orthogonal(m, homogeneous=False, tol=None):
    """M M^T = I (8.8.5, Eq 9.8): rotation, reflection, translation; det = +-1."""
    a, _, affine = _split(m, homogeneous, tol)
    return affine & (orthogonality_error(a) <= _tol(a, tol))


def is_rigid(m, homogeneous=False, tol=None):
    """Rigid body / proper (8.8.6): orthogonal with det = +1 (rotation and translation)."""
    a, _, _ = _split(m, homogeneous, tol)
    return is_orthogonal(m, homogeneous, tol) & (determinant(a) > 0)


def is_length_preserving(m, homogeneous=False, tol=None):
    """Lengths kept: exactly the orthogonal transforms (8.8 table)."""
    return is_orthogonal(m, homogeneous, tol)


def is_volume_preserving(m, homogeneous=False, tol=None):
    """Areas/volumes kept (ignoring sign): |det| = 1 (rigid, reflection, shear)."""
    a, _, affine = _split(m, homogeneous, tol)
    return affine & (np.abs(np.abs(determinant(a)) - 1) <= _tol(a, tol))


def classify(m, homogeneous=False, tol=None):
    """All the 8.8 predicates at once: a dict name -> bool mask."""
    names = ("linear", "affine", "invertible", "angle_preserving", "orthogonal", "rigid",
             "length_preserving", "volume_preserving")
    return {k: globals()["is_" + k](m, homogeneous, tol) for k in names}
