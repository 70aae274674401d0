"""Linear transforms of chapter 8 as batched row-vector matrices (``v' = v @ M``).

Angles are radians; positive rotation follows the left-hand rule (8.2.2). Direction arguments
``n`` must be unit vectors, | |n| - 1 | <= 1e-3 (ValueError otherwise). 2D variants are chosen by
a 2-component ``n``. Deliberate departure: the book's listings assert 0.01 (on |n| or n.n, kept by
the classes ``Quaternion`` and ``Matrix4x3``); the batched functions use eq. 8.5-8.9 without
renormalising, so an axis 1 % long would put a 2 % scale into a "rotation" -- 1e-3 bounds that
by 2e-3, and float32 input (relative error ~1e-7) still passes.
"""

from functools import reduce

import numpy as np

from ._arrays import as_float

__all__ = [
    "rotation_2d", "rotate_x", "rotate_y", "rotate_z", "rotate_about", "rotate_axis",
    "rotate_vector_axis", "scale", "scale_along", "scale_vector_along",
    "project_x", "project_y", "project_xy", "project_xz", "project_yz", "project_plane",
    "reflect", "shear_x_2d", "shear_y_2d", "shear_xy", "shear_xz", "shear_yz", "compose",
]


def _unit(n, name, sizes=(2, 3), tol=1e-3):
    n = as_float(n)
    if n.ndim < 1 or n.shape[-1] not in sizes:
        raise ValueError(f"{name}: expected a direction of shape (..., {' or '.join(map(str, sizes))}), "
                         f"got shape {n.shape}")
    length = np.sqrt(np.einsum("...i,...i->...", n, n))
    if np.any(np.abs(length - 1) > tol):
        raise ValueError(f"{name}: the direction must be unit length (within {tol}), got lengths "
                         f"as far off as {np.max(np.abs(length - 1)):.3g}; normalize it first")
    return n


def _rot(theta, i, j):
    """Rotation in the (i, j) coordinate plane of 3D: rows i, j = [c s], [-s c]."""
    theta = as_float(theta)
    c, s = np.cos(theta), np.sin(theta)
    m = np.zeros(theta.shape + (3, 3), dtype=theta.dtype)
    k = 3 - i - j
    m[..., k, k] = 1
    m[..., i, i] = c
    m[..., i, j] = s
    m[..., j, i] = -s
    m[..., j, j] = c
    return m


def rotation_2d(theta):
    """R(theta) = [[cos, sin], [-sin, cos]] (Eq 8.1), counter-clockwise positive."""
    theta = as_float(theta)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], -2)


def rotate_x(theta):
    """Rx(theta) (Eq 8.2): [0 1 0] Rx(90 deg) = [0 0 1]."""
    return _rot(theta, 1, 2)


def rotate_y(theta):
    """Ry(theta) (Eq 8.3): [0 0 1] Ry(90 deg) = [1 0 0]."""
    return _rot(theta, 2, 0)


def rotate_z(theta):
    """Rz(theta) (Eq 8.4): [1 0 0] Rz(90 deg) = [0 1 0]."""
    return _rot(theta, 0, 1)


def rotate_about(axis_index, theta):
    """Rotation about cardinal axis 0 (x), 1 (y) or 2 (z) (Matrix4x3::setupRotate's index form)."""
    funcs = (rotate_x, rotate_y, rotate_z)
    if axis_index not in (0, 1, 2):
        raise ValueError(f"rotate_about: axis_index must be 0 (x), 1 (y) or 2 (z), got {axis_index!r}")
    return funcs[axis_index](theta)


def rotate_axis(n, theta):
    """R(n, theta) about the unit axis n through the origin (Eq 8.5), (..., 3, 3)."""
    n = _unit(n, "rotate_axis", (3,))
    n, theta = as_float(n, theta)
    c, s = np.cos(theta)[..., None, None], np.sin(theta)[..., None, None]
    outer = n[..., :, None] * n[..., None, :]
    x, y, z = n[..., 0], n[..., 1], n[..., 2]
    zero = np.zeros_like(x)
    skew = np.stack([np.stack([zero, z, -y], -1), np.stack([-z, zero, x], -1),
                     np.stack([y, -x, zero], -1)], -2)
    return outer * (1 - c) + np.eye(3, dtype=n.dtype) * c + skew * s


def rotate_vector_axis(v, n, theta):
    """The vector form of 8.2.3: v' = cos(theta)(v - (v.n)n) + sin(theta)(n x v) + (v.n)n."""
    n = _unit(n, "rotate_vector_axis", (3,))
    v, n, theta = as_float(v, n, theta)
    par = np.einsum("...i,...i->...", v, n)[..., None] * n
    c, s = np.cos(theta)[..., None], np.sin(theta)[..., None]
    return c * (v - par) + s * np.cross(n, v) + par


