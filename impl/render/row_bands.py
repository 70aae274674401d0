"""The opaque rasterisation pass (15.10) on several threads, bit-identical to the single-threaded
:func:`impl.render.raster.rasterize`: the sample rows are dealt out in interleaved bands of
``ROW_BAND`` rows (band b belongs to thread b % T), and each thread draws, in the pass's order,
only the triangles that can reach its bands. Every sample therefore sees the same triangles in
the same order as in one pass over all of them, so depth ties and the G-buffer come out alike.

Steps, each split over the threads: the vertex setup (outcodes and projection, over vertex
ranges); binning (over runs of the triangle list, twice as many runs as threads so that the
threads stay evenly loaded: trivial reject, cull and the triangle's sample rows, then the bands
it touches), which appends each triangle to one list per (run, thread) it reaches; then each
thread rasterises its lists of run 0, run 1, ... in turn into its own bands, which keeps the
pass's order. Binning costs one pass over the triangles split between the threads instead of
every thread walking all of them; it reads neither the triangle list when that is every
triangle in order nor the objects' cull modes when they are all alike.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from impl.render.crossing import clipped_polygons
from impl.render.layout import O_CULL, Fragments
from impl.render.raster import (ROW_BAND, RasterPass, culled, new_polygon, new_screen_vertices,
                                rasterize_rows, sample_rows, sample_window, setup_vertices,
                                signed_area, trivially_rejected)
from impl.render.threads import runs

__all__ = ["bin_triangles", "rasterize_threaded"]


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True, _nrt=False)
def bin_triangles(tris, tri_obj, obj_int, tri_list, every, cull, screen, window, threads, k0, k1, lists, counts):
    """Append each triangle of ``tri_list[k0:k1]`` (of triangles k0..k1 - 1 when ``every``: the
    list is every triangle in order, and is not read), in order, to ``lists[g]`` (``counts[g]`` =
    how many so far) for every thread g whose bands (b % threads == g) it can reach; rejected
    and culled triangles (never drawn) to none; ``cull`` = the cull mode of every object, or -1:
    each object's own. A triangle inside the view volume reaches the bands of the sample rows it
    can cover, or, covering none, the band of the thread that counts it (the owner of its first
    row, as :func:`impl.render.raster.rasterize_rows` decides); a triangle that needs clipping
    goes to every thread (its rows are known only after clipping)."""
    mask = threads - 1 if threads & (threads - 1) == 0 else -1     # b % threads as b & mask (no division)
    for k in range(k0, k1):
        t = k if every else tri_list[k]
        ia, ib, ic = tris[t, 0], tris[t, 1], tris[t, 2]
        ca, cb, cc = screen.codes[ia], screen.codes[ib], screen.codes[ic]
        lo_band, hi_band = 0, -1
        if trivially_rejected(ca, cb, cc):
            pass
        elif (ca | cb | cc) != 0:
            hi_band = threads - 1
        else:
            x, y = screen.x, screen.y
            mode = cull if cull >= 0 else obj_int[tri_obj[t], O_CULL]
            if not culled(signed_area(x[ia], y[ia], x[ib], y[ib], x[ic], y[ic]), mode):
                lo, hi = sample_rows(y[ia], y[ib], y[ic], window)
                if lo <= hi:     # at most `threads` consecutive bands: they already reach every thread
                    lo_band, hi_band = lo // ROW_BAND, min(hi // ROW_BAND, lo // ROW_BAND + threads - 1)
                else:
                    lo_band = hi_band = min(max(lo, window[1]), window[3] - 1) // ROW_BAND
        if hi_band >= lo_band:
            g = lo_band & mask if mask >= 0 else lo_band % threads
            for _ in range(hi_band - lo_band + 1):     # bands lo_band.. belong to g, g + 1, ...
                lists[g, counts[g]] = t
                counts[g] += 1
                g = g + 1 if g + 1 < threads else 0


def rasterize_threaded(geometry, materials, tri_list, viewport, buf, marks, pool, threads, every=False):
    """:func:`impl.render.raster.rasterize` of an opaque pass (``emit`` False) by ``threads``
    threads of ``pool`` running the GIL-free kernels; same buffers, marks and count. ``every``:
    ``tri_list`` is every triangle in index order (then not read). Returns (triangles drawn, 0)."""
    hn, wn = buf.depth.shape
    nv, nt = geometry.clip.shape[0], tri_list.shape[0]
    screen = new_screen_vertices(nv)
    outside = sum(pool.map(lambda r: setup_vertices(geometry.clip, viewport.directx, wn, hn, screen, r[0], r[1]),
                           runs(nv, threads)))
    clipped = clipped_polygons(geometry, tri_list, screen, viewport.directx, wn, hn, outside)
    window = sample_window(viewport, hn, wn)
    tri_runs = runs(nt, 2 * threads)    # more runs than threads: the binning work is unevenly spread
    # run p's triangles for thread g: lists[p, g, :counts[p, g]] (a run reaches a thread's list at
    # most once per triangle; untouched capacity is never paged in)
    lists = np.empty((len(tri_runs), threads, max(1, max(k1 - k0 for k0, k1 in tri_runs))), np.int64)
    counts = np.zeros((len(tri_runs), threads), np.int64)
    modes = materials.obj_int[:, O_CULL]
    cull = int(modes[0]) if len(modes) and bool(np.all(modes == modes[0])) else -1
    list(pool.map(lambda p: bin_triangles(geometry.tris, geometry.tri_obj, materials.obj_int, tri_list, every, cull,
                                          screen, window, threads, *tri_runs[p], lists[p], counts[p]),
                  range(len(tri_runs))))
    no_frags = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))

    def draw(g):        # thread g: run 0's triangles, then run 1's, ...: the pass's order
        rpass = RasterPass(viewport, window, (threads, g), False, buf, no_frags)
        poly, rgba = new_polygon(), np.empty(4)
        return sum(rasterize_rows(geometry, materials, lists[p, g, :counts[p, g]], rpass, marks, screen, clipped,
                                  poly, rgba)[0] for p in range(len(tri_runs)))

    return int(sum(pool.map(draw, range(threads)))), 0
