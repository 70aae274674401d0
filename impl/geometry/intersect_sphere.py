"""Sphere tests: sphere-sphere static and moving (13.13), sphere-AABB (13.14, Arvo),
sphere-plane static and moving (13.15).  Batched; ``t = inf`` and ``hit = False`` on a miss.

Moving tests take the displacement over the time step and return ``t`` in displacement units
(t = 1 is the end of the step); pass ``t_max`` to look beyond it.
"""

import numpy as np

from ._arrays import as_float, as_vectors, dot, safe_divide
from .closest import closest_point_on_aabb
from .intersect_ray import intersect_ray_sphere

__all__ = [
    "spheres_intersect",
    "intersect_moving_spheres",
    "sphere_intersects_aabb",
    "classify_sphere_plane",
    "intersect_moving_sphere_plane",
]


def spheres_intersect(c1, r1, c2, r2):
    """13.13 static test: ``|c2 - c1|² < (r1 + r2)²`` (touching spheres do not intersect)."""
    e = as_vectors("c2", c2) - as_vectors("c1", c1)
    return dot(e, e) < (as_float("r1", r1) + as_float("r2", r2)) ** 2


def intersect_moving_spheres(c1, r1, d1, c2, r2, d2, *, t_max=1.0):
    """13.13 moving spheres, displacements ``d1``, ``d2`` over the step -> ``(t, hit)``.

    Sphere 1 is held still and sphere 2 moves by ``d = d2 - d1``.  With unit ``u = d/|d|``,
    ``e = c1 - c2``, ``r = r1 + r2``: first contact at distance ``e·u - sqrt((e·u)² - e·e + r²)``
    along ``u``, i.e. ``t = distance/|d|`` (the book compares the distance against 1; the bound
    is ``|d|``, or 1 after dividing by ``|d|``, as here).  Overlapping or touching at the start
    (``|e| <= r``) gives ``t = 0``.  Never touching (negative radicand, moving apart, or no
    relative motion) is a miss.
    """
    c1, d1, c2, d2 = (as_vectors(n, v) for n, v in (("c1", c1), ("d1", d1), ("c2", c2), ("d2", d2)))
    r = as_float("r1", r1) + as_float("r2", r2)
    # The same equation as the ray-sphere test (13.12): the ray c2 + t·d against the sphere
    # (c1, r); only touching at the start (|e| = r exactly) is added as a t = 0 contact.
    t, hit = intersect_ray_sphere(c2, d2 - d1, c1, r, t_max=t_max)
    e = c1 - c2
    touching = dot(e, e) <= r**2
    return np.where(touching, 0.0, t), hit | touching


def sphere_intersects_aabb(center, radius, box_min, box_max):
    """13.14 (Arvo): the closest box point ``q`` to the centre; intersect iff ``|q - c|² < r²``."""
    center = as_vectors("center", center)
    e = closest_point_on_aabb(center, box_min, box_max) - center
    return dot(e, e) < as_float("radius", radius) ** 2


def classify_sphere_plane(n, d, center, radius):
    """Listing 13.2 ``classifySpherePlane`` for a unit ``n``: +1 entirely in front
    (``dist >= r``), -1 entirely behind (``dist <= -r``), 0 straddling; int8."""
    dist = dot(as_vectors("center", center), as_vectors("n", n)) - as_float("d", d)
    radius = as_float("radius", radius)
    return np.where(dist >= radius, 1, np.where(dist <= -radius, -1, 0)).astype(np.int8)


def intersect_moving_sphere_plane(center, radius, delta, n, d, *, t_max=1.0, both_sides=False):
    """Eq. 13.9: a sphere ``center + t·delta`` against the fixed plane ``p·n = d`` (unit ``n``)
    -> ``(t, hit)``, t in [0, t_max].

    Front approach (``delta·n < 0``): the first point to touch is ``c - r·n`` and
    ``t = (d - c·n + r)/(delta·n)``.  With ``both_sides`` a sphere behind the plane moving
    toward it (``delta·n > 0``) touches first with ``c + r·n``: ``t = (d - c·n - r)/(delta·n)``
    (**[DERIVED]**).  A sphere already straddling the plane gives ``t = 0``; moving away or
    parallel is a miss.
    """
    center, delta, n = as_vectors("center", center), as_vectors("delta", delta), as_vectors("n", n)
    radius, d = as_float("radius", radius), as_float("d", d)
    dist = dot(center, n) - d
    approach = dot(delta, n)
    straddling = np.abs(dist) < radius
    front = (approach < 0) & (dist >= radius)
    back = both_sides & (approach > 0) & (dist <= -radius)
    t_front = safe_divide(-dist + radius, approach, fill=np.inf)
    t_back = safe_divide(-dist - radius, approach, fill=np.inf)
    t = np.where(front, t_front, np.where(back, t_back, np.inf))
    hit = straddling | ((front | back) & (t <= t_max))
    return np.where(straddling, 0.0, np.where(hit, t, np.inf)), hit
