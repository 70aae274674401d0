"""The book's standard lighting model, fog and shading frequencies (15.4, eq. 15.7-15.18),
evaluated in numpy on surface points -- written from the book and the impl/__init__.py conventions,
independently of ``impl.render``.

c = sum_j i_j·cone_j·(max(n·l_j, 0)·s_diff (*) m_diff + spec_j·s_spec (*) m_spec) + g_amb (*) m_diff
(cone_j: a round spot's cone or a rectangular spot's pyramid factor, 15.4.2),
spec_j = max(n·h, 0)^m_gls (Blinn, eq. 15.9-15.10) or max(v·r, 0)^m_gls (Phong, eq. 15.8),
with no n·l > 0 condition on the specular term (eq. 15.13-15.14 have none; only diffuse is
clamped by max(n·l, 0)); fog (eq. 15.15) c += f(d)·(g_fog - c); clamp to [0, 1] last.
"""
from __future__ import annotations

import numpy as np

from .coordinate_frames import camera_frame


def _dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def _unit(v):
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0)


def attenuation(model: str, d_min: float, d_max: float, d: np.ndarray) -> np.ndarray:
    """i(d) of 15.4.7: linear 1 -> 0 between d_min and d_max; inverse_square 1/d^2; none 1."""
    if model == "none":
        return np.ones_like(d)
    if model == "inverse_square":
        return 1.0 / np.maximum(d * d, 1e-300)
    if model == "linear":
        if d_max <= d_min:
            raise ValueError(f"linear attenuation: expected d_min < d_max, got {d_min}, {d_max}")
        return np.clip((d_max - d) / (d_max - d_min), 0.0, 1.0)
    raise ValueError(f"attenuation model: expected 'none', 'linear' or 'inverse_square', got {model!r}")


def spot_cone(light, to_point: np.ndarray) -> np.ndarray:
    """1 inside the hotspot, 0 beyond the falloff, linear in angle between (degrees)."""
    cos_t = np.clip(_dot(_unit(to_point), np.asarray(light.direction, np.float64)), -1.0, 1.0)
    theta = np.degrees(np.arccos(cos_t))
    hot, fall = float(light.hotspot), float(light.falloff)
    return np.clip((fall - theta) / (fall - hot), 0.0, 1.0)


def spot_pyramid(light, to_point: np.ndarray) -> np.ndarray:
    """A rectangular spot (15.4.2): the light frame's forward is its direction, its right
    up x forward and its up forward x right (the book's left-handed camera frame); each of the
    angles atan(right/forward), atan(up/forward) of the direction to the point, in degrees, ramps
    from 1 at that axis's hotspot to 0 at its falloff, and the factor is the smaller ramp (the
    pyramid spot of tests/scenes/README.md). Behind the light (forward <= 0) it is 0."""
    p = light.pyramid
    fwd = np.asarray(light.direction, np.float64)
    fwd = fwd / np.linalg.norm(fwd)
    right = _unit(np.cross(np.asarray(p.up, np.float64), fwd))
    up = np.cross(fwd, right)
    u = _unit(to_point)
    along, across, upward = _dot(u, fwd), _dot(u, right), _dot(u, up)
    ahead = along > 0
    safe = np.where(ahead, along, 1.0)
    ramps = []
    for offset, hot, fall in ((across, p.hotspot_x, p.falloff_x), (upward, p.hotspot_y, p.falloff_y)):
        theta = np.degrees(np.arctan(np.abs(offset) / safe))
        ramps.append(np.clip((float(fall) - theta) / (float(fall) - float(hot)), 0.0, 1.0))
    return np.where(ahead, np.minimum(*ramps), 0.0)


def light_sums(scene, p: np.ndarray, n: np.ndarray, shininess: float):
    """(Σ i·cone·max(n·l,0)·s_diff, Σ i·cone·spec·s_spec) at points p with unit normals n."""
    eye = np.asarray(scene.camera.position, np.float64)
    v = _unit(eye - p)
    diff = np.zeros(p.shape)
    spec = np.zeros(p.shape)
    for light in scene.lights:
        if light.type == "directional":
            l = np.broadcast_to(-np.asarray(light.direction, np.float64), p.shape)
            weight = np.ones(p.shape[:-1])
        else:
            to_light = np.asarray(light.position, np.float64) - p
            dist = np.linalg.norm(to_light, axis=-1)
            l = _unit(to_light)
            a = light.attenuation
            weight = attenuation(a.model, a.d_min, a.d_max, dist)
            if light.type == "spot" and light.pyramid is not None:
                weight = weight * spot_pyramid(light, -to_light)
            elif light.type == "spot":
                weight = weight * spot_cone(light, -to_light)
            elif light.type != "point":
                raise ValueError(f"light type: expected directional, point or spot, got {light.type!r}")
        ndl = _dot(n, l)
        diff += (weight * np.maximum(ndl, 0.0))[..., None] * np.asarray(light.color, np.float64)
        if scene.lighting.specular_model == "phong":
            r = 2.0 * ndl[..., None] * n - l
            base = np.maximum(_dot(v, r), 0.0)
        else:
            base = np.maximum(_dot(n, _unit(v + l)), 0.0)
        s = np.power(base, shininess)
        spec += (weight * s)[..., None] * np.asarray(light.specular, np.float64)
    return diff, spec


