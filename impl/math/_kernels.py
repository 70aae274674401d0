"""Compiled (numba, ``cache=True``) loops behind the hot batched rotation functions.

Each kernel works on flat ``(N, ...)`` arrays (any strides; broadcast inputs are zero-stride
views) and writes into a preallocated output, so float32 stays float32. The formulas are the
book's; the public wrappers in ``quaternion.py`` and ``euler.py`` cite the equations.
"""

import math

import numba as nb

_jit = nb.njit(cache=True, nogil=True, fastmath=False, no_cfunc_wrapper=True)


@_jit
def quat_to_matrix(q, out):
    """Eq 10.23 for each row of ``q`` (w, x, y, z) into ``out`` (N, 3, 3)."""
    for i in range(q.shape[0]):
        w, x, y, z = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        x2, y2, z2 = x + x, y + y, z + z
        xx, yy, zz = x * x2, y * y2, z * z2
        xy, xz, yz = x * y2, x * z2, y * z2
        wx, wy, wz = w * x2, w * y2, w * z2
        out[i, 0, 0] = 1 - yy - zz
        out[i, 0, 1] = xy + wz
        out[i, 0, 2] = xz - wy
        out[i, 1, 0] = xy - wz
        out[i, 1, 1] = 1 - xx - zz
        out[i, 1, 2] = yz + wx
        out[i, 2, 0] = xz + wy
        out[i, 2, 1] = yz - wx
        out[i, 2, 2] = 1 - xx - yy


@_jit
def matrix_to_quat(m, out):
    """Listing 10.4 (largest of 4w^2, 4x^2, 4y^2, 4z^2 positive), then normalized."""
    for i in range(m.shape[0]):
        m11, m12, m13 = m[i, 0, 0], m[i, 0, 1], m[i, 0, 2]
        m21, m22, m23 = m[i, 1, 0], m[i, 1, 1], m[i, 1, 2]
        m31, m32, m33 = m[i, 2, 0], m[i, 2, 1], m[i, 2, 2]
        four_w = m11 + m22 + m33
        four_x = m11 - m22 - m33
        four_y = m22 - m11 - m33
        four_z = m33 - m11 - m22
        big, k = four_w, 0
        if four_x > big:
            big, k = four_x, 1
        if four_y > big:
            big, k = four_y, 2
        if four_z > big:
            big, k = four_z, 3
        val = math.sqrt(max(big + 1.0, 0.0)) * 0.5
        mult = 0.25 / val
        if k == 0:
            w, x, y, z = val, (m23 - m32) * mult, (m31 - m13) * mult, (m12 - m21) * mult
        elif k == 1:
            x, w, y, z = val, (m23 - m32) * mult, (m12 + m21) * mult, (m31 + m13) * mult
        elif k == 2:
            y, w, x, z = val, (m31 - m13) * mult, (m12 + m21) * mult, (m23 + m32) * mult
        else:
            z, w, x, y = val, (m12 - m21) * mult, (m31 + m13) * mult, (m23 + m32) * mult
        inv = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
        out[i, 0] = w * inv
        out[i, 1] = x * inv
        out[i, 2] = y * inv
        out[i, 3] = z * inv


@_jit
def book_product(a, b, out):
    """Eq 10.13 (the book's order, cross term v2 x v1): ``out = a * b`` = "a, then b"."""
    for i in range(a.shape[0]):
        w1, x1, y1, z1 = a[i, 0], a[i, 1], a[i, 2], a[i, 3]
        w2, x2, y2, z2 = b[i, 0], b[i, 1], b[i, 2], b[i, 3]
        out[i, 0] = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
        out[i, 1] = w1 * x2 + x1 * w2 + z1 * y2 - y1 * z2
        out[i, 2] = w1 * y2 + y1 * w2 + x1 * z2 - z1 * x2
        out[i, 3] = w1 * z2 + z1 * w2 + y1 * x2 - x1 * y2


