"""Appendix A (math review): sigma notation, degree/radian conversion, the six trigonometric functions, the
special-angle table (every entry, with the printed errata), the identities of A.4 and the laws of
sines and cosines. Tolerances: 1e-12 on values computed in float64 from exact forms (a few ulp of
the largest entry, 2); the book's 4- and 7-digit decimals are compared at half their last digit."""
from __future__ import annotations

import math

import numpy as np
import pytest

from impl.math import trig

R2, R3 = math.sqrt(2), math.sqrt(3)
U = None   # "undefined" in the book's table
# the special-angle table of A.3 as the book gives it, with its errata corrected:
# degrees: (radians to 4 places, cos, sin, tan, sec, csc, cot)
TABLE = {
    0: (0.0, 1, 0, 0, 1, U, U),
    30: (0.5236, R3 / 2, 1 / 2, R3 / 3, 2 * R3 / 3, 2, R3),
    45: (0.7854, R2 / 2, R2 / 2, 1, R2, R2, 1),
    60: (1.0472, 1 / 2, R3 / 2, R3, 2, 2 * R3 / 3, R3 / 3),
    90: (1.5708, 0, 1, U, U, 1, 0),
    120: (2.0944, -1 / 2, R3 / 2, -R3, -2, 2 * R3 / 3, -R3 / 3),
    135: (2.3562, -R2 / 2, R2 / 2, -1, -R2, R2, -1),
    150: (2.6180, -R3 / 2, 1 / 2, -R3 / 3, -2 * R3 / 3, 2, -R3),
    180: (3.1416, -1, 0, 0, -1, U, U),
    210: (3.6652, -R3 / 2, -1 / 2, R3 / 3, -2 * R3 / 3, -2, R3),
    225: (3.9270, -R2 / 2, -R2 / 2, 1, -R2, -R2, 1),
    240: (4.1888, -1 / 2, -R3 / 2, R3, -2, -2 * R3 / 3, R3 / 3),
    270: (4.7124, 0, -1, U, U, -1, 0),
    300: (5.2360, 1 / 2, -R3 / 2, -R3, 2, -2 * R3 / 3, -R3 / 3),
    315: (5.4978, R2 / 2, -R2 / 2, -1, R2, -R2, -1),
    330: (5.7596, R3 / 2, -1 / 2, -R3 / 3, 2 * R3 / 3, -2, -R3),
    360: (6.2832, 1, 0, 0, 1, U, U),
}
FUNCTIONS = ("cos", "sin", "tan", "sec", "csc", "cot")
# what the printed table says where it is wrong: (degrees, column) -> printed value
PRINTED_ERRATA = {(30, "rad"): 0.5263, (90, "rad"): 1.5707, (210, "cot"): -R3, (225, "cot"): -1.0,
                  (240, "cot"): -R3 / 3}
MISSING = {(330, "cot")}     # the printed table leaves cot 330 deg empty


def test_summation_a_1():
    a = [3, 1, 4, 1, 5, 9]
    assert trig.summation(a) == 23                              # a1 + ... + a6
    assert trig.summation(a, 2, 4) == 6 and trig.summation(a, 4, 3) == 0
    assert trig.summation(lambda i: i * i, 1, 10) == 385
    with pytest.raises(ValueError, match="1-based"):
        trig.summation(a, 0, 6)


def test_degree_radian_conversion_and_its_erratum():
    assert trig.rad_to_deg(1.0) == pytest.approx(57.29578, abs=5e-6)       # 7 digits as printed
    assert abs(trig.rad_to_deg(1.0) - 52.29578) > 4.9                    # the printed "52.29578"
    assert trig.deg_to_rad(1.0) == pytest.approx(0.01745329, abs=5e-9)
    assert abs(trig.deg_to_rad(1.0) - 180 / math.pi) > 57                # "1 deg = (180/pi) rad"
    assert trig.deg_to_rad(360.0) == pytest.approx(2 * math.pi, abs=1e-15)
    assert trig.deg_to_rad(180.0) == pytest.approx(3.14159265359, abs=5e-12)
    x = np.random.default_rng(0).uniform(-1e3, 1e3, 1000)
    np.testing.assert_allclose(trig.rad_to_deg(trig.deg_to_rad(x)), x, rtol=1e-15, atol=1e-12)


@pytest.mark.parametrize("deg", sorted(TABLE))
def test_special_angle_table_every_entry(deg):
    rows = {d: (rad, r) for d, rad, r in trig.special_angle_table()}
    rad, computed = rows[deg]
    book = TABLE[deg]
    assert rad == pytest.approx(book[0], abs=5e-5)                  # 4 decimals
    for name, expected in zip(FUNCTIONS, book[1:]):
        value = getattr(computed, name)
        if expected is U:
            assert math.isnan(value), f"{name} {deg} deg is undefined, got {value}"
        else:
            assert value == pytest.approx(expected, abs=1e-12), f"{name} {deg} deg"


def test_the_table_errata_are_what_the_printed_values_get_wrong():
    rows = {d: (rad, r) for d, rad, r in trig.special_angle_table()}
    for (deg, column), printed in PRINTED_ERRATA.items():
        rad, r = rows[deg]
        value = rad if column == "rad" else getattr(r, column)
        # the corrected entry is right to its printed precision; the printed one is not
        assert abs(value - printed) > 5e-5, f"{column} {deg} deg: printed {printed} should be wrong"
    assert rows[30][0] == pytest.approx(0.5236, abs=5e-5) and rows[90][0] == pytest.approx(1.5708, abs=5e-5)
    assert rows[210][1].cot == pytest.approx(R3) and rows[225][1].cot == pytest.approx(1.0)
    assert rows[240][1].cot == pytest.approx(R3 / 3)
    for deg, column in MISSING:
        assert getattr(rows[deg][1], column) == pytest.approx(-R3, abs=1e-12)


