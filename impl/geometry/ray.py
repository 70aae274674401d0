"""Rays as directed segments, 12.2.1-12.2.2 (any dimension, batched over leading axes).

The book's ray is ``p(t) = p0 + t·d`` with ``t`` in [0, 1]: ``d`` ("delta") carries both the
direction and the length, and the ray ends at ``p0 + d``.  The variant with a unit direction
``u`` and ``t`` in [0, l] (``l`` the length) is the "unit form" here.
"""

import numpy as np

from ._arrays import as_float, safe_divide

__all__ = [
    "ray_from_points",
    "ray_to_points",
    "ray_point",
    "ray_to_unit",
    "ray_from_unit",
]


def _vectors(name, value):
    array = as_float(name, value)
    if array.ndim == 0:
        raise ValueError(f"Expected `{name}` to be a vector (..., D), got a scalar.")
    return array


def ray_from_points(p_org, p_end):
    """Two points -> parametric form (12.2.4): ``p0 = p_org``, ``d = p_end - p_org``."""
    p_org, p_end = _vectors("p_org", p_org), _vectors("p_end", p_end)
    return p_org, p_end - p_org


def ray_to_points(p0, d):
    """Parametric form -> two points (12.2.4): ``p_org = p0``, ``p_end = p0 + d``."""
    p0, d = _vectors("p0", p0), _vectors("d", d)
    return p0, p0 + d


def ray_point(p0, d, t):
    """Eq. 12.2: ``p(t) = p0 + t·d``; ``t`` broadcasts against the leading axes."""
    p0, d = _vectors("p0", p0), _vectors("d", d)
    return p0 + np.asarray(t)[..., None] * d


def ray_to_unit(p0, d):
    """Parametric form -> unit form ``(p0, u, l)`` with ``|u| = 1`` and ``t`` in [0, l].

    A zero-length ``d`` gives ``u = 0`` and ``l = 0`` (the ray is the single point ``p0``).
    """
    p0, d = _vectors("p0", p0), _vectors("d", d)
    length = np.linalg.norm(d, axis=-1)
    return p0, safe_divide(d, length[..., None]), length


def ray_from_unit(p0, u, length):
    """Unit form -> parametric form: ``d = l·u``."""
    p0, u = _vectors("p0", p0), _vectors("u", u)
    return p0, np.asarray(length)[..., None] * u
