"""Stage 2 of the rasteriser (15.9.2, 15.10): the triangles of a pass that cross a plane of the
view volume, clipped (Sutherland-Hodgman, :func:`impl.render.clip.clip_homogeneous`, carrying the
barycentrics of the triangle's corners) and projected (eq. 15.6) once per pass, before the scan.

The scan (:func:`impl.render.raster.rasterize_rows`) then reads each such triangle's screen
polygon from these tables in its drawing order. Kept out of the scan's kernel so that the
clipper is compiled only the first time a frame has a vertex outside the view volume: a scene
entirely inside it (most of them) never compiles it. Every thread of a banded pass reads the
same polygons (each was clipped once, not once per thread).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from impl.render.clip import clip_homogeneous, trivially_rejected
from impl.render.layout import MAX_CLIPPED_VERTICES

__all__ = ["ClippedPolygons", "clip_crossing", "clipped_polygons"]


class ClippedPolygons(NamedTuple):
    """The screen polygons of a pass's triangles that cross a clip plane: polygon k has
    ``count[k]`` vertices (0 when nothing is left, or a vertex does not project to a finite
    point) with screen x, y (sample units), 1/w and the barycentrics of the original triangle's
    corners; ``slot[t]`` is triangle t's polygon, -1 for a triangle that needs no clipping
    (``slot`` is empty when no triangle of the pass crosses a plane)."""
    slot: np.ndarray        # (T,) int64
    count: np.ndarray       # (K,) int64
    x: np.ndarray           # (K, MAX_CLIPPED_VERTICES) float64
    y: np.ndarray
    inv_w: np.ndarray
    bary: np.ndarray        # (K, MAX_CLIPPED_VERTICES, 3) float64


def _no_polygons() -> ClippedPolygons:
    m = MAX_CLIPPED_VERTICES
    return ClippedPolygons(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, m)), np.zeros((0, m)),
                           np.zeros((0, m)), np.zeros((0, m, 3)))


#: the tables of a pass none of whose triangles crosses a clip plane
NO_POLYGONS = _no_polygons()


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def clip_crossing(clip, tris, tri_list, codes, directx, wn, hn):
    """:class:`ClippedPolygons` of the triangles of ``tri_list`` whose vertices (outcodes
    ``codes``, eq. 15.3) are not all inside the view volume but not trivially outside it either:
    each clipped against the six planes with its corners' barycentrics carried along, then
    projected to the (wn, hn) sample grid."""
    slot = np.empty(tris.shape[0], np.int64)
    for t in range(tris.shape[0]):
        slot[t] = -1
    k = 0
    for ti in range(tri_list.shape[0]):
        t = tri_list[ti]
        ca, cb, cc = codes[tris[t, 0]], codes[tris[t, 1]], codes[tris[t, 2]]
        if (ca | cb | cc) != 0 and not trivially_rejected(ca, cb, cc):
            slot[t] = k
            k += 1
    m = MAX_CLIPPED_VERTICES
    out = ClippedPolygons(slot, np.zeros(k, np.int64), np.empty((k, m)), np.empty((k, m)), np.empty((k, m)),
                          np.empty((k, m, 3)))
    rows, scratch, dist = np.empty((m, 7)), np.empty((m, 7)), np.empty(m)
    for ti in range(tri_list.shape[0]):
        t = tri_list[ti]
        s = slot[t]
        if s < 0:
            continue
        for corner in range(3):
            v = tris[t, corner]
            for c in range(4):
                rows[corner, c] = clip[v, c]
            for c in range(3):
                rows[corner, 4 + c] = 1.0 if c == corner else 0.0
        n = clip_homogeneous(rows, tris.shape[1], scratch, dist, directx)   # not a literal 3: one
        # specialisation of the clipper, shared with clip_to_view_volume's int
        if n < 3:
            continue
        ok = True
        for j in range(n):
            inv = 1.0 / rows[j, 3]
            out.x[s, j] = (rows[j, 0] * inv * 0.5 + 0.5) * wn
            out.y[s, j] = (0.5 - rows[j, 1] * inv * 0.5) * hn
            out.inv_w[s, j] = inv
            for c in range(3):
                out.bary[s, j, c] = rows[j, 4 + c]
            if not (math.isfinite(out.x[s, j]) and math.isfinite(out.y[s, j]) and inv > 0.0):
                ok = False
        out.count[s] = n if ok else 0
    return out


def clipped_polygons(geometry, tri_list, screen, directx, wn, hn, outside) -> ClippedPolygons:
    """The :class:`ClippedPolygons` of a pass over ``tri_list`` whose vertex setup (``screen``,
    :func:`impl.render.raster.setup_vertices`) found ``outside`` vertices off the view volume
    (none: no triangle needs clipping, and the clipper is not run, nor compiled)."""
    if not outside:
        return NO_POLYGONS
    return clip_crossing(geometry.clip, geometry.tris, tri_list, screen.codes, directx, wn, hn)
