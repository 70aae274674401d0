"""The opaque rasterisation pass (15.10) on several threads, bit-identical to the single-threaded
:func:`impl.render.raster.rasterize`: the sample rows are dealt out in interleaved bands of
``ROW_BAND`` rows (band b belongs to thread b % T), and each thread draws, in the pass's order,
only the triangles that can reach its bands. Every sample therefore sees the same triangles in
the same order as in one pass over all of them, so depth ties and the G-buffer come out alike.

Steps, each split over the threads: the vertex setup (outcodes and projection, over vertex
ranges); binning (over runs of the triangle list: trivial reject, cull and the triangle's sample
rows, then the bands it touches), an exclusive prefix sum of the per-run counts, and the scatter
of each run's triangles into every thread's list (so each list keeps the pass's order); then the
rasterisation of each thread's list into its own bands. Binning costs one pass over the
triangles split between the threads instead of every thread walking all of them.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from impl.render.layout import O_CULL, Fragments
from impl.render.raster import (ROW_BAND, RasterPass, culled, new_polygon, new_screen_vertices,
                                rasterize_rows, sample_rows, sample_window, setup_vertices,
                                signed_area, trivially_rejected)

__all__ = ["bin_triangles", "rasterize_threaded", "scatter_bins"]


@njit(cache=True, error_model="numpy", nogil=True, _nrt=False)
def bin_triangles(tris, tri_obj, obj_int, tri_list, screen, window, threads, k0, k1, first, last, counts):
    """The bands of the triangles ``tri_list[k0:k1]`` as ``first[k]..last[k]`` (empty when
    ``last < first``: rejected or culled, never drawn), and ``counts[g]`` += 1 for each thread g
    whose bands b (b % threads == g) that range reaches. A triangle inside the view volume gets
    the bands of the sample rows it can cover, or, covering none, the band of the thread that
    counts it (the owner of its first row, as :func:`impl.render.raster.rasterize_rows` decides);
    a triangle that needs clipping goes to every thread (its rows are known only after
    clipping). At most ``threads`` consecutive bands are kept: they already reach every thread."""
    for k in range(k0, k1):
        t = tri_list[k]
        ia, ib, ic = tris[t, 0], tris[t, 1], tris[t, 2]
        ca, cb, cc = screen.codes[ia], screen.codes[ib], screen.codes[ic]
        lo_band, hi_band = 0, -1
        if trivially_rejected(ca, cb, cc):
            pass
        elif (ca | cb | cc) != 0:
            hi_band = threads - 1
        else:
            x, y = screen.x, screen.y
            if not culled(signed_area(x[ia], y[ia], x[ib], y[ib], x[ic], y[ic]), obj_int[tri_obj[t], O_CULL]):
                lo, hi = sample_rows(y[ia], y[ib], y[ic], window)
                if lo <= hi:
                    lo_band, hi_band = lo // ROW_BAND, min(hi // ROW_BAND, lo // ROW_BAND + threads - 1)
                else:
                    lo_band = hi_band = min(max(lo, window[1]), window[3] - 1) // ROW_BAND
        first[k], last[k] = lo_band, hi_band
        for band in range(lo_band, hi_band + 1):
            counts[band % threads] += 1


@njit(cache=True, error_model="numpy", nogil=True, _nrt=False)
def scatter_bins(tri_list, first, last, threads, k0, k1, starts, out):
    """Append each triangle of ``tri_list[k0:k1]`` to the list of every thread its bands
    ``first[k]..last[k]`` reach: ``out[starts[g]]``, then ``starts[g]`` += 1 (in list order)."""
    for k in range(k0, k1):
        for band in range(first[k], last[k] + 1):
            g = band % threads
            out[starts[g]] = tri_list[k]
            starts[g] += 1


def _runs(n, parts):
    return [(p * n // parts, (p + 1) * n // parts) for p in range(parts)]


def rasterize_threaded(geometry, materials, tri_list, viewport, buf, marks, pool, threads):
    """:func:`impl.render.raster.rasterize` of an opaque pass (``emit`` False) by ``threads``
    threads of ``pool`` running the GIL-free kernels; same buffers, marks and count. Returns
    (triangles drawn, 0)."""
    hn, wn = buf.depth.shape
    nv, nt = geometry.clip.shape[0], tri_list.shape[0]
    screen = new_screen_vertices(nv)
    list(pool.map(lambda r: setup_vertices(geometry.clip, viewport.directx, wn, hn, screen, r[0], r[1]),
                  _runs(nv, threads)))
    window = sample_window(viewport, hn, wn)
    first, last = np.empty(nt, np.int32), np.empty(nt, np.int32)
    runs = _runs(nt, threads)
    counts = np.zeros((threads, threads), np.int64)          # (run, thread)
    list(pool.map(lambda p: bin_triangles(geometry.tris, geometry.tri_obj, materials.obj_int, tri_list, screen,
                                          window, threads, runs[p][0], runs[p][1], first, last, counts[p]),
                  range(threads)))
    totals = counts.sum(axis=0)
    base = np.concatenate([[0], np.cumsum(totals)[:-1]])     # where each thread's list starts
    starts = base + np.cumsum(counts, axis=0) - counts       # where each run writes into it
    out = np.empty(int(totals.sum()), np.int64)
    list(pool.map(lambda p: scatter_bins(tri_list, first, last, threads, runs[p][0], runs[p][1], starts[p], out),
                  range(threads)))
    no_frags = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))
    drawn = pool.map(lambda g: rasterize_rows(geometry, materials, out[base[g]:base[g] + totals[g]],
                                              RasterPass(viewport, window, (threads, g), False, buf, no_frags),
                                              marks, screen, new_polygon(), np.empty(4))[0], range(threads))
    return int(sum(drawn)), 0
