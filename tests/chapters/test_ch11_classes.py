"""Chapter 11: MathUtil, EulerAngles, Quaternion, RotationMatrix and Matrix4x3, method by method,
with a regression test for every fixed C++ bug (each shows the printed form failing).

Tolerance 1e-12: float64 classes compared with the batched float64 functions.
"""

import math

import numpy as np
import pytest

from impl.math import EulerAngles, Matrix4x3, Quaternion, RotationMatrix, Vector3
from impl.math import euler as E
from impl.math import mathutil as MU
from impl.math import homogeneous as H
from impl.math import quaternion as Q
from impl.math import transform as T
from impl.math import affine_class as M43
from impl.math import quaternion_class as QC

TOL = 1e-12


def vec_close(v, expected, tol=TOL):
    return np.allclose(list(v), expected, atol=tol)


def m3(m):
    """The 3x3 part of a Matrix4x3 or RotationMatrix as an array."""
    return np.array([[m.m11, m.m12, m.m13], [m.m21, m.m22, m.m23], [m.m31, m.m32, m.m33]])


def rand_euler(rng):
    return EulerAngles(rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi))


# ---- 11.1 MathUtil -----------------------------------------------------------------------------------
def test_wrap_pi_and_safe_acos():
    assert MU.wrap_pi(math.pi) == -math.pi and MU.wrap_pi(-math.pi) == -math.pi
    assert MU.wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert MU.wrap_pi(7.0) == pytest.approx(0.716815, abs=1e-6)
    x = np.linspace(-50, 50, 1001)
    w = MU.wrap_pi(x)
    assert np.all((w >= -math.pi) & (w < math.pi)) and np.allclose(np.cos(w), np.cos(x))
    c = MU.wrap_canonical(x)
    assert np.all((c > -math.pi) & (c <= math.pi)) and np.allclose(np.sin(c), np.sin(x), atol=1e-12)
    assert MU.safe_acos(-2.0) == math.pi and MU.safe_acos(1.5) == 0 and MU.safe_acos(0.5) == pytest.approx(math.acos(0.5))
    s, co = MU.sin_cos(0.3)
    assert (s, co) == (math.sin(0.3), math.cos(0.3))
    assert MU.K_PI_OVER_2 == math.pi / 2 and MU.K_1_OVER_2PI == pytest.approx(1 / (2 * math.pi))
    assert abs(MU.K_PI - 3.14159265) < 1e-8


# ---- 11.2 EulerAngles --------------------------------------------------------------------------------
def test_euler_angles_basics():
    e = EulerAngles()
    assert list(e) == [0, 0, 0]
    e = EulerAngles(1, 2, 3)                    # argument order h, p, b
    assert (e.heading, e.pitch, e.bank) == (1, 2, 3)
    assert e.identity() == EulerAngles() and EulerAngles.from_array([1, 2, 3]).to_array().tolist() == [1, 2, 3]
    with pytest.raises(ValueError):
        EulerAngles.from_array([1, 2])


def test_euler_angles_identity_constant():
    """Listing 11.2's kEulerAnglesIdentity = (0, 0, 0): the identity orientation in every form."""
    from impl.math.euler_class import K_EULER_ANGLES_IDENTITY as K
    assert (K.heading, K.pitch, K.bank) == (0.0, 0.0, 0.0) and K == EulerAngles()
    assert RotationMatrix().setup(K).to_array().tolist() == np.eye(3).tolist()
    q = Quaternion().set_to_rotate_object_to_inertial(K)
    assert list(q) == [1, 0, 0, 0]
    assert list(Vector3(1, 2, 3) * Matrix4x3().setup_local_to_parent(Vector3(), K)) == [1, 2, 3]
    assert list(EulerAngles(*K).canonize()) == [0, 0, 0] and list(K) == [0, 0, 0]


