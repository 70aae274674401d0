"""Appendix A (math review): sigma notation (A.1), angle units, the six trigonometric functions, the special-angle
table, the sum and double-angle identities and the laws of sines and cosines.

A.2: 360 deg = 2 pi rad, so 1 rad = 180/pi deg ~ 57.29578 deg and 1 deg = pi/180 rad
~ 0.01745329 rad (the printed text has "52.29578" and "1 deg = (180/pi) rad"; both are errata).
A.3: an angle in standard position (from +x, counter-clockwise, y up) ends on the ray through a
point (x, y) at distance r; cos = x/r, sin = y/r, tan = y/x, sec = r/x, csc = r/y, cot = x/y
(on a right triangle: adj/hyp, opp/hyp, opp/adj, hyp/adj, hyp/opp, adj/opp). A ratio whose
denominator is 0 is undefined ("U" in the table) and is returned as ``nan``.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._arrays import as_float

__all__ = ["summation", "DEG_PER_RAD", "RAD_PER_DEG", "deg_to_rad", "rad_to_deg", "TrigRatios", "ratios",
           "right_triangle_ratios", "unit_circle_point", "trig_of_degrees", "SPECIAL_ANGLES_DEG",
           "special_angle_table", "sin_of_sum", "cos_of_sum", "tan_of_sum", "sin_double",
           "cos_double", "tan_double", "law_of_cosines_side", "law_of_cosines_angle",
           "law_of_sines_side", "triangle_angles"]

DEG_PER_RAD = 180.0 / math.pi     # A.2: 1 rad ~ 57.29578 deg
RAD_PER_DEG = math.pi / 180.0     # A.2: 1 deg ~ 0.01745329 rad

# the angles of the special-angle table (A.3), degrees
SPECIAL_ANGLES_DEG = (0, 30, 45, 60, 90, 120, 135, 150, 180, 210, 225, 240, 270, 300, 315, 330, 360)


def summation(a, first: int = 1, last: int | None = None):
    """A.1: sum_{i=first}^{last} a_i with the book's 1-based index i, for a sequence ``a`` (a_1 is
    a[0]) or a function of i. ``last`` defaults to len(a); an empty range (last < first) sums to 0."""
    if callable(a):
        if last is None:
            raise ValueError("summation: give last when a is a function of the index")
        return sum(a(i) for i in range(first, last + 1))
    last = len(a) if last is None else last
    if first < 1 or last > len(a):
        raise ValueError(f"summation: indices run 1..{len(a)} (1-based, A.1), got {first}..{last}")
    return sum(a[i - 1] for i in range(first, last + 1))


def deg_to_rad(deg):
    """Degrees to radians (A.2), batched."""
    return as_float(deg) * RAD_PER_DEG


def rad_to_deg(rad):
    """Radians to degrees (A.2), batched."""
    return as_float(rad) * DEG_PER_RAD


class TrigRatios(NamedTuple):
    """The six trigonometric functions of one angle (A.3); ``nan`` where undefined."""
    cos: float
    sin: float
    tan: float
    sec: float
    csc: float
    cot: float


def _ratio(num: float, den: float) -> float:
    return num / den if den != 0.0 else math.nan


def ratios(x: float, y: float) -> TrigRatios:
    """The six functions of the angle whose terminal ray passes through (x, y) (A.3, general
    radius r = |(x, y)|): cos x/r, sin y/r, tan y/x, sec r/x, csc r/y, cot x/y."""
    x, y = float(x), float(y)
    r = math.hypot(x, y)
    if r == 0.0:
        raise ValueError("ratios: the point (0, 0) gives no angle; pass a point on the angle's terminal ray")
    return TrigRatios(x / r, y / r, _ratio(y, x), _ratio(r, x), _ratio(r, y), _ratio(x, y))


def right_triangle_ratios(adjacent: float, opposite: float, hypotenuse: float) -> TrigRatios:
    """The six functions of an acute angle of a right triangle (A.3): adj/hyp, opp/hyp, opp/adj,
    hyp/adj, hyp/opp, adj/opp. The sides must satisfy adj^2 + opp^2 = hyp^2 (relative 1e-9)."""
    a, o, h = float(adjacent), float(opposite), float(hypotenuse)
    if min(a, o, h) <= 0.0 or not math.isclose(a * a + o * o, h * h, rel_tol=1e-9):
        raise ValueError(f"right_triangle_ratios: expected positive sides with adj^2 + opp^2 = hyp^2, "
                         f"got adj={a}, opp={o}, hyp={h}")
    return TrigRatios(a / h, o / h, o / a, h / a, h / o, a / o)


def unit_circle_point(deg: float) -> tuple[float, float]:
    """(cos, sin) of an angle in degrees: the point where its ray meets the unit circle (A.3).
    Multiples of 90 deg give the exact axis point, so the table's "U" entries divide by an exact
    0 instead of by cos(pi/2) ~ 6e-17."""
    d = float(deg) % 360.0
    if d % 90.0 == 0.0:
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(d // 90.0)]
    t = d * RAD_PER_DEG
    return math.cos(t), math.sin(t)


def trig_of_degrees(deg: float) -> TrigRatios:
    """The six functions of an angle given in degrees (A.3)."""
    return ratios(*unit_circle_point(deg))


def special_angle_table() -> list[tuple[float, float, TrigRatios]]:
    """The special-angle table of A.3, computed: (degrees, radians, the six functions)."""
    return [(float(d), float(deg_to_rad(d)), trig_of_degrees(d)) for d in SPECIAL_ANGLES_DEG]


# A.4 identities, each evaluated from the parts (batched, radians)
def sin_of_sum(x, y, sign=1):
    """sin(x +- y) = sin x cos y +- cos x sin y (sign = +1 or -1)."""
    x, y = as_float(x), as_float(y)
    return np.sin(x) * np.cos(y) + sign * np.cos(x) * np.sin(y)


def cos_of_sum(x, y, sign=1):
    """cos(x +- y) = cos x cos y -+ sin x sin y (sign = +1 or -1)."""
    x, y = as_float(x), as_float(y)
    return np.cos(x) * np.cos(y) - sign * np.sin(x) * np.sin(y)


def tan_of_sum(x, y, sign=1):
    """tan(x +- y) = (tan x +- tan y) / (1 -+ tan x tan y) (sign = +1 or -1)."""
    tx, ty = np.tan(as_float(x)), np.tan(as_float(y))
    return (tx + sign * ty) / (1 - sign * tx * ty)


def sin_double(theta):
    """sin 2 theta = 2 sin theta cos theta."""
    t = as_float(theta)
    return 2 * np.sin(t) * np.cos(t)


def cos_double(theta, form="cos2-sin2"):
    """cos 2 theta in one of the book's three forms: "cos2-sin2" (cos^2 - sin^2),
    "1-2sin2" (1 - 2 sin^2) or "2cos2-1" (2 cos^2 - 1)."""
    t = as_float(theta)
    s, c = np.sin(t), np.cos(t)
    forms = {"cos2-sin2": lambda: c * c - s * s, "1-2sin2": lambda: 1 - 2 * s * s,
             "2cos2-1": lambda: 2 * c * c - 1}
    if form not in forms:
        raise ValueError(f"cos_double: form expected one of {sorted(forms)}, got {form!r}")
    return forms[form]()


def tan_double(theta):
    """tan 2 theta = 2 tan theta / (1 - tan^2 theta)."""
    t = np.tan(as_float(theta))
    return 2 * t / (1 - t * t)


# laws of sines and cosines (A.4): triangle with sides a, b, c opposite angles A, B, C (radians)
def law_of_cosines_side(b, c, angle_a):
    """a = sqrt(b^2 + c^2 - 2 b c cos A): the side opposite A from the two sides around it."""
    b, c, angle_a = as_float(b), as_float(c), as_float(angle_a)
    return np.sqrt(np.maximum(b * b + c * c - 2 * b * c * np.cos(angle_a), 0.0))


def law_of_cosines_angle(a, b, c):
    """A = acos((b^2 + c^2 - a^2) / (2 b c)): the angle opposite side a from three sides."""
    a, b, c = as_float(a), as_float(b), as_float(c)
    return np.arccos(np.clip((b * b + c * c - a * a) / (2 * b * c), -1.0, 1.0))


def law_of_sines_side(a, angle_a, angle_b):
    """b = a sin B / sin A (sin A / a = sin B / b)."""
    a, angle_a, angle_b = as_float(a), as_float(angle_a), as_float(angle_b)
    return a * np.sin(angle_b) / np.sin(angle_a)


def triangle_angles(a: float, b: float, c: float) -> tuple[float, float, float]:
    """(A, B, C) of the triangle with sides a, b, c (law of cosines, cyclic). The sides must be
    positive and satisfy the strict triangle inequality."""
    s = sorted((float(a), float(b), float(c)))
    if s[0] <= 0.0 or s[0] + s[1] <= s[2]:
        raise ValueError(f"triangle_angles: sides {a}, {b}, {c} make no triangle; each side must be "
                         "positive and shorter than the sum of the other two")
    return (float(law_of_cosines_angle(a, b, c)), float(law_of_cosines_angle(b, c, a)),
            float(law_of_cosines_angle(c, a, b)))
