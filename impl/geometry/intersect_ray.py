"""Ray intersection tests: ray-plane (13.9), ray-sphere (13.12), and the book's scalar
ray-triangle function (13.16).  Batched ray-triangle and ray-AABB are in :mod:`.batched`;
the scalar ray-AABB test is :meth:`AABB3.ray_intersect`."""

import numpy as np

from . import _kernels
from ._arrays import as_float, as_vectors, dot, safe_divide
from .batched import _cull_code

__all__ = ["NO_INTERSECTION", "intersect_ray_plane", "intersect_ray_sphere", "ray_triangle_intersect"]

# The book's kNoIntersection (1e30) is inf here, so that "t < t_max" is always the hit test.
NO_INTERSECTION = np.inf


def intersect_ray_plane(p0, delta, n, d, *, t_max=1.0, front_only=False):
    """Eq. 13.6: ``t = (d - p0·n)/(delta·n)`` -> ``(t, hit)``; neither ``delta`` nor ``n`` needs
    to be unit.

    Hits need ``0 <= t <= t_max``.  ``delta·n = 0`` (parallel, including a ray lying in the
    plane, and a zero-length ray) is a miss.  ``front_only`` keeps only rays that approach the
    front side (``delta·n < 0``), as a one-sided (culling) test.  ``t = inf`` on a miss.
    """
    p0, delta, n = as_vectors("p0", p0), as_vectors("delta", delta), as_vectors("n", n)
    approach = dot(delta, n)
    t = safe_divide(as_float("d", d) - dot(p0, n), approach, fill=np.inf)
    hit = (approach != 0) & (t >= 0) & (t <= t_max)
    if front_only:
        hit &= approach < 0
    return np.where(hit, t, np.inf), hit


def intersect_ray_sphere(p0, delta, center, radius, *, t_max=1.0):
    """Eq. 13.8 (ref [15]) for the ray ``p0 + t·delta``, t in [0, t_max] -> ``(t, hit)``.

    With ``u = delta/|delta|``: ``e = c - p0``, ``a = e·u``, ``f = sqrt(r² - e·e + a²)``,
    first contact at distance ``a - f``, i.e. ``t = (a - f)/|delta|``.  A negative radicand is
    a miss (a tangent ray, radicand 0, hits).  An origin inside the sphere (``e·e < r²``) gives
    ``t = 0``, "already in contact" (as Woo's ray-box test does); a zero-length ray hits only
    then.  ``t = inf`` on a miss.
    """
    p0, delta, center = as_vectors("p0", p0), as_vectors("delta", delta), as_vectors("center", center)
    radius = as_float("radius", radius)
    length = np.linalg.norm(delta, axis=-1)
    u = safe_divide(delta, length[..., None])
    e = center - p0
    ee = dot(e, e)
    a = dot(e, u)
    radicand = radius**2 - ee + a**2
    distance = a - np.sqrt(np.maximum(radicand, 0.0))
    t = safe_divide(distance, length, fill=np.inf)
    inside = ee < radius**2
    hit = inside | ((length > 0) & (radicand >= 0) & (t >= 0) & (t <= t_max))
    return np.where(inside, 0.0, np.where(hit, t, np.inf)), hit


def ray_triangle_intersect(ray_org, ray_delta, p0, p1, p2, min_t=1.0, *, cull="back", barycentric=False):
    """13.16 ``rayTriangleIntersect``, one ray and one triangle, exactly as printed (Badouel).

    Returns the parametric ``t`` in [0, min_t] of the hit, or ``inf`` (the book's 1e30) if
    the ray misses, approaches the back face, is parallel, or the triangle/ray is degenerate
    or has NaNs.  ``min_t`` is the closest hit so far (start with 1.0).  With
    ``barycentric=True`` returns ``(t, (gamma, alpha, beta))``, the weights of p0, p1, p2.
    ``cull`` as in :func:`.batched.intersect_rays_triangles` (default: the book's front only).
    """
    cull_code = _cull_code(cull)
    values = [as_vectors(n, v) for n, v in (("ray_org", ray_org), ("ray_delta", ray_delta), ("p0", p0), ("p1", p1), ("p2", p2))]
    if any(v.shape != (3,) for v in values):
        raise ValueError(
            f"ray_triangle_intersect takes single 3-vectors, got shapes {[v.shape for v in values]}; "
            "use impl.geometry.intersect_rays_triangles for batches."
        )
    flat = [float(x) for v in values for x in v]
    t, alpha, beta = _kernels.book_ray_triangle(*flat, float(min_t), cull_code)
    if barycentric:
        return t, ((1.0 - alpha - beta) if t < np.inf else 0.0, alpha, beta)
    return t
