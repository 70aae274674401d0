"""Per-fragment shading (15.10 step 1, compiled): interpolate the vertex attributes with the
perspective-correct barycentrics of the hit, look up the texture, evaluate the lighting for the
object's shading mode (15.4.10: flat = per-triangle values at the centroid with the face normal;
Gouraud = interpolated v_diff / v_spec, eq. 15.16-15.18; Phong = the full model per fragment with
the renormalised interpolated normal; m_diff times the texture or the barycentric pattern of
fig. 12.20), apply fog (per vertex and interpolated for Gouraud, per
fragment otherwise), clamp, and write or blend (15.10 step 3, :func:`blend_write`: alpha, add,
subtract or multiply over the colour already there).
Fog on flat-shaded triangles is per fragment, not per polygon: 15.4.10 defines flat shading by
its single lighting evaluation, and 15.10's per-pixel step is "lighting, then fog"; one fog value
per triangle would turn a large floor triangle into one flat fog colour, undoing fog's distance
cue (15.4.9). A choice on an open reading, shared with ``reference``.
Optionally also writes the G-buffer attributes of each fragment.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from impl.render.layout import (BLEND_ADD, BLEND_ALPHA, BLEND_SUBTRACT, F_BACKGROUND, F_CLAMP, F_FOG,
                                F_FOG_MODE, FLAT, GOURAUD, O_BLEND, O_DIFFUSE, O_HAS_UV, O_MIRRORED,
                                O_OPACITY, O_PATTERN, O_SHADING, O_SHININESS, O_SPECULAR, O_TEX, PHONG,
                                SHADING_MODES)
from impl.render.pattern import pattern_rgb
from impl.render.shading import fog_at, lighting
from impl.render.texture import sample_rgba
from impl.render.threads import runs

__all__ = ["FLAT", "GOURAUD", "PHONG", "SHADING_MODES", "shade_fragments", "shade_samples_threaded"]


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def write_background(k, color, frame, want_g, gbuf):
    """Sample k saw no triangle: the background colour and the background G-buffer values."""
    for c in range(3):
        color[k, c] = frame[F_BACKGROUND + c]
    if want_g:
        gbuf.depth[k] = np.inf
        gbuf.object_id[k] = 0
        gbuf.triangle_id[k] = -1
        for c in range(3):
            gbuf.normal[k, c] = 0.0
            gbuf.geo_normal[k, c] = 0.0
            gbuf.albedo[k, c] = 0.0
        gbuf.uv[k, 0] = 0.0
        gbuf.uv[k, 1] = 0.0


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", inline="always")
def blend_write(mode, alpha, src, dst, clamp):
    """One colour component written over ``dst`` (15.10 step 3, "blend with the old colour by
    alpha (hardware may also add, subtract or multiply)"): BLEND_ALPHA ``a src + (1 - a) dst``,
    BLEND_ADD ``dst + src``, BLEND_SUBTRACT ``dst - src``, BLEND_MULTIPLY ``src dst``; clamped
    to [0, 1] when ``clamp`` (a saturating frame buffer; alpha of [0, 1] values needs none).
    Layers are written in fixture order (then triangle order), each over the result of the
    ones before: alpha is order-dependent; add and multiply are not (up to rounding), nor is
    subtract among subtracts when it saturates at 0 (max(0, dst - s1 - s2)); mixing modes is
    (add then subtract differs from subtract then add where the subtraction saturates)."""
    if mode == BLEND_ALPHA:
        return alpha * src + (1.0 - alpha) * dst
    if mode == BLEND_ADD:
        out = dst + src
    elif mode == BLEND_SUBTRACT:
        out = dst - src
    else:
        out = src * dst
    return min(1.0, max(0.0, out)) if clamp else out


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True, _nrt=False)
def shade_range(k0, k1, frags, target, geometry, materials, lit, scratch):
    """Fragments k0 <= k < k1 of ``frags``: see :func:`shade_fragments`; ``scratch`` = (rgba (4,)
    filled with 1, vd (3,), vs (3,)). The fragment of triangle t at barycentrics
    (1 - b1 - b2, b1, b2) goes to sample s of ``target`` (a ShadeTarget: blended over the colour
    there when it blends, its G-buffer too when it wants one). One loop body rather than a
    per-fragment function inlined into it: numba copies an inlined function's IR at each call
    site, a measurable share of the cold compile (tests/benchmarks/bench_cold_compile.py).
    Compiled without reference counting (it allocates nothing): the arrays of the named tuples
    are read in the loop without atomic increments."""
    rgba, vd, vs = scratch
    color, blend, want_g, gbuf = target.color, target.blend, target.want_g, target.gbuf
    positions, normals, uvs, obj_int, obj_f = (geometry.positions, geometry.normals, geometry.uvs,
                                               materials.obj_int, materials.obj_f)
    frame = lit.frame
    fog_on = frame[F_FOG_MODE] != 0.0
    for k in range(k0, k1):
        t = frags.tri[k]
        if t < 0:
            if target.dense:
                write_background(k, color, frame, want_g, gbuf)
            continue
        s = k if target.dense else frags.sample[k]
        b1, b2 = frags.b1[k], frags.b2[k]
        obj = geometry.tri_obj[t]
        b0 = 1.0 - b1 - b2
        ia, ib, ic = geometry.tris[t, 0], geometry.tris[t, 1], geometry.tris[t, 2]
        mode = obj_int[obj, O_SHADING]
        tex = obj_int[obj, O_TEX]
        patterned = obj_int[obj, O_PATTERN] != 0
        # only what this fragment needs is gathered (Gouraud without texture or G-buffer needs
        # neither the position nor the uv)
        px0 = py0 = pz0 = px = py = pz = 0.0
        if mode != GOURAUD or want_g or patterned:
            px0, py0, pz0 = positions[ia, 0], positions[ia, 1], positions[ia, 2]
            px = b0 * px0 + b1 * positions[ib, 0] + b2 * positions[ic, 0]
            py = b0 * py0 + b1 * positions[ib, 1] + b2 * positions[ic, 1]
            pz = b0 * pz0 + b1 * positions[ib, 2] + b2 * positions[ic, 2]
        u = v = 0.0
        if tex >= 0 or want_g:
            if obj_int[obj, O_HAS_UV] != 0:
                u = b0 * uvs[ia, 0] + b1 * uvs[ib, 0] + b2 * uvs[ic, 0]
                v = b0 * uvs[ia, 1] + b1 * uvs[ib, 1] + b2 * uvs[ic, 1]
            elif obj_int[obj, O_MIRRORED] != 0:  # barycentrics of the listed (unreversed) order
                u, v = b2, b1
            else:
                u, v = b1, b2
        # m_diff's texture or pattern (15.6, fig. 12.20), then the lighting of the shading mode
        alpha = obj_f[obj, O_OPACITY]
        if tex >= 0:
            sample_rgba(materials.texels, materials.tex_info, tex, u, v, rgba)
            alpha *= rgba[3]
        elif patterned:
            pattern_rgb(materials.patterns, obj, px, py, pz, materials.pattern_colours, rgba)
        nx = ny = nz = 0.0
        if mode == PHONG or want_g:
            nx = b0 * normals[ia, 0] + b1 * normals[ib, 0] + b2 * normals[ic, 0]
            ny = b0 * normals[ia, 1] + b1 * normals[ib, 1] + b2 * normals[ic, 1]
            nz = b0 * normals[ia, 2] + b1 * normals[ib, 2] + b2 * normals[ic, 2]
            nlen = math.sqrt(nx * nx + ny * ny + nz * nz)
            if nlen > 0.0:
                nx, ny, nz = nx / nlen, ny / nlen, nz / nlen
        if mode == FLAT:
            for c in range(3):
                vd[c] = lit.face_diff[t, c]
                vs[c] = lit.face_spec[t, c]
            fog = fog_at(px, py, pz, frame) if fog_on else 0.0
        elif mode == GOURAUD:
            for c in range(3):
                vd[c] = b0 * lit.vert_diff[ia, c] + b1 * lit.vert_diff[ib, c] + b2 * lit.vert_diff[ic, c]
                vs[c] = b0 * lit.vert_spec[ia, c] + b1 * lit.vert_spec[ib, c] + b2 * lit.vert_spec[ic, c]
            fog = b0 * lit.vert_fog[ia] + b1 * lit.vert_fog[ib] + b2 * lit.vert_fog[ic] if fog_on else 0.0
        else:
            lighting(px, py, pz, nx, ny, nz, obj_f[obj, O_SHININESS], lit.lights, frame, vd, vs)
            fog = fog_at(px, py, pz, frame) if fog_on else 0.0
        # eq. 15.18, fog (eq. 15.15), clamp, write or blend (15.10 step 3)
        for c in range(3):
            m_diff = obj_f[obj, O_DIFFUSE + c] * (rgba[c] if tex >= 0 or patterned else 1.0)
            lit_c = vd[c] * m_diff + vs[c] * obj_f[obj, O_SPECULAR + c]
            lit_c += fog * (frame[F_FOG + c] - lit_c)
            if frame[F_CLAMP] != 0.0:
                lit_c = min(1.0, max(0.0, lit_c))
            color[s, c] = blend_write(obj_int[obj, O_BLEND], alpha, lit_c, color[s, c],
                                      frame[F_CLAMP] != 0.0) if blend else lit_c
            if want_g:
                gbuf.albedo[s, c] = m_diff
        if want_g:
            gbuf.depth[s] = target.depth[s]
            gbuf.object_id[s] = gbuf.obj_ids[obj]
            gbuf.triangle_id[s] = t - gbuf.tri_offset[obj]
            gbuf.normal[s, 0], gbuf.normal[s, 1], gbuf.normal[s, 2] = nx, ny, nz
            gbuf.uv[s, 0], gbuf.uv[s, 1] = u, v
            ex, ey, ez = positions[ib, 0] - px0, positions[ib, 1] - py0, positions[ib, 2] - pz0
            fx, fy, fz = positions[ic, 0] - px0, positions[ic, 1] - py0, positions[ic, 2] - pz0
            gx, gy, gz = ey * fz - ez * fy, ez * fx - ex * fz, ex * fy - ey * fx
            glen = math.sqrt(gx * gx + gy * gy + gz * gz)
            if not glen > 0.0:
                glen = np.inf
            gbuf.geo_normal[s, 0], gbuf.geo_normal[s, 1], gbuf.geo_normal[s, 2] = gx / glen, gy / glen, gz / glen


def shade_fragments(frags, target, geometry, materials, lit):
    """Shade fragment k (triangle ``frags.tri[k]``, barycentrics (1 - b1 - b2, b1, b2)) into
    ``target.color[s]``, s = ``frags.sample[k]`` (or s = k when ``target.dense``: the fragments
    are then the flattened sample buffers, and samples with triangle -1 get the background
    colour and the background G-buffer values); blend (over what is there) when
    ``target.blend``. With ``target.want_g`` also write the G-buffer ``target.gbuf`` at s:
    camera z from ``target.depth``, object id, triangle id, shading normal, geometric normal,
    uv and albedo. Plain Python around the compiled :func:`shade_range` (a compiled wrapper
    would be compiled, and the whole kernel optimised, once more)."""
    shade_range(0, frags.tri.shape[0], frags, target, geometry, materials, lit, _scratch())


def _scratch():
    """shade_range's scratch: rgba (4,) filled with 1, vd (3,), vs (3,)."""
    return np.ones(4), np.empty(3), np.empty(3)


def shade_samples_threaded(frags, target, geometry, materials, lit, pool, threads):
    """:func:`shade_fragments` of a dense, non-blending pass split into runs of samples shaded
    by ``threads`` threads of ``pool``; every sample is shaded by the same code from the same
    inputs, so the result is bit-identical to the single-threaded pass."""
    parts = runs(frags.tri.shape[0], 4 * threads)
    list(pool.map(lambda p: shade_range(p[0], p[1], frags, target, geometry, materials, lit, _scratch()),
                  parts))
