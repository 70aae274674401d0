"""Camera->clip matrices (15.3.3, eq. 15.4 OpenGL style and eq. 15.5 DirectX style), outcodes
against the six clip planes (eq. 15.3) and Sutherland-Hodgman polygon clipping (15.9.2).

Clip space (row vectors, ``[x y z 1] @ M``): inside iff -w <= x, y <= w and -w <= z <= w (OpenGL)
or 0 <= z <= w (DirectX). Both styles describe the same near and far planes (camera z = n and
z = f), so they clip identically and differ only in the stored z/w.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

CLIP_STYLES = ("opengl", "directx")

# Outcode bits (eq. 15.3); a triangle whose three codes AND to non-zero is trivially outside.
LEFT, RIGHT, BOTTOM, TOP, NEAR, FAR = 1, 2, 4, 8, 16, 32
#: the outcode of a non-finite point: every bit set, outside everything
NON_FINITE = LEFT | RIGHT | BOTTOM | TOP | NEAR | FAR


def clip_matrix(zoom_x: float, zoom_y: float, near: float, far: float,
                style: str = "opengl") -> np.ndarray:
    """Eq. 15.4 (``style="opengl"``: z/w = -1 at z = near, +1 at z = far) or eq. 15.5
    (``"directx"``: z/w = 0 at near, 1 at far). Row-vector layout, w_clip = camera z."""
    if style not in CLIP_STYLES:
        raise ValueError(f"clip_matrix: expected style in {CLIP_STYLES}, got {style!r}")
    if not 0.0 < near < far:
        raise ValueError(f"clip_matrix: expected 0 < near < far, got near={near}, far={far}")
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1], m[2, 3] = zoom_x, zoom_y, 1.0
    if style == "opengl":
        m[2, 2], m[3, 2] = (far + near) / (far - near), 2.0 * near * far / (near - far)
    else:
        m[2, 2], m[3, 2] = far / (far - near), near * far / (near - far)
    return m


def outcodes(clip: np.ndarray, style: str = "opengl") -> np.ndarray:
    """Eq. 15.3 outcodes of clip-space points ``(..., 4)`` as int32 bit masks (LEFT ... FAR).
    Non-finite coordinates get every bit set (the point is outside everything)."""
    clip = np.asarray(clip, dtype=np.float64)
    x, y, z, w = np.moveaxis(clip, -1, 0)
    near_dist = z if style == "directx" else z + w
    code = ((x < -w) * LEFT | (x > w) * RIGHT | (y < -w) * BOTTOM | (y > w) * TOP
            | (near_dist < 0) * NEAR | (z > w) * FAR).astype(np.int32)
    return np.where(np.all(np.isfinite(clip), axis=-1), code, np.int32(NON_FINITE)).astype(np.int32)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def outcode(x, y, z, w, directx):
    """Eq. 15.3 outcode of one clip-space point (the compiled twin of ``outcodes``)."""
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z) and math.isfinite(w)):
        return NON_FINITE
    code = 0
    if x < -w:
        code |= LEFT
    if x > w:
        code |= RIGHT
    if y < -w:
        code |= BOTTOM
    if y > w:
        code |= TOP
    if (z < 0.0) if directx else (z < -w):
        code |= NEAR
    if z > w:
        code |= FAR
    return code


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def trivially_rejected(ca, cb, cc):
    """All three vertices outside one clip plane, or a vertex not finite (15.9.2)."""
    return (ca & cb & cc) != 0 or ca == NON_FINITE or cb == NON_FINITE or cc == NON_FINITE


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def clip_polygon_plane(src, n, dist, dst):
    """One Sutherland-Hodgman pass (15.9.2, fig. 15.25) of the n rows of ``src`` (each a vertex
    with any attributes) against a plane, given the signed distance of each vertex (inside iff
    dist >= 0). Edges are walked start -> end beginning with the closing edge (last -> first):
    in-in outputs end, in-out the intersection, out-in the intersection then end. The
    intersection is always interpolated from the inside vertex, so the two triangles sharing an
    edge compute bit-identical points. Writes to ``dst``, returns the output count (0 or >= 3)."""
    m = 0
    if n == 0:
        return 0
    k = src.shape[1]
    s = n - 1
    for e in range(n):
        ds, de = dist[s], dist[e]
        if de >= 0.0:
            if ds < 0.0:  # out -> in: intersection, then end
                t = de / (de - ds)
                for c in range(k):
                    dst[m, c] = src[e, c] + t * (src[s, c] - src[e, c])
                m += 1
            for c in range(k):
                dst[m, c] = src[e, c]
            m += 1
        elif ds >= 0.0:  # in -> out: intersection only
            t = ds / (ds - de)
            for c in range(k):
                dst[m, c] = src[s, c] + t * (src[e, c] - src[s, c])
            m += 1
        s = e
    return m if m >= 3 else 0


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def clip_homogeneous(poly, n, scratch, dist, directx):
    """Clip the polygon in ``poly[:n]`` (columns x, y, z, w, then attributes) against the six
    clip planes in turn, ping-ponging through ``scratch``; the result is left in ``poly``.
    Returns the vertex count (0 when nothing is left). Buffers need >= n + 6 rows."""
    for plane in range(6):
        for i in range(n):
            x, y, z, w = poly[i, 0], poly[i, 1], poly[i, 2], poly[i, 3]
            if plane == 0:
                d = x + w
            elif plane == 1:
                d = w - x
            elif plane == 2:
                d = y + w
            elif plane == 3:
                d = w - y
            elif plane == 4:
                d = z if directx else z + w
            else:
                d = w - z
            dist[i] = d
        n = clip_polygon_plane(poly, n, dist, scratch)
        for i in range(n):
            for c in range(poly.shape[1]):
                poly[i, c] = scratch[i, c]
        if n == 0:
            return 0
    return n


def clip_polygon(vertices, normal, offset) -> np.ndarray:
    """Sutherland-Hodgman against the half-space ``v . normal + offset >= 0`` (15.9.2) for any
    (n, K) vertex rows (all columns are interpolated with the same t). Returns (m, K)."""
    src = np.ascontiguousarray(vertices, dtype=np.float64)
    if src.ndim != 2 or src.shape[1] != len(normal):
        raise ValueError(f"clip_polygon: expected (n, {len(normal)}) vertices, got {src.shape}")
    dst = np.empty((2 * len(src) + 1, src.shape[1]))
    m = clip_polygon_plane(src, len(src), src @ np.asarray(normal, dtype=np.float64) + offset, dst)
    return dst[:m].copy()


def clip_to_view_volume(polygon, style: str = "opengl") -> np.ndarray:
    """Clip a convex clip-space polygon ``(K, 4 + A)`` (x, y, z, w, then A attributes
    interpolated alongside) against the six clip planes (15.9.2): ``(M, 4 + A)``, M = 0 when
    nothing with an area is left (points on a plane are inside). Used by the rasteriser's
    kernel and, for box faces and portals, by the visibility queries (16.1, 16.6.2)."""
    src = np.asarray(polygon, dtype=np.float64)
    if src.ndim != 2 or src.shape[1] < 4:
        raise ValueError(f"clip_to_view_volume: expected (K, 4 + attributes) clip-space rows, got "
                         f"{src.shape}")
    k = len(src)
    rows = 8 * k + 8     # a pass turns n vertices into at most 4n/3 (n + 1 if convex): room for six
    poly = np.zeros((rows, src.shape[1]))
    poly[:k] = src
    m = clip_homogeneous(poly, k, np.zeros_like(poly), np.zeros(rows), style == "directx")
    return poly[:m].copy()


def clip_triangle(clip_vertices, style: str = "opengl") -> tuple[np.ndarray, np.ndarray]:
    """Clip one clip-space triangle (3, 4) against the view volume: (polygon (m, 4), the
    original-triangle barycentrics of each output vertex (m, 3)); m = 0 when it is outside."""
    out = clip_to_view_volume(np.c_[np.asarray(clip_vertices, dtype=np.float64), np.eye(3)], style)
    return out[:, :4], out[:, 4:]