def fog_factor(scene, p: np.ndarray) -> np.ndarray | None:
    """f(d) of eq. 15.15 with d = |p - eye| (radial) or camera z (depth); None without fog."""
    fog = scene.fog
    if fog is None:
        return None
    eye = np.asarray(scene.camera.position, np.float64)
    if fog.distance == "depth":
        d = camera_frame(scene.camera).camera_z(p)
    else:
        d = np.linalg.norm(p - eye, axis=-1)
    return np.clip((d - fog.d_min) / (fog.d_max - fog.d_min), 0.0, 1.0)


def combine(scene, v_diff, v_spec, m_diff, m_spec, fog_f):
    """c = v_diff (*) m_diff + v_spec (*) m_spec (eq. 15.16-15.18), then fog, then clamp."""
    c = v_diff * m_diff + v_spec * np.asarray(m_spec, np.float64)
    if fog_f is not None:
        c = c + fog_f[..., None] * (np.asarray(scene.fog.color, np.float64) - c)
    if scene.lighting.clamp:
        c = np.clip(c, 0.0, 1.0)
    return c


def vertex_terms(scene, p: np.ndarray, n: np.ndarray, shininess: float):
    """v_diff = g_amb + Σ i·max(n·l,0)·s_diff and v_spec = Σ i·spec·s_spec, with the
    [lighting] term switches applied (eq. 15.17, 15.18)."""
    lighting = scene.lighting
    diff, spec = light_sums(scene, p, n, shininess)
    v_diff = np.zeros(p.shape)
    if lighting.ambient_term:
        v_diff = v_diff + np.asarray(scene.ambient, np.float64)
    if lighting.diffuse_term:
        v_diff = v_diff + diff
    v_spec = spec if lighting.specular_term else np.zeros(p.shape)
    return v_diff, v_spec


def barycentrics(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(b0, b1, b2) of points p on triangles (a, b, c) (the 3D, perspective-correct weights)."""
    e0, e1, e2 = b - a, c - a, p - a
    d00, d01, d11 = _dot(e0, e0), _dot(e0, e1), _dot(e1, e1)
    d20, d21 = _dot(e2, e0), _dot(e2, e1)
    den = d00 * d11 - d01 * d01
    den = np.where(den == 0.0, 1.0, den)
    b1 = (d11 * d20 - d01 * d21) / den
    b2 = (d00 * d21 - d01 * d20) / den
    return np.stack([1.0 - b1 - b2, b1, b2], -1)


def shade_object(scene, mesh, obj, p, sh_n, prim, m_diff) -> np.ndarray:
    """Colour of hits on one object at points p (M, 3) per its shading mode (15.4.10)."""
    mat = obj.material
    gls = float(mat.shininess)
    if obj.shading == "flat":    # lighting once per triangle (15.4.10); fog per hit, as 15.10
        tri = mesh.positions[mesh.indices[prim]]                # (M, 3, 3)
        v_diff, v_spec = vertex_terms(scene, tri.mean(axis=1), mesh.face_normals[prim], gls)
        return combine(scene, v_diff, v_spec, m_diff, mat.specular, fog_factor(scene, p))
    if obj.shading == "phong":
        v_diff, v_spec = vertex_terms(scene, p, sh_n, gls)
        return combine(scene, v_diff, v_spec, m_diff, mat.specular, fog_factor(scene, p))
    if obj.shading != "gouraud":
        raise ValueError(f"object {obj.name!r}: shading expected flat, gouraud or phong, got {obj.shading!r}")
    corners = mesh.positions[mesh.indices]                      # (F, 3, 3)
    if mesh.normals is not None:
        vd, vs = vertex_terms(scene, mesh.positions, mesh.normals, gls)
        cd, cs = vd[mesh.indices], vs[mesh.indices]
        fog_v = fog_factor(scene, mesh.positions)
        cf = None if fog_v is None else fog_v[mesh.indices]
    else:                                                       # face normal at every corner
        fn = np.broadcast_to(mesh.face_normals[:, None, :], corners.shape)
        cd, cs = vertex_terms(scene, corners, fn, gls)
        cf = fog_factor(scene, corners)
    bary = barycentrics(p, *(corners[prim, k] for k in range(3)))   # (M, 3)
    v_diff = np.einsum("mk,mkc->mc", bary, cd[prim])
    v_spec = np.einsum("mk,mkc->mc", bary, cs[prim])
    fog_f = None if cf is None else np.einsum("mk,mk->m", bary, cf[prim])
    return combine(scene, v_diff, v_spec, m_diff, mat.specular, fog_f)
