"""Batched vector operations of chapter 5 on ``(..., n)`` arrays (row vectors, any n unless said).

Zero-vector rule: ``normalize`` leaves a zero vector as the zero vector (as ``Vector3.normalize``,
Listing 6.1, does), since 5.7 says the zero vector cannot be normalized; use
``normalize(v, zero="raise")`` to get a ValueError instead. ``angle_between`` raises for a
zero vector (it has no direction, 5.3).
"""

import numpy as np

from ._arrays import as_float, check_trailing

__all__ = [
    "zero", "negate", "magnitude", "magnitude_squared", "scale", "divide", "normalize", "add",
    "subtract", "distance", "dot", "angle_between", "project_parallel", "project_perpendicular",
    "cross", "triple_product",
]


def _same(a, b, name):
    a, b = as_float(a, b)
    if a.ndim < 1 or b.ndim < 1 or a.shape[-1] != b.shape[-1]:
        raise ValueError(f"{name}: both vectors need the same dimension, got shapes {a.shape} "
                         f"and {b.shape}")
    return a, b


def zero(n=3, dtype=np.float64):
    """The zero vector of dimension n (5.3), the additive identity."""
    return np.zeros(n, dtype=dtype)


def negate(v):
    """-v = [-v1 ... -vn] (Eq 5.1-5.2)."""
    return -as_float(v)


def magnitude_squared(v):
    """||v||^2 = v . v."""
    v = as_float(v)
    return np.einsum("...i,...i->...", v, v)


def _max_abs(v):
    """(max |v_i|, the divisor that scales v into [-1, 1]: 1 where that maximum is 0 or inf, so
    an infinite component keeps the magnitude inf instead of inf/inf = NaN)."""
    s = np.max(np.abs(v), axis=-1)
    return s, np.where((s > 0) & (s < np.inf), s, 1)


def magnitude(v):
    """||v|| = sqrt(sum v_i^2) (Eq 5.3-5.4), shape (...); scaled by max |v_i| first, so huge
    (1e200) and tiny (1e-200) vectors neither overflow nor lose precision to underflow."""
    v = as_float(v)
    s, safe = _max_abs(v)
    u = v / safe[..., None]
    return s * np.sqrt(np.einsum("...i,...i->...", u, u))


def scale(v, k):
    """k v = [k v1 ... k vn] (Eq 5.5-5.6), k broadcast over the batch."""
    v, k = as_float(v, k)
    return v * k[..., None]


def divide(v, k):
    """v / k = (1/k) v (Eq 5.7); k = 0 raises ValueError (division by zero is undefined)."""
    v, k = as_float(v, k)
    if np.any(k == 0):
        raise ValueError("divide: got k = 0; a vector can only be divided by a nonzero scalar")
    return v / k[..., None]


def normalize(v, zero="keep"):
    """v / ||v|| (Eq 5.8). Zero vectors: ``zero="keep"`` returns them unchanged (the book's
    Vector3 rule), ``zero="raise"`` raises ValueError."""
    if zero not in ("keep", "raise"):
        raise ValueError(f'normalize: zero must be "keep" or "raise", got {zero!r}')
    v = as_float(v)
    s, safe = _max_abs(v)
    is_zero = s == 0
    if zero == "raise" and np.any(is_zero):
        raise ValueError("normalize: got the zero vector, which has no direction (5.7); "
                         "check the input or use zero='keep'")
    u = v / safe[..., None]
    n = np.sqrt(np.einsum("...i,...i->...", u, u))
    return u / np.where(is_zero, 1, n)[..., None]


def add(a, b):
    """a + b componentwise (Eq 5.9); dimensions must match."""
    a, b = _same(a, b, "add")
    return a + b


def subtract(a, b):
    """a - b = a + (-b) (Eq 5.10): the vector from b to a."""
    a, b = _same(a, b, "subtract")
    return a - b


def distance(a, b):
    """dist(a, b) = ||b - a|| (Eq 5.11-5.12)."""
    a, b = _same(a, b, "distance")
    return magnitude(b - a)


def dot(a, b):
    """a . b = sum a_i b_i (Eq 5.13-5.15), shape (...)."""
    a, b = _same(a, b, "dot")
    return np.einsum("...i,...i->...", a, b)


def angle_between(a, b):
    """theta = acos(a . b / (||a|| ||b||)) in [0, pi] (Eq 5.17); ValueError for a zero vector."""
    a, b = _same(a, b, "angle_between")
    na, nb = magnitude(a), magnitude(b)
    if np.any(na == 0) or np.any(nb == 0):
        raise ValueError("angle_between: got a zero vector, which has no direction (5.3)")
    c = dot(a, b) / (na * nb)
    return np.arccos(np.clip(c, -1, 1))


def project_parallel(v, n):
    """v_par = n (v . n) / ||n||^2 = (v . n^) n^, the part of v along n (Eq 5.19); n != 0."""
    v, n = _same(v, n, "project_parallel")
    if np.any(np.all(n == 0, axis=-1)):
        raise ValueError("project_parallel: got n = 0; projection needs a nonzero direction")
    u = normalize(n)
    return u * dot(v, u)[..., None]


def project_perpendicular(v, n):
    """v_perp = v - v_par (Eq 5.19 corrected: the printed form subtracts from ||v||)."""
    v, n = _same(v, n, "project_perpendicular")
    return v - project_parallel(v, n)


def cross(a, b):
    """a x b = [y1 z2 - z1 y2, z1 x2 - x1 z2, x1 y2 - y1 x2] (Eq 5.20), 3D only."""
    a, b = as_float(a, b)
    check_trailing(a, (3,), "a")
    check_trailing(b, (3,), "b")
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx], axis=-1)


def triple_product(a, b, c):
    """a . (b x c) (5.11.1; = det of the rows [a; b; c], 9.1.2)."""
    a, b, c = as_float(a, b, c)
    return dot(a, cross(b, c))
