"""Chapter 7: matrices (7.1 examples, 7.3 exercises, test ideas)."""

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
    a = np.array([[13, 4, -8], [12, 0, 6], [-3, -1, 5], [10, -2, 5]], dtype=float)
    b = np.diag([2.0, 3.0])
    c = np.array([[15.0, 8], [-7, 3]])
    d = np.array([[0.0, 1, 2]])
    e = np.arange(10.0).reshape(5, 2)
    f = np.array([[1.0], [2], [3], [4]])
    assert [m.shape for m in (a, b, c, d, e, f)] == [(4, 3), (2, 2), (2, 2), (1, 3), (5, 2), (4, 1)]
    assert Mx.product(b, c).shape == (2, 2)
    for x, y in ((d, a), (a, d), (a, f), (e.T, b)):
        with pytest.raises(ValueError):
            Mx.product(x, y)
    assert Mx.transpose(a).tolist() == [[13, 12, -3, 10], [4, 0, -1, -2], [-8, 6, 5, 5]]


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
    tol = dict(rtol=1e-9, atol=1e-6)
    assert np.allclose(Mx.transpose(a @ b), Mx.transpose(b) @ Mx.transpose(a), **tol)
    assert np.allclose((a @ b) @ c, a @ (b @ c), rtol=1e-9, atol=1e-3)
    assert np.allclose(Mx.vector_product(Mx.vector_product(v, a), b), Mx.vector_product(v, a @ b),
                       rtol=1e-9, atol=1e-3)
    # row vs column: v M == (M^T v^T)^T
    assert np.allclose(Mx.vector_product(v, a), (Mx.transpose(a) @ v[:, None])[:, 0], **tol)
    assert np.allclose(Mx.vector_product(v + v, a), 2 * Mx.vector_product(v, a), **tol)


def test_not_commutative():
    rx, ry = transform.rotate_x(0.5), transform.rotate_y(0.7)
    assert not np.allclose(rx @ ry, ry @ rx)


def test_zero_vector_is_fixed():
    assert np.array_equal(Mx.vector_product(np.zeros(3), np.arange(9.0).reshape(3, 3)), np.zeros(3))


def test_batched_and_float32():
    m = np.ones((7, 3, 3), dtype=np.float32)
    assert Mx.transpose(m).dtype == np.float32 and Mx.product(m, m).shape == (7, 3, 3)
    assert Mx.vector_product(np.ones((7, 3), np.float32), m).dtype == np.float32
