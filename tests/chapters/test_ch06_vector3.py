"""Chapter 6: the Vector3 class of Listing 6.1, member by member, and its special cases."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from impl.math import vector as V
from impl.math.vector_class import K_ZERO_VECTOR, Vector3, cross_product, distance, vector_mag

finite = st.floats(-1e250, 1e250, allow_nan=False, allow_infinity=False)


def test_default_constructor_is_zero_and_copy():
    assert Vector3() == Vector3(0, 0, 0)
    a = Vector3(1, 2, 3)
    b = a.copy()
    b.x = 9
    assert a == Vector3(1, 2, 3)
    assert Vector3.from_array(np.array([1, 2, 3])) == a and a.to_array().tolist() == [1, 2, 3]
    with pytest.raises(ValueError, match="3 components"):
        Vector3.from_array([1, 2])


def test_constructors_are_listing_6_1s_and_no_scalar_one():
    a = Vector3(1, 2, 3)
    c = Vector3(a)                                  # the copy constructor
    c.x = 7
    assert a == Vector3(1, 2, 3) and c == Vector3(7, 2, 3)
    for args in ((5,), (1, 2), (5.0,)):
        with pytest.raises(TypeError, match="no scalar constructor"):
            Vector3(*args)
    with pytest.raises(TypeError, match="no scalar constructor"):
        Vector3(y=1.0)


def test_equality_is_exact():
    assert Vector3(0.1 + 0.2, 0, 0) != Vector3(0.3, 0, 0)
    assert not (Vector3(1, 2, 3) != Vector3(1, 2, 3))
    assert Vector3(1, 2, 3) == Vector3(1.0, 2.0, 3.0)


def test_zero_negate_add_subtract():
    v = Vector3(1, -2, 3)
    assert -v == Vector3(-1, 2, -3)
    assert v + Vector3(1, 1, 1) == Vector3(2, -1, 4)
    assert v - Vector3(1, 1, 1) == Vector3(0, -3, 2)
    v.zero()
    assert v == K_ZERO_VECTOR == Vector3()


def test_scalar_multiply_both_sides_and_divide():
    v = Vector3(1, 2, 3)
    assert 2 * v == v * 2 == Vector3(2, 4, 6)
    assert v / 2 == v * 0.5
    w = Vector3(1, 2, 3)
    w /= 2
    assert w == v * 0.5


def test_divide_by_zero_raises():
    # documented choice: ZeroDivisionError (the C++ multiplies by 1/0 unchecked)
    with pytest.raises(ZeroDivisionError):
        Vector3(1, 2, 3) / 0
    v = Vector3(1, 2, 3)
    with pytest.raises(ZeroDivisionError):
        v /= 0.0


def test_in_place_operators_modify_self():
    v = Vector3(1, 2, 3)
    ident = id(v)
    v += Vector3(1, 1, 1)
    v -= Vector3(0, 1, 0)
    v *= 2
    assert id(v) == ident and v == Vector3(4, 4, 8)


def test_dot_operator_and_non_members():
    assert Vector3(1, 2, 3) * Vector3(4, 5, 6) == 32
    assert cross_product(Vector3(1, 3, 4), Vector3(2, -5, 8)) == Vector3(44, 0, -11)
    a, b = Vector3(1, 2, 3), Vector3(-4, 0, 8)
    assert distance(a, b) == vector_mag(a - b) == distance(b, a)
    assert vector_mag(Vector3(3, 0, 4)) == 5


def test_normalize_cases():
    v = Vector3(3, 0, 4)
    v.normalize()
    assert list(v) == pytest.approx([0.6, 0, 0.8], abs=2e-16)   # 1/sqrt(25) * 3 rounds
    z = Vector3()
    z.normalize()              # the zero vector is left unchanged (Listing 6.1)
    assert z == Vector3()


def test_no_cross_operator_or_componentwise_product():
    with pytest.raises(TypeError):
        Vector3(1, 0, 0) % Vector3(0, 1, 0)
    with pytest.raises(TypeError):
        Vector3(1, 0, 0) < Vector3(0, 1, 0)


@settings(max_examples=60, deadline=None)
@given(finite, finite, finite)
def test_normalize_tiny_and_huge_no_nan(x, y, z):
    v = Vector3(x, y, z)
    expected = V.normalize([x, y, z])
    v.normalize()
    assert not any(math.isnan(c) for c in v)
    # tolerance: a few ulps of a unit vector (1e-15); zero stays zero
    assert list(v) == pytest.approx(expected.tolist(), abs=1e-15 * 4)


@settings(max_examples=60, deadline=None)
@given(finite, finite, finite)
def test_magnitude_tiny_and_huge_matches_batched(x, y, z):
    v = Vector3(x, y, z)
    assert vector_mag(v) == pytest.approx(float(V.magnitude([x, y, z])), rel=1e-15 * 4)
    assert math.isfinite(vector_mag(v))


def test_class_matches_batched_functions():
    rng = np.random.default_rng(6)
    a, b = rng.normal(size=3), rng.normal(size=3)
    va, vb = Vector3(*a), Vector3(*b)
    assert list(cross_product(va, vb)) == pytest.approx(V.cross(a, b).tolist(), abs=1e-15)
    assert va * vb == pytest.approx(V.dot(a, b), abs=1e-15)
    assert distance(va, vb) == pytest.approx(V.distance(a, b), abs=1e-15)