@_jit
def slerp(q0, q1, t, shortest, out):
    """Eq 10.19 in the sin-weight form of Listing 10.2, angle from atan2 of chord lengths.

    omega = 2 atan2(|q1 - q0|, |q1 + q0|) is accurate for nearly equal inputs (acos of the dot
    is not); below sin(omega) < 1e-6 the weights are the lerp limit (1 - t, t) and the result
    is renormalized (the near-parallel fallback).
    """
    for i in range(q0.shape[0]):
        a0, a1, a2, a3 = q0[i, 0], q0[i, 1], q0[i, 2], q0[i, 3]
        b0, b1, b2, b3 = q1[i, 0], q1[i, 1], q1[i, 2], q1[i, 3]
        ti = t[i]
        if shortest and a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3 < 0:
            b0, b1, b2, b3 = -b0, -b1, -b2, -b3
        d0, d1, d2, d3 = b0 - a0, b1 - a1, b2 - a2, b3 - a3
        s0, s1, s2, s3 = b0 + a0, b1 + a1, b2 + a2, b3 + a3
        omega = 2.0 * math.atan2(math.sqrt(d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3),
                                 math.sqrt(s0 * s0 + s1 * s1 + s2 * s2 + s3 * s3))
        sin_omega = math.sin(omega)
        if sin_omega < 1e-6:
            k0, k1 = 1.0 - ti, ti
            r0, r1, r2, r3 = k0 * a0 + k1 * b0, k0 * a1 + k1 * b1, k0 * a2 + k1 * b2, k0 * a3 + k1 * b3
            n = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3)
            inv = 1.0 / n if n > 0 else 1.0
            r0, r1, r2, r3 = r0 * inv, r1 * inv, r2 * inv, r3 * inv
        else:
            k0 = math.sin((1.0 - ti) * omega) / sin_omega
            k1 = math.sin(ti * omega) / sin_omega
            r0, r1, r2, r3 = k0 * a0 + k1 * b0, k0 * a1 + k1 * b1, k0 * a2 + k1 * b2, k0 * a3 + k1 * b3
        out[i, 0] = r0
        out[i, 1] = r1
        out[i, 2] = r2
        out[i, 3] = r3


@_jit
def rotate_vectors(q, v, out):
    """``v @ M(q)`` (Eq 10.23) without forming M: t = 2 u x v, v' = v + w t + u x t."""
    for i in range(v.shape[0]):
        w, ux, uy, uz = q[i, 0], q[i, 1], q[i, 2], q[i, 3]
        vx, vy, vz = v[i, 0], v[i, 1], v[i, 2]
        tx = 2.0 * (uy * vz - uz * vy)
        ty = 2.0 * (uz * vx - ux * vz)
        tz = 2.0 * (ux * vy - uy * vx)
        out[i, 0] = vx + w * tx + (uy * tz - uz * ty)
        out[i, 1] = vy + w * ty + (uz * tx - ux * tz)
        out[i, 2] = vz + w * tz + (ux * ty - uy * tx)


@_jit
def euler_to_matrix(h, p, b, object_to_inertial, out):
    """Eq 10.21 (inertial->object) or its transpose Eq 10.22 (object->inertial)."""
    for i in range(h.shape[0]):
        sh, ch = math.sin(h[i]), math.cos(h[i])
        sp, cp = math.sin(p[i]), math.cos(p[i])
        sb, cb = math.sin(b[i]), math.cos(b[i])
        a11 = ch * cb + sh * sp * sb
        a12 = -ch * sb + sh * sp * cb
        a13 = sh * cp
        a21 = sb * cp
        a22 = cb * cp
        a23 = -sp
        a31 = -sh * cb + ch * sp * sb
        a32 = sb * sh + ch * sp * cb
        a33 = ch * cp
        if object_to_inertial:
            a12, a21 = a21, a12
            a13, a31 = a31, a13
            a23, a32 = a32, a23
        out[i, 0, 0] = a11
        out[i, 0, 1] = a12
        out[i, 0, 2] = a13
        out[i, 1, 0] = a21
        out[i, 1, 1] = a22
        out[i, 1, 2] = a23
        out[i, 2, 0] = a31
        out[i, 2, 1] = a32
        out[i, 2, 2] = a33
