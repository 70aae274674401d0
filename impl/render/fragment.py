"""Per-fragment shading (15.10 step 1, compiled): interpolate the vertex attributes with the
perspective-correct barycentrics of the hit, look up the texture, evaluate the lighting for the
object's shading mode (15.4.10: flat = per-triangle values at the centroid with the face normal;
Gouraud = interpolated v_diff / v_spec, eq. 15.16-15.18; Phong = the full model per fragment with
the renormalised interpolated normal; m_diff times the texture or the barycentric pattern of
fig. 12.20), apply fog (per vertex and interpolated for Gouraud, per
fragment otherwise), clamp, and write or alpha-blend (``c = a src + (1 - a) dst``).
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

from impl.render.pattern import pattern_rgb
from impl.render.raster import (O_DIFFUSE, O_HAS_UV, O_MIRRORED, O_OPACITY, O_PATTERN, O_SHADING,
                                O_SHININESS, O_SPECULAR, O_TEX)
from impl.render.shading import F_BACKGROUND, F_CLAMP, F_FOG, F_FOG_MODE, fog_at, lighting
from impl.render.texture import sample_rgba

FLAT, GOURAUD, PHONG = 0, 1, 2
SHADING_MODES = {"flat": FLAT, "gouraud": GOURAUD, "phong": PHONG}


@njit(cache=True, error_model="numpy")
def shade_fragments(dense, frag_sample, frag_tri, frag_b1, frag_b2, blend, color, tris, tri_obj,
                    positions, normals, uvs, face_diff, face_spec, vert_diff, vert_spec, vert_fog,
                    obj_int, obj_f, texels, tex_info, patterns, pattern_colours, lights, frame,
                    want_g, depth, obj_ids, tri_offset, g_depth, g_object_id, g_triangle_id,
                    g_normal, g_geo, g_uv, g_albedo):
    """Shade fragment k (triangle ``frag_tri[k]``, barycentrics (1 - b1 - b2, b1, b2)) into
    ``color[s]``, s = ``frag_sample[k]`` (or s = k when ``dense``: the fragment arrays are then
    the flattened sample buffers, and samples with triangle -1 get the background colour and
    the background G-buffer values); blend (over what is there) when ``blend``. With ``want_g``
    also write the G-buffer at s: camera z from ``depth``,
    (object id ``obj_ids[object]``, triangle id - ``tri_offset[object]``), shading normal,
    geometric normal, uv and albedo."""
    rgba = np.ones(4)
    vd = np.empty(3)
    vs = np.empty(3)
    fog_on = frame[F_FOG_MODE] != 0.0
    for k in range(frag_tri.shape[0]):
        t = frag_tri[k]
        if t < 0:
            if dense:
                for c in range(3):
                    color[k, c] = frame[F_BACKGROUND + c]
                if want_g:
                    g_depth[k] = np.inf
                    g_object_id[k] = 0
                    g_triangle_id[k] = -1
                    for c in range(3):
                        g_normal[k, c] = 0.0
                        g_geo[k, c] = 0.0
                        g_albedo[k, c] = 0.0
                    g_uv[k, 0] = 0.0
                    g_uv[k, 1] = 0.0
            continue
        s = k if dense else frag_sample[k]
        obj = tri_obj[t]
        b1, b2 = frag_b1[k], frag_b2[k]
        b0 = 1.0 - b1 - b2
        ia, ib, ic = tris[t, 0], tris[t, 1], tris[t, 2]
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
        alpha = obj_f[obj, O_OPACITY]
        if tex >= 0:
            sample_rgba(texels, tex_info, tex, u, v, rgba)
            alpha *= rgba[3]
        elif patterned:
            pattern_rgb(patterns, obj, px, py, pz, pattern_colours, rgba)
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
                vd[c] = face_diff[t, c]
                vs[c] = face_spec[t, c]
            fog = fog_at(px, py, pz, frame) if fog_on else 0.0
        elif mode == GOURAUD:
            for c in range(3):
                vd[c] = b0 * vert_diff[ia, c] + b1 * vert_diff[ib, c] + b2 * vert_diff[ic, c]
                vs[c] = b0 * vert_spec[ia, c] + b1 * vert_spec[ib, c] + b2 * vert_spec[ic, c]
            fog = b0 * vert_fog[ia] + b1 * vert_fog[ib] + b2 * vert_fog[ic] if fog_on else 0.0
        else:
            lighting(px, py, pz, nx, ny, nz, obj_f[obj, O_SHININESS], lights, frame, vd, vs)
            fog = fog_at(px, py, pz, frame) if fog_on else 0.0
        for c in range(3):
            m_diff = obj_f[obj, O_DIFFUSE + c] * (rgba[c] if tex >= 0 or patterned else 1.0)
            lit = vd[c] * m_diff + vs[c] * obj_f[obj, O_SPECULAR + c]
            lit += fog * (frame[F_FOG + c] - lit)
            if frame[F_CLAMP] != 0.0:
                lit = min(1.0, max(0.0, lit))
            color[s, c] = alpha * lit + (1.0 - alpha) * color[s, c] if blend else lit
            if want_g:
                g_albedo[s, c] = m_diff
        if want_g:
            g_depth[s] = depth[s]
            g_object_id[s] = obj_ids[obj]
            g_triangle_id[s] = t - tri_offset[obj]
            g_normal[s, 0], g_normal[s, 1], g_normal[s, 2] = nx, ny, nz
            g_uv[s, 0], g_uv[s, 1] = u, v
            ex, ey, ez = positions[ib, 0] - px0, positions[ib, 1] - py0, positions[ib, 2] - pz0
            fx, fy, fz = positions[ic, 0] - px0, positions[ic, 1] - py0, positions[ic, 2] - pz0
            gx, gy, gz = ey * fz - ez * fy, ez * fx - ex * fz, ex * fy - ey * fx
            glen = math.sqrt(gx * gx + gy * gy + gz * gz)
            if not glen > 0.0:
                glen = np.inf
            g_geo[s, 0], g_geo[s, 1], g_geo[s, 2] = gx / glen, gy / glen, gz / glen