def test_definitions_on_a_general_radius_and_a_right_triangle():
    r = trig.ratios(-3.0, 4.0)                           # r = 5, second quadrant
    assert r == pytest.approx((-0.6, 0.8, -4 / 3, -5 / 3, 1.25, -0.75), abs=1e-15)
    t = trig.right_triangle_ratios(4.0, 3.0, 5.0)       # adj, opp, hyp
    assert t == pytest.approx((0.8, 0.6, 0.75, 1.25, 5 / 3, 4 / 3), abs=1e-15)
    # the ratios of any point on the ray are the same (scale invariance), cos = x, sin = y on r = 1
    theta = 0.7
    on_ray = trig.ratios(7 * math.cos(theta), 7 * math.sin(theta))
    assert on_ray.cos == pytest.approx(math.cos(theta)) and on_ray.tan == pytest.approx(math.tan(theta))
    with pytest.raises(ValueError, match="adj"):
        trig.right_triangle_ratios(1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"\(0, 0\)"):
        trig.ratios(0.0, 0.0)


def _angles(n=1000, seed=1):
    """Random angles away from the poles of tan, cot, sec and csc (multiples of 90 deg)."""
    t = np.random.default_rng(seed).uniform(-2 * np.pi, 2 * np.pi, n)
    return t[np.abs(np.sin(2 * t)) > 1e-3]


def test_pythagorean_and_symmetry_identities_on_the_implemented_functions():
    for t in _angles(300):
        r = trig.trig_of_degrees(math.degrees(t))
        assert r.sin ** 2 + r.cos ** 2 == pytest.approx(1.0, abs=1e-12)
        assert 1 + r.tan ** 2 == pytest.approx(r.sec ** 2, rel=1e-9)       # rel: sec^2 up to 1e6
        assert 1 + r.cot ** 2 == pytest.approx(r.csc ** 2, rel=1e-9)
        m = trig.trig_of_degrees(-math.degrees(t))
        assert (m.sin, m.cos, m.tan) == pytest.approx((-r.sin, r.cos, -r.tan), rel=1e-9, abs=1e-12)
        c = trig.trig_of_degrees(90 - math.degrees(t))
        assert (c.sin, c.cos, c.tan) == pytest.approx((r.cos, r.sin, r.cot), rel=1e-9, abs=1e-12)


def test_sum_and_double_angle_identities():
    x, y = _angles(seed=2)[:400], _angles(seed=3)[:400]
    for sign in (1, -1):
        np.testing.assert_allclose(trig.sin_of_sum(x, y, sign), np.sin(x + sign * y), atol=1e-12)
        np.testing.assert_allclose(trig.cos_of_sum(x, y, sign), np.cos(x + sign * y), atol=1e-12)
        ok = np.abs(np.cos(x + sign * y)) > 1e-3                          # away from tan's poles
        np.testing.assert_allclose(trig.tan_of_sum(x, y, sign)[ok], np.tan(x + sign * y)[ok], rtol=1e-8)
    np.testing.assert_allclose(trig.sin_double(x), np.sin(2 * x), atol=1e-12)
    for form in ("cos2-sin2", "1-2sin2", "2cos2-1"):
        np.testing.assert_allclose(trig.cos_double(x, form), np.cos(2 * x), atol=1e-12)
    ok = np.abs(np.cos(2 * x)) > 1e-3
    np.testing.assert_allclose(trig.tan_double(x)[ok], np.tan(2 * x)[ok], rtol=1e-8)
    with pytest.raises(ValueError, match="form"):
        trig.cos_double(x, "sin2")


def test_laws_of_sines_and_cosines_on_random_triangles():
    rng = np.random.default_rng(4)
    for _ in range(200):
        p = rng.normal(size=(3, 2))
        a, b, c = (np.linalg.norm(p[1] - p[2]), np.linalg.norm(p[2] - p[0]), np.linalg.norm(p[0] - p[1]))
        if min(a, b, c) < 1e-2 or abs(np.linalg.det(np.stack([p[1] - p[0], p[2] - p[0]]))) < 1e-2:
            continue                                                      # skip slivers
        A = math.acos(np.dot(p[1] - p[0], p[2] - p[0]) / (b * c))        # angle at vertex 0
        B = math.acos(np.dot(p[2] - p[1], p[0] - p[1]) / (c * a))
        angles = trig.triangle_angles(a, b, c)
        assert angles == pytest.approx((A, B, math.pi - A - B), abs=1e-9)
        assert sum(angles) == pytest.approx(math.pi, abs=1e-12)
        assert trig.law_of_cosines_side(b, c, A) == pytest.approx(a, rel=1e-9)
        assert trig.law_of_sines_side(a, A, B) == pytest.approx(b, rel=1e-9)
        assert math.sin(angles[0]) / a == pytest.approx(math.sin(angles[1]) / b, rel=1e-9)
    assert trig.triangle_angles(1, 1, 1) == pytest.approx((math.pi / 3,) * 3, abs=1e-15)
    assert trig.triangle_angles(3, 4, 5)[2] == pytest.approx(math.pi / 2, abs=1e-15)
    with pytest.raises(ValueError, match="no triangle"):
        trig.triangle_angles(1, 2, 3)
