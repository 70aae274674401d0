"""Chapter 12.2: rays and 2D lines in every form, the conversions, and the bisector erratum."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from impl.geometry import (
    implicit_to_slope_intercept,
    line_from_normal_point,
    normalize_line,
    perpendicular_bisector,
    ray_from_points,
    ray_from_unit,
    ray_point,
    ray_to_implicit,
    ray_to_points,
    ray_to_unit,
    slope_intercept_to_implicit,
)

RNG = np.random.default_rng(12)
coordinate = st.floats(-100, 100, allow_nan=False)
point2 = st.tuples(coordinate, coordinate).map(np.array)


def test_two_points_parametric_round_trip():
    p_org, p_end = RNG.normal(size=(50, 3)), RNG.normal(size=(50, 3))
    p0, d = ray_from_points(p_org, p_end)
    np.testing.assert_allclose(d, p_end - p_org)
    back_org, back_end = ray_to_points(p0, d)
    np.testing.assert_allclose(back_org, p_org)
    np.testing.assert_allclose(back_end, p_end, atol=1e-14)


def test_ray_point_ends_at_p0_plus_d():
    p0, d = np.array([1.0, 2.0, 3.0]), np.array([4.0, -2.0, 0.5])
    np.testing.assert_allclose(ray_point(p0, d, [0.0, 1.0, 0.5]), [p0, p0 + d, p0 + 0.5 * d])


def test_unit_form_round_trip_and_zero_length():
    p0, d = RNG.normal(size=(20, 3)), RNG.normal(size=(20, 3))
    _, u, length = ray_to_unit(p0, d)
    np.testing.assert_allclose(np.linalg.norm(u, axis=-1), 1.0)
    np.testing.assert_allclose(ray_from_unit(p0, u, length)[1], d, atol=1e-14)
    _, u0, l0 = ray_to_unit([1.0, 1.0, 1.0], [0.0, 0.0, 0.0])
    assert l0 == 0 and np.all(u0 == 0)


def test_ray_to_implicit_contains_both_ends():
    p_org, d = RNG.normal(size=(100, 2)) * 10, RNG.normal(size=(100, 2))
    n, dist = ray_to_implicit(p_org, d)
    # n is d rotated 90° clockwise: perpendicular to d
    np.testing.assert_allclose(np.sum(n * d, axis=-1), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.sum(n * p_org, axis=-1), dist, atol=1e-10)
    np.testing.assert_allclose(np.sum(n * (p_org + d), axis=-1), dist, atol=1e-10)


def test_implicit_slope_intercept_round_trip():
    # exercise 12.8.1: 4x + 7y = 42 -> m = -4/7, b = 6
    m, b = implicit_to_slope_intercept([4.0, 7.0], 42.0)
    assert m == pytest.approx(-0.5714, abs=1e-4) and b == pytest.approx(6.0)
    n, d = slope_intercept_to_implicit(m, b)
    x = np.linspace(-5, 5, 11)
    np.testing.assert_allclose(n[0] * x + n[1] * (m * x + b), d, atol=1e-12)


def test_vertical_line_has_no_slope_form():
    with pytest.raises(ValueError, match="vertical"):
        implicit_to_slope_intercept([1.0, 0.0], 3.0)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.01, 100), st.floats(-50, 50))
def test_normalised_line_is_scale_invariant(k, d):
    n = np.array([3.0, -4.0])
    n1, d1 = normalize_line(n, d)
    n2, d2 = normalize_line(k * n, k * d)
    np.testing.assert_allclose(n1, n2, atol=1e-12)
    assert d1 == pytest.approx(d2, rel=1e-12, abs=1e-12)
    assert np.linalg.norm(n1) == pytest.approx(1.0)


def test_normalize_rejects_zero_normal():
    with pytest.raises(ValueError, match="nonzero normal"):
        normalize_line([0.0, 0.0], 1.0)


def test_normal_and_point_to_normal_and_distance():
    n, q = np.array([0.6, 0.8]), np.array([3.0, 4.0])
    n_out, d = line_from_normal_point(n, q)
    np.testing.assert_allclose(n_out, n)
    assert d == pytest.approx(5.0)


def _printed_bisector(q, r):
    """The book's 12.2.4 formula, kept to show it is the line through q and r."""
    return np.array([q[1] - r[1], r[0] - q[0]]), r[0] * q[1] - r[1] * q[0]


def _points_on(n, d, s):
    """Points of the line p·n = d at signed offsets s from the foot of the origin."""
    foot = n * d / (n @ n)
    return foot + np.asarray(s)[:, None] * np.array([-n[1], n[0]]) / np.linalg.norm(n)


def _equidistant(n, d, q, r):
    p = _points_on(n, d, np.linspace(-10, 10, 21))
    return np.allclose(np.linalg.norm(p - q, axis=-1), np.linalg.norm(p - r, axis=-1), atol=1e-9)


def test_bisector_erratum_printed_form_fails_and_corrected_passes():
    q, r = np.array([1.0, 2.0]), np.array([5.0, 4.0])
    n_book, d_book = _printed_bisector(q, r)
    np.testing.assert_allclose(n_book, [-2.0, 4.0])
    assert d_book == pytest.approx(6.0)
    # the printed line contains q and r: it is the line through them, not the bisector
    assert n_book @ q == pytest.approx(d_book) and n_book @ r == pytest.approx(d_book)
    assert not _equidistant(n_book, d_book, q, r)
    assert _equidistant(*perpendicular_bisector(q, r), q, r)


@settings(max_examples=100, deadline=None)
@given(point2, point2, st.floats(-10, 10))
def test_bisector_points_are_equidistant(q, r, s):
    n, d = perpendicular_bisector(q, r)
    if np.allclose(q, r):
        return
    p = _points_on(n, d, [s])[0]
    assert n @ p == pytest.approx(d, abs=1e-6 * max(1.0, abs(d)))
    scale = max(1.0, np.linalg.norm(q), np.linalg.norm(r), abs(s))
    assert np.linalg.norm(p - q) == pytest.approx(np.linalg.norm(p - r), abs=1e-7 * scale)


def test_bisector_of_coincident_points_is_everything():
    n, d = perpendicular_bisector([2.0, 3.0], [2.0, 3.0])
    assert np.all(n == 0) and d == 0  # 0·p = 0 holds for every point


def test_shape_errors_name_the_argument():
    with pytest.raises(ValueError, match=r"`d` to have shape \(\.\.\., 2\)"):
        ray_to_implicit([0.0, 0.0], [1.0, 2.0, 3.0])
