"""Chapter 8: linear transforms (exercises 8.9, test ideas, the 8.8 classification table)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from impl.math import classify, euler, matrix, transform as T

D = math.radians
N111 = np.array([1.0, -1, 1]) / math.sqrt(3)
ATOL6 = 1e-6        # the book's answers are printed to 6 decimals
angles = st.floats(-10, 10, allow_nan=False)
PROPS = settings(max_examples=40, deadline=None)


def unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def test_exercises_1_2_5_cardinal_rotations():
    assert np.allclose(T.rotate_x(D(-22)), [[1, 0, 0], [0, 0.927184, -0.374607], [0, 0.374607, 0.927184]], atol=ATOL6)
    assert np.allclose(T.rotate_y(D(30)), [[0.866025, 0, -0.5], [0, 1, 0], [0.5, 0, 0.866025]], atol=ATOL6)
    assert np.allclose(T.rotate_z(D(164)), [[-0.961262, 0.275637, 0], [-0.275637, -0.961262, 0], [0, 0, 1]], atol=ATOL6)


def test_exercises_3_4_inertial_to_object_and_forward_axis():
    m = T.rotate_y(D(-30)) @ T.rotate_x(D(22))
    expected = [[0.866025, -0.187303, 0.463592], [0, 0.927184, 0.374607], [-0.5, -0.324419, 0.802965]]
    assert np.allclose(m, expected, atol=ATOL6)
    assert np.allclose(euler.inertial_to_object_matrix(D(30), D(-22), 0), expected, atol=ATOL6)
    o2i = euler.object_to_inertial_matrix(D(30), D(-22), 0)
    assert np.allclose(o2i[2], [0.463592, 0.374607, 0.802965], atol=ATOL6)     # exercise 4
    alt = (T.rotate_y(D(30)) @ T.rotate_x(D(-22))).T
    assert np.allclose(alt, [[0.866025, 0, 0.5], [-0.187303, 0.927184, 0.324419],
                             [-0.463592, -0.374607, 0.802965]], atol=ATOL6)


def test_exercise_6_arbitrary_axis():
    r = T.rotate_axis(N111, D(-5))
    assert np.allclose(r, [[0.997463, -0.051588, -0.049051], [0.049051, 0.997463, -0.051588],
                           [0.051588, 0.049051, 0.997463]], atol=ATOL6)


def test_exercises_7_to_11():
    assert np.array_equal(T.scale([2, 2, 2]), np.diag([2.0, 2, 2]))                         # 7
    assert np.allclose(T.scale_along(N111, 5), np.array([[7, -4, 4], [-4, 7, -4], [4, -4, 7]]) / 3)  # 8
    assert np.allclose(T.project_plane(N111), np.array([[2, 1, -1], [1, 2, 1], [-1, 1, 2]]) / 3)     # 9
    r = np.array([[1, 2, -2], [2, 1, 2], [-2, 2, 1]]) / 3                                     # 10
    assert np.allclose(T.reflect(N111), r) and np.allclose(T.reflect(-N111), r)
    m = np.array([[34, 1.7, math.pi], [math.sqrt(2), 0, 18], [4, -9, -1.3]])                # 11
    assert classify.is_linear(m) and classify.is_affine(m)


def test_rotation_directions_left_hand_rule():
    assert np.allclose(np.array([0, 1, 0]) @ T.rotate_x(D(90)), [0, 0, 1])
    assert np.allclose(np.array([0, 0, 1]) @ T.rotate_y(D(90)), [1, 0, 0])
    assert np.allclose(np.array([1, 0, 0]) @ T.rotate_z(D(90)), [0, 1, 0])
    assert np.allclose(T.rotation_2d(D(90)), [[0, 1], [-1, 0]])     # counter-clockwise in 2D


@PROPS
@given(angles, angles)
def test_rotation_properties(theta, phi):
    rng = np.random.default_rng(abs(int(theta * 1e6)) % 2**32)
    n = unit(rng)
    r = T.rotate_axis(n, theta)
    assert matrix.determinant(r) == pytest.approx(1, abs=1e-12)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.allclose(r @ T.rotate_axis(n, phi), T.rotate_axis(n, theta + phi), atol=1e-12)
    assert np.allclose(T.rotate_axis(n, -theta), r.T, atol=1e-12)
    assert np.allclose(n @ r, n, atol=1e-12)
    v = rng.normal(size=3)
    assert np.allclose(v @ r, T.rotate_vector_axis(v, n, theta), atol=1e-12)


def test_axis_rotation_matches_cardinal():
    for axis, f in zip(np.eye(3), (T.rotate_x, T.rotate_y, T.rotate_z)):
        assert np.allclose(T.rotate_axis(axis, 0.7), f(0.7), atol=1e-15)
    for i, f in enumerate((T.rotate_x, T.rotate_y, T.rotate_z)):
        assert np.array_equal(T.rotate_about(i, 0.3), f(0.3))
        assert matrix.determinant(f(1.1)) == pytest.approx(1)
    with pytest.raises(ValueError, match="axis_index"):
        T.rotate_about(3, 0.1)


def test_scale_along_direction():
    rng = np.random.default_rng(2)
    n = unit(rng)
    s = T.scale_along(n, 2.5)
    assert np.allclose(n @ s, 2.5 * n)
    u = np.cross(n, unit(rng))
    assert np.allclose(u @ s, u)                       # perpendicular parts unchanged
    assert matrix.determinant(s) == pytest.approx(2.5)
    assert np.allclose(T.scale_along(n, 1), np.eye(3))
    v = rng.normal(size=3)
    assert np.allclose(T.scale_vector_along(v, n, 2.5), v @ s)
    # erratum 8.3.2: it is the parallel part that is scaled (v'_par = k v_par), not v_perp
    par = (v @ n) * n
    assert np.allclose(T.scale_vector_along(v, n, 2.5), (v - par) + 2.5 * par)
    assert not np.allclose(T.scale_vector_along(v, n, 2.5), 2.5 * (v - par) + par)
    assert np.allclose(T.scale_along(np.array([0.6, 0.8]), 3),
                       [[1 + 2 * 0.36, 2 * 0.48], [2 * 0.48, 1 + 2 * 0.64]])      # Eq 8.8


def test_unit_direction_required():
    for f in (T.scale_along, T.reflect, T.project_plane):
        with pytest.raises(ValueError, match="unit length"):
            f(np.array([1.0, 1, 0]), *(() if f is not T.scale_along else (2,)))
    with pytest.raises(ValueError, match="unit length"):
        T.rotate_axis([0, 0, 2.0], 1.0)


def test_unit_length_thresholds_batched_1e_3_classes_the_books_0_01():
    """Deliberate departure: the batched functions accept | |n| - 1 | <= 1e-3; the classes keep the
    listings' 0.01 (Listing 11.4 on |n|, Listing 11.9 on n.n)."""
    from impl.math import Matrix4x3, Quaternion, Vector3, quaternion as Q
    close, off = np.array([0.0, 0.0, 1.0009]), np.array([0.0, 0.0, 1.004])
    T.rotate_axis(close, 1.0), T.scale_along(close, 2.0), Q.from_axis_angle(close, 1.0)
    for f in (lambda: T.rotate_axis(off, 1.0), lambda: T.reflect(off), lambda: Q.from_axis_angle(off, 1.0)):
        with pytest.raises(ValueError, match="1e-3|0.001"):
            f()
    Quaternion().set_to_rotate_about_axis(Vector3(*off), 1.0)          # within the book's 0.01
    Matrix4x3().setup_rotate(Vector3(*off), 1.0)                        # n.n - 1 = 0.008 < 0.01
    with pytest.raises(ValueError, match="0.01"):
        Quaternion().set_to_rotate_about_axis(Vector3(0, 0, 1.011), 1.0)
    with pytest.raises(ValueError, match="0.01"):
        Matrix4x3().setup_rotate(Vector3(0, 0, 1.006), 1.0)            # n.n - 1 = 0.012


