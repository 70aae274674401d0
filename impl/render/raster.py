"""Rasterisation (15.10), compiled: trivial reject by outcodes, Sutherland-Hodgman clipping of the
triangles that cross a clip plane (15.9.2), projection (eq. 15.6), screen-space culling (15.9.1),
coverage by edge functions at sample centres with a top-left fill rule, perspective-correct
barycentrics (1/w interpolated linearly, 15.6), a depth buffer on camera z (= clip w; the
non-linear z/w of eq. 15.4/15.5 lacks precision), scissor and the alpha test.
Deliberate departure: 15.5 stores z/w cleared to 1.0; this buffer stores camera z cleared to
+inf. z/w increases strictly with z inside the frustum, so the same surface wins; camera z is
linear (z/w gives the far half of the depth range under 2 % of its interval at n = 1, f = 101)
and +inf keeps "no surface" apart from a surface on the far plane.

Samples: the buffers are the NxN supersampled grid (W*N, H*N); sample (i, j) sits at pixel
coordinates ((i + 0.5)/N, (j + 0.5)/N), which for N = 1 are the pixel centres.

Fill rule: the triangle is oriented clockwise (y down); an edge a->b is *top* if it is horizontal
with b right of a, *left* if it goes up (b.y < a.y); a sample exactly on an edge belongs to the
triangle only for top and left edges. Edge functions are evaluated from the endpoint that sorts
first (by y, then x) and negated as needed, so the two triangles sharing an edge get exactly
opposite values: every sample of a shared edge is drawn exactly once.

Equal depths: the first triangle drawn wins (strict ``z < stored``).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from impl.render.clip import outcode, trivially_rejected
from impl.render.crossing import clipped_polygons
from impl.render.layout import (CULL_BACK, CULL_FRONT, MAX_CLIPPED_VERTICES, O_CULL, O_CUTOFF,
                                O_HAS_UV, O_MIRRORED, O_OPACITY, O_TEX, DrawnMarks, Fragments,
                                Geometry, Materials, SampleBuffers, Viewport)
from impl.render.texture import sample_rgba

__all__ = ["ROW_BAND", "edge_function", "fragment_alpha", "is_top_left", "rasterize"]

#: sample rows per band when the rows are shared out between threads: thread g of T draws the
#: bands b with b % T == g (interleaved, so a centred object keeps every thread busy)
ROW_BAND = 16
_ALL_ROWS = (1, 0)   # (row groups, this group): group 0 of 1 owns every row


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def edge_function(ax, ay, bx, by, px, py):
    """(b - a) x (p - a) in y-down screen space, exactly antisymmetric in a and b."""
    if ay > by or (ay == by and ax > bx):
        return -((ax - bx) * (py - by) - (ay - by) * (px - bx))
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def is_top_left(ax, ay, bx, by):
    """Top or left edge a->b of a clockwise (y-down) triangle."""
    dy = by - ay
    return dy < 0.0 or (dy == 0.0 and bx > ax)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def fragment_alpha(materials, obj, b0, b1, b2, ia, ib, ic, uvs, rgba):
    """alpha = opacity * texture alpha at the fragment (uv interpolated, or the barycentrics
    (b1, b2) of the listed index order when the mesh has no uvs)."""
    alpha = materials.obj_f[obj, O_OPACITY]
    tex = materials.obj_int[obj, O_TEX]
    if tex >= 0:
        if materials.obj_int[obj, O_HAS_UV] != 0:
            u = b0 * uvs[ia, 0] + b1 * uvs[ib, 0] + b2 * uvs[ic, 0]
            v = b0 * uvs[ia, 1] + b1 * uvs[ib, 1] + b2 * uvs[ic, 1]
        elif materials.obj_int[obj, O_MIRRORED] != 0:
            u, v = b2, b1
        else:
            u, v = b1, b2
        sample_rgba(materials.texels, materials.tex_info, tex, u, v, rgba)
        alpha *= rgba[3]
    return alpha


class ScreenVertices(NamedTuple):
    """Stage 1's per-vertex results: outcode (eq. 15.3), screen x, y in samples, 1/w."""
    codes: np.ndarray
    x: np.ndarray
    y: np.ndarray
    inv_w: np.ndarray


