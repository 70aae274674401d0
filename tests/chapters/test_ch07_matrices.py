"""Chapter 7: matrices (7.1 examples, 7.3 exercises, test ideas)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from impl.math import matrix as Mx
from impl.math import transform

mat3 = arrays(np.float64, (3, 3), elements=st.floats(-100, 100, allow_nan=False))
vec3 = arrays(np.float64, 3, elements=st.floats(-100, 100, allow_nan=False))
PROPS = settings(max_examples=40, deadline=None)


def test_transpose_example_and_involution():
    m = np.arange(1, 13).reshape(4, 3)
    assert Mx.transpose(m).tolist() == [[1, 4, 7, 10], [2, 5, 8, 11], [3, 6, 9, 12]]
    assert np.array_equal(Mx.transpose(Mx.transpose(m)), m)
    d = np.diag([1.0, 2, 3])
    assert np.array_equal(Mx.transpose(d), d)


def test_product_examples():
    a = Mx.product([[-3, 0], [5, 0.5]], [[-7, 2], [4, 6]])
    assert a.tolist() == [[21, -6], [-33, 13]]
    b = Mx.product([[1, -5, 3], [0, -2, 6], [7, 2, -4]], [[-8, 6, 1], [7, 0, -3], [2, 4, 5]])
    assert b.tolist() == [[-37, 18, 31], [-2, 24, 36], [-50, 26, -19]]
    with pytest.raises(ValueError, match="inner dimensions|\\(n x c\\)"):
        Mx.product(np.ones((1, 3)), np.ones((4, 3)))


def test_identity_and_scalar_multiple():
    m = np.array([[1.0, 2], [3, 4]])
    assert np.array_equal(Mx.product(m, np.eye(2)), m) and np.array_equal(Mx.product(np.eye(2), m), m)
    assert np.array_equal(Mx.product(2 * m, m), 2 * Mx.product(m, m))


def test_exercise_1_dimensions_and_legal_products():
    """7.3 exercise 1: which matrices are square or diagonal (B = diag(kx, ky), kx = 2, ky = 3),
    which products are legal and their sizes, the transposes."""
    a = np.array([[13, 4, -8], [12, 0, 6], [-3, -1, 5], [10, -2, 5]], dtype=float)
    b = np.diag([2.0, 3.0])
    c = np.array([[15.0, 8], [-7, 3]])
    d = np.array([[0.0, 1, 2]])
    e = np.arange(10.0).reshape(5, 2)
    f = np.array([[1.0], [2], [3], [4]])
    mats = dict(A=a, B=b, C=c, D=d, E=e, F=f)
    assert [k for k, m in mats.items() if Mx.is_square(m)] == ["B", "C"]
    assert [k for k, m in mats.items() if Mx.is_diagonal(m)] == ["B"]
    assert Mx.product(b, c).tolist() == [[30, 16], [-21, 9]]                 # BC: the one legal product
    for x, y in ((d, a), (a, d), (a, f), (Mx.transpose(e), b), (d, f)):     # DA AD AF E^T B, and DF of DFA
        with pytest.raises(ValueError, match="inner|needed"):
            Mx.product(x, y)
    assert Mx.transpose(a).tolist() == [[13, 12, -3, 10], [4, 0, -1, -2], [-8, 6, 5, 5]]
    assert Mx.transpose(e).shape == (2, 5) and np.array_equal(Mx.transpose(b), b)
    assert Mx.is_diagonal(np.stack([b, c])).tolist() == [True, False]       # batched


def test_exercise_2_products():
    assert np.allclose(Mx.product([[1, -2], [5, 0]], [[-3, 7], [4, 1 / 3]]), [[-11, 19 / 3], [-15, 35]])
    assert Mx.vector_product([3, -1, 4], [[-2, 0, 3], [0, 7, -6], [3, -4, 2]]).tolist() == [6, -23, 23]


def test_exercise_3_simplify_transposes():
    rng = np.random.default_rng(1)
    A, B, C, D, E = rng.normal(size=(5, 3, 3))
    lhs = Mx.transpose(Mx.transpose(A @ B) @ Mx.transpose(C @ D @ E))
    assert np.allclose(lhs, C @ D @ E @ A @ B)


def test_exercise_4_is_rotation_by_minus_90():
    m = np.array([[0.0, -1], [1, 0]])
    assert np.allclose(m, transform.rotation_2d(-np.pi / 2))
    assert Mx.vector_product([1, 0], m).tolist() == [0, -1]     # x -> -y


def test_section_7_2_1_example_vector_erratum():
    # 7.2.1 uses v = [1, -3, 4] (printed once as [1, -3, -4]): v M = 1 r1 - 3 r2 + 4 r3
    m = np.array([[2.0, 1, 0], [-1, 2, 0], [0, 0, 3]])
    assert np.array_equal(Mx.vector_product([1, -3, 4], m), m[0] - 3 * m[1] + 4 * m[2])
    assert not np.array_equal(Mx.vector_product([1, -3, -4], m), m[0] - 3 * m[1] + 4 * m[2])


def test_rows_are_images_of_basis_vectors():
    m = np.arange(9.0).reshape(3, 3)
    for i in range(3):
        assert np.array_equal(Mx.vector_product(np.eye(3)[i], m), m[i])
    v = np.array([2.0, -1, 3])
    assert np.allclose(Mx.vector_product(v, m), 2 * m[0] - m[1] + 3 * m[2])


@PROPS
@given(mat3, mat3, mat3, vec3)
def test_product_laws(a, b, c, v):
    """7.1.6 laws with the library's product (Eq 7.6) and vector product (Eq 7.7), each also
    against the sum c_ij = sum_k a_ik b_kj written out. Entries up to 10: atol 1e-6 on sums of
    products of order 1e2, 1e-3 on triple products of order 1e4 (float64)."""
    P, VP, T = Mx.product, Mx.vector_product, Mx.transpose
    tol = dict(rtol=1e-9, atol=1e-6)
    explicit = np.array([[sum(a[i, k] * b[k, j] for k in range(3)) for j in range(3)] for i in range(3)])
    assert np.allclose(P(a, b), explicit, **tol)
    assert np.allclose(T(P(a, b)), P(T(b), T(a)), **tol)
    assert np.allclose(P(P(a, b), c), P(a, P(b, c)), rtol=1e-9, atol=1e-3)
    assert np.allclose(P(2.5 * a, b), 2.5 * P(a, b), rtol=1e-9, atol=1e-3)     # (kA)B = k(AB)
    assert np.allclose(VP(VP(v, a), b), VP(v, P(a, b)), rtol=1e-9, atol=1e-3)
    assert np.allclose(VP(v, a), [sum(v[k] * a[k, j] for k in range(3)) for j in range(3)], **tol)
    # row vs column: v M == (M^T v^T)^T
    assert np.allclose(VP(v, a), P(T(a), v[:, None])[:, 0], **tol)
    assert np.allclose(VP(v + v, a), 2 * VP(v, a), **tol)


def test_not_commutative():
    rx, ry = transform.rotate_x(0.5), transform.rotate_y(0.7)
    assert not np.allclose(rx @ ry, ry @ rx)


def test_zero_vector_is_fixed():
    assert np.array_equal(Mx.vector_product(np.zeros(3), np.arange(9.0).reshape(3, 3)), np.zeros(3))


def test_batched_and_float32():
    m = np.ones((7, 3, 3), dtype=np.float32)
    assert Mx.transpose(m).dtype == np.float32 and Mx.product(m, m).shape == (7, 3, 3)
    assert Mx.vector_product(np.ones((7, 3), np.float32), m).dtype == np.float32


def test_7_2_worked_examples():
    """7.2: M = [[2, 1], [-1, 2]] maps the basis to its rows, a rotation by atan(1/2) = 26.57 deg
    counter-clockwise times sqrt(5); M = [[0.707, -0.707, 0], [1.25, 1.25, 0], [0, 0, 1]] is a
    45 deg clockwise rotation about z (x right, y up as drawn; R_z(-45 deg), eq. 8.4) after a
    non-uniform scale along y (1.25 sqrt 2), with z unaffected. atol 1e-12 for the exact 2D case,
    5e-4 for the 3-digit 0.707."""
    m2 = np.array([[2.0, 1.0], [-1.0, 2.0]])
    assert Mx.vector_product([1.0, 0.0], m2).tolist() == [2, 1] and Mx.vector_product([0.0, 1.0], m2).tolist() == [-1, 2]
    angle = math.atan2(*Mx.vector_product([1.0, 0.0], m2)[::-1])
    assert math.degrees(angle) == pytest.approx(26.57, abs=5e-3)
    np.testing.assert_allclose(m2, math.sqrt(5) * transform.rotation_2d(angle), atol=1e-12)
    assert Mx.determinant(m2) == pytest.approx(5.0)                    # areas scale by |det| = 5
    m3 = np.array([[0.707, -0.707, 0], [1.25, 1.25, 0], [0, 0, 1]])
    expected = Mx.product(transform.scale([1.0, 1.25 * math.sqrt(2), 1.0]), transform.rotate_z(math.radians(-45)))
    np.testing.assert_allclose(m3, expected, atol=5e-4)
    assert Mx.vector_product([0.0, 0.0, 1.0], m3).tolist() == [0, 0, 1]
    x_image = Mx.vector_product([1.0, 0.0, 0.0], m3)
    assert math.degrees(math.atan2(x_image[1], x_image[0])) == pytest.approx(-45.0)   # clockwise as drawn
