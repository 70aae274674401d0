"""Compiled (numba, single-threaded) kernels shared by the scalar API and the batched loops.

``book_ray_triangle`` is the book's 13.16 algorithm (Badouel) step by step and ``woo_ray_box``
is ``AABB3::rayIntersect`` (13.17, Woo).  Both return ``inf`` on a miss, where the book
returns ``kNoIntersection = 1e30``.
"""

import math

from numba import njit

# Culling modes of the ray-triangle kernels ("back" draws front faces only, as in the renderer: 15.9.1).
CULL_BACK = 0  # the book: front faces only (clockwise seen from the ray origin)
CULL_FRONT = 1  # back faces only
CULL_NONE = 2  # both sides

INF = math.inf


@njit(cache=True, no_cfunc_wrapper=True)
def book_ray_triangle(ox, oy, oz, dx, dy, dz, ax, ay, az, bx, by, bz, cx, cy, cz, min_t, cull):
    """13.16 ``rayTriangleIntersect(rayOrg, rayDelta, p0=a, p1=b, p2=c, minT)``.

    Returns ``(t, alpha, beta)``: alpha weights p1, beta weights p2, gamma = 1 - alpha - beta
    weights p0.  Every comparison is written negated so that NaN inputs exit.
    """
    # 1. clockwise edge vectors and the unnormalised surface normal
    e1x, e1y, e1z = bx - ax, by - ay, bz - az
    e2x, e2y, e2z = cx - bx, cy - by, cz - bz
    nx = e1y * e2z - e1z * e2y
    ny = e1z * e2x - e1x * e2z
    nz = e1x * e2y - e1y * e2x
    # 2. how steeply the ray approaches the front side
    dot = nx * dx + ny * dy + nz * dz
    if (cull == CULL_NONE and dot > 0.0) or cull == CULL_FRONT:
        # a back face that may be hit: treat the triangle as if it were wound the other way
        nx, ny, nz, dot = -nx, -ny, -nz, -dot
    if not (dot < 0.0):  # parallel, back-facing, degenerate triangle or ray, NaN
        return INF, 0.0, 0.0
    # 3. plane equation n·p = d; the origin must not be behind the plane
    d = nx * ax + ny * ay + nz * az
    t = d - (nx * ox + ny * oy + nz * oz)
    if not (t <= 0.0):
        return INF, 0.0, 0.0
    # 4. the plane hit must not be beyond min_t (t/dot > min_t  <=>  t < dot*min_t)
    if not (t >= dot * min_t):
        return INF, 0.0, 0.0
    # 5. the ray hits the plane: parametric t and the 3D point
    t /= dot
    px, py, pz = ox + dx * t, oy + dy * t, oz + dz * t
    # 6. projection plane: drop the dominant axis of n (strict comparisons, as printed)
    if abs(nx) > abs(ny):
        if abs(nx) > abs(nz):
            u0, u1, u2 = py - ay, by - ay, cy - ay
            v0, v1, v2 = pz - az, bz - az, cz - az
        else:
            u0, u1, u2 = px - ax, bx - ax, cx - ax
            v0, v1, v2 = py - ay, by - ay, cy - ay
    else:
        if abs(ny) > abs(nz):
            u0, u1, u2 = px - ax, bx - ax, cx - ax
            v0, v1, v2 = pz - az, bz - az, cz - az
        else:
            u0, u1, u2 = px - ax, bx - ax, cx - ax
            v0, v1, v2 = py - ay, by - ay, cy - ay
    # 8. denominator
    temp = u1 * v2 - v1 * u2
    if not (temp != 0.0):
        return INF, 0.0, 0.0
    temp = 1.0 / temp
    # 9. barycentric coordinates, each checked as soon as it is known
    alpha = (u0 * v2 - v0 * u2) * temp
    if not (alpha >= 0.0):
        return INF, 0.0, 0.0
    beta = (u1 * v0 - v1 * u0) * temp
    if not (beta >= 0.0):
        return INF, 0.0, 0.0
    gamma = 1.0 - alpha - beta
    if not (gamma >= 0.0):
        return INF, 0.0, 0.0
    return t, alpha, beta


@njit(cache=True, no_cfunc_wrapper=True)
def _woo_axis(org, delta, lo, hi):
    """One axis of Woo's test: ``(t, normal_sign, outside, miss)``; a NaN anywhere is a miss
    (as the triangle, sphere and plane tests: no comparison with NaN succeeds)."""
    if org != org or delta != delta or lo != lo or hi != hi:
        return 0.0, 0.0, True, True
    if org < lo:
        t = lo - org
        if t > delta:
            return 0.0, 0.0, True, True
        return t / delta, -1.0, True, False
    if org > hi:
        t = hi - org
        if t < delta:
            return 0.0, 0.0, True, True
        return t / delta, 1.0, True, False
    return -1.0, 0.0, False, False


