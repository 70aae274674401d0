"""Batched matrix algebra of chapters 7 and 9 (row-vector convention, ``v' = v @ M``).

Determinants: explicit 2x2 (Eq 9.1), 3x3 (Eq 9.2), 4x4 (Eq 9.5, cofactor form) and the general
Laplace expansion (Eq 9.3-9.4). Inverse = adjoint / determinant (Eq 9.7); a singular matrix
raises ValueError. Orthogonality (Eq 9.8), Gram-Schmidt (Eq 9.9) and the book's unbiased
iterative orthogonalization (9.3.3).
"""

import numpy as np

from ._arrays import as_float

__all__ = [
    "is_square", "is_diagonal", "transpose", "product", "vector_product", "determinant_2x2", "determinant_3x3",
    "determinant_4x4", "determinant", "minor", "cofactor", "cofactor_matrix", "adjoint",
    "inverse", "is_orthogonal", "orthogonality_error", "gram_schmidt", "orthogonalize",
]


def _square(m, name="m", sizes=None):
    m = as_float(m)
    if m.ndim < 2 or m.shape[-1] != m.shape[-2] or (sizes and m.shape[-1] not in sizes):
        want = " or ".join(f"(..., {k}, {k})" for k in sizes) if sizes else "(..., n, n)"
        raise ValueError(f"{name}: expected a square matrix of shape {want}, got shape {m.shape}")
    return m


def is_square(m):
    """7.1.2: as many rows as columns (on the last two axes)."""
    m = np.asarray(m)
    if m.ndim < 2:
        raise ValueError(f"is_square: expected an array of shape (..., r, c), got shape {m.shape}")
    return m.shape[-1] == m.shape[-2]


def is_diagonal(m):
    """7.1.2: square with every off-diagonal entry 0 (mask over the batch)."""
    m = as_float(m)
    if not is_square(m):
        return np.zeros(m.shape[:-2], dtype=bool)
    off = ~np.eye(m.shape[-1], dtype=bool)
    return ~np.any((m != 0) & off, axis=(-2, -1))


def transpose(m):
    """M^T (Eq 7.2): (M^T)_ij = M_ji, on the last two axes."""
    m = as_float(m)
    if m.ndim < 2:
        raise ValueError(f"transpose: expected an array of shape (..., r, c), got shape {m.shape}")
    return np.swapaxes(m, -1, -2)


def product(a, b):
    """AB (Eq 7.6), c_ij = sum_k a_ik b_kj; ValueError if the inner dimensions differ."""
    a, b = as_float(a, b)
    if a.ndim < 2 or b.ndim < 2 or a.shape[-1] != b.shape[-2]:
        raise ValueError(f"product: an (r x n) matrix times an (n x c) one is needed, got shapes "
                         f"{a.shape} and {b.shape}")
    return a @ b


def vector_product(v, m):
    """The row vector v times M (Eq 7.7): [x y z] M = x row1 + y row2 + z row3."""
    v, m = as_float(v, m)
    if v.ndim < 1 or m.ndim < 2 or v.shape[-1] != m.shape[-2]:
        raise ValueError(f"vector_product: a length-n row vector times an (n x c) matrix is needed, "
                         f"got shapes {v.shape} and {m.shape}")
    return np.einsum("...i,...ij->...j", v, m)


def determinant_2x2(m):
    """|M| = m11 m22 - m12 m21 (Eq 9.1)."""
    m = _square(m, sizes=(2,))
    return m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0]


def determinant_3x3(m):
    """|M| = m11(m22 m33 - m23 m32) + m12(m23 m31 - m21 m33) + m13(m21 m32 - m22 m31) (Eq 9.2)."""
    m = _square(m, sizes=(3,))
    g = lambda i, j: m[..., i - 1, j - 1]
    return (g(1, 1) * (g(2, 2) * g(3, 3) - g(2, 3) * g(3, 2))
            + g(1, 2) * (g(2, 3) * g(3, 1) - g(2, 1) * g(3, 3))
            + g(1, 3) * (g(2, 1) * g(3, 2) - g(2, 2) * g(3, 1)))


def determinant_4x4(m):
    """The 4x4 determinant by cofactors of the first row (Eq 9.5, corrected form)."""
    m = _square(m, sizes=(4,))
    g = lambda i, j: m[..., i - 1, j - 1]
    return (g(1, 1) * (g(2, 2) * (g(3, 3) * g(4, 4) - g(3, 4) * g(4, 3))
                       + g(2, 3) * (g(3, 4) * g(4, 2) - g(3, 2) * g(4, 4))
                       + g(2, 4) * (g(3, 2) * g(4, 3) - g(3, 3) * g(4, 2)))
            - g(1, 2) * (g(2, 1) * (g(3, 3) * g(4, 4) - g(3, 4) * g(4, 3))
                         + g(2, 3) * (g(3, 4) * g(4, 1) - g(3, 1) * g(4, 4))
                         + g(2, 4) * (g(3, 1) * g(4, 3) - g(3, 3) * g(4, 1)))
            + g(1, 3) * (g(2, 1) * (g(3, 2) * g(4, 4) - g(3, 4) * g(4, 2))
                         + g(2, 2) * (g(3, 4) * g(4, 1) - g(3, 1) * g(4, 4))
                         + g(2, 4) * (g(3, 1) * g(4, 2) - g(3, 2) * g(4, 1)))
            - g(1, 4) * (g(2, 1) * (g(3, 2) * g(4, 3) - g(3, 3) * g(4, 2))
                         + g(2, 2) * (g(3, 3) * g(4, 1) - g(3, 1) * g(4, 3))
                         + g(2, 3) * (g(3, 1) * g(4, 2) - g(3, 2) * g(4, 1))))


