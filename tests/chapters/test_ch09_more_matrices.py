"""Chapter 9: determinant, inverse, orthogonality, homogeneous matrices, perspective (9.5)."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from impl.math import matrix as Mx
from impl.math import homogeneous as H
from impl.math import transform as T
from impl.math import vector as V

PROPS = settings(max_examples=40, deadline=None)
mat4 = arrays(np.float64, (4, 4), elements=st.floats(-10, 10, allow_nan=False))
# 9.5 exercise 3 with m13 = -0.9685 (an OCR-dropped minus; as printed it is not orthogonal)
EX3 = np.array([[-0.1495, -0.1986, -0.9685], [-0.8256, 0.5640, 0.0117], [-0.5439, -0.8015, 0.2482]])


def leibniz(m):
    """Brute-force determinant: sum over permutations (independent of the cofactor code)."""
    n = m.shape[-1]
    total = 0.0
    for perm in itertools.permutations(range(n)):
        inv = sum(1 for i in range(n) for j in range(i + 1, n) if perm[i] > perm[j])
        total += (-1) ** inv * np.prod([m[i, perm[i]] for i in range(n)])
    return total


def test_determinant_examples():
    assert Mx.determinant([[2, 1], [-1, 2]]) == 5
    assert Mx.determinant([[-3, 4], [2, 5]]) == -23
    assert Mx.determinant([[3, -2, 0], [1, 4, -3], [-1, 0, 2]]) == 22
    assert Mx.determinant([[3, -2], [1, 4]]) == 14                      # exercise 1
    assert Mx.determinant_2x2([[3, -2], [1, 4]]) == 14
    assert Mx.determinant_3x3([[3, -2, 0], [1, 4, -3], [-1, 0, 2]]) == 22


def test_minor_example():
    m = np.array([[-4, -3, 3], [0, 2, -2], [1, 4, -1]], dtype=float)
    assert Mx.minor(m, 0, 1).tolist() == [[0, -2], [1, -1]]     # the book's M^{12} (1-based)
    with pytest.raises(ValueError, match="indices"):
        Mx.minor(m, 3, 0)


@PROPS
@given(mat4)
def test_4x4_cofactor_expansion_equals_leibniz(m):
    # Eq 9.5 (corrected form) against the permutation sum; tolerance: 1e-9 of the term scale
    assert Mx.determinant_4x4(m) == pytest.approx(leibniz(m), rel=1e-9, abs=1e-9 * 10 ** 4)
    assert Mx.determinant(m) == pytest.approx(leibniz(m), rel=1e-9, abs=1e-9 * 10 ** 4)


def test_eq_9_5_printed_expansion_is_wrong():
    # a sample of the printed expansion's garbled term "m24(m13 m24 - m14 m23)" used in place
    # of the correct "m24(m32 m43 - m33 m42)": it does not give the determinant
    rng = np.random.default_rng(0)
    m = rng.normal(size=(4, 4))
    g = lambda i, j: m[i - 1, j - 1]
    printed = (g(1, 1) * (g(2, 2) * (g(3, 3) * g(4, 4) - g(3, 4) * g(4, 3))
                          + g(2, 3) * (g(3, 4) * g(4, 2) - g(3, 2) * g(4, 4))
                          + g(2, 4) * (g(1, 3) * g(2, 4) - g(1, 4) * g(2, 3))))
    correct_first = g(1, 1) * Mx.determinant(Mx.minor(m, 0, 0))
    assert printed != pytest.approx(correct_first)
    assert Mx.determinant_4x4(m) == pytest.approx(leibniz(m))


def test_general_cofactor_5x5_and_1x1():
    rng = np.random.default_rng(1)
    m = rng.normal(size=(5, 5))
    assert Mx.determinant(m) == pytest.approx(leibniz(m))
    assert Mx.determinant([[7.0]]) == 7
    with pytest.raises(ValueError, match="square"):
        Mx.determinant(np.ones((2, 3)))


def test_determinant_properties():
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(2, 3, 3))
    assert Mx.determinant(a @ b) == pytest.approx(Mx.determinant(a) * Mx.determinant(b))
    assert Mx.determinant(a.T) == pytest.approx(Mx.determinant(a))
    assert Mx.determinant(a[[1, 0, 2]]) == pytest.approx(-Mx.determinant(a))
    z = a.copy()
    z[1] = 0
    assert Mx.determinant(z) == 0
    c = a.copy()
    c[2] += 3 * c[0]
    assert Mx.determinant(c) == pytest.approx(Mx.determinant(a))
    assert Mx.determinant(a) == pytest.approx(V.triple_product(a[2], a[0], a[1]))
    assert Mx.determinant(a) == pytest.approx(np.dot(np.cross(a[0], a[1]), a[2]))


def test_worked_inverse_example():
    m = np.array([[-4, -3, 3], [0, 2, -2], [1, 4, -1]], dtype=float)
    cof = [[6, -2, -2], [9, 1, 13], [0, -8, -8]]
    assert np.allclose(Mx.cofactor_matrix(m), cof)
    assert Mx.cofactor(m, 1, 2) == pytest.approx(13)
    assert np.allclose(Mx.adjoint(m), [[6, 9, 0], [-2, 1, -8], [-2, 13, -8]])
    assert Mx.determinant(m) == -24
    inv = np.array([[-1 / 4, -3 / 8, 0], [1 / 12, -1 / 24, 1 / 3], [1 / 12, -13 / 24, 1 / 3]])
    assert np.allclose(Mx.inverse(m), inv, atol=1e-15)


def test_exercise_2_det_adjoint_inverse():
    m = np.array([[3, -2, 0], [1, 4, 0], [0, 0, 2]], dtype=float)
    assert Mx.determinant(m) == 28
    assert np.allclose(Mx.cofactor_matrix(m), [[8, -2, 0], [4, 6, 0], [0, 0, 14]])
    assert np.allclose(Mx.adjoint(m), [[8, 4, 0], [-2, 6, 0], [0, 0, 14]])
    assert np.allclose(Mx.inverse(m), [[2 / 7, 1 / 7, 0], [-1 / 14, 3 / 14, 0], [0, 0, 0.5]])


def test_singular_inverse_raises():
    with pytest.raises(ValueError, match="singular"):
        Mx.inverse(T.project_xy())
    with pytest.raises(ValueError, match="singular"):
        Mx.inverse(np.stack([np.eye(3), np.zeros((3, 3))]))
    # a tiny but regular matrix is not singular (the test is relative to the row scale)
    assert np.allclose(Mx.inverse(1e-5 * np.eye(3)), 1e5 * np.eye(3))


def test_inverse_properties():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(2, 4, 4))
    assert np.allclose(a @ Mx.inverse(a), np.eye(4), atol=1e-10)
    assert np.allclose(Mx.inverse(Mx.inverse(a)), a, atol=1e-10)
    assert np.allclose(Mx.inverse(np.eye(3)), np.eye(3))
    assert np.allclose(Mx.inverse(a.T), Mx.inverse(a).T, atol=1e-10)
    assert np.allclose(Mx.inverse(a @ b), Mx.inverse(b) @ Mx.inverse(a), atol=1e-9)
    v = rng.normal(size=4)
    assert np.allclose((v @ a) @ Mx.inverse(a), v, atol=1e-10)
    batch = rng.normal(size=(6, 3, 3))
    assert np.allclose(batch @ Mx.inverse(batch), np.eye(3), atol=1e-9)


def test_exercise_3_4_orthogonal_with_corrected_sign():
    as_printed = EX3.copy()
    as_printed[0, 2] = 0.9685
    assert not Mx.is_orthogonal(as_printed, tol=1e-3)
    assert Mx.is_orthogonal(EX3, tol=5e-4)                     # 4-digit data: about 2e-4
    assert Mx.determinant(EX3) == pytest.approx(-1, abs=1e-3)   # it contains a reflection
    assert np.allclose(Mx.inverse(EX3), EX3.T, atol=5e-4)       # exercise 4


def test_exercise_5_rigid_4x4_inverse():
    t = np.array([1.7928, -5.3116, 8.0151])
    m = H.from_linear(EX3, t)
    inv = H.affine_inverse(m)
    assert np.allclose(inv[:3, :3], EX3.T, atol=5e-4)
    assert np.allclose(inv[3, :3], [6.9758, 4.3821, -5.2715], atol=2e-3)
    assert np.allclose(-t @ EX3.T, [6.9758, 4.3821, -5.2715], atol=1e-4)
    assert np.allclose(m @ inv, np.eye(4), atol=1e-12)


def test_gram_schmidt():
    rng = np.random.default_rng(4)
    m = rng.normal(size=(3, 3))
    g = Mx.gram_schmidt(m)
    assert Mx.orthogonality_error(g) < 1e-14
    assert np.allclose(np.cross(g[0], m[0]), 0, atol=1e-14) and g[0] @ m[0] > 0
    assert np.sign(Mx.determinant(g)) == np.sign(Mx.determinant(m))
    with pytest.raises(ValueError, match="dependent"):
        Mx.gram_schmidt(np.array([[1.0, 0, 0], [2.0, 0, 0], [0, 0, 1]]))


def test_iterative_orthogonalization_converges_and_is_unbiased():
    rng = np.random.default_rng(5)
    r = T.rotate_axis(np.array([0.6, 0.8, 0]), 0.9)
    noisy = r + 1e-2 * rng.normal(size=(3, 3))
    off_diagonal = lambda x: np.max(np.abs(np.triu(x @ x.T, 1)))
    errors = [off_diagonal(Mx.orthogonalize(noisy, k, final_gram_schmidt=False)) for k in (0, 1, 3, 10)]
    assert errors[0] > errors[1] > errors[2] > errors[3]
    # unbiased: permuting the input rows permutes the output rows (Gram-Schmidt is not so)
    perm = [2, 0, 1]
    it = Mx.orthogonalize(noisy, 10, final_gram_schmidt=False)
    assert np.allclose(Mx.orthogonalize(noisy[perm], 10, final_gram_schmidt=False), it[perm], atol=1e-15)
    assert not np.allclose(Mx.gram_schmidt(noisy[perm]), Mx.gram_schmidt(noisy)[perm], atol=1e-6)
    out = Mx.orthogonalize(noisy)
    assert Mx.orthogonality_error(out) < 1e-14
    assert np.allclose(Mx.orthogonalize(np.eye(3)), np.eye(3), atol=0)


def test_homogeneous_translation_points_and_directions():
    m = H.translation([4, 2, 3])
    assert m.tolist() == [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [4, 2, 3, 1]]     # exercise 6
    p = np.array([1.0, -2, 5])
    assert np.allclose(H.transform_points(p, m), [5, 0, 8])
    assert np.allclose(H.transform_directions(p, m), p)            # w = 0 ignores translation
    assert np.allclose(H.from_homogeneous([2.0, 4, 6, 2]), [1, 2, 3])
    assert np.allclose(H.to_homogeneous(p, 0.0), [1, -2, 5, 0])


def test_exercises_7_8_rotate_translate_order():
    r = H.from_linear(T.rotate_x(math.radians(20)))
    t = H.translation([4, 2, 3])
    rt = r @ t
    assert np.allclose(rt, [[1, 0, 0, 0], [0, 0.939693, 0.342020, 0], [0, -0.342020, 0.939693, 0],
                            [4, 2, 3, 1]], atol=1e-6)
    tr = t @ r
    assert np.allclose(tr[3], [4, 0.853325, 3.503118, 1], atol=1e-6)
    assert not np.allclose(rt, tr)


def test_about_point_fixes_p_and_erratum():
    p = np.array([1.0, 2.0, 3.0])
    r = T.rotate_axis(np.array([0.0, 0.6, 0.8]), 0.7)
    m = H.about_point(r, p)
    assert np.allclose(H.transform_points(p, m), p)
    v = np.array([-2.0, 0.5, 4.0])
    assert np.allclose(H.transform_points(v, m), (v - p) @ r + p)
    printed_t = np.eye(4)
    printed_t[3, :3] = -p[0]                               # the printed row [-px -px -px 1]
    printed = printed_t @ H.from_linear(r) @ H.translation(p)
    assert not np.allclose(H.transform_points(p, printed), p)


def test_perspective_projection_9_4():
    d = 2.0
    m = H.perspective_projection(d)
    assert np.array_equal(m, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 0]])
    x, y, z = 3.0, -1.0, 8.0
    assert np.allclose(np.array([x, y, z, 1]) @ m, [x, y, z, z / d])                  # Eq 9.13
    assert np.allclose(H.project_points([x, y, z], d), [d * x / z, d * y / z, d])    # Eq 9.12
    on_plane = np.array([5.0, 7.0, d])
    assert np.allclose(H.project_points(on_plane, d), on_plane)
    with pytest.raises(ValueError, match="nonzero"):
        H.perspective_projection(0.0)


def test_pinhole_projection_onto_z_equals_minus_d_eq_9_11():
    """9.4.4: the image plane behind the pinhole, z = -d: p' = [-dx/z, -dy/z, -d], the image of
    eq. 9.12 turned upside down and mirrored; the same as the eq. 9.13 matrix built for the plane
    distance -d. Tolerance 1e-12 (float64 division)."""
    d, p = 2.0, np.array([[3.0, -1.0, 8.0], [-4.0, 6.0, 5.0]])
    out = H.project_points_pinhole(p, d)
    np.testing.assert_allclose(out, [[-0.75, 0.25, -2.0], [1.6, -2.4, -2.0]], atol=1e-12)
    front = H.project_points(p, d)                                  # eq. 9.12, plane z = +d
    np.testing.assert_allclose(out[:, :2], -front[:, :2], atol=1e-12)   # inverted image
    np.testing.assert_allclose(out, H.project_points(p, -d), atol=1e-12)
    # the pinhole, the point and its image are collinear
    np.testing.assert_allclose(np.cross(p, out), 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="> 0"):
        H.project_points_pinhole(p, -1.0)


def test_exercises_9_10_projection_onto_x_equals_5():
    m = H.perspective_projection(5.0, axis=0)
    assert np.allclose(m, [[1, 0, 0, 0.2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 0]])
    h = np.array([107.0, -243, 89, 1]) @ m
    assert np.allclose(h, [107, -243, 89, 21.4])
    assert np.allclose(H.from_homogeneous(h), [5, -11.355140, 4.158879], atol=1e-6)


def test_affine_inverse_and_errors():
    rng = np.random.default_rng(6)
    m = H.from_linear(rng.normal(size=(3, 3)), rng.normal(size=3))
    assert np.allclose(m @ H.affine_inverse(m), np.eye(4), atol=1e-10)
    with pytest.raises(ValueError, match="last column"):
        H.affine_inverse(H.perspective_projection(1.0))
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        H.translation([1.0, 2.0])


def test_homogeneous_batched_float32():
    p = np.ones((5, 3), dtype=np.float32)
    m = H.translation(np.ones((5, 3), dtype=np.float32))
    out = H.transform_points(p, m)
    assert out.dtype == np.float32 and np.allclose(out, 2)
