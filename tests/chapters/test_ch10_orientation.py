"""Chapter 10: Euler angles, quaternions and the conversions of 10.6 (batched functions).

Tolerances: float64 identities on unit quaternions / rotations hold to 1e-12 (a few hundred
ulps after a handful of operations); the book's printed answers to 6 decimals (1e-6), or 1e-3
where the book's inputs are themselves only 3 digits (exercise 3).
"""

import math

import numpy as np
import pytest

from impl.math import EulerAngles, Quaternion, RotationMatrix
from impl.math import complex2d as C
from impl.math import euler as E
from impl.math import mathutil as MU
from impl.math import quaternion as Q
from impl.math import transform as T

D = math.radians
TOL = 1e-12


def same_rotation(a, b, tol=TOL):
    """Quaternions equal up to sign (q and -q are the same angular displacement, 10.4.4)."""
    a, b = np.asarray(a), np.asarray(b)
    return np.all(np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1)) <= tol)


def rand_unit_q(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def rand_euler(rng, n, spread=math.pi):
    return np.stack([rng.uniform(-spread, spread, n), rng.uniform(-math.pi / 2, math.pi / 2, n),
                     rng.uniform(-spread, spread, n)], -1)


# ---- 10.6.1 Euler -> matrix ------------------------------------------------------------------
def test_euler_to_matrix_is_product_of_negated_rotations():
    h, p, b = 0.4, -0.9, 2.2
    i2o = E.inertial_to_object_matrix(h, p, b)
    assert np.allclose(i2o, T.rotate_y(-h) @ T.rotate_x(-p) @ T.rotate_z(-b), atol=TOL)
    o2i = E.object_to_inertial_matrix(h, p, b)
    assert np.allclose(o2i, T.rotate_z(b) @ T.rotate_x(p) @ T.rotate_y(h), atol=TOL)
    assert np.allclose(o2i, i2o.T, atol=0)
    assert np.linalg.det(o2i) == pytest.approx(1) and np.allclose(o2i @ o2i.T, np.eye(3), atol=TOL)
    assert np.array_equal(E.object_to_inertial_matrix(np.array([h, p, b])), o2i)


def test_heading_pitch_bank_signs_10_3_1():
    rows = lambda *e: E.object_to_inertial_matrix(*[D(a) for a in e])
    assert np.allclose(rows(90, 0, 0)[2], [1, 0, 0], atol=TOL)      # heading 90: object +z = +x
    assert np.allclose(rows(0, 90, 0)[2], [0, -1, 0], atol=TOL)     # pitch 90: nose down
    m = rows(0, 0, 90)
    assert np.allclose(m[0], [0, 1, 0], atol=TOL) and np.allclose(m[1], [-1, 0, 0], atol=TOL)


def test_aliasing_and_gimbal_identities():
    m = E.object_to_inertial_matrix
    assert np.allclose(m(0, D(135), 0), m(D(180), D(45), D(180)), atol=TOL)
    for h, b in ((0.4, 0.3), (-2.0, 1.7)):
        assert np.allclose(m(h, D(90), b), m(h - b, D(90), 0), atol=TOL)
        assert np.allclose(m(h, D(-90), b), m(h + b, D(-90), 0), atol=TOL)


def test_gimbal_example_sign_erratum():
    # 10.3.4: "heading 45 then pitch 90 = pitch 90 then bank 45" -- it is bank -45
    m = E.object_to_inertial_matrix
    assert np.allclose(m(D(45), D(90), 0), m(0, D(90), D(-45)), atol=TOL)
    assert not np.allclose(m(D(45), D(90), 0), m(0, D(90), D(45)), atol=1e-3)


def test_memory_example_10_2_from_the_classes():
    """10.2: 15 parts at 15 Hz: 8100 bytes/s as matrices, 2700 as Euler angles, 162 KB more over
    30 s; 10.5: Euler angles use 25 % less than quaternions. Counted from the classes' fields."""
    from impl.math import storage
    assert [storage.stored_floats(c) for c in (RotationMatrix, EulerAngles, Quaternion)] == [9, 3, 4]
    mats, eulers = storage.storage_rate(RotationMatrix, 15, 15), storage.storage_rate(EulerAngles, 15, 15)
    assert (mats, eulers) == (8100, 2700)
    assert (mats - eulers) * 30 == 162000
    assert 1 - storage.orientation_bytes(EulerAngles) / storage.orientation_bytes(Quaternion) == 0.25
    with pytest.raises(TypeError, match="__slots__"):
        storage.stored_floats(dict)


# ---- 10.6.2 matrix -> Euler, canonical form ----------------------------------------------------
def test_matrix_to_euler_round_trip_canonical():
    rng = np.random.default_rng(0)
    e = np.stack([rng.uniform(-20, 20, 500), rng.uniform(-20, 20, 500), rng.uniform(-20, 20, 500)], -1)
    m = E.object_to_inertial_matrix(e)
    c = E.from_object_to_inertial_matrix(m)
    assert np.all(E.is_canonical(c))
    assert np.allclose(E.object_to_inertial_matrix(c), m, atol=1e-13)
    c2 = E.from_inertial_to_object_matrix(np.swapaxes(m, -1, -2))
    assert np.allclose(c, c2, atol=1e-13)
    assert np.allclose(E.canonize(e), c, atol=1e-10)


def test_canonical_uniqueness():
    a = E.from_object_to_inertial_matrix(E.object_to_inertial_matrix(0, D(135), 0))
    b = E.from_object_to_inertial_matrix(E.object_to_inertial_matrix(D(180), D(45), D(180)))
    assert np.allclose(a, b, atol=TOL) and np.allclose(a, [D(180), D(45), D(180)], atol=TOL)
    assert np.allclose(E.canonize(0, D(135), 0), a, atol=TOL)
    # heading exactly 180 deg comes back as +pi (the range is (-pi, pi]), never -pi
    assert E.from_object_to_inertial_matrix(E.object_to_inertial_matrix(math.pi, 0, 0))[0] == math.pi


def test_gimbal_lock_output_and_listing_10_3_fabs_erratum():
    for sign in (1, -1):
        m = E.inertial_to_object_matrix(0.4, sign * math.pi / 2, 0.3)
        h, p, b = E.from_inertial_to_object_matrix(m)
        assert b == 0 and p == sign * math.pi / 2
        assert h == pytest.approx(0.4 - sign * 0.3, abs=TOL)
        assert np.allclose(E.inertial_to_object_matrix(h, p, b), m, atol=TOL)
    # Listing 10.3 tests `sp > 0.9999` without fabs: looking straight up (sp = -1) would take the
    # general branch, atan2(0, 0) -> heading 0 and bank 0.7 instead of the canonical (0.7, -90, 0)
    m = E.inertial_to_object_matrix(0.4, -math.pi / 2, 0.3)
    printed_h = math.atan2(m[0, 2], m[2, 2])
    assert printed_h != pytest.approx(0.7)
    assert E.from_inertial_to_object_matrix(m)[0] == pytest.approx(0.7, abs=TOL)


def test_exercise_5_object_to_inertial_matrix_to_euler():
    e = np.array([-1.1, 0.6, 2.9])
    m = E.object_to_inertial_matrix(e)
    sp = -m[2, 1]
    assert E.from_object_to_inertial_matrix(m) == pytest.approx(
        [math.atan2(m[2, 0], m[2, 2]), math.asin(sp), math.atan2(m[0, 1], m[1, 1])], abs=TOL)
    g = E.object_to_inertial_matrix(0.4, math.pi / 2, 0.3)
    assert E.from_object_to_inertial_matrix(g) == pytest.approx([math.atan2(-g[0, 2], g[0, 0]), math.pi / 2, 0], abs=TOL)


# ---- canonize ---------------------------------------------------------------------------------
def test_canonize_book_example_idempotent_and_preserving():
    assert E.canonize(0.3, 2.0, 0.1) == pytest.approx([-2.841593, 1.141593, -3.041593], abs=1e-6)
    rng = np.random.default_rng(1)
    e = rng.uniform(-12, 12, size=(300, 3))
    c = E.canonize(e)
    assert np.all(E.is_canonical(c))
    assert np.allclose(E.canonize(c), c, atol=1e-12)
    assert np.allclose(E.object_to_inertial_matrix(c), E.object_to_inertial_matrix(e), atol=1e-12)


def test_canonize_gimbal_sign_fix():
    e = (0.4, math.pi / 2, 0.3)
    c = E.canonize(*e)
    assert c[2] == 0 and c[0] == pytest.approx(0.1)
    assert np.allclose(E.object_to_inertial_matrix(c), E.object_to_inertial_matrix(*e), atol=TOL)
    book = (0.4 + 0.3, math.pi / 2, 0.0)           # the listing's `heading += bank` at +90 deg
    assert not np.allclose(E.object_to_inertial_matrix(*book), E.object_to_inertial_matrix(*e), atol=1e-3)
    down = E.canonize(0.4, -math.pi / 2, 0.3)
    assert down[0] == pytest.approx(0.7) and down[2] == 0


def test_canonize_with_book_tolerance_bounds_the_change():
    e = (0.4, math.pi / 2 - 5e-5, 0.3)
    c = E.canonize(*e, gimbal_tolerance=1e-4)
    assert c[2] == 0
    # moving the bank into the heading off exact lock changes the orientation by <= 2 * 5e-5
    err = np.abs(E.object_to_inertial_matrix(c) - E.object_to_inertial_matrix(*e)).max()
    assert 0 < err <= 1e-4
    assert E.canonize(*e)[2] == pytest.approx(0.3)   # the default keeps it exact


def test_euler_interpolation_shortest_arc():
    """10.3.4: the delta is wrapped into [-180, 180) by Listing 11.1's wrapPi, so -170 -> 170
    goes the 20 degrees through 180, not the 340 through 0; the inputs are canonized first."""
    assert MU.wrap_pi(D(170) - D(-170)) == pytest.approx(D(-20), abs=1e-15)
    wrapped = MU.wrap_pi(np.radians([-540, -180, 179.9, 180, 720.5]))
    assert np.all((wrapped >= -math.pi) & (wrapped < math.pi))
    np.testing.assert_allclose(wrapped, np.radians([-180, -180, 179.9, -180, 0.5]), atol=1e-12)
    quarter = E.interpolate([D(-170), 0, 0], [D(170), 0, 0], 0.25)
    assert quarter[0] == pytest.approx(D(-175), abs=1e-12)       # moving down through -180
    mid = E.interpolate([D(-170), 0, 0], [D(170), 0, 0], 0.5)
    assert abs(abs(mid[0]) - math.pi) < 1e-12        # through 180, not through 0
    q = E.interpolate([D(720), 0, 0], [D(45), 0, 0], 0.5)
    assert q[0] == pytest.approx(D(22.5))            # the inputs are canonized first
    np.testing.assert_allclose(E.interpolate([0.1, 0.2, 0.3], [-0.4, 0.5, 1.0], 1.0), [-0.4, 0.5, 1.0], atol=1e-15)


def test_canonical_heading_and_bank_pi_agree_across_the_api():
    """Deliberate departure (documented in euler.canonize): returned heading and bank lie in
    (-pi, pi], atan2's range, in canonize, the matrix and quaternion conversions and the class;
    Listing 11.3's canonize would give -pi through wrapPi, whose book range [-pi, pi) is kept
    for mathutil.wrap_pi (used for deltas)."""
    e = [math.pi, 0.0, -math.pi]
    expected = [math.pi, 0.0, math.pi]
    np.testing.assert_array_equal(E.canonize(e), expected)
    np.testing.assert_allclose(E.from_object_to_inertial_matrix(E.object_to_inertial_matrix(e)), expected, atol=1e-15)
    np.testing.assert_allclose(E.from_object_to_inertial_quaternion(E.object_to_inertial_quaternion(e)),
                               expected, atol=1e-15)
    c = EulerAngles(*e).canonize()
    assert (c.heading, c.pitch, c.bank) == tuple(expected)
    assert MU.wrap_pi(math.pi) == -math.pi and MU.wrap_canonical(-math.pi) == math.pi


def test_complex_numbers_as_2d_rotations_10_4_2():
    """Eq. 10.1-10.3 against Python's complex; rotation by cos t + i sin t equals eq. 8.1's
    matrix. Tolerance 1e-12 (a few float64 ulps of values of order 10)."""
    rng = np.random.default_rng(7)
    p, q = rng.normal(0, 3, (200, 2)), rng.normal(0, 3, (200, 2))
    pc, qc = p[:, 0] + 1j * p[:, 1], q[:, 0] + 1j * q[:, 1]
    prod = C.product(p, q)
    np.testing.assert_allclose(prod[:, 0] + 1j * prod[:, 1], pc * qc, atol=1e-12)
    conj = C.conjugate(p)
    np.testing.assert_array_equal(conj[:, 0] + 1j * conj[:, 1], np.conj(pc))
    np.testing.assert_allclose(C.magnitude(p), np.abs(pc), rtol=1e-14)
    t = rng.uniform(-7, 7, 200)
    rot = C.rotate(p, t)
    np.testing.assert_allclose(rot[:, 0] + 1j * rot[:, 1], pc * np.exp(1j * t), atol=1e-12)
    np.testing.assert_allclose(rot, np.einsum("ni,nij->nj", p, T.rotation_2d(t)), atol=1e-12)
    np.testing.assert_allclose(C.rotate([1.0, 0.0], math.pi / 2), [0.0, 1.0], atol=1e-15)   # counter-clockwise
    np.testing.assert_allclose(C.magnitude(rot), C.magnitude(p), rtol=1e-13)              # lengths kept
    assert complex(*C.product([1.0, 2.0], [3.0, -1.0])) == (1 + 2j) * (3 - 1j)           # 5 + 5i
    with pytest.raises(ValueError, match="shape"):
        C.product([1.0, 2.0, 3.0], [1.0, 0.0])


# ---- 10.4 quaternion algebra --------------------------------------------------------------------
def test_hamilton_rules():
    one, i, j, k = np.eye(4)
    hp = Q.hamilton_product
    for u in (i, j, k):
        assert np.array_equal(hp(u, u), -one)
    assert np.array_equal(hp(i, j), k) and np.array_equal(hp(j, i), -k)
    assert np.array_equal(hp(j, k), i) and np.array_equal(hp(k, j), -i)
    assert np.array_equal(hp(k, i), j) and np.array_equal(hp(i, k), -j)


def test_book_product_is_reversed_hamilton_and_concatenates_left_to_right():
    rng = np.random.default_rng(2)
    a, b, c = rand_unit_q(rng, 3)
    assert np.allclose(Q.book_product(a, b), Q.hamilton_product(b, a), atol=0)
    assert np.allclose(Q.book_product(Q.book_product(a, b), c), Q.book_product(a, Q.book_product(b, c)), atol=TOL)
    assert np.allclose(Q.to_matrix(Q.book_product(a, b)), Q.to_matrix(a) @ Q.to_matrix(b), atol=TOL)
    v = rng.normal(size=3)
    assert np.allclose(Q.rotate(Q.book_product(a, b), v), Q.rotate(b, Q.rotate(a, v)), atol=TOL)
    # component form of Eq 10.13 (cross term v2 x v1), not the swapped displayed Eq 10.9/10.13
    w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
    ab = Q.book_product(a, b)
    assert np.allclose(ab[1:], w1 * v2 + w2 * v1 + np.cross(v2, v1), atol=TOL)
    assert not np.allclose(ab[1:], w1 * v2 + w2 * v1 + np.cross(v1, v2), atol=1e-3)


def test_quaternion_identities():
    rng = np.random.default_rng(3)
    a, b = rand_unit_q(rng, 2)
    ident = Q.identity()
    assert Q.magnitude(Q.book_product(a, b)) == pytest.approx(1)
    p, q = rng.normal(size=(2, 4))
    assert Q.magnitude(Q.book_product(p, q)) == pytest.approx(Q.magnitude(p) * Q.magnitude(q))
    assert np.allclose(Q.book_product(a, Q.conjugate(a)), ident, atol=TOL)
    assert np.allclose(Q.conjugate(Q.book_product(a, b)), Q.book_product(Q.conjugate(b), Q.conjugate(a)), atol=TOL)
    assert np.allclose(Q.inverse(Q.book_product(p, q)), Q.book_product(Q.inverse(q), Q.inverse(p)), atol=TOL)
    assert np.allclose(Q.book_product(a, -ident), -a) and np.allclose(Q.book_product(a, ident), a)
    assert np.array_equal(Q.negate(a), -a) and same_rotation(Q.to_matrix(-a), Q.to_matrix(a))
    assert Q.dot(a, b) == pytest.approx(-Q.dot(a, -b))
    assert np.array_equal(Q.scale(a, 2.0), 2 * a)
    assert Q.identity((2, 3)).shape == (2, 3, 4) and Q.identity(5).shape == (5, 4)


def test_inverse_divides_by_squared_magnitude_erratum():
    q = np.array([2.0, 1.0, -1.0, 0.5])
    assert np.allclose(Q.book_product(q, Q.inverse(q)), Q.identity(), atol=TOL)
    printed = Q.conjugate(q) / Q.magnitude(q)       # Eq 10.8 as printed
    assert not np.allclose(Q.book_product(q, printed), Q.identity(), atol=1e-3)
    with pytest.raises(ValueError, match="zero quaternion"):
        Q.inverse([0.0, 0, 0, 0])
    with pytest.raises(ValueError, match="zero quaternion"):
        Q.normalize(np.zeros((2, 4)))


def test_rotation_agreement_matrix_book_rotation_axis_angle():
    rng = np.random.default_rng(4)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    theta = 1.3
    q = Q.from_axis_angle(n, theta)
    v = rng.normal(size=3)
    p = np.concatenate([[0.0], v])
    book = Q.book_product(Q.book_product(Q.inverse(q), p), q)          # q^-1 p q (book order)
    assert np.allclose(book[1:], v @ Q.to_matrix(q), atol=TOL) and abs(book[0]) < TOL
    assert np.allclose(Q.to_matrix(q), T.rotate_axis(n, theta), atol=TOL)
    assert np.allclose(Q.rotate(q, v), v @ Q.to_matrix(q), atol=TOL)
    axis, angle = Q.to_axis_angle(q)
    assert np.allclose(axis, n) and angle == pytest.approx(theta)
    assert Q.rotation_axis(Q.identity()).tolist() == [1, 0, 0]
    with pytest.raises(ValueError, match="unit length"):
        Q.from_axis_angle([1.0, 1.0, 0.0], 0.3)


def test_from_rotate_about_matches_axis_matrices():
    for i, f in enumerate((T.rotate_x, T.rotate_y, T.rotate_z)):
        assert np.allclose(Q.to_matrix(Q.from_rotate_about(i, 0.8)), f(0.8), atol=TOL)
    with pytest.raises(ValueError, match="axis_index"):
        Q.from_rotate_about(5, 0.1)


def test_difference():
    rng = np.random.default_rng(5)
    a, b = rand_unit_q(rng, 2)
    d = Q.difference(a, b)
    assert np.allclose(Q.book_product(a, d), b, atol=TOL)


def test_log_exp_pow():
    rng = np.random.default_rng(6)
    q = rand_unit_q(rng, 50)
    q[:, 0] = np.abs(q[:, 0])
    lq = Q.log(q)
    assert np.allclose(lq[:, 0], 0, atol=TOL)
    assert np.allclose(Q.exp(lq), q, atol=TOL)
    assert np.array_equal(Q.log(Q.identity()), np.zeros(4))
    assert np.allclose(Q.pow(q, 0), Q.identity(), atol=TOL)
    assert np.allclose(Q.pow(q, 1), q, atol=TOL)
    half = Q.pow(q, 0.5)
    assert np.allclose(Q.book_product(half, half), q, atol=TOL)
    t = 0.3
    assert np.allclose(Q.rotation_angle(Q.pow(q, t)), t * Q.rotation_angle(q), atol=TOL)
    assert np.array_equal(Q.pow(Q.identity(), 0.37), Q.identity())
    third = Q.pow(q[0], 1 / 3)
    assert np.allclose(Q.book_product(Q.book_product(third, third), third), q[0], atol=TOL)
    assert np.allclose(Q.book_product(Q.pow(q[0], -1 / 3), third), Q.identity(), atol=TOL)


def test_power_example_erratum_q8():
    # 10.4.12: 30 deg to the 8th is 240 deg one way = 120 deg the other way (printed: q^4, 80 deg)
    q = Q.from_axis_angle([0.0, 1.0, 0.0], D(30))
    r = Q.identity()
    for _ in range(8):
        r = Q.book_product(r, q)
    assert np.allclose(Q.pow(q, 8), r, atol=TOL)
    assert Q.rotation_angle(r) == pytest.approx(D(240))
    assert Q.angle_between(r, Q.identity()) == pytest.approx(D(120))


def test_angle_between_small_and_opposite():
    q = Q.from_axis_angle([0.0, 0.6, 0.8], 0.4)
    step = Q.from_axis_angle([1.0, 0.0, 0.0], 1e-9)
    assert Q.angle_between(q, Q.book_product(q, step)) == pytest.approx(1e-9, rel=1e-6)
    assert Q.angle_between(q, -Q.book_product(q, step)) == pytest.approx(1e-9, rel=1e-6)
    assert 2 * math.acos(min(abs(Q.dot(q, Q.book_product(q, step))), 1.0)) == 0    # acos loses it


# ---- 10.6.3-10.6.6 conversions ------------------------------------------------------------------
def test_euler_to_quaternion_matches_axis_products():
    h, p, b = 0.7, -0.4, 1.9
    hq = np.array([math.cos(h / 2), 0, -math.sin(h / 2), 0])
    pq = np.array([math.cos(p / 2), -math.sin(p / 2), 0, 0])
    bq = np.array([math.cos(b / 2), 0, 0, -math.sin(b / 2)])
    i2o = E.inertial_to_object_quaternion(h, p, b)
    assert np.allclose(i2o, Q.book_product(Q.book_product(hq, pq), bq), atol=TOL)
    assert np.allclose(E.object_to_inertial_quaternion(h, p, b), Q.conjugate(i2o), atol=TOL)
    assert np.allclose(Q.to_matrix(i2o), E.inertial_to_object_matrix(h, p, b), atol=TOL)
    # Eq 10.24 intermediate h p: its y component is -sin(h/2) cos(p/2) (printed with +)
    hp = Q.book_product(hq, pq)
    assert hp[2] == pytest.approx(-math.sin(h / 2) * math.cos(p / 2))


def test_matrix_to_quaternion_every_branch_and_180_degrees():
    for n in (np.eye(3)[0], np.eye(3)[1], np.eye(3)[2], np.array([1.0, 1, 1]) / math.sqrt(3)):
        for theta in (0.3, math.pi, 2.5):
            q = Q.from_axis_angle(n, theta)
            assert same_rotation(Q.from_matrix(Q.to_matrix(q)), q)
    assert Q.from_matrix(np.eye(3)).tolist() == [1, 0, 0, 0]
    assert Q.from_matrix(np.diag([1.0, -1, -1])).tolist() == [0, 1, 0, 0]
    # make each of w, x, y, z the largest in turn: the chosen component comes back positive
    for k in range(4):
        q = np.full(4, 0.2)
        q[k] = 0.9
        q /= np.linalg.norm(q)
        got = Q.from_matrix(Q.to_matrix(q))
        assert np.argmax(np.abs(got)) == k and got[k] > 0 and same_rotation(got, q)


def test_quaternion_matrix_round_trip_batched():
    rng = np.random.default_rng(7)
    q = rand_unit_q(rng, 2000).reshape(40, 50, 4)
    assert same_rotation(Q.from_matrix(Q.to_matrix(q)), q)


def test_quaternion_to_euler_round_trip_and_gimbal():
    rng = np.random.default_rng(8)
    e = rand_euler(rng, 500)
    q = E.object_to_inertial_quaternion(e)
    assert np.allclose(E.from_object_to_inertial_quaternion(q), e, atol=1e-12)
    assert np.allclose(E.from_inertial_to_object_quaternion(Q.conjugate(q)), e, atol=1e-12)
    assert same_rotation(E.object_to_inertial_quaternion(E.from_object_to_inertial_quaternion(q)), q)
    up = E.from_inertial_to_object_quaternion(E.inertial_to_object_quaternion(0.4, math.pi / 2, 0.3))
    down = E.from_inertial_to_object_quaternion(E.inertial_to_object_quaternion(0.4, -math.pi / 2, 0.3))
    assert np.allclose(up, [0.1, math.pi / 2, 0], atol=TOL) and np.allclose(down, [0.7, -math.pi / 2, 0], atol=TOL)


def test_listing_10_5_pitch_shortcut_is_inaccurate_near_lock():
    # the listing returns pitch = (pi/2) sp when |sp| > 0.9999; at pitch 89.5 deg that is off by 0.013
    e = (0.2, D(89.5), 0.1)
    q = E.inertial_to_object_quaternion(*e)
    w, x, y, z = q
    sp = -2 * (y * z + w * x)
    assert abs(sp) > 0.9999 and abs(math.pi / 2 * sp - e[1]) > 1e-3
    assert np.allclose(E.from_inertial_to_object_quaternion(q), e, atol=1e-12)


def test_bank_summary_formula_erratum_10_6_6():
    m = E.inertial_to_object_matrix(0.5, 0.2, -1.0)
    assert E.from_inertial_to_object_matrix(m)[2] == pytest.approx(math.atan2(m[1, 0], m[1, 1]))
    assert math.atan2(m[0, 2], m[2, 2]) != pytest.approx(-1.0)      # the printed b = atan2(m13, m33)


# ---- slerp and squad -----------------------------------------------------------------------------
def test_slerp_endpoints_unit_and_constant_speed():
    rng = np.random.default_rng(9)
    q0, q1 = rand_unit_q(rng, 2)
    q1 = q1 if Q.dot(q0, q1) >= 0 else -q1
    assert np.allclose(Q.slerp(q0, q1, 0.0), q0, atol=TOL) and np.allclose(Q.slerp(q0, q1, 1.0), q1, atol=TOL)
    t = np.array([0.25, 0.5, 0.75])
    s = Q.slerp(q0, q1, t)
    assert np.allclose(Q.magnitude(s), 1, atol=TOL)
    omega = math.acos(Q.dot(q0, q1))
    assert np.allclose(np.arccos(np.clip(Q.dot(q0, s), -1, 1)), t * omega, atol=1e-9)
    theory = Q.book_product(q0, Q.pow(Q.book_product(Q.inverse(q0), q1), t))
    assert np.allclose(s, theory, atol=1e-12)


def test_slerp_shortest_path_and_near_parallel():
    rng = np.random.default_rng(10)
    q0, q1 = rand_unit_q(rng, 2)
    q1 = -q1 if Q.dot(q0, q1) > 0 else q1
    assert np.allclose(Q.slerp(q0, q1, 0.3), Q.slerp(q0, -q1, 0.3), atol=TOL)
    assert not same_rotation(Q.slerp(q0, q1, 0.3, shortest=False), Q.slerp(q0, q1, 0.3), tol=1e-3)
    near = Q.normalize(q0 + 1e-9)
    s = Q.slerp(q0, near, np.linspace(0, 1, 11))
    assert np.all(np.isfinite(s)) and np.allclose(Q.magnitude(s), 1, atol=TOL)
    assert np.allclose(Q.slerp(q0, q0, 0.5), q0, atol=TOL)


def test_slerp_broadcasts_and_keeps_float32():
    q0 = np.tile(Q.identity(dtype=np.float32), (5, 1))
    q1 = Q.from_axis_angle(np.array([0, 1, 0], np.float32), np.float32(1.0))
    s = Q.slerp(q0, q1, np.linspace(0, 1, 5, dtype=np.float32))
    assert s.dtype == np.float32 and s.shape == (5, 4)
    assert Q.slerp(q0[:, None], q1, np.zeros((1, 3), np.float32)).shape == (5, 3, 4)


def test_squad_control_points_corrected_helper():
    r = Q.from_axis_angle([0.0, 0.6, 0.8], 0.4)
    keys = np.array([Q.pow(r, k) for k in range(5)])           # evenly spaced on one great arc
    s = Q.squad_control_points(keys)
    assert np.allclose(s, keys, atol=TOL)                       # s_i = q_i
    # the printed second term log(q_i q_{i-1}^-1) does not give s_i = q_i
    i = 2
    inv = Q.conjugate(keys[i])
    printed = Q.book_product(Q.exp(-(Q.log(Q.book_product(keys[i + 1], inv))
                                     + Q.log(Q.book_product(keys[i], Q.conjugate(keys[i - 1])))) / 4), keys[i])
    assert not np.allclose(printed, keys[i], atol=1e-3)
    h = np.linspace(0, 1, 7)
    curve = Q.squad(keys[1], keys[2], s[1], s[2], h)
    assert np.allclose(curve, Q.slerp(keys[1], keys[2], h), atol=1e-12)


def test_squad_interpolates_keys():
    rng = np.random.default_rng(11)
    keys = rand_unit_q(rng, 5)
    s = Q.squad_control_points(keys)
    k = Q.align_hemispheres(keys)
    for i in range(4):
        assert np.allclose(Q.squad(k[i], k[i + 1], s[i], s[i + 1], 0.0), k[i], atol=TOL)
        assert np.allclose(Q.squad(k[i], k[i + 1], s[i], s[i + 1], 1.0), k[i + 1], atol=TOL)
    mid = Q.squad(k[1], k[2], s[1], s[2], 0.5)
    assert Q.magnitude(mid) == pytest.approx(1, abs=TOL)
    with pytest.raises(ValueError, match="at least 2"):
        Q.squad_control_points(keys[:1])


# ---- 10.7 exercises -------------------------------------------------------------------------------
def test_exercise_1():
    q = Q.from_rotate_about(0, D(30))
    assert np.allclose(q, [0.965926, 0.258819, 0, 0], atol=1e-6)
    assert Q.magnitude(q) == pytest.approx(1)
    c = Q.conjugate(q)
    assert np.allclose(c, [0.965926, -0.258819, 0, 0], atol=1e-6)
    assert np.allclose(c, Q.from_rotate_about(0, D(-30)), atol=TOL)


def test_exercise_2_axis_angle_and_fifth():
    q = np.array([0.965, 0.149, -0.149, 0.149])
    assert np.allclose(Q.rotation_axis(q), [0.577350, -0.577350, 0.577350], atol=1e-6)
    assert math.degrees(2 * math.acos(0.965)) == pytest.approx(30.41, abs=0.01)
    assert math.degrees(Q.rotation_angle(q)) == pytest.approx(29.95, abs=0.01)
    fifth = Q.pow(Q.normalize(q), 0.2)
    assert np.allclose(fifth, [0.998635, 0.030161, -0.030161, 0.030161], atol=1e-6)


def test_exercise_3_dot_difference_product():
    a = np.array([0.233, 0.060, -0.257, 0.935])
    b = np.array([-0.752, 0.280, 0.374, 0.495])
    assert Q.dot(a, b) == pytest.approx(0.208291, abs=1e-6)
    d = Q.book_product(Q.conjugate(a), b)                    # a^-1 = a* (|a| ~ 0.99908)
    assert np.allclose(d, [0.208291, -0.366545, 0.125978, 0.912855], atol=1e-6)
    assert np.allclose(Q.difference(a, b), d, atol=3e-3)     # exact inverse of the 3-digit a
    assert np.allclose(Q.book_product(a, b), [-0.558723, 0.497025, 0.048306, -0.682185], atol=1e-6)
    assert np.allclose(Q.hamilton_product(a, b), [-0.558723, -0.456785, 0.512506, -0.493385], atol=1e-6)


def test_exercise_4_matrix_of_exercise_2():
    q = np.array([0.965, 0.149, -0.149, 0.149])
    raw = [[0.911196, 0.243168, 0.331972], [-0.331972, 0.911196, 0.243168], [-0.243168, -0.331972, 0.911196]]
    assert np.allclose(Q.to_matrix(q), raw, atol=1e-6)
    norm = [[0.911003, 0.243697, 0.332695], [-0.332695, 0.911003, 0.243697], [-0.243697, -0.332695, 0.911003]]
    assert np.allclose(Q.to_matrix(Q.normalize(q)), norm, atol=1e-6)


def test_float32_conversions_stay_float32():
    e = np.array([[0.3, 0.2, 0.1]], dtype=np.float32)
    m = E.object_to_inertial_matrix(e)
    q = E.object_to_inertial_quaternion(e)
    assert m.dtype == q.dtype == np.float32
    assert E.from_object_to_inertial_matrix(m).dtype == np.float32
    assert E.from_object_to_inertial_quaternion(q).dtype == np.float32
    assert Q.to_matrix(q).dtype == Q.from_matrix(m).dtype == np.float32
    assert Q.book_product(q, q).dtype == Q.rotate(q, np.ones(3, np.float32)).dtype == np.float32
    assert E.canonize(e).dtype == np.float32
    assert np.allclose(E.from_object_to_inertial_matrix(m), e, atol=1e-6)
    assert np.all(E.is_canonical(E.from_object_to_inertial_matrix(E.object_to_inertial_matrix(
        np.array([0.3, np.float32(np.pi / 2), 0.2], np.float32)))))


def test_bad_shapes_raise_clear_errors():
    with pytest.raises(ValueError, match=r"\(\.\.\., 4\)"):
        Q.to_matrix(np.ones(3))
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 3\)"):
        Q.from_matrix(np.ones((4, 4)))
    with pytest.raises(ValueError, match="heading, pitch and bank"):
        E.object_to_inertial_matrix(0.1, 0.2)