def minor(m, i, j):
    """M^{ij}: M without row i and column j (0-based indices here; the book's are 1-based)."""
    m = _square(m)
    n = m.shape[-1]
    if not (0 <= i < n and 0 <= j < n):
        raise ValueError(f"minor: row/column indices must be in 0..{n - 1}, got ({i}, {j})")
    rows = [k for k in range(n) if k != i]
    cols = [k for k in range(n) if k != j]
    return m[..., rows, :][..., :, cols]


def determinant(m):
    """|M| of any n x n (n >= 1) by Laplace expansion along the first row (Eq 9.4).

    Uses the explicit forms for n <= 4; larger n recurse (O(n!), meant for the book's sizes).
    """
    m = _square(m)
    n = m.shape[-1]
    if n == 1:
        return m[..., 0, 0]
    if n == 2:
        return determinant_2x2(m)
    if n == 3:
        return determinant_3x3(m)
    if n == 4:
        return determinant_4x4(m)
    return sum((-1) ** j * m[..., 0, j] * determinant(minor(m, 0, j)) for j in range(n))


def cofactor(m, i, j):
    """c_ij = (-1)^(i+j) |M^{ij}| (Eq 9.3; 0-based indices)."""
    m = _square(m)
    if m.shape[-1] == 1:
        raise ValueError("cofactor: a 1x1 matrix has no minors; expected n >= 2")
    return (-1) ** (i + j) * determinant(minor(m, i, j))


def cofactor_matrix(m):
    """The matrix of cofactors c_ij (9.2.1)."""
    m = _square(m)
    n = m.shape[-1]
    if n == 1:
        return np.ones_like(m)
    out = np.empty_like(m)
    for i in range(n):
        for j in range(n):
            out[..., i, j] = cofactor(m, i, j)
    return out


def adjoint(m):
    """The classical adjoint adj M = (cofactor matrix)^T (9.2.1)."""
    return np.swapaxes(cofactor_matrix(m), -1, -2)


def _singular_tol(m):
    """|det| <= n * eps * prod(row norms) counts as singular (Hadamard's bound scaled)."""
    rows = np.sqrt(np.sum(m * m, axis=-1))
    return m.shape[-1] * np.finfo(m.dtype).eps * np.prod(rows, axis=-1)


def inverse(m):
    """M^-1 = adj M / |M| (Eq 9.7); ValueError if M is singular (|M| ~ 0 relative to its rows)."""
    m = _square(m)
    det = determinant(m)
    bad = np.abs(det) <= _singular_tol(m)
    if np.any(bad):
        where = np.argwhere(np.atleast_1d(bad))[:3].tolist()
        raise ValueError(f"inverse: the matrix is singular (determinant {np.ravel(det)[0]:.3g} ~ 0 "
                         f"at batch index {where}); a projection has no inverse (8.8.3)")
    return adjoint(m) / det[..., None, None]


def orthogonality_error(m):
    """max |M M^T - I| over the entries (0 for an orthogonal matrix, Eq 9.8)."""
    m = _square(m)
    e = m @ np.swapaxes(m, -1, -2) - np.eye(m.shape[-1], dtype=m.dtype)
    return np.max(np.abs(e), axis=(-1, -2))


def is_orthogonal(m, tol=None):
    """M M^T = I within ``tol`` (default sqrt(eps) of the dtype) (Eq 9.8)."""
    m = _square(m)
    tol = float(np.sqrt(np.finfo(m.dtype).eps)) if tol is None else tol
    return orthogonality_error(m) <= tol


def _normalize_rows(m):
    n = np.sqrt(np.sum(m * m, axis=-1, keepdims=True))
    if np.any(n == 0):
        raise ValueError("orthogonalize: a row became zero (the rows are linearly dependent); "
                         "expected a non-singular matrix")
    return m / n


def gram_schmidt(m):
    """Orthonormalize the rows in order (Eq 9.9): r1 keeps its direction, each later row loses
    its parts along the earlier ones, normalizing as it goes. Works for any n x n."""
    m = _square(m)
    out = m.copy()
    n = m.shape[-1]
    for i in range(n):
        r = m[..., i, :].copy()
        for j in range(i):
            q = out[..., j, :]
            r = r - np.sum(r * q, axis=-1, keepdims=True) * q
        out[..., i, :] = r
        out[..., i:i + 1, :] = _normalize_rows(out[..., i:i + 1, :])
    return out


def orthogonalize(m, iterations=10, k=0.25, final_gram_schmidt=True):
    """The book's unbiased iterative orthogonalization (9.3.3): every row moves by the fraction
    k of its projections on the other rows (all from the previous rows), ``iterations`` times,
    then (``final_gram_schmidt``) a Gram-Schmidt pass makes the rows exactly orthonormal.
    Without the final pass the result does not depend on the order of the rows."""
    m = _square(m)
    n = m.shape[-1]
    r = m.copy()
    for _ in range(iterations):
        nsq = np.sum(r * r, axis=-1)                    # (..., n)
        dots = r @ np.swapaxes(r, -1, -2)               # (..., n, n): r_i . r_j
        coef = k * dots / nsq[..., None, :]             # k (r_i . r_j) / (r_j . r_j)
        coef = coef * (1 - np.eye(n, dtype=m.dtype))
        r = r - coef @ r
    return gram_schmidt(r) if final_gram_schmidt else r
