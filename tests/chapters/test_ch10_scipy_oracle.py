"""Chapter 10 conversions against an independent oracle, scipy.spatial.transform.Rotation, and
property tests (hypothesis) for round trips, gimbal lock, slerp and extreme magnitudes.

Convention map (verified below, exact to rounding):
* book quaternion [w, x, y, z] = scipy ``from_quat(q, scalar_first=True)``; the book's row-vector
  matrix ``to_matrix(q)`` is the TRANSPOSE of scipy's column-vector ``as_matrix()``, so
  ``v @ to_matrix(q) == Rotation.apply(v)``: the same rotation of v.
* heading-pitch-bank = scipy intrinsic ``"YXZ"`` with angles [h, p, b]: scipy's ``as_matrix()``
  equals the book's ``inertial_to_object_matrix`` numerically, i.e. ``object_to_inertial_matrix``
  is its transpose (no inverse of angles; the transpose is only the row/column change), and
  ``object_to_inertial_quaternion`` equals scipy's quaternion up to sign.
* book ``book_product(a, b)`` ("a, then b") = scipy ``Rb * Ra``.
Tolerances: 1e-12 absolute on unit quantities (float64 rounding after a few operations).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial.transform import Rotation as R
from scipy.spatial.transform import Slerp

from impl.math import euler as E
from impl.math import quaternion as Q

TOL = 1e-12
PROPS = settings(max_examples=80, deadline=None)
angle = st.floats(-20, 20, allow_nan=False)
unit_angle = st.floats(-math.pi, math.pi, allow_nan=False)
quat = st.tuples(*[st.floats(-1, 1, allow_nan=False)] * 4).map(np.array).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(lambda q: q / np.linalg.norm(q))


def same_rotation(a, b, tol=TOL):
    return np.all(np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1)) <= tol)


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(42)
    q = rng.normal(size=(1000, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    e = np.stack([rng.uniform(-math.pi, math.pi, 1000), rng.uniform(-1.5, 1.5, 1000),
                  rng.uniform(-math.pi, math.pi, 1000)], -1)
    return q, e, rng.normal(size=(1000, 3))


def test_quaternion_to_matrix_is_scipy_transposed(data):
    q, _, v = data
    r = R.from_quat(q, scalar_first=True)
    assert np.allclose(Q.to_matrix(q), np.swapaxes(r.as_matrix(), -1, -2), atol=TOL)
    assert np.allclose(Q.rotate(q, v), r.apply(v), atol=TOL)
    assert np.allclose(np.einsum("ni,nij->nj", v, Q.to_matrix(q)), r.apply(v), atol=TOL)


def test_matrix_to_quaternion_matches_scipy(data):
    q, _, _ = data
    m = Q.to_matrix(q)
    ours = Q.from_matrix(m)
    theirs = R.from_matrix(np.swapaxes(m, -1, -2)).as_quat(scalar_first=True)
    assert same_rotation(ours, theirs) and same_rotation(ours, q)


def test_heading_pitch_bank_is_scipy_intrinsic_yxz(data):
    _, e, v = data
    r = R.from_euler("YXZ", e)
    assert np.allclose(E.inertial_to_object_matrix(e), r.as_matrix(), atol=TOL)
    assert np.allclose(E.object_to_inertial_matrix(e), np.swapaxes(r.as_matrix(), -1, -2), atol=TOL)
    assert np.allclose(np.einsum("ni,nij->nj", v, E.object_to_inertial_matrix(e)), r.apply(v), atol=TOL)
    assert same_rotation(E.object_to_inertial_quaternion(e), r.as_quat(scalar_first=True))
    # and not the extrinsic "yxz" (that is the reversed order)
    assert not np.allclose(E.inertial_to_object_matrix(e), R.from_euler("yxz", e).as_matrix(), atol=1e-3)


def test_matrix_and_quaternion_to_euler_match_scipy(data):
    _, e, _ = data
    r = R.from_euler("YXZ", e)
    expected = r.as_euler("YXZ")
    assert np.allclose(E.from_object_to_inertial_matrix(np.swapaxes(r.as_matrix(), -1, -2)), expected, atol=1e-10)
    assert np.allclose(E.from_object_to_inertial_quaternion(r.as_quat(scalar_first=True)), expected, atol=1e-10)


def test_products_match_scipy_composition(data):
    q, _, _ = data
    a, b = q[:500], q[500:]
    ra, rb = R.from_quat(a, scalar_first=True), R.from_quat(b, scalar_first=True)
    assert same_rotation(Q.book_product(a, b), (rb * ra).as_quat(scalar_first=True))
    assert same_rotation(Q.hamilton_product(a, b), (ra * rb).as_quat(scalar_first=True))
    assert same_rotation(Q.inverse(a), ra.inv().as_quat(scalar_first=True))


def test_log_pow_match_scipy_rotvec_and_power(data):
    q, _, _ = data
    q = np.where(q[:, :1] < 0, -q, q)                  # w >= 0: the shortest-arc representative
    r = R.from_quat(q, scalar_first=True)
    assert np.allclose(2 * Q.log(q)[:, 1:], r.as_rotvec(), atol=TOL)
    assert same_rotation(Q.pow(q, 0.37), (r ** 0.37).as_quat(scalar_first=True))


def test_slerp_matches_scipy(data):
    q, _, _ = data
    t = np.linspace(0, 1, 9)
    for k in range(20):
        a, b = q[2 * k], q[2 * k + 1]
        s = Slerp([0, 1], R.from_quat(np.stack([a, b]), scalar_first=True))(t).as_quat(scalar_first=True)
        assert same_rotation(Q.slerp(a, b, t), s, tol=1e-11)


# ---- hypothesis: round trips, gimbal lock ----------------------------------------------------------
@PROPS
@given(angle, angle, angle)
def test_euler_matrix_round_trip(h, p, b):
    m = E.object_to_inertial_matrix(h, p, b)
    c = E.from_object_to_inertial_matrix(m)
    assert bool(E.is_canonical(c)) and np.all(np.isfinite(c))
    assert np.allclose(E.object_to_inertial_matrix(c), m, atol=TOL)
    qc = E.from_object_to_inertial_quaternion(E.object_to_inertial_quaternion(h, p, b))
    assert np.allclose(E.object_to_inertial_matrix(qc), m, atol=TOL)
    assert np.allclose(E.canonize(h, p, b), E.canonize(c), atol=1e-9) or abs(abs(c[1]) - math.pi / 2) < 1e-6


@PROPS
@given(unit_angle, st.sampled_from([1.0, -1.0]), st.floats(-1e-7, 1e-7, allow_nan=False), unit_angle)
def test_near_gimbal_lock_keeps_orientation(h, sign, delta, b):
    p = sign * math.pi / 2 + delta
    m = E.inertial_to_object_matrix(h, p, b)
    for c in (E.from_inertial_to_object_matrix(m),
              E.from_inertial_to_object_quaternion(E.inertial_to_object_quaternion(h, p, b))):
        assert np.all(np.isfinite(c)) and bool(E.is_canonical(c))
        assert np.allclose(E.inertial_to_object_matrix(c), m, atol=1e-11)
    cz = E.canonize(h, p, b)
    assert np.allclose(E.inertial_to_object_matrix(cz), m, atol=1e-11)


@PROPS
@given(quat)
def test_quaternion_matrix_round_trip(q):
    assert same_rotation(Q.from_matrix(Q.to_matrix(q)), q)
    assert same_rotation(E.object_to_inertial_quaternion(E.from_object_to_inertial_quaternion(q)), q, tol=1e-11)


# ---- hypothesis: slerp near-parallel and antipodal ---------------------------------------------------
@PROPS
@given(quat, st.floats(1e-12, 1e-3), st.floats(0, 1), st.sampled_from([1.0, -1.0]))
def test_slerp_near_parallel_and_antipodal(q0, theta, t, sign):
    n = np.array([0.48, 0.6, 0.64])
    step = Q.from_axis_angle(n, theta)
    q1 = sign * Q.book_product(q0, step)            # sign -1: nearly antipodal in 4D
    s = Q.slerp(q0, q1, t)
    assert np.all(np.isfinite(s)) and Q.magnitude(s) == pytest.approx(1, abs=TOL)
    expected = Q.book_product(q0, Q.from_axis_angle(n, t * theta))
    assert np.allclose(s, expected, atol=TOL)


def test_slerp_exactly_antipodal_returns_start():
    q0 = Q.from_axis_angle([0.0, 0.0, 1.0], 0.3)
    s = Q.slerp(q0, -q0, np.linspace(0, 1, 5))
    assert np.allclose(s, q0, atol=TOL)


# ---- hypothesis: tiny and huge magnitudes -------------------------------------------------------------
@PROPS
@given(quat, st.floats(-200, 200))
def test_normalize_and_magnitude_tiny_huge(q, exponent):
    k = 10.0 ** exponent
    big = q * k
    assert math.isfinite(Q.magnitude(big)) and Q.magnitude(big) == pytest.approx(k, rel=1e-14)
    assert np.allclose(Q.normalize(big), q, atol=TOL)


@PROPS
@given(quat, st.floats(-200, 200))
def test_rotate_tiny_huge_vectors(q, exponent):
    v = np.array([0.3, -0.8, 0.52]) * 10.0 ** exponent
    out = Q.rotate(q, v)
    assert np.all(np.isfinite(out))
    ref = R.from_quat(q, scalar_first=True).apply(v / 10.0 ** exponent) * 10.0 ** exponent
    assert np.allclose(out, ref, rtol=0, atol=1e-12 * 10.0 ** exponent)


@PROPS
@given(quat, st.floats(-1.5, 1.5))
def test_log_exp_pow_extremes(q, t):
    q = q if q[0] >= 0 else -q
    out = Q.pow(q, t)
    assert np.all(np.isfinite(out)) and Q.magnitude(out) == pytest.approx(1, abs=TOL)
    assert np.allclose(Q.exp(Q.log(q)), q, atol=TOL)
