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

import numpy as np
from numba import njit

from impl.render.clip import clip_homogeneous, outcode
from impl.render.texture import sample_rgba

# columns of the per-object integer table
O_CULL, O_TEX, O_HAS_UV, O_SHADING, O_MIRRORED, O_PATTERN = 0, 1, 2, 3, 4, 5
OBJ_INT_COLUMNS = 6
# columns of the per-object float table
O_DIFFUSE, O_SPECULAR, O_SHININESS, O_OPACITY, O_CUTOFF = 0, 3, 6, 7, 8
OBJ_FLOAT_COLUMNS = 9


@njit(cache=True, error_model="numpy")
def edge_function(ax, ay, bx, by, px, py):
    """(b - a) x (p - a) in y-down screen space, exactly antisymmetric in a and b."""
    if ay > by or (ay == by and ax > bx):
        return -((ax - bx) * (py - by) - (ay - by) * (px - bx))
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


@njit(cache=True, error_model="numpy")
def is_top_left(ax, ay, bx, by):
    """Top or left edge a->b of a clockwise (y-down) triangle."""
    dy = by - ay
    return dy < 0.0 or (dy == 0.0 and bx > ax)


@njit(cache=True, error_model="numpy")
def fragment_alpha(obj, b0, b1, b2, ia, ib, ic, obj_int, obj_f, uvs, texels, tex_info, rgba):
    """alpha = opacity * texture alpha at the fragment (uv interpolated, or the barycentrics
    (b1, b2) of the listed index order when the mesh has no uvs)."""
    alpha = obj_f[obj, O_OPACITY]
    tex = obj_int[obj, O_TEX]
    if tex >= 0:
        if obj_int[obj, O_HAS_UV] != 0:
            u = b0 * uvs[ia, 0] + b1 * uvs[ib, 0] + b2 * uvs[ic, 0]
            v = b0 * uvs[ia, 1] + b1 * uvs[ib, 1] + b2 * uvs[ic, 1]
        elif obj_int[obj, O_MIRRORED] != 0:
            u, v = b2, b1
        else:
            u, v = b1, b2
        sample_rgba(texels, tex_info, tex, u, v, rgba)
        alpha *= rgba[3]
    return alpha


