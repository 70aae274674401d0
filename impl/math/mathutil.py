"""MathUtil (Listing 11.1): the book's float constants, wrapPi, safeAcos, sinCos (batched)."""

import math

import numpy as np

from ._arrays import as_float

__all__ = ["K_PI", "K_2PI", "K_PI_OVER_2", "K_1_OVER_PI", "K_1_OVER_2PI",
           "wrap_pi", "safe_acos", "sin_cos", "wrap_canonical"]

K_PI = math.pi          # the listing's kPi = 3.14159265f is pi rounded to float
K_2PI = 2 * math.pi
K_PI_OVER_2 = math.pi / 2
K_1_OVER_PI = 1 / math.pi
K_1_OVER_2PI = 1 / (2 * math.pi)


def wrap_pi(theta):
    """The book's wrapPi: theta + k 2 pi in [-pi, pi) (wrap_pi(pi) == -pi, Listing 11.1)."""
    theta = as_float(theta)
    t = theta + K_PI
    t = t - np.floor(t * K_1_OVER_2PI) * K_2PI
    return t - K_PI


def wrap_canonical(theta):
    """theta + k 2 pi in (-pi, pi]: the range of returned canonical heading and bank (atan2's)."""
    theta = as_float(theta)
    out = K_PI - np.mod(K_PI - theta, K_2PI)
    pi = np.asarray(np.pi, dtype=out.dtype)          # pi rounded to the dtype
    return np.where(out <= -pi, pi, out).astype(out.dtype, copy=False)


def safe_acos(x):
    """acos clamped: x <= -1 gives pi, x >= 1 gives 0 (Listing 11.1)."""
    x = as_float(x)
    return np.arccos(np.clip(x, -1, 1))


def sin_cos(theta):
    """(sin theta, cos theta) (Listing 11.1's sinCos, as a tuple)."""
    theta = as_float(theta)
    return np.sin(theta), np.cos(theta)
