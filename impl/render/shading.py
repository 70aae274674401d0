"""The standard local lighting model (15.4) and fog (15.4.9), compiled.

``lighting`` returns the split of eq. 15.16-15.17 at one surface point:
``v_diff = g_amb + sum_j i_j cone_j max(n.l_j, 0) s_j,diff`` and
``v_spec = sum_j i_j cone_j spec_j s_j,spec`` so that the lit colour is
``c = v_diff (*) m_diff + v_spec (*) m_spec`` (eq. 15.18), which equals eq. 15.14 exactly with
m_amb = m_diff. Specular is Blinn ``max(n.h, 0)^m_gls`` (eq. 15.9-15.10) or Phong
``max(v.r, 0)^m_gls`` with ``r = 2(n.l)n - l`` (eq. 15.8). As in eq. 15.13-15.14, the specular
term has no n.l > 0 condition (only diffuse is clamped by max(n.l, 0)): a surface lit from
behind at a grazing angle can still show a highlight (fixture ch15_specular_backlit). Attenuation
(15.4.7) is linear between d_min and d_max, inverse-square or none, for point and spot lights;
directional lights never attenuate; the spot cone factor is linear in angle from the hotspot to
the falloff, a rectangular (pyramid) spot's (15.4.2) the smaller of its two per-axis ramps
(:func:`spot_pyramid`). Fog (eq. 15.15) blends ``c + f (g_fog - c)``.

Lights are packed as rows of ``LIGHT_COLUMNS`` floats (columns ``L_*``), the frame's constants
as ``F_*`` indices into one float64 vector (both defined in :mod:`impl.render.layout`), so all
kernels share one signature.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from impl.render.layout import (ATTENUATION_INVERSE_SQUARE, ATTENUATION_LINEAR, ATTENUATION_MODELS,
                                F_AMB, F_AMB_ON, F_BACKGROUND, F_CLAMP, F_DIFF_ON, F_EYE, F_FOG,
                                F_FOG_MAX, F_FOG_MIN, F_FOG_MODE, F_FWD, F_SPEC_MODEL, F_SPEC_ON,
                                FOG_DEPTH, FOG_OFF, FOG_RADIAL, FRAME_SIZE, L_ATTENUATION, L_COLOR,
                                L_AXIS_X, L_AXIS_Y, L_D_MAX, L_D_MIN, L_DIRECTION, L_FALLOFF,
                                L_FALLOFF_Y, L_HOTSPOT, L_HOTSPOT_Y, L_POSITION, L_SPECULAR, L_TYPE,
                                LIGHT_COLUMNS, LIGHT_DIRECTIONAL, LIGHT_SPOT, LIGHT_SPOT_PYRAMID,
                                LIGHT_TYPES, SPECULAR_BLINN, SPECULAR_PHONG)
from impl.render.threads import runs, worth_threads

__all__ = ["ATTENUATION_MODELS", "LIGHT_COLUMNS", "LIGHT_TYPES", "clamp_color", "fog_at", "lighting",
           "pack_frame", "pack_lights", "scale_color_to_max", "shade_points"]


def clamp_color(color) -> np.ndarray:
    """15.4.1: clamp each component to [0, 1] (what the pipeline does when [lighting] clamp is
    on); shifts the hue of over-bright colours: (1, 2, 1) -> (1, 1, 1)."""
    return np.clip(np.asarray(color, dtype=np.float64), 0.0, 1.0)


def scale_color_to_max(color) -> np.ndarray:
    """15.4.1's alternative: divide by the largest component when it exceeds 1, keeping the
    hue: (1, 2, 1) -> (0.5, 1, 0.5). Works on (..., 3) arrays."""
    c = np.asarray(color, dtype=np.float64)
    peak = np.max(c, axis=-1, keepdims=True)
    return np.where(peak > 1.0, c / np.where(peak > 1.0, peak, 1.0), c)


def pack_lights(lights) -> np.ndarray:
    """(L, LIGHT_COLUMNS) float64 rows for a sequence of scene ``Light`` objects."""
    rows = np.zeros((max(len(lights), 0), LIGHT_COLUMNS))
    for k, light in enumerate(lights):
        row = rows[k]
        row[L_TYPE] = LIGHT_TYPES[light.type]
        row[L_COLOR:L_COLOR + 3], row[L_SPECULAR:L_SPECULAR + 3] = light.color, light.specular
        if light.position is not None:
            row[L_POSITION:L_POSITION + 3] = light.position
        if light.direction is not None:
            d = np.asarray(light.direction, dtype=np.float64)
            row[L_DIRECTION:L_DIRECTION + 3] = d / np.linalg.norm(d)
        row[L_ATTENUATION] = ATTENUATION_MODELS[light.attenuation.model]
        row[L_D_MIN], row[L_D_MAX] = light.attenuation.d_min, light.attenuation.d_max
        row[L_HOTSPOT], row[L_FALLOFF] = math.radians(light.hotspot), math.radians(light.falloff)
        if light.pyramid is not None:
            pack_pyramid(row, light.pyramid)
    return rows


def pack_pyramid(row, pyramid) -> None:
    """A rectangular spot's row (15.4.2): the light frame x = normalise(up x z), y = z x x with
    z = the direction (left-handed, as the camera's), and its half-angles in radians."""
    z = row[L_DIRECTION:L_DIRECTION + 3]
    x = np.cross(pyramid.up, z)
    x /= np.linalg.norm(x)
    row[L_TYPE] = LIGHT_SPOT_PYRAMID
    row[L_AXIS_X:L_AXIS_X + 3], row[L_AXIS_Y:L_AXIS_Y + 3] = x, np.cross(z, x)
    row[L_HOTSPOT], row[L_FALLOFF] = math.radians(pyramid.hotspot_x), math.radians(pyramid.falloff_x)
    row[L_HOTSPOT_Y], row[L_FALLOFF_Y] = math.radians(pyramid.hotspot_y), math.radians(pyramid.falloff_y)


def pack_frame(scene, eye, forward) -> np.ndarray:
    """The frame constants vector (see ``F_*``) of a scene seen from ``eye`` along ``forward``."""
    f = np.zeros(FRAME_SIZE)
    f[F_EYE:F_EYE + 3], f[F_FWD:F_FWD + 3] = eye, forward
    f[F_AMB:F_AMB + 3] = scene.ambient
    if scene.fog is not None:
        f[F_FOG:F_FOG + 3] = scene.fog.color
        f[F_FOG_MIN], f[F_FOG_MAX] = scene.fog.d_min, scene.fog.d_max
        f[F_FOG_MODE] = FOG_RADIAL if scene.fog.distance == "radial" else FOG_DEPTH
    lit = scene.lighting
    f[F_SPEC_MODEL] = SPECULAR_BLINN if lit.specular_model == "blinn" else SPECULAR_PHONG
    f[F_AMB_ON], f[F_DIFF_ON], f[F_SPEC_ON] = lit.ambient_term, lit.diffuse_term, lit.specular_term
    f[F_CLAMP] = lit.clamp
    f[F_BACKGROUND:F_BACKGROUND + 3] = scene.image.background
    return f


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def linear_ramp(d, d_min, d_max):
    """1 at d <= d_min, 0 at d >= d_max, linear between (15.4.7 attenuation)."""
    if d <= d_min:
        return 1.0
    if d >= d_max:
        return 0.0
    return (d_max - d) / (d_max - d_min)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def fog_density(d, d_min, d_max):
    """Eq. 15.15: 0 at d <= d_min, 1 at d >= d_max, linear between."""
    return 1.0 - linear_ramp(d, d_min, d_max)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def angle_ramp(theta, hotspot, falloff):
    """1 at theta <= hotspot, 0 at theta >= falloff, linear in the angle between (radians)."""
    if theta <= hotspot:
        return 1.0
    if theta >= falloff:
        return 0.0
    return (falloff - theta) / (falloff - hotspot)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def spot_cone(cos_theta, hotspot, falloff):
    """Cone factor of a spot light: 1 inside the hotspot angle, 0 beyond the falloff angle,
    linear in the angle between (Mitsuba's spot emitter)."""
    return angle_ramp(math.acos(min(1.0, max(-1.0, cos_theta))), hotspot, falloff)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def spot_pyramid(ux, uy, uz, lights, j):
    """Pyramid factor of the rectangular spot ``lights[j]`` (15.4.2) for the unit vector u from
    the light to the point: with a, b, c = u's components on the light's x, y and z axes, the
    horizontal angle atan2(|a|, c) ramps from the x hotspot to the x falloff, the vertical
    atan2(|b|, c) from the y hotspot to the y falloff (points behind the light, c <= 0, have
    angles >= 90 degrees: dark), and the smaller ramp wins (see impl.scene.SpotPyramid)."""
    a = ux * lights[j, L_AXIS_X] + uy * lights[j, L_AXIS_X + 1] + uz * lights[j, L_AXIS_X + 2]
    b = ux * lights[j, L_AXIS_Y] + uy * lights[j, L_AXIS_Y + 1] + uz * lights[j, L_AXIS_Y + 2]
    c = ux * lights[j, L_DIRECTION] + uy * lights[j, L_DIRECTION + 1] + uz * lights[j, L_DIRECTION + 2]
    return min(angle_ramp(math.atan2(abs(a), c), lights[j, L_HOTSPOT], lights[j, L_FALLOFF]),
               angle_ramp(math.atan2(abs(b), c), lights[j, L_HOTSPOT_Y], lights[j, L_FALLOFF_Y]))


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def lighting(px, py, pz, nx, ny, nz, shininess, lights, frame, out_diff, out_spec):
    """v_diff and v_spec (eq. 15.17) at world point p with unit normal n; see the module doc."""
    for c in range(3):
        out_diff[c] = frame[F_AMB + c] if frame[F_AMB_ON] != 0.0 else 0.0
        out_spec[c] = 0.0
    vx, vy, vz = frame[F_EYE] - px, frame[F_EYE + 1] - py, frame[F_EYE + 2] - pz
    vlen = math.sqrt(vx * vx + vy * vy + vz * vz)
    if vlen > 0.0:
        vx, vy, vz = vx / vlen, vy / vlen, vz / vlen
    for j in range(lights.shape[0]):
        kind = lights[j, L_TYPE]
        intensity = 1.0
        if kind == LIGHT_DIRECTIONAL:
            lx, ly, lz = -lights[j, L_DIRECTION], -lights[j, L_DIRECTION + 1], -lights[j, L_DIRECTION + 2]
        else:
            lx = lights[j, L_POSITION] - px
            ly = lights[j, L_POSITION + 1] - py
            lz = lights[j, L_POSITION + 2] - pz
            d = math.sqrt(lx * lx + ly * ly + lz * lz)
            if d == 0.0:
                continue
            lx, ly, lz = lx / d, ly / d, lz / d
            model = lights[j, L_ATTENUATION]
            if model == ATTENUATION_LINEAR:
                intensity = linear_ramp(d, lights[j, L_D_MIN], lights[j, L_D_MAX])
            elif model == ATTENUATION_INVERSE_SQUARE:
                intensity = 1.0 / (d * d)
            if kind == LIGHT_SPOT:  # angle between the spot axis and (p - light position) = -l
                cos_t = -(lx * lights[j, L_DIRECTION] + ly * lights[j, L_DIRECTION + 1]
                          + lz * lights[j, L_DIRECTION + 2])
                intensity *= spot_cone(cos_t, lights[j, L_HOTSPOT], lights[j, L_FALLOFF])
            elif kind == LIGHT_SPOT_PYRAMID:
                intensity *= spot_pyramid(-lx, -ly, -lz, lights, j)
        ndotl = nx * lx + ny * ly + nz * lz
        if intensity == 0.0:
            continue
        if frame[F_DIFF_ON] != 0.0 and ndotl > 0.0:
            for c in range(3):
                out_diff[c] += intensity * ndotl * lights[j, L_COLOR + c]
        if frame[F_SPEC_ON] != 0.0:
            if frame[F_SPEC_MODEL] == SPECULAR_BLINN:
                hx, hy, hz = vx + lx, vy + ly, vz + lz
                hlen = math.sqrt(hx * hx + hy * hy + hz * hz)
                base = (nx * hx + ny * hy + nz * hz) / hlen if hlen > 0.0 else 0.0
            else:
                rx, ry, rz = 2.0 * ndotl * nx - lx, 2.0 * ndotl * ny - ly, 2.0 * ndotl * nz - lz
                base = vx * rx + vy * ry + vz * rz
            spec = max(base, 0.0) ** shininess
            for c in range(3):
                out_spec[c] += intensity * spec * lights[j, L_SPECULAR + c]


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy")
def fog_at(px, py, pz, frame):
    """Fog density f at world point p (0 when fog is off): radial |p - eye| or camera z."""
    mode = frame[F_FOG_MODE]
    if mode == FOG_OFF:
        return 0.0
    dx, dy, dz = px - frame[F_EYE], py - frame[F_EYE + 1], pz - frame[F_EYE + 2]
    if mode == FOG_RADIAL:
        d = math.sqrt(dx * dx + dy * dy + dz * dz)
    else:
        d = dx * frame[F_FWD] + dy * frame[F_FWD + 1] + dz * frame[F_FWD + 2]
    return fog_density(d, frame[F_FOG_MIN], frame[F_FOG_MAX])


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True)
def light_points(points, normals, shininess, lights, frame, mask, out_diff, out_spec, out_fog, k0, k1, d, s):
    """v_diff, v_spec and fog density at many points (Gouraud vertices, flat-shaded centroids),
    point k with m_gls = ``shininess[k]`` (or ``shininess[0]`` for all when it holds one value);
    points with ``mask[k] == 0`` are skipped (an empty mask means all). Only the points
    k0 <= k < k1 (k1 = -1: to the end); ``d``, ``s``: scratch (3,) each (allocated by the
    caller: np.empty in a kernel costs a compile of its own)."""
    use_mask = mask.shape[0] == points.shape[0]
    per_point = shininess.shape[0] > 1
    for k in range(k0, points.shape[0] if k1 < 0 else k1):
        if use_mask and mask[k] == 0:
            continue
        lighting(points[k, 0], points[k, 1], points[k, 2], normals[k, 0], normals[k, 1],
                 normals[k, 2], shininess[k if per_point else 0], lights, frame, d, s)
        out_diff[k, 0], out_diff[k, 1], out_diff[k, 2] = d[0], d[1], d[2]
        out_spec[k, 0], out_spec[k, 1], out_spec[k, 2] = s[0], s[1], s[2]
        out_fog[k] = fog_at(points[k, 0], points[k, 1], points[k, 2], frame)