def test_euler_angles_canonize_book_example_and_gimbal_fix():
    e = EulerAngles(0.3, 2.0, 0.1).canonize()
    assert list(e) == pytest.approx([-2.841593, 1.141593, -3.041593], abs=1e-6)
    g = EulerAngles(0.4, math.pi / 2, 0.3).canonize()
    assert list(g) == pytest.approx([0.1, math.pi / 2, 0], abs=TOL)
    ref = E.object_to_inertial_matrix(0.4, math.pi / 2, 0.3)
    assert np.allclose(E.object_to_inertial_matrix(*g), ref, atol=TOL)
    printed = (0.4 + 0.3, math.pi / 2, 0.0)      # Listing 11.3: heading += bank
    assert not np.allclose(E.object_to_inertial_matrix(*printed), ref, atol=1e-3)
    d = EulerAngles(0.4, -math.pi / 2, 0.3).canonize()
    assert list(d) == pytest.approx([0.7, -math.pi / 2, 0], abs=TOL)


def test_euler_angles_canonize_idempotent_preserving_matches_batched():
    rng = np.random.default_rng(0)
    for _ in range(200):
        raw = rng.uniform(-12, 12, 3)
        e = EulerAngles(*raw).canonize()
        assert bool(E.is_canonical(*e, gimbal_tolerance=1e-4))
        again = EulerAngles(*e).canonize()
        assert list(again) == pytest.approx(list(e), abs=1e-12)
        assert np.allclose(E.object_to_inertial_matrix(*e), E.object_to_inertial_matrix(*raw), atol=1e-12)
        assert list(e) == pytest.approx(E.canonize(raw, gimbal_tolerance=1e-4).tolist(), abs=1e-9)


def test_euler_angles_from_quaternions_and_matrices_round_trip():
    rng = np.random.default_rng(1)
    for _ in range(100):
        e = rand_euler(rng)
        q_o2i = Quaternion().set_to_rotate_object_to_inertial(e)
        q_i2o = Quaternion().set_to_rotate_inertial_to_object(e)
        r = RotationMatrix().setup(e)
        for got in (EulerAngles.from_object_to_inertial_quaternion(q_o2i),
                    EulerAngles.from_inertial_to_object_quaternion(q_i2o),
                    EulerAngles.from_rotation_matrix(r),
                    EulerAngles.from_object_to_world_matrix(Matrix4x3().setup_local_to_parent(Vector3(1, 2, 3), e)),
                    EulerAngles.from_world_to_object_matrix(Matrix4x3().setup_parent_to_local(Vector3(1, 2, 3), e))):
            assert list(got) == pytest.approx(list(e), abs=1e-12)
        assert list(EulerAngles.from_object_to_inertial_quaternion(q_o2i)) == pytest.approx(
            E.from_object_to_inertial_quaternion(q_o2i.to_array()).tolist(), abs=1e-12)


def test_from_object_to_world_matrix_gimbal_bugs_fixed():
    e = EulerAngles(0.4, math.pi / 2, 0.3)
    m = Matrix4x3().setup_local_to_parent(Vector3(), e)
    got = EulerAngles.from_object_to_world_matrix(m)
    assert list(got) == pytest.approx([0.1, math.pi / 2, 0], abs=TOL)
    # the listing's gimbal heading atan2(-m23, m11) gives -0.785 here (and the branch is dead
    # behind the 9.99999 threshold, so the listing really computes asin(sp) and the general case)
    assert math.atan2(-m.m23, m.m11) == pytest.approx(-0.785, abs=1e-3)
    w2o = EulerAngles.from_world_to_object_matrix(Matrix4x3().setup_parent_to_local(Vector3(), e))
    assert list(w2o) == pytest.approx([0.1, math.pi / 2, 0], abs=TOL)