def scale(k):
    """S(kx, ky[, kz]) = diag(k) (Eq 8.6, 8.7); k has shape (..., 2) or (..., 3)."""
    k = as_float(k)
    if k.ndim < 1 or k.shape[-1] not in (2, 3):
        raise ValueError(f"scale: expected factors of shape (..., 2) or (..., 3), got shape {k.shape}")
    n = k.shape[-1]
    return k[..., :, None] * np.eye(n, dtype=k.dtype)


def scale_along(n, k):
    """S(n, k)_ij = delta_ij + (k - 1) n_i n_j: scale by k along the unit n (Eq 8.8, 8.9)."""
    n = _unit(n, "scale_along")
    n, k = as_float(n, k)
    d = n.shape[-1]
    return np.eye(d, dtype=n.dtype) + (k - 1)[..., None, None] * (n[..., :, None] * n[..., None, :])


def scale_vector_along(v, n, k):
    """The vector form of 8.3.2: v' = v + (k - 1)(v . n) n (only the part along n is scaled)."""
    n = _unit(n, "scale_vector_along")
    v, n, k = as_float(v, n, k)
    return v + ((k - 1) * np.einsum("...i,...i->...", v, n))[..., None] * n


def _diag(values, dtype=np.float64):
    return np.diag(np.asarray(values, dtype=dtype))


def project_x(dtype=np.float64):
    """Px = S([0 1], 0) = [[1, 0], [0, 0]]: onto the x-axis (Eq 8.10)."""
    return _diag([1, 0], dtype)


def project_y(dtype=np.float64):
    """Py = S([1 0], 0) = [[0, 0], [0, 1]]: onto the y-axis (Eq 8.11)."""
    return _diag([0, 1], dtype)


def project_xy(dtype=np.float64):
    """Pxy = diag(1, 1, 0): onto the xy plane (Eq 8.12)."""
    return _diag([1, 1, 0], dtype)


def project_xz(dtype=np.float64):
    """Pxz = diag(1, 0, 1): onto the xz plane (Eq 8.13; printed mislabelled as Pxy)."""
    return _diag([1, 0, 1], dtype)


def project_yz(dtype=np.float64):
    """Pyz = diag(0, 1, 1): onto the yz plane (Eq 8.14; printed mislabelled as Pxy)."""
    return _diag([0, 1, 1], dtype)


def project_plane(n):
    """P(n)_ij = delta_ij - n_i n_j: orthographic projection onto the line/plane through the
    origin perpendicular to the unit n (Eq 8.15, 8.16) = scale_along(n, 0)."""
    n = _unit(n, "project_plane")
    return np.eye(n.shape[-1], dtype=n.dtype) - n[..., :, None] * n[..., None, :]


def reflect(n):
    """R_ij = delta_ij - 2 n_i n_j: reflection about the line/plane through the origin
    perpendicular to the unit n (Eq 8.17, 8.18) = scale_along(n, -1)."""
    n = _unit(n, "reflect")
    return np.eye(n.shape[-1], dtype=n.dtype) - 2 * n[..., :, None] * n[..., None, :]


def _shear(s, t, row, cols):
    s, t = as_float(s, t)
    lead = np.broadcast_shapes(s.shape, t.shape)
    m = np.broadcast_to(np.eye(3, dtype=s.dtype), lead + (3, 3)).copy()
    m[..., row, cols[0]] = s
    m[..., row, cols[1]] = t
    return m


def shear_x_2d(s):
    """Hx(s) = [[1, 0], [s, 1]]: x' = x + s y (8.6)."""
    s = as_float(s)
    m = np.broadcast_to(np.eye(2, dtype=s.dtype), s.shape + (2, 2)).copy()
    m[..., 1, 0] = s
    return m


def shear_y_2d(s):
    """Hy(s) = [[1, s], [0, 1]]: y' = y + s x (8.6)."""
    s = as_float(s)
    m = np.broadcast_to(np.eye(2, dtype=s.dtype), s.shape + (2, 2)).copy()
    m[..., 0, 1] = s
    return m


def shear_xy(s, t):
    """Hxy(s, t) (Eq 8.19): x' = x + s z, y' = y + t z."""
    return _shear(s, t, 2, (0, 1))


def shear_xz(s, t):
    """Hxz(s, t): x' = x + s y, z' = z + t y."""
    return _shear(s, t, 1, (0, 2))


def shear_yz(s, t):
    """Hyz(s, t): y' = y + s x, z' = z + t x."""
    return _shear(s, t, 0, (1, 2))


def compose(*matrices):
    """The product M1 @ M2 @ ... (8.7): apply M1 first (row vectors), broadcast over batches."""
    if not matrices:
        raise ValueError("compose: expected at least one matrix, got none")
    return reduce(np.matmul, [as_float(m) for m in matrices])