@njit(cache=True, error_model="numpy")
def rasterize(clip, tris, tri_list, tri_obj, obj_int, obj_f, uvs, texels, tex_info, directx,
              n_ss, scissor, depth, tri_buf, b1_buf, b2_buf, emit, frag_sample, frag_tri,
              frag_b1, frag_b2, tri_used, vert_used):
    """Rasterise the triangles ``tri_list`` (indices into ``tris``) in order.

    emit = False (opaque): depth-test and write ``depth`` / ``tri_buf`` / ``b1_buf`` /
    ``b2_buf`` (barycentrics of the hit w.r.t. vertices 1 and 2 of ``tris[t]``).
    emit = True (transparent): depth-test without writing and append fragments
    (sample index, triangle, b1, b2) in drawing order; returns the full count even when it
    exceeds the capacity of the ``frag_*`` arrays (the caller then grows them and repeats).
    Returns (number of triangles that reached the rasteriser after cull and clip, fragments);
    those triangles and their vertices are marked 1 in ``tri_used`` / ``vert_used`` (so that
    lighting is evaluated only where it can be seen, 15.8).
    ``scissor`` = (x0, y0, x1, y1) in pixels. Non-finite vertices drop the triangle.
    Vertices inside the view volume are projected once; triangles with all three inside take
    the direct path, the others are clipped (15.9.2) and fanned.
    """
    hn, wn = depth.shape
    window = np.empty(4, np.int64)
    window[0], window[1] = max(0, scissor[0] * n_ss), max(0, scissor[1] * n_ss)
    window[2], window[3] = min(wn, scissor[2] * n_ss), min(hn, scissor[3] * n_ss)
    nv = clip.shape[0]
    codes = np.empty(nv, np.int64)
    vx = np.empty(nv)
    vy = np.empty(nv)
    vw = np.empty(nv)
    for v in range(nv):
        codes[v] = outcode(clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3], directx)
        inv = 1.0 / clip[v, 3]
        vx[v] = (clip[v, 0] * inv * 0.5 + 0.5) * wn
        vy[v] = (0.5 - clip[v, 1] * inv * 0.5) * hn
        vw[v] = inv
    poly = np.empty((16, 7))
    scratch = np.empty((16, 7))
    dist = np.empty(16)
    sx = np.empty(16)
    sy = np.empty(16)
    iw = np.empty(16)
    bary = np.empty((16, 3))
    rgba = np.empty(4)
    drawn = 0
    nfrag = 0
    for ti in range(tri_list.shape[0]):
        t = tri_list[ti]
        obj = tri_obj[t]
        cull = obj_int[obj, O_CULL]
        cutoff = obj_f[obj, O_CUTOFF]
        ia, ib, ic = tris[t, 0], tris[t, 1], tris[t, 2]
        ca, cb, cc = codes[ia], codes[ib], codes[ic]
        if (ca & cb & cc) != 0 or ca == 63 or cb == 63 or cc == 63:
            continue
        if (ca | cb | cc) == 0:  # inside the view volume: no clipping, cull before any copying
            area = (vx[ib] - vx[ia]) * (vy[ic] - vy[ia]) - (vx[ic] - vx[ia]) * (vy[ib] - vy[ia])
            if not (area != 0.0 and math.isfinite(area)):
                continue
            if (cull == 1 and area < 0.0) or (cull == 2 and area > 0.0):
                continue
            for k in range(3):
                v = ia if k == 0 else (ib if k == 1 else ic)
                sx[k], sy[k], iw[k] = vx[v], vy[v], vw[v]
                for c in range(3):
                    bary[k, c] = 1.0 if c == k else 0.0
            n = 3
        else:
            for k in range(3):
                v = ia if k == 0 else (ib if k == 1 else ic)
                for c in range(4):
                    poly[k, c] = clip[v, c]
                for c in range(3):
                    poly[k, 4 + c] = 1.0 if c == k else 0.0
            n = clip_homogeneous(poly, 3, scratch, dist, directx)
            if n < 3:
                continue
            ok = True
            for k in range(n):
                inv = 1.0 / poly[k, 3]
                sx[k] = (poly[k, 0] * inv * 0.5 + 0.5) * wn
                sy[k] = (0.5 - poly[k, 1] * inv * 0.5) * hn
                iw[k] = inv
                for c in range(3):
                    bary[k, c] = poly[k, 4 + c]
                if not (math.isfinite(sx[k]) and math.isfinite(sy[k]) and inv > 0.0):
                    ok = False
            if not ok:
                continue
        counted = False
        for f in range(1, n - 1):
            i0, i1, i2 = 0, f, f + 1
            area = (sx[i1] - sx[i0]) * (sy[i2] - sy[i0]) - (sx[i2] - sx[i0]) * (sy[i1] - sy[i0])
            if not (area != 0.0 and math.isfinite(area)):
                continue
            if (cull == 1 and area < 0.0) or (cull == 2 and area > 0.0):
                continue
            if area < 0.0:
                i1, i2 = i2, i1
            if not counted:
                drawn += 1
                counted = True
                tri_used[t] = 1
                vert_used[ia] = 1
                vert_used[ib] = 1
                vert_used[ic] = 1
            x0, y0, x1, y1, x2, y2 = sx[i0], sy[i0], sx[i1], sy[i1], sx[i2], sy[i2]
            tl0 = is_top_left(x1, y1, x2, y2)
            tl1 = is_top_left(x2, y2, x0, y0)
            tl2 = is_top_left(x0, y0, x1, y1)
            px_lo = max(window[0], int(math.ceil(min(x0, x1, x2) - 0.5)))
            px_hi = min(window[2] - 1, int(math.floor(max(x0, x1, x2) - 0.5)))
            py_lo = max(window[1], int(math.ceil(min(y0, y1, y2) - 0.5)))
            py_hi = min(window[3] - 1, int(math.floor(max(y0, y1, y2) - 0.5)))
            for py in range(py_lo, py_hi + 1):
                cy = py + 0.5
                for px in range(px_lo, px_hi + 1):
                    cx = px + 0.5
                    e0 = edge_function(x1, y1, x2, y2, cx, cy)
                    if e0 < 0.0 or (e0 == 0.0 and not tl0):
                        continue
                    e1 = edge_function(x2, y2, x0, y0, cx, cy)
                    if e1 < 0.0 or (e1 == 0.0 and not tl1):
                        continue
                    e2 = edge_function(x0, y0, x1, y1, cx, cy)
                    if e2 < 0.0 or (e2 == 0.0 and not tl2):
                        continue
                    q0, q1, q2 = e0 * iw[i0], e1 * iw[i1], e2 * iw[i2]
                    s = q0 + q1 + q2
                    if not s > 0.0:
                        continue
                    z = (e0 + e1 + e2) / s
                    if not z < depth[py, px]:
                        continue
                    q0, q1, q2 = q0 / s, q1 / s, q2 / s
                    ob1 = q0 * bary[i0, 1] + q1 * bary[i1, 1] + q2 * bary[i2, 1]
                    ob2 = q0 * bary[i0, 2] + q1 * bary[i1, 2] + q2 * bary[i2, 2]
                    if cutoff > 0.0 or emit:
                        ob0 = q0 * bary[i0, 0] + q1 * bary[i1, 0] + q2 * bary[i2, 0]
                        alpha = fragment_alpha(obj, ob0, ob1, ob2, ia, ib, ic, obj_int, obj_f,
                                               uvs, texels, tex_info, rgba)
                        if alpha < cutoff:
                            continue
                    if emit:
                        if nfrag < frag_sample.shape[0]:
                            frag_sample[nfrag] = py * wn + px
                            frag_tri[nfrag] = t
                            frag_b1[nfrag] = ob1
                            frag_b2[nfrag] = ob2
                        nfrag += 1
                    else:
                        depth[py, px] = z
                        tri_buf[py, px] = t
                        b1_buf[py, px] = ob1
                        b2_buf[py, px] = ob2
    return drawn, nfrag