def test_from_matrix_threshold_bug_no_nan_when_sp_exceeds_one():
    # a slightly non-orthonormal matrix with -m32 > 1: the listing's asin(sp) is NaN in C (its
    # 9.99999 threshold never catches it); here the result is finite and canonical
    m = Matrix4x3().setup_local_to_parent(Vector3(), EulerAngles(0.2, math.pi / 2, 0.0))
    m.m32 *= 1 + 1e-7
    assert -m.m32 > 1
    with np.errstate(invalid="ignore"):
        assert math.isnan(float(np.arcsin(np.float64(-m.m32))))
    got = EulerAngles.from_object_to_world_matrix(m)
    assert all(math.isfinite(a) for a in got) and got.pitch == pytest.approx(math.pi / 2)


# ---- 11.3 Quaternion -----------------------------------------------------------------------------------
def test_quaternion_basics_and_axis_rotations():
    q = Quaternion()
    assert list(q) == [1, 0, 0, 0] == list(QC.K_QUATERNION_IDENTITY)
    for i, name in enumerate(("x", "y", "z")):
        q = getattr(Quaternion(), f"set_to_rotate_about_{name}")(0.8)
        assert np.allclose(q.to_array(), Q.from_rotate_about(i, 0.8), atol=TOL)
    a = Quaternion().set_to_rotate_about_axis(Vector3(0, 0.6, 0.8), 1.1)
    assert np.allclose(a.to_array(), Q.from_axis_angle([0, 0.6, 0.8], 1.1), atol=TOL)
    with pytest.raises(ValueError, match="unit length"):
        Quaternion().set_to_rotate_about_axis(Vector3(0, 0, 1.02), 0.5)
    Quaternion().set_to_rotate_about_axis(Vector3(0, 0, 1.009), 0.5)      # within the listing's 0.01
    assert Quaternion.from_array([1, 2, 3, 4]) == Quaternion(1, 2, 3, 4)
    with pytest.raises(ValueError):
        Quaternion.from_array([1, 2, 3])


def test_quaternion_from_euler_and_product():
    rng = np.random.default_rng(2)
    e = rand_euler(rng)
    o2i = Quaternion().set_to_rotate_object_to_inertial(e)
    i2o = Quaternion().set_to_rotate_inertial_to_object(e)
    assert np.allclose(o2i.to_array(), E.object_to_inertial_quaternion(*e), atol=TOL)
    assert np.allclose(i2o.to_array(), E.inertial_to_object_quaternion(*e), atol=TOL)
    a, b = Quaternion(*Q.normalize(rng.normal(size=4))), Quaternion(*Q.normalize(rng.normal(size=4)))
    assert np.allclose((a * b).to_array(), Q.book_product(a.to_array(), b.to_array()), atol=TOL)
    c = Quaternion(*a)
    c *= b
    assert c == a * b


def test_quaternion_normalize_and_rotation_angle_axis():
    q = Quaternion(2, 0, 0, 0).normalize()
    assert q == Quaternion()
    z = Quaternion(0, 0, 0, 0).normalize()       # documented: the release fallback, identity
    assert z == Quaternion()
    n = Vector3(0.48, 0.6, 0.64)
    for theta in np.linspace(0.1, 2 * math.pi - 0.1, 9):
        q = Quaternion().set_to_rotate_about_axis(n, theta)
        assert q.get_rotation_angle() == pytest.approx(theta, abs=1e-12)
        assert vec_close(q.get_rotation_axis(), list(n), tol=1e-12)
    assert list(Quaternion().get_rotation_axis()) == [1, 0, 0]
    assert Quaternion(-1.0000001, 0, 0, 0).get_rotation_angle() == 2 * math.pi


def test_quaternion_dot_conjugate():
    a, b = Quaternion(0.233, 0.060, -0.257, 0.935), Quaternion(-0.752, 0.280, 0.374, 0.495)
    assert QC.dot_product(a, b) == pytest.approx(0.208291, abs=1e-6)
    assert QC.conjugate(a) == Quaternion(0.233, -0.060, 0.257, -0.935)