def test_projections():
    assert np.array_equal(T.project_x(), [[1, 0], [0, 0]])
    assert np.array_equal(T.project_y(), [[0, 0], [0, 1]])
    assert np.array_equal(T.project_xy(), np.diag([1.0, 1, 0]))
    # erratum: Eq 8.13/8.14 are Pxz and Pyz (both printed as Pxy)
    assert np.array_equal(T.project_xz(), np.diag([1.0, 0, 1]))
    assert np.array_equal(T.project_yz(), np.diag([0.0, 1, 1]))
    assert np.allclose(T.project_xz(), T.scale_along([0, 1, 0], 0))
    assert np.allclose(T.project_plane(np.array([0.6, 0.8])), [[1 - 0.36, -0.48], [-0.48, 1 - 0.64]])
    rng = np.random.default_rng(4)
    n = unit(rng)
    p = T.project_plane(n)
    assert np.allclose(p @ p, p) and np.allclose(n @ p, 0) and np.allclose(p, p.T)
    assert matrix.determinant(p) == pytest.approx(0, abs=1e-15)


def test_reflection():
    rng = np.random.default_rng(5)
    n = unit(rng)
    r = T.reflect(n)
    assert np.allclose(r @ r, np.eye(3)) and np.allclose(n @ r, -n)
    assert matrix.determinant(r) == pytest.approx(-1) and classify.is_orthogonal(r)
    m = unit(rng)
    assert classify.is_rigid(T.reflect(n) @ T.reflect(m))        # two reflections make a rotation
    assert np.allclose(T.reflect(np.array([1.0, 0])), [[-1, 0], [0, 1]])