def shade_points(points, normals, shininess, lights, frame, mask=None, out=None, threads=1, pool=None):
    """(v_diff, v_spec, fog) arrays for (N,3) points and unit normals; ``shininess`` = m_gls, one
    number or one per point; see ``light_points`` (``mask``: uint8 (N,), 0 = skip, left as they
    were in the outputs; ``out``: three arrays to write into, default new zeroed ones;
    ``threads`` > 1 splits the points between that many threads of the executor ``pool``, same
    result)."""
    points = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 3)
    normals = np.ascontiguousarray(normals, dtype=np.float64).reshape(-1, 3)
    n = len(points)
    if out is None:
        out = (np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n))
    mask = np.zeros(0, np.uint8) if mask is None else np.ascontiguousarray(mask, dtype=np.uint8)
    gls = np.ascontiguousarray(shininess, dtype=np.float64).reshape(-1)
    if len(gls) != 1 and len(gls) != n:
        raise ValueError(f"shade_points: expected one shininess or one per point ({n}), got {len(gls)}")
    args = (points, normals, gls, np.ascontiguousarray(lights, dtype=np.float64).reshape(-1, LIGHT_COLUMNS),
            np.asarray(frame, dtype=np.float64), mask, *out)
    if pool is not None and worth_threads(threads, points=n):
        list(pool.map(lambda r: light_points(*args, r[0], r[1], np.empty(3), np.empty(3)), runs(n, 4 * threads)))
    else:
        light_points(*args, 0, -1, np.empty(3), np.empty(3))
    return out