def test_class_slerp_semantics():
    q0 = Quaternion().set_to_rotate_about_y(0.2)
    q1 = Quaternion(*(-Q.from_rotate_about(1, 1.4)))          # negative dot with q0
    assert QC.slerp(q0, q1, -0.5) == q0 and QC.slerp(q0, q1, 0.0) == q0
    assert QC.slerp(q0, q1, 1.0) == q1 and QC.slerp(q0, q1, 2.0) == q1     # returned as given
    mid = QC.slerp(q0, q1, 0.5)
    assert np.allclose(mid.to_array(), Q.slerp(q0.to_array(), q1.to_array(), 0.5), atol=TOL)
    near = Quaternion().set_to_rotate_about_y(0.2 + 1e-6)
    s = QC.slerp(q0, near, 0.5)                               # the lerp branch (cos > 0.9999)
    assert all(math.isfinite(c) for c in s)
    assert np.allclose(s.to_array(), Q.from_rotate_about(1, 0.2 + 5e-7), atol=1e-12)
    with pytest.raises(ValueError, match="unit"):
        QC.slerp(Quaternion(2, 0, 0, 0), Quaternion(2, 0, 0, 0), 0.5)


def test_class_pow_listing_10_1():
    q = Quaternion(0.965, 0.149, -0.149, 0.149)               # exercise 10.7(2), raw values
    fifth = QC.pow(q, 1 / 5)
    assert list(fifth) == pytest.approx([0.998592, 0.030138, -0.030138, 0.030138], abs=1e-6)
    tiny = Quaternion().set_to_rotate_about_x(0.01)            # |w| > 0.9999: returned unchanged
    assert QC.pow(tiny, 3.0) == tiny
    r = Quaternion().set_to_rotate_about_z(1.2)
    assert np.allclose(QC.pow(r, 0.25).to_array(), Q.pow(r.to_array(), 0.25), atol=TOL)


# ---- 11.4 RotationMatrix ---------------------------------------------------------------------------------
def test_rotation_matrix_setup_and_quaternion_constructors():
    rng = np.random.default_rng(3)
    for _ in range(20):
        e = rand_euler(rng)
        r = RotationMatrix().setup(e)
        assert np.allclose(m3(r), E.inertial_to_object_matrix(*e), atol=TOL)
        a = RotationMatrix.from_inertial_to_object_quaternion(Quaternion().set_to_rotate_inertial_to_object(e))
        b = RotationMatrix.from_object_to_inertial_quaternion(Quaternion().set_to_rotate_object_to_inertial(e))
        assert np.allclose(m3(a), m3(r), atol=TOL) and np.allclose(m3(b), m3(r), atol=TOL)
    assert np.array_equal(RotationMatrix().to_array(), np.eye(3))
    assert np.array_equal(RotationMatrix.from_array(m3(r)).to_array(), m3(r))
    with pytest.raises(ValueError):
        RotationMatrix.from_array(np.eye(4))


def test_rotation_matrix_directions():
    r = RotationMatrix().setup(EulerAngles(math.pi / 2, 0, 0))
    assert vec_close(r.object_to_inertial(Vector3(0, 0, 1)), [1, 0, 0])      # heading 90: forward = +x
    rng = np.random.default_rng(4)
    r = RotationMatrix().setup(rand_euler(rng))
    v = Vector3(*rng.normal(size=3))
    assert vec_close(r.inertial_to_object(r.object_to_inertial(v)), list(v))
    assert vec_close(r.inertial_to_object(v), (v.to_array() @ m3(r)).tolist())


# ---- 11.5 Matrix4x3 ----------------------------------------------------------------------------------------
def test_identity_translation_bug_fixed():
    m = Matrix4x3()
    assert (m.tx, m.ty, m.tz) == (0, 0, 0)
    p = Vector3(1, 2, 3)
    assert p * m == p
    printed = Matrix4x3()
    printed.tz = 1.0                                   # the listing's identity()
    assert p * printed != p
    m.setup_translation(Vector3(4, 5, 6)).identity()
    assert m.to_matrix4().tolist() == np.eye(4).tolist()


