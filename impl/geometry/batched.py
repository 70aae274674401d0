"""Batched ray queries for the renderer and the visibility code (compiled numba loops).

Rays follow the book: ``p(t) = org + t·delta`` with ``t`` in [0, t_max] (``t_max = 1`` is the
book's directed segment; pass ``np.inf`` for a half-line, or a unit ``delta`` and its length).
Results hold ``t = inf`` on a miss and a boolean ``hit`` mask; nothing raises on a miss.
"""

from typing import NamedTuple

import numpy as np

from . import _kernels
from ._arrays import as_vectors

__all__ = [
    "CULL_MODES",
    "TriangleHits",
    "NearestTriangleHits",
    "BoxHits",
    "intersect_rays_triangles",
    "nearest_triangle_hits",
    "intersect_rays_aabbs",
]

CULL_MODES = {"back": _kernels.CULL_BACK, "front": _kernels.CULL_FRONT, "none": _kernels.CULL_NONE}


class TriangleHits(NamedTuple):
    """Pairwise ray-triangle results, shape = broadcast shape of the inputs."""

    t: np.ndarray  # ray parameter of the hit, inf on a miss
    hit: np.ndarray  # t < inf
    b1: np.ndarray  # barycentric weight of v1 (0 on a miss)
    b2: np.ndarray  # barycentric weight of v2; v0's weight is 1 - b1 - b2


class NearestTriangleHits(NamedTuple):
    """Nearest hit of each ray over a set of triangles, shape = the rays' leading shape."""

    t: np.ndarray
    hit: np.ndarray
    index: np.ndarray  # index of the nearest triangle, -1 on a miss (int64)
    b1: np.ndarray
    b2: np.ndarray


class BoxHits(NamedTuple):
    """Pairwise ray-AABB results."""

    t: np.ndarray  # entry parameter, 0 if the origin is inside, inf on a miss
    hit: np.ndarray
    normal: np.ndarray  # outward normal of the entered face; -delta/|delta| if inside; 0 on a miss


def _cull_code(cull):
    if cull not in CULL_MODES:
        raise ValueError(f"Expected cull to be one of {sorted(CULL_MODES)}, got {cull!r}.")
    return CULL_MODES[cull]


def _flat(array, shape):
    """``array`` broadcast to ``shape + (3,)``, as a writable C-contiguous (N, 3) float64 array
    (a view when it already is one, so that one compiled specialisation serves every call)."""
    if array.shape != shape + (3,):
        array = np.broadcast_to(array, shape + (3,))
    flat = array.reshape(-1, 3)
    if flat.dtype != np.float64 or not flat.flags.c_contiguous or not flat.flags.writeable:
        flat = np.array(flat, dtype=np.float64, order="C")
    return flat


def _leading_shape(arrays, t_max=0.0):
    """Broadcast shape of the arrays' leading axes (and of ``t_max``)."""
    return np.broadcast(*(a[..., 0] for a in arrays), np.asarray(t_max)).shape


def _t_max(t_max, shape):
    t_max = np.asarray(t_max, dtype=np.float64)
    if t_max.ndim == 0:
        return np.full(int(np.prod(shape)), float(t_max))
    return np.array(np.broadcast_to(t_max, shape), dtype=np.float64).ravel()


def intersect_rays_triangles(origins, deltas, v0, v1, v2, *, t_max=1.0, cull="back"):
    """Ray k against triangle k for broadcast inputs (..., 3): the book's 13.16 algorithm.

    Triangles are clockwise seen from their front (left-handed).  ``cull="back"`` (the book)
    reports front-face hits only, ``"front"`` back-face hits only, ``"none"`` both.
    Degenerate triangles, zero-length rays and rays in the triangle's plane miss; NaN inputs
    miss.  Use ``origins[:, None]`` against ``v0[None, :]`` for all rays x all triangles.
    """
    arrays = [as_vectors(n, v) for n, v in (("origins", origins), ("deltas", deltas), ("v0", v0), ("v1", v1), ("v2", v2))]
    shape = _leading_shape(arrays, t_max)
    flat = [_flat(a, shape) for a in arrays]
    min_t = _t_max(t_max, shape)
    n = min_t.size
    t, b1, b2 = np.empty(n), np.empty(n), np.empty(n)
    _kernels.rays_triangles_pairs(*flat, min_t, _cull_code(cull), t, b1, b2)
    t = t.reshape(shape)
    return TriangleHits(t, np.isfinite(t), b1.reshape(shape), b2.reshape(shape))


def nearest_triangle_hits(origins, deltas, v0, v1, v2, *, t_max=1.0, cull="back"):
    """Each ray (..., 3) against every triangle (T, 3) (given by its vertices ``v0, v1, v2``):
    the nearest hit, found with the book's shrinking ``minT`` (13.16).

    Brute force, O(rays x triangles): meant for picking, occlusion queries and tests, not as a
    substitute for a spatial structure.
    """
    origins, deltas = as_vectors("origins", origins), as_vectors("deltas", deltas)
    tris = [as_vectors(n, v) for n, v in (("v0", v0), ("v1", v1), ("v2", v2))]
    if any(v.ndim != 2 for v in tris) or len({v.shape for v in tris}) != 1:
        raise ValueError(
            f"Expected v0, v1, v2 of one shape (T, 3), got {[v.shape for v in tris]}."
        )
    shape = _leading_shape((origins, deltas), t_max)
    org, delta = _flat(origins, shape), _flat(deltas, shape)
    min_t = _t_max(t_max, shape)
    n = min_t.size
    t, index, b1, b2 = np.empty(n), np.empty(n, np.int64), np.empty(n), np.empty(n)
    a, b, c = (_flat(v, v.shape[:1]) for v in tris)
    _kernels.rays_nearest_triangle(org, delta, a, b, c, min_t, _cull_code(cull), t, index, b1, b2)
    t = t.reshape(shape)
    return NearestTriangleHits(t, np.isfinite(t), index.reshape(shape), b1.reshape(shape), b2.reshape(shape))


def intersect_rays_aabbs(origins, deltas, box_min, box_max):
    """Ray k against box k for broadcast inputs (..., 3): Woo's test (13.17), t in [0, 1].

    An origin inside the box gives ``t = 0`` (normal ``-delta`` normalised).  A hit beyond
    ``t = 1`` is a miss; to test a half-line pass a long ``delta``.
    """
    arrays = [as_vectors(n, v) for n, v in (("origins", origins), ("deltas", deltas), ("box_min", box_min), ("box_max", box_max))]
    shape = _leading_shape(arrays)
    flat = [_flat(a, shape) for a in arrays]
    n = flat[0].shape[0]
    t, normal = np.empty(n), np.empty((n, 3))
    _kernels.rays_boxes_pairs(*flat, t, normal)
    t = t.reshape(shape)
    return BoxHits(t, np.isfinite(t), normal.reshape(shape + (3,)))