def test_shears():
    x, y, z, s, t = 2.0, 3.0, 5.0, 0.5, -1.5
    assert np.allclose(np.array([x, y, z]) @ T.shear_xy(s, t), [x + s * z, y + t * z, z])
    assert np.allclose(np.array([x, y, z]) @ T.shear_xz(s, t), [x + s * y, y, z + t * y])
    assert np.allclose(np.array([x, y, z]) @ T.shear_yz(s, t), [x, y + s * x, z + t * x])
    assert np.allclose(np.array([x, y]) @ T.shear_x_2d(s), [x + s * y, y])
    assert np.allclose(np.array([x, y]) @ T.shear_y_2d(s), [x, y + s * x])
    for h in (T.shear_xy(s, t), T.shear_xz(s, t), T.shear_yz(s, t)):
        assert matrix.determinant(h) == pytest.approx(1)


def test_composition_order():
    rng = np.random.default_rng(7)
    a, b = T.rotate_axis(unit(rng), 0.4), T.scale([1.0, 2, 3])
    v = rng.normal(size=3)
    assert np.allclose(v @ T.compose(a, b), (v @ a) @ b)
    assert not np.allclose(T.compose(a, b), T.compose(b, a))
    with pytest.raises(ValueError):
        T.compose()


def test_object_vs_space_transform_8_1():
    # rotating the object by 20 deg clockwise and scaling x2 = scaling the space by 1/2 then
    # rotating it 20 deg counter-clockwise: the opposite amounts in reverse order
    obj = T.compose(T.rotation_2d(D(-20)), T.scale([2.0, 2.0]))
    space = T.compose(T.scale([0.5, 0.5]), T.rotation_2d(D(20)))
    assert np.allclose(obj @ space, np.eye(2))


# ---- 8.8: the corrected classification table -------------------------------------------------
COLS = ("linear", "affine", "invertible", "angle_preserving", "orthogonal", "rigid",
        "length_preserving", "volume_preserving")


def _h(m, t=(0.0, 0.0, 0.0)):
    from impl.math import homogeneous
    return homogeneous.from_linear(m, t)


TABLE = {   # name: (4x4 homogeneous matrix, expected Y set, det)
    "translation": (_h(np.eye(3), (1, 2, 3)), {"affine", "invertible", "angle_preserving", "orthogonal",
                                               "rigid", "length_preserving", "volume_preserving"}, 1),
    "rotation": (_h(T.rotate_axis(N111, 0.8)), set(COLS), 1),
    "uniform_scale": (_h(T.scale([2.0, 2, 2])), {"linear", "affine", "invertible", "angle_preserving"}, 8),
    "nonuniform_scale": (_h(T.scale([2.0, 1, 3])), {"linear", "affine", "invertible"}, 6),
    "projection": (_h(T.project_plane(N111)), {"linear", "affine"}, 0),
    "reflection": (_h(T.reflect(N111)), {"linear", "affine", "invertible", "orthogonal",
                                         "length_preserving", "volume_preserving"}, -1),
    "shear": (_h(T.shear_xy(0.5, 0.2)), {"linear", "affine", "invertible", "volume_preserving"}, 1),
}


@pytest.mark.parametrize("name", sorted(TABLE))
def test_classification_table(name):
    m, yes, det = TABLE[name]
    got = {k for k, v in classify.classify(m, homogeneous=True).items() if v}
    assert got == yes
    assert matrix.determinant(m[:3, :3]) == pytest.approx(det)


def test_classification_of_linear_3x3_and_projective_4x4():
    assert classify.classify(T.rotate_x(0.3))["rigid"]
    persp = np.eye(4)
    persp[2, 3], persp[3, 3] = 1.0, 0.0
    assert not classify.is_affine(persp, homogeneous=True)
    batch = np.stack([T.rotate_x(0.3), T.scale([1.0, 2, 3])])
    assert classify.is_orthogonal(batch).tolist() == [True, False]
    with pytest.raises(ValueError, match="square"):
        classify.is_linear(np.ones((3, 4)))


def test_tol_applies_to_the_affine_column_check():
    # a last column off [0 0 0 1] by 1e-6: not affine at the default sqrt(eps) ~ 1.5e-8, affine
    # (and so rigid) when the caller passes tol = 1e-3, for every predicate that checks it
    m = np.eye(4)
    m[2, 3] = 1e-6
    assert not classify.is_affine(m, homogeneous=True)
    assert not classify.is_rigid(m, homogeneous=True)
    assert classify.is_affine(m, homogeneous=True, tol=1e-3)
    assert classify.is_rigid(m, homogeneous=True, tol=1e-3)