def test_translation_setters():
    m = Matrix4x3().setup_rotate(1, 0.5).set_translation(Vector3(1, 2, 3))
    assert np.allclose(m3(m), T.rotate_x(0.5)) and list(M43.get_translation(m)) == [1, 2, 3]
    m.zero_translation()
    assert list(M43.get_translation(m)) == [0, 0, 0] and np.allclose(m3(m), T.rotate_x(0.5))
    t = Matrix4x3().setup_rotate(1, 0.5).setup_translation(Vector3(1, 2, 3))
    assert np.array_equal(m3(t), np.eye(3)) and Vector3(1, 1, 1) * t == Vector3(2, 3, 4)


def test_local_parent_setups_and_positions():
    rng = np.random.default_rng(5)
    for orient_kind in ("euler", "matrix"):
        e = rand_euler(rng)
        orient = e if orient_kind == "euler" else RotationMatrix().setup(e)
        pos = Vector3(*rng.normal(size=3))
        l2p = Matrix4x3().setup_local_to_parent(pos, orient)
        p2l = Matrix4x3().setup_parent_to_local(pos, orient)
        assert np.allclose(m3(l2p), E.object_to_inertial_matrix(*e), atol=TOL)
        both = l2p * p2l
        assert np.allclose(both.to_matrix4(), np.eye(4), atol=TOL)
        inv = M43.inverse(l2p)
        assert np.allclose(inv.to_matrix4(), p2l.to_matrix4(), atol=TOL)
        assert vec_close(M43.get_position_from_local_to_parent_matrix(l2p), list(pos))
        assert vec_close(M43.get_position_from_parent_to_local_matrix(p2l), list(pos))


def test_setup_rotate_forms_agree_and_validate():
    for axis, vec, name in ((1, Vector3(1, 0, 0), "x"), (2, Vector3(0, 1, 0), "y"), (3, Vector3(0, 0, 1), "z")):
        a = Matrix4x3().setup_rotate(axis, 0.7)
        b = Matrix4x3().setup_rotate(vec, 0.7)
        c = Matrix4x3.from_quaternion(getattr(Quaternion(), f"set_to_rotate_about_{name}")(0.7))
        assert np.allclose(m3(a), m3(b), atol=TOL) and np.allclose(m3(a), m3(c), atol=TOL)
    n = np.array([1.0, -1, 1]) / math.sqrt(3)
    assert np.allclose(m3(Matrix4x3().setup_rotate(Vector3(*n), -0.3)), T.rotate_axis(n, -0.3), atol=TOL)
    for bad in (0, 4):
        with pytest.raises(ValueError, match="axis must be 1"):
            Matrix4x3().setup_rotate(bad, 0.1)
    with pytest.raises(ValueError, match="unit length"):
        Matrix4x3().setup_rotate(Vector3(0, 0, 1.1), 0.1)


def test_from_quaternion_m13_bug_fixed():
    rng = np.random.default_rng(6)
    q = Quaternion(*Q.normalize(rng.normal(size=4)))
    m = Matrix4x3.from_quaternion(q)
    r = RotationMatrix.from_inertial_to_object_quaternion(q)
    assert np.allclose(m3(m), m3(r), atol=TOL)
    assert np.allclose(m3(m), Q.to_matrix(q.to_array()), atol=TOL)
    printed_m13 = 2 * q.x * q.z - 2 * q.w * q.x                 # the listing's xx*z - ww*x
    assert printed_m13 != pytest.approx(m.m13)
    a, b = Quaternion(*Q.normalize(rng.normal(size=4))), Quaternion(*Q.normalize(rng.normal(size=4)))
    assert np.allclose((Matrix4x3.from_quaternion(a * b)).to_matrix4(),
                       (Matrix4x3.from_quaternion(a) * Matrix4x3.from_quaternion(b)).to_matrix4(), atol=TOL)