class Polygon(NamedTuple):
    """Scratch rows of one triangle's screen polygon (after clipping): screen x, y, 1/w and the
    barycentrics of the original triangle at each vertex."""
    x: np.ndarray
    y: np.ndarray
    inv_w: np.ndarray
    bary: np.ndarray


class Triangle(NamedTuple):
    """The triangle being drawn: its index, object, vertex indices, cull mode, alpha cutoff."""
    t: int
    obj: int
    ia: int
    ib: int
    ic: int
    cull: int
    cutoff: float


class RasterPass(NamedTuple):
    """One pass of the rasteriser: the viewport, the sample window (scissor in samples), the
    row group drawn (groups, this group), whether fragments are emitted (transparent) or
    written (opaque), the sample buffers and the fragment list."""
    viewport: Viewport
    window: np.ndarray
    rows: tuple
    emit: bool
    buf: SampleBuffers
    frags: Fragments


# -- stage 1, setup: outcodes (eq. 15.3) and the screen mapping (eq. 15.6) of every vertex -------
@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True)
def setup_vertices(clip, directx, wn, hn, screen, v0, v1):
    """Outcode, screen x, y (sample units) and 1/w of the clip-space vertices v0 <= v < v1.
    Returns how many of them are outside the view volume (outcode not 0)."""
    outside = 0
    for v in range(v0, v1):
        code = outcode(clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3], directx)
        screen.codes[v] = code
        outside += code != 0
        inv = 1.0 / clip[v, 3]
        screen.x[v] = (clip[v, 0] * inv * 0.5 + 0.5) * wn
        screen.y[v] = (0.5 - clip[v, 1] * inv * 0.5) * hn
        screen.inv_w[v] = inv
    return outside


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def signed_area(ax, ay, bx, by, cx, cy):
    """Twice the signed screen area; > 0 = clockwise on screen (y down) = front-facing."""
    return (bx - ax) * (cy - ay) - (cx - ax) * (by - ay)


# -- stage 3, cull (15.9.1) ----------------------------------------------------------------------
@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def culled(area, cull):
    """Degenerate or non-finite, or removed by the object's cull mode."""
    if not (area != 0.0 and math.isfinite(area)):
        return True
    return (cull == CULL_BACK and area < 0.0) or (cull == CULL_FRONT and area > 0.0)