@njit(cache=True, no_cfunc_wrapper=True)
def woo_ray_box(ox, oy, oz, dx, dy, dz, x0, y0, z0, x1, y1, z1):
    """13.17 ``AABB3::rayIntersect`` -> ``(t, axis, sign)``.

    ``axis`` is 0, 1, 2 for a hit on an x, y or z face whose outward normal is ``sign`` along
    it; ``axis = -1`` means the origin is inside (t = 0, normal = -delta normalised) or a miss
    (t = inf).
    """
    xt, xn, xout, xmiss = _woo_axis(ox, dx, x0, x1)
    if xmiss:
        return INF, -1, 0.0
    yt, yn, yout, ymiss = _woo_axis(oy, dy, y0, y1)
    if ymiss:
        return INF, -1, 0.0
    zt, zn, zout, zmiss = _woo_axis(oz, dz, z0, z1)
    if zmiss:
        return INF, -1, 0.0
    if not (xout or yout or zout):
        return 0.0, -1, 0.0
    # the farthest candidate plane is where the ray enters (ties: x, then y, then z)
    which, t, sign = 0, xt, xn
    if yt > t:
        which, t, sign = 1, yt, yn
    if zt > t:
        which, t, sign = 2, zt, zn
    x, y, z = ox + dx * t, oy + dy * t, oz + dz * t
    if which != 0 and (x < x0 or x > x1):
        return INF, -1, 0.0
    if which != 1 and (y < y0 or y > y1):
        return INF, -1, 0.0
    if which != 2 and (z < z0 or z > z1):
        return INF, -1, 0.0
    return t, which, sign


@njit(cache=True, no_cfunc_wrapper=True)
def rays_triangles_pairs(org, delta, a, b, c, min_t, cull, out_t, out_b1, out_b2):
    """Pair k: ray k against triangle k (all inputs (N, 3) / (N,))."""
    for k in range(org.shape[0]):
        t, alpha, beta = book_ray_triangle(
            org[k, 0], org[k, 1], org[k, 2], delta[k, 0], delta[k, 1], delta[k, 2],
            a[k, 0], a[k, 1], a[k, 2], b[k, 0], b[k, 1], b[k, 2], c[k, 0], c[k, 1], c[k, 2],
            min_t[k], cull,
        )
        out_t[k], out_b1[k], out_b2[k] = t, alpha, beta


@njit(cache=True, no_cfunc_wrapper=True)
def rays_nearest_triangle(org, delta, a, b, c, min_t, cull, out_t, out_index, out_b1, out_b2):
    """Each of R rays against all T triangles, keeping the nearest hit (minT shrinks, 13.16)."""
    for r in range(org.shape[0]):
        best, index, best_alpha, best_beta = min_t[r], -1, 0.0, 0.0
        for k in range(a.shape[0]):
            t, alpha, beta = book_ray_triangle(
                org[r, 0], org[r, 1], org[r, 2], delta[r, 0], delta[r, 1], delta[r, 2],
                a[k, 0], a[k, 1], a[k, 2], b[k, 0], b[k, 1], b[k, 2], c[k, 0], c[k, 1], c[k, 2],
                best, cull,
            )
            if t < INF and t <= best:
                best, index, best_alpha, best_beta = t, k, alpha, beta
        out_index[r] = index
        out_t[r] = best if index >= 0 else INF
        out_b1[r], out_b2[r] = best_alpha, best_beta


@njit(cache=True, no_cfunc_wrapper=True)
def rays_boxes_pairs(org, delta, lo, hi, out_t, out_normal):
    """Pair k: ray k against box k with Woo's test (all inputs (N, 3))."""
    for k in range(org.shape[0]):
        t, axis, sign = woo_ray_box(
            org[k, 0], org[k, 1], org[k, 2], delta[k, 0], delta[k, 1], delta[k, 2],
            lo[k, 0], lo[k, 1], lo[k, 2], hi[k, 0], hi[k, 1], hi[k, 2],
        )
        out_t[k] = t
        out_normal[k, 0] = out_normal[k, 1] = out_normal[k, 2] = 0.0
        if axis >= 0:
            out_normal[k, axis] = sign
        elif t == 0.0:
            length = math.sqrt(delta[k, 0] ** 2 + delta[k, 1] ** 2 + delta[k, 2] ** 2)
            if length > 0.0:
                for i in range(3):
                    out_normal[k, i] = -delta[k, i] / length