def test_scale_shear_project_reflect_and_determinants():
    s = Matrix4x3().setup_scale(Vector3(2, 3, 4))
    assert M43.determinant(s) == 24
    n = Vector3(*(np.array([1.0, -1, 1]) / math.sqrt(3)))
    sa = Matrix4x3().setup_scale_along_axis(n, 5)
    assert np.allclose(m3(sa), T.scale_along(n.to_array(), 5)) and M43.determinant(sa) == pytest.approx(5)
    for axis, ref in ((1, T.shear_yz(0.5, -2)), (2, T.shear_xz(0.5, -2)), (3, T.shear_xy(0.5, -2))):
        h = Matrix4x3().setup_shear(axis, 0.5, -2)
        assert np.allclose(m3(h), ref) and M43.determinant(h) == pytest.approx(1)
    assert list(Vector3(2, 3, 5) * Matrix4x3().setup_shear(1, 0.5, -2)) == [2, 3 + 1, 5 - 4]
    pr = Matrix4x3().setup_project(n)
    assert np.allclose(m3(pr), T.project_plane(n.to_array())) and M43.determinant(pr) == pytest.approx(0, abs=1e-15)
    rf = Matrix4x3().setup_reflect(n)
    assert np.allclose(m3(rf), T.reflect(n.to_array())) and M43.determinant(rf) == pytest.approx(-1)
    assert M43.determinant(Matrix4x3().setup_rotate(2, 1.0)) == pytest.approx(1)
    for f in (lambda: Matrix4x3().setup_shear(0, 1, 1), lambda: Matrix4x3().setup_reflect(4)):
        with pytest.raises(ValueError, match="axis must be 1"):
            f()
    for f in (Matrix4x3().setup_scale_along_axis, Matrix4x3().setup_project, Matrix4x3().setup_reflect):
        with pytest.raises(ValueError, match="unit length"):
            f(Vector3(1, 1, 0), *((2.0,) if f.__name__ == "setup_scale_along_axis" else ()))


def test_setup_reflect_about_axis_plane_with_offset():
    k = 1.5
    for axis in (1, 2, 3):
        m = Matrix4x3().setup_reflect(axis, k)
        p = Vector3(0.2, -0.7, 4.0)
        out = list(p * m)
        expected = list(p)
        expected[axis - 1] = 2 * k - expected[axis - 1]
        assert out == pytest.approx(expected, abs=TOL)
        on_plane = [0.3, 0.3, 0.3]
        on_plane[axis - 1] = k
        assert list(Vector3(*on_plane) * m) == pytest.approx(on_plane, abs=TOL)
        assert M43.determinant(m) == -1


def test_products_inverse_and_operators():
    rng = np.random.default_rng(7)
    a = Matrix4x3().setup_shear(2, 0.3, 0.1) * Matrix4x3().setup_rotate(Vector3(0, 0.6, 0.8), 0.9)
    a.set_translation(Vector3(1, -2, 3))
    b = Matrix4x3().setup_scale(Vector3(1, 2, 0.5))
    b.set_translation(Vector3(-4, 0, 2))
    p = Vector3(*rng.normal(size=3))
    assert vec_close(p * (a * b), list((p * a) * b))
    ab = a * b
    assert np.allclose(ab.to_matrix4(), a.to_matrix4() @ b.to_matrix4(), atol=TOL)
    assert np.allclose(H.transform_points(p.to_array(), a.to_matrix4()), list(p * a), atol=TOL)
    assert np.allclose((a * M43.inverse(a)).to_matrix4(), np.eye(4), atol=1e-12)
    c = Matrix4x3.from_matrix4(a.to_matrix4())
    c *= b
    assert np.allclose(c.to_matrix4(), ab.to_matrix4(), atol=0)
    q = Vector3(*p)
    q *= a
    assert q == p * a
    with pytest.raises(ValueError, match="singular"):
        M43.inverse(Matrix4x3().setup_project(Vector3(0, 1, 0)))
    small = Matrix4x3().setup_scale(Vector3(0.01, 0.01, 0.01))       # det 1e-6: regular
    assert np.allclose(m3(M43.inverse(small)), 100 * np.eye(3))
    with pytest.raises(ValueError):
        Matrix4x3.from_matrix4(np.eye(3))
