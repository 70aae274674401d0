"""Chapter 5: operations on vectors (examples, exercises 5.13, identities 5.12, errata)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from impl.math import vector as V

# Tolerances: exact-input arithmetic is checked to 1e-12 (a few ulps of the values involved);
# the identities on random inputs of magnitude <= 1e3 to 1e-9 relative (float64 rounding).
vec3 = arrays(np.float64, 3, elements=st.floats(-1e3, 1e3, allow_nan=False))
scalar = st.floats(-1e3, 1e3, allow_nan=False)
REL = 1e-9
PROPS = settings(max_examples=60, deadline=None)


def close(a, b, scale=1.0):
    return np.allclose(a, b, rtol=REL, atol=REL * max(1.0, scale))


def test_negation_examples():
    assert V.negate([4, -5]).tolist() == [-4, 5]
    assert np.allclose(V.negate([-1, 0, math.sqrt(3)]), [1, 0, -math.sqrt(3)])
    assert np.allclose(V.negate([1.34, -3 / 4, -5, 10]), [-1.34, 3 / 4, 5, -10])


def test_magnitude_examples():
    assert V.magnitude([5, -4, 7]) == pytest.approx(math.sqrt(90))
    assert V.magnitude([3, 4]) == 5


def test_scalar_multiplication_and_division_examples():
    assert V.scale([1, 2, 3], 2).tolist() == [2, 4, 6]
    assert np.allclose(V.scale([-5, 0, 0.4], -3), [15, 0, -1.2])
    assert np.allclose(V.divide([4.7, -6, 8], 2), [2.35, -3, 4])
    with pytest.raises(ValueError, match="k = 0"):
        V.divide([1, 2, 3], 0)


def test_normalize_example_and_zero_vector():
    assert np.allclose(V.normalize([12, -5]), [12 / 13, -5 / 13])
    assert V.normalize([0.0, 0.0, 0.0]).tolist() == [0, 0, 0]       # documented: kept as zero
    with pytest.raises(ValueError, match="zero vector"):
        V.normalize([0.0, 0.0, 0.0], zero="raise")
    batch = V.normalize([[3.0, 0, 4], [0, 0, 0]])
    assert np.allclose(batch, [[0.6, 0, 0.8], [0, 0, 0]])


def test_addition_subtraction_examples():
    a, b, c = np.array([1, 2, 3]), np.array([4, 5, 6]), np.array([7, -3, 0])
    assert V.add(a, b).tolist() == [5, 7, 9]
    assert V.subtract(a, b).tolist() == [-3, -3, -3]
    assert V.subtract(V.add(b, c), a).tolist() == [10, 0, 3]
    with pytest.raises(ValueError, match="same dimension"):
        V.add([1, 2], [1, 2, 3])


def test_distance_and_dot_examples():
    assert V.distance([5, 0], [-1, 8]) == 10
    assert V.dot([4, 6], [-3, 7]) == 30
    assert V.dot([3, -2, 7], [0, 4, -1]) == -15


def test_dot_sign_table_fig_5_11_corrected():
    # > 0 for theta < 90, = 0 at exactly 90, < 0 for 90 < theta <= 180 (printed: "<= 90", "<= 108")
    a = np.array([1.0, 0.0])
    for deg, sign in ((0, 1), (89, 1), (90, 0), (91, -1), (150, -1), (180, -1)):
        t = math.radians(deg)
        d = V.dot(a, [math.cos(t), math.sin(t)])
        assert (0 if abs(d) < 1e-12 else np.sign(d)) == sign, deg
    assert V.dot([0, 0, 0], [1, 2, 3]) == 0     # the zero vector is perpendicular to everything


def test_projection_erratum_vperp_is_vector_minus_parallel():
    v, n = np.array([4.0, 3.0, -1.0]), np.array([math.sqrt(2) / 2, math.sqrt(2) / 2, 0])
    par, perp = V.project_parallel(v, n), V.project_perpendicular(v, n)
    assert np.allclose(par, [3.5, 3.5, 0]) and np.allclose(perp, [0.5, -0.5, -1])
    printed = V.magnitude(v) - par               # the printed "||v|| - v_par"
    assert not np.allclose(printed, perp)


def test_cross_product_example_erratum():
    c = V.cross([1, 3, 4], [2, -5, 8])
    assert c.tolist() == [44, 0, -11]
    assert c.tolist() != [44, 0, -10]            # the printed value
    assert V.cross([1, 0, 0], [0, 1, 0]).tolist() == [0, 0, 1]
    assert V.cross([0, 1, 0], [0, 0, 1]).tolist() == [1, 0, 0]
    assert V.cross([0, 0, 1], [1, 0, 0]).tolist() == [0, 1, 0]


def test_exercises_5_13():
    assert V.negate([3, 7]).tolist() == [-3, -7]                                     # 1a
    assert V.magnitude([-12, 5]) == 13                                              # 1b
    assert V.magnitude([8, -3, 0.5]) == pytest.approx(8.558621, abs=1e-6)           # 1c
    assert V.scale([4, -7, 0], 3).tolist() == [12, -21, 0]                          # 1d
    assert V.divide([4, 5], 2).tolist() == [2, 2.5]                                 # 1e
    assert np.allclose(V.normalize([-12, 5]), [-0.923077, 0.384615], atol=1e-6)    # 2a
    assert np.allclose(V.normalize([8, -3, 0.5]), [0.934730, -0.350524, 0.058421], atol=1e-6)
    assert V.subtract([3, 10, 7], [8, -7, 4]).tolist() == [-5, 17, 3]               # 3a
    a, b, c = 1.5, -2.0, 0.25                                                        # 3b symbolic
    assert np.allclose(V.subtract(V.scale([a, b, c], 3), V.scale([2, 10, -6], 4)),
                       [3 * a - 8, 3 * b - 40, 3 * c + 24])
    assert V.distance([3, 10, 7], [8, -7, 4]) == pytest.approx(17.972201, abs=1e-6)  # 4a
    assert V.distance([10, 6], [-14, 30]) == pytest.approx(24 * math.sqrt(2))        # 4b
    assert V.dot([2, 6], [-3, 8]) == 42                                              # 5a
    assert V.dot(V.scale([-2, 0, 4], 3), V.add([8, -2, 1.5], [0, 9, 7])) == 54      # 5b
    assert V.angle_between([1, 2], [-6, 3]) == pytest.approx(math.pi / 2)            # 6
    v, n = [4, 3, -1], [math.sqrt(2) / 2, math.sqrt(2) / 2, 0]                        # 7
    assert V.dot(v, n) == pytest.approx(7 * math.sqrt(2) / 2)
    assert V.cross([3, 10, 7], [8, -7, 4]).tolist() == [89, 44, -101]                # 8
    assert V.magnitude([2, 2, 2]) == pytest.approx(3.4641, abs=1e-4) and V.magnitude([2, 2, 2]) > 3  # 9
    lat, lon = 10 * 1.15, 8 * 0.97                                                     # 12
    assert V.magnitude([lat, lon]) == pytest.approx(13.873, abs=1e-3)


def test_angle_between_zero_vector_raises():
    with pytest.raises(ValueError, match="zero vector"):
        V.angle_between([0, 0, 0], [1, 0, 0])


def test_batched_broadcast_and_dtype():
    a = np.ones((4, 1, 3), dtype=np.float32)
    b = np.ones((5, 3), dtype=np.float32)
    assert V.cross(a, b).shape == (4, 5, 3) and V.cross(a, b).dtype == np.float32
    assert V.dot(a, b).shape == (4, 5) and V.dot(a, b).dtype == np.float32
    assert V.normalize(a).dtype == np.float32 and V.scale(a, 2.0).dtype == np.float32
    assert V.magnitude(np.array([3, 4])).dtype == np.float64      # ints compute in float64


# ---- 5.12 identities (each one a property) --------------------------------------------------
@PROPS
@given(vec3, vec3)
def test_addition_commutes(a, b):
    assert np.array_equal(V.add(a, b), V.add(b, a))


@PROPS
@given(vec3, vec3)
def test_subtraction_is_adding_the_negation(a, b):
    assert np.array_equal(V.subtract(a, b), V.add(a, V.negate(b)))


@PROPS
@given(vec3, vec3, vec3)
def test_addition_associates(a, b, c):
    assert close(V.add(V.add(a, b), c), V.add(a, V.add(b, c)), 3e3)


@PROPS
@given(scalar, scalar, vec3)
def test_scalar_multiplication_associates(s, t, a):
    assert close(V.scale(V.scale(a, t), s), V.scale(a, s * t), 1e9)


@PROPS
@given(scalar, vec3, vec3)
def test_scalar_distributes(k, a, b):
    assert close(V.scale(V.add(a, b), k), V.add(V.scale(a, k), V.scale(b, k)), 1e6)


@PROPS
@given(scalar, vec3)
def test_magnitude_of_scaled_uses_absolute_value(k, a):
    assert V.magnitude(V.scale(a, k)) == pytest.approx(abs(k) * V.magnitude(a), rel=REL, abs=REL)
    assert V.magnitude(a) >= 0


@PROPS
@given(vec3, vec3)
def test_pythagoras_only_for_perpendicular(a, b):
    if V.magnitude(a) == 0:
        return
    b_perp = V.project_perpendicular(b, a)
    lhs = V.magnitude(a) ** 2 + V.magnitude(b_perp) ** 2
    assert lhs == pytest.approx(V.magnitude(V.add(a, b_perp)) ** 2, rel=1e-8, abs=1e-6)


def test_pythagoras_fails_without_perpendicularity():
    a, b = np.array([1.0, 0, 0]), np.array([1.0, 1, 0])
    assert V.magnitude(a) ** 2 + V.magnitude(b) ** 2 != pytest.approx(V.magnitude(a + b) ** 2)


@PROPS
@given(vec3, vec3)
def test_triangle_inequality_and_distance_symmetry(a, b):
    assert V.magnitude(a) + V.magnitude(b) >= V.magnitude(V.add(a, b)) * (1 - 1e-12)
    assert V.distance(a, b) == V.distance(b, a)
    assert V.distance(a, a) == 0


@PROPS
@given(vec3, vec3, vec3, scalar)
def test_dot_identities(a, b, c, k):
    assert V.dot(a, b) == V.dot(b, a)
    assert V.magnitude(a) == pytest.approx(math.sqrt(V.dot(a, a)), rel=1e-12)
    assert k * V.dot(a, b) == pytest.approx(V.dot(V.scale(a, k), b), rel=1e-9, abs=1e-3)
    assert k * V.dot(a, b) == pytest.approx(V.dot(a, V.scale(b, k)), rel=1e-9, abs=1e-3)
    assert V.dot(a, V.add(b, c)) == pytest.approx(V.dot(a, b) + V.dot(a, c), rel=1e-9, abs=1e-6)


@PROPS
@given(vec3, vec3, vec3, scalar)
def test_cross_identities(a, b, c, k):
    assert np.array_equal(V.cross(a, a), np.zeros(3))
    assert np.array_equal(V.cross(a, b), -V.cross(b, a))
    assert np.array_equal(V.cross(a, b), V.cross(-a, -b))
    big = 1e9
    assert close(k * V.cross(a, b), V.cross(V.scale(a, k), b), big)
    assert close(k * V.cross(a, b), V.cross(a, V.scale(b, k)), big)
    assert close(V.cross(a, V.add(b, c)), V.add(V.cross(a, b), V.cross(a, c)), 1e7)
    assert V.dot(a, V.cross(a, b)) == pytest.approx(0, abs=1e-6 * max(1, V.magnitude(a) ** 2 * V.magnitude(b)))


# ---- test ideas of chapter 5 ----------------------------------------------------------------
@PROPS
@given(vec3, vec3)
def test_cross_magnitude_is_area(a, b):
    na, nb = V.magnitude(a), V.magnitude(b)
    if na < 1e-3 or nb < 1e-3:
        return
    theta = V.angle_between(a, b)
    assert V.magnitude(V.cross(a, b)) == pytest.approx(na * nb * math.sin(theta), rel=1e-6, abs=1e-6 * na * nb)
    assert V.dot(V.cross(a, b), b) == pytest.approx(0, abs=1e-9 * na * nb * nb)


@PROPS
@given(vec3, vec3)
def test_projection_parts(v, n):
    if V.magnitude(n) < 1e-3:
        return
    par, perp = V.project_parallel(v, n), V.project_perpendicular(v, n)
    scale = V.magnitude(v) * V.magnitude(n) + 1
    assert close(par + perp, v, 1e3)
    assert V.dot(perp, n) == pytest.approx(0, abs=1e-9 * scale)
    assert np.allclose(V.cross(par, n), 0, atol=1e-9 * scale * V.magnitude(n))


@PROPS
@given(vec3)
def test_normalize_unit_and_idempotent(v):
    if V.magnitude(v) < 1e-200:
        return
    u = V.normalize(v)
    assert V.magnitude(u) == pytest.approx(1, abs=1e-15 * 4)
    assert np.allclose(V.normalize(u), u, atol=1e-15 * 4)


def test_triple_product_is_determinant():
    a, b, c = np.array([3.0, -2, 0]), np.array([1.0, 4, -3]), np.array([-1.0, 0, 2])
    assert V.triple_product(a, b, c) == pytest.approx(22)