# -- stage 2, clip: the screen polygon of one triangle (crossing ones: impl.render.crossing) ----
@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def load_inside(tri, screen, poly):
    """A triangle inside the view volume: its projected vertices, unclipped. Returns 3."""
    for k in range(3):
        v = tri.ia if k == 0 else (tri.ib if k == 1 else tri.ic)
        poly.x[k], poly.y[k], poly.inv_w[k] = screen.x[v], screen.y[v], screen.inv_w[v]
        for c in range(3):
            poly.bary[k, c] = 1.0 if c == k else 0.0
    return 3


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def load_clipped(clipped, t, poly):
    """A triangle crossing the view volume's planes: its screen polygon, clipped and projected
    before the scan (:mod:`impl.render.crossing`). Returns the vertex count, 0 when nothing is
    left or a vertex does not project to a finite point."""
    s = clipped.slot[t]
    n = clipped.count[s]
    for k in range(n):
        poly.x[k], poly.y[k], poly.inv_w[k] = clipped.x[s, k], clipped.y[s, k], clipped.inv_w[s, k]
        for c in range(3):
            poly.bary[k, c] = clipped.bary[s, k, c]
    return n


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def sample_rows(y0, y1, y2, window):
    """The sample rows [lo, hi] whose centres a screen triangle's y extent can cover."""
    lo = max(window[1], math.ceil(min(y0, y1, y2) - 0.5))     # int64, as in Python
    hi = min(window[3] - 1, math.floor(max(y0, y1, y2) - 0.5))
    return lo, hi


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def own_row(py, rows):
    """Sample row ``py`` belongs to row group ``rows[1]`` of ``rows[0]`` (interleaved bands of
    ROW_BAND rows; one group of one owns every row)."""
    return rows[0] == 1 or (py // ROW_BAND) % rows[0] == rows[1]


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def owns_any_row(lo, hi, rows):
    """Some row in [lo, hi] belongs to this row group."""
    if rows[0] == 1:
        return True
    for band in range(lo // ROW_BAND, hi // ROW_BAND + 1):
        if band % rows[0] == rows[1]:
            return lo <= hi
    return False


# -- stages 4-6, scan: coverage, depth test, fragment output -------------------------------------
@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def scan_triangle(tri, poly, i0, i1, i2, r1, r2, rpass, geometry, materials, nfrag, rgba):
    """Coverage of one clockwise screen triangle (polygon vertices i0, i1, i2) at the sample
    centres of the rows this pass owns (edge functions, top-left rule), the depth test on
    camera z, the alpha test, then the fragment output: write the sample buffers, or append to
    the fragment list when the pass emits. Depth and barycentrics come from the polygon's
    interpolation basis (0, r1, r2) (see :func:`interpolation_basis`). Returns the new fragment
    count."""
    buf, frags, window, emit = rpass.buf, rpass.frags, rpass.window, rpass.emit
    sx, sy, iw, bary = poly.x, poly.y, poly.inv_w, poly.bary
    wn = buf.depth.shape[1]
    x0, y0, x1, y1, x2, y2 = sx[i0], sy[i0], sx[i1], sy[i1], sx[i2], sy[i2]
    tl0 = is_top_left(x1, y1, x2, y2)
    tl1 = is_top_left(x2, y2, x0, y0)
    tl2 = is_top_left(x0, y0, x1, y1)
    px_lo = max(window[0], math.ceil(min(x0, x1, x2) - 0.5))
    px_hi = min(window[2] - 1, math.floor(max(x0, x1, x2) - 0.5))
    py_lo, py_hi = sample_rows(y0, y1, y2, window)
    for py in range(py_lo, py_hi + 1):
        if not own_row(py, rpass.rows):
            continue
        cy = py + 0.5
        for px in range(px_lo, px_hi + 1):
            cx = px + 0.5
            # coverage
            e0 = edge_function(x1, y1, x2, y2, cx, cy)
            if e0 < 0.0 or (e0 == 0.0 and not tl0):
                continue
            e1 = edge_function(x2, y2, x0, y0, cx, cy)
            if e1 < 0.0 or (e1 == 0.0 and not tl1):
                continue
            e2 = edge_function(x0, y0, x1, y1, cx, cy)
            if e2 < 0.0 or (e2 == 0.0 and not tl2):
                continue
            if not (i1 == r1 and i2 == r2):   # not the basis piece: the basis's own
                e0 = edge_function(sx[r1], sy[r1], sx[r2], sy[r2], cx, cy)
                e1 = edge_function(sx[r2], sy[r2], sx[0], sy[0], cx, cy)
                e2 = edge_function(sx[0], sy[0], sx[r1], sy[r1], cx, cy)
            # depth test on camera z = 1 / (interpolated 1/w)
            q0, q1, q2 = e0 * iw[0], e1 * iw[r1], e2 * iw[r2]
            s = q0 + q1 + q2
            if not s > 0.0:
                continue
            z = (e0 + e1 + e2) / s
            if not z < buf.depth[py, px]:
                continue
            # perspective-correct barycentrics of the original triangle (15.6), alpha test
            q0, q1, q2 = q0 / s, q1 / s, q2 / s
            ob1 = q0 * bary[0, 1] + q1 * bary[r1, 1] + q2 * bary[r2, 1]
            ob2 = q0 * bary[0, 2] + q1 * bary[r1, 2] + q2 * bary[r2, 2]
            if tri.cutoff > 0.0 or emit:
                ob0 = q0 * bary[0, 0] + q1 * bary[r1, 0] + q2 * bary[r2, 0]
                alpha = fragment_alpha(materials, tri.obj, ob0, ob1, ob2, tri.ia, tri.ib, tri.ic,
                                       geometry.uvs, rgba)
                if alpha < tri.cutoff:
                    continue
            # fragment output
            if emit:
                if nfrag < frags.sample.shape[0]:
                    frags.sample[nfrag] = py * wn + px
                    frags.tri[nfrag] = tri.t
                    frags.b1[nfrag] = ob1
                    frags.b2[nfrag] = ob2
                nfrag += 1
            else:
                buf.depth[py, px] = z
                buf.tri[py, px] = tri.t
                buf.b1[py, px] = ob1
                buf.b2[py, px] = ob2
    return nfrag


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def interpolation_basis(poly, n):
    """(r1, r2): the fan triangle (0, r1, r2) of largest area of the screen polygon, oriented
    clockwise. 1/w and b/w are affine in screen space over the whole polygon (15.6), so every fan
    piece gives the same depth and barycentrics exactly; but a piece of rounding-noise area (two
    clip vertices a few ulps apart where an edge crosses two clip planes at one point, a frustum
    corner) has noise for edge functions. So every piece interpolates with this one."""
    r1, r2 = 1, 2
    best = 0.0
    for f in range(1, n - 1):
        area = signed_area(poly.x[0], poly.y[0], poly.x[f], poly.y[f], poly.x[f + 1], poly.y[f + 1])
        if abs(area) > best:
            best = abs(area)
            r1, r2 = (f, f + 1) if area > 0.0 else (f + 1, f)
    return r1, r2


def sample_window(viewport, hn, wn) -> np.ndarray:
    """The scissor rectangle (pixels) in samples, clamped to the buffer: int64 x0, y0, x1, y1."""
    n_ss, scissor = viewport.n_ss, viewport.scissor
    return np.array([max(0, scissor[0] * n_ss), max(0, scissor[1] * n_ss),
                     min(wn, scissor[2] * n_ss), min(hn, scissor[3] * n_ss)], np.int64)


def new_polygon() -> Polygon:
    """Scratch rows for one triangle's screen polygon (:class:`Polygon`)."""
    n = MAX_CLIPPED_VERTICES
    return Polygon(np.empty(n), np.empty(n), np.empty(n), np.empty((n, 3)))


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True, _nrt=False)
def rasterize_rows(geometry, materials, tri_list, rpass, marks, screen, clipped, poly, rgba):
    """The triangles ``tri_list`` in order, drawn into the sample rows of the pass's row group
    (see :func:`rasterize`); ``screen``: the vertex setup, ``clipped``: the polygons of the
    triangles crossing a clip plane (:func:`impl.render.crossing.clipped_polygons`); a
    triangle is counted and marked by the group owning its first row (by group 0 when it was
    clipped); ``poly`` (a Polygon) and ``rgba`` (4,) are scratch.
    Returns (triangles counted, fragments). Compiled without reference counting (it allocates
    nothing): the arrays of the named tuples are read in the loop without atomic increments."""
    window, rows = rpass.window, rpass.rows
    tris = geometry.tris
    drawn = 0
    nfrag = 0
    for ti in range(tri_list.shape[0]):
        t = tri_list[ti]
        obj = geometry.tri_obj[t]
        tri = Triangle(t, obj, tris[t, 0], tris[t, 1], tris[t, 2], materials.obj_int[obj, O_CULL],
                       materials.obj_f[obj, O_CUTOFF])
        ca, cb, cc = screen.codes[tri.ia], screen.codes[tri.ib], screen.codes[tri.ic]
        if trivially_rejected(ca, cb, cc):
            continue
        if (ca | cb | cc) == 0:  # inside the view volume: no clipping, cull before any copying
            counts = True
            if rows[0] != 1:     # only another group's rows: skip before any work
                lo, hi = sample_rows(screen.y[tri.ia], screen.y[tri.ib], screen.y[tri.ic], window)
                counts = own_row(min(max(lo, window[1]), window[3] - 1), rows)
                if not counts and not owns_any_row(lo, hi, rows):
                    continue
            x, y = screen.x, screen.y
            area = signed_area(x[tri.ia], y[tri.ia], x[tri.ib], y[tri.ib], x[tri.ic], y[tri.ic])
            if culled(area, tri.cull):
                continue
            n = load_inside(tri, screen, poly)
        else:
            counts = rows[1] == 0
            n = load_clipped(clipped, t, poly)
            if n < 3:
                continue
        counted = not counts
        r1, r2 = interpolation_basis(poly, n)
        for f in range(1, n - 1):   # the screen polygon as a fan of triangles
            i0, i1, i2 = 0, f, f + 1
            area = signed_area(poly.x[i0], poly.y[i0], poly.x[i1], poly.y[i1], poly.x[i2], poly.y[i2])
            if culled(area, tri.cull):
                continue
            if area < 0.0:
                i1, i2 = i2, i1
            if not counted:
                drawn += 1
                counted = True
                marks.tri_used[t] = 1
                marks.vert_used[tri.ia] = 1
                marks.vert_used[tri.ib] = 1
                marks.vert_used[tri.ic] = 1
            nfrag = scan_triangle(tri, poly, i0, i1, i2, r1, r2, rpass, geometry, materials, nfrag,
                                  rgba)
    return drawn, nfrag


def new_screen_vertices(n) -> ScreenVertices:
    """Uninitialised stage-1 results for n vertices (filled by :func:`setup_vertices`)."""
    return ScreenVertices(np.empty(n, np.int64), np.empty(n), np.empty(n), np.empty(n))


def rasterize(geometry, materials, tri_list, viewport, buf, emit, frags, marks):
    """Rasterise the triangles ``tri_list`` (indices into ``geometry.tris``) in order.

    emit = False (opaque): depth-test and write the sample buffers ``buf`` (barycentrics of the
    hit w.r.t. vertices 1 and 2 of ``tris[t]``).
    emit = True (transparent): depth-test without writing and append fragments to ``frags``
    (sample index, triangle, b1, b2) in drawing order; returns the full count even when it
    exceeds their capacity (the caller then grows them and repeats).
    Returns (number of triangles that reached the rasteriser after cull and clip, fragments);
    those triangles and their vertices are marked 1 in ``marks`` (so that lighting is
    evaluated only where it can be seen, 15.8).
    Stages: setup (outcodes and projection of every vertex, once), then per triangle trivial
    reject, clip (only triangles crossing a plane; the others take the direct path), cull, and
    the scan of each fan triangle: coverage, depth test, fragment output. Plain Python around
    the two compiled stages (:func:`setup_vertices`, :func:`rasterize_rows`): a compiled wrapper
    would cost a compile of its own, with every stage it calls linked in and optimised again.
    """
    hn, wn = buf.depth.shape
    nv = geometry.clip.shape[0]
    screen = new_screen_vertices(nv)
    outside = setup_vertices(geometry.clip, viewport.directx, wn, hn, screen, 0, nv)
    clipped = clipped_polygons(geometry, tri_list, screen, viewport.directx, wn, hn, outside)
    rpass = RasterPass(viewport, sample_window(viewport, hn, wn), _ALL_ROWS, emit, buf, frags)
    return rasterize_rows(geometry, materials, tri_list, rpass, marks, screen, clipped, new_polygon(),
                          np.empty(4))
