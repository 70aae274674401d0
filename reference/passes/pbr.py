"""The ``pbr`` pass: Mitsuba's stock ``direct``/``path`` integrators on Lambert surfaces.

Emitters are scaled by pi so that Mitsuba's ``rho/pi·E·cos`` means the book's
``max(n·l, 0)·s_diff (*) m_diff``: directional ``irradiance = pi·colour``, point and spot
``intensity = pi·colour`` (inverse-square, the only falloff Mitsuba has), spot
``cutoff_angle = falloff``, ``beam_width = hotspot`` (linear in angle, as impl.render.shading.spot_cone); the
ambient term ``g_amb (*) m_diff`` is a ``constant`` emitter of radiance ``g_amb`` (a Lambert
surface under uniform radiance L reflects rho·L where the hemisphere is unoccluded, i.e. on
convex objects).

Sampling: the integrator's ``sample()`` is called on camera rays through the fixture's NxN
ordered sub-pixel grid -- the very positions the book pass and impl use -- with
``s = max(2, ceil(spp / N^2))`` independent-sampler samples per position (box filter: the
pixel is the mean over its grid). Sampling the pixel area instead would make sharp texture
and silhouette edges differ from impl's point samples by far more than the noise. The
variance image is the per-sample variance of the light-transport estimate: the unbiased
variance of the s samples at each position, averaged over the pixel's N^2 positions, so the
standard error of the pixel is ``sqrt(variance / spp)`` with ``spp = N^2·s``. Delta lights
on convex Lambert objects give variance 0. A sample whose ray misses everything is the
book's background colour (Mitsuba's integrators return 0 there).
"""
from __future__ import annotations

import numpy as np

from ..raycast import film_positions
from ..scene_builder import build_scene
from ..variant import is_jit, mitsuba


def _rgb(value) -> dict:
    return {"type": "rgb", "value": [float(x) for x in value]}


def unsupported(scene) -> list[str]:
    """Why Mitsuba's stock integrators cannot represent this scene (empty list: they can)."""
    why = []
    if scene.fog is not None:
        why.append("fog (no fog in Mitsuba's direct/path integrators)")
    for k, obj in enumerate(scene.objects):
        mat = obj.material
        if np.any(np.asarray(mat.specular) != 0) and scene.lighting.specular_term:
            why.append(f"objects[{k}] ({obj.name}): specular != 0 (no Phong/Blinn BSDF in Mitsuba 3.9.1)")
        if mat.opacity < 1.0 or mat.alpha_cutoff > 0.0:
            why.append(f"objects[{k}] ({obj.name}): opacity < 1 or alpha test (masks cast full shadows)")
        if mat.blend != "alpha":
            why.append(f"objects[{k}] ({obj.name}): blend = {mat.blend!r} (Mitsuba's integrators "
                       f"have no add / subtract / multiply frame-buffer write)")
    for k, light in enumerate(scene.lights):
        if light.pyramid is not None:
            why.append(f"lights[{k}]: a rectangular (pyramid) spot (Mitsuba's spot emitter is a cone)")
        if light.type != "directional" and light.attenuation.model != "inverse_square":
            why.append(f"lights[{k}]: {light.attenuation.model!r} attenuation (Mitsuba point/spot "
                       f"lights fall off as 1/d^2 only)")
    return why


def emitters(scene) -> list[dict]:
    mi = mitsuba()
    out = []
    if scene.lighting.diffuse_term:
        for light in scene.lights:
            power = _rgb(np.pi * np.asarray(light.color, np.float64))
            if light.type == "directional":
                out.append({"type": "directional", "direction": [float(x) for x in light.direction],
                            "irradiance": power})
            elif light.type == "point":
                out.append({"type": "point", "position": [float(x) for x in light.position], "intensity": power})
            elif light.pyramid is not None:
                raise ValueError(f"a rectangular (pyramid) spot in a pbr scene: {unsupported(scene)}")
            else:
                pos, d = np.asarray(light.position, np.float64), np.asarray(light.direction, np.float64)
                up = [0.0, 1.0, 0.0] if abs(d[1]) < 0.9 else [1.0, 0.0, 0.0]
                out.append({"type": "spot", "intensity": power, "cutoff_angle": float(light.falloff),
                            "beam_width": float(light.hotspot),
                            "to_world": mi.ScalarTransform4f().look_at(origin=pos.tolist(),
                                                                       target=(pos + d).tolist(), up=up)})
    if scene.lighting.ambient_term and np.any(np.asarray(scene.ambient) > 0):
        out.append({"type": "constant", "radiance": _rgb(scene.ambient)})
    return out


def integrator_dict(pbr) -> dict:
    d = {"type": pbr.integrator, "hide_emitters": True}
    if pbr.integrator == "path":
        d["max_depth"] = int(pbr.max_depth)
    return d


RAYS_PER_LAUNCH = 1 << 21


def _samples(built, integrator, film: np.ndarray, seed: int, background: np.ndarray) -> np.ndarray:
    """One light-transport sample per film position (rows), background where nothing is hit."""
    mi = mitsuba()
    sensor = built.mi_scene.sensors()[0]
    sampler = mi.load_dict({"type": "independent"})
    if is_jit():
        import drjit as dr
        sampler.seed(seed, len(film))
        pos = mi.Point2f(mi.Float(film[:, 0].astype(np.float32)), mi.Float(film[:, 1].astype(np.float32)))
        ray, _ = sensor.sample_ray(0.0, sampler.next_1d(), pos, mi.Point2f(0.5))
        value, valid, _ = integrator.sample(built.mi_scene, sampler, ray, None, True)
        dr.eval(value, valid)
        value, valid = np.array(value, np.float64).T, np.array(valid, bool)
    else:
        sampler.seed(seed, 1)
        value, valid = np.zeros((len(film), 3)), np.zeros(len(film), bool)
        for k, (u, v) in enumerate(film):
            ray, _ = sensor.sample_ray(0.0, sampler.next_1d(), mi.Point2f(float(u), float(v)), mi.Point2f(0.5))
            c, ok, _ = integrator.sample(built.mi_scene, sampler, ray, None, True)
            value[k], valid[k] = list(c), bool(ok)
            sampler.advance()
    return np.where(valid[:, None], value, background)


def render_pbr(scene):
    """(mean (H, W, 3), variance of one sample (H, W, 3), settings for meta.json)."""
    if scene.pbr is None:
        raise ValueError(f"scene {scene.name!r}: the pbr pass needs a [pbr] table")
    why = unsupported(scene)
    if why:
        raise ValueError(f"scene {scene.name!r}: [pbr] cannot be rendered by Mitsuba's stock integrators: "
                         + "; ".join(why) + ". Remove the [pbr] table or those features.")
    mi = mitsuba()
    w, h, n = scene.image.width, scene.image.height, scene.image.ssaa
    per_position = max(2, -(-int(scene.pbr.spp) // (n * n)))
    built = build_scene(scene, emitters=emitters(scene), pbr=True)
    integrator = mi.load_dict(integrator_dict(scene.pbr))
    film = film_positions(w, h, n, built.camera.pixel_aspect).reshape(-1, 2)
    bg = np.asarray(scene.image.background, np.float64)
    chunk = max(1, min(per_position, RAYS_PER_LAUNCH // len(film)))
    total, total_sq, done, seed = np.zeros((len(film), 3)), np.zeros((len(film), 3)), 0, 0
    while done < per_position:
        c = min(chunk, per_position - done)
        y = _samples(built, integrator, np.tile(film, (c, 1)), seed, bg).reshape(c, len(film), 3)
        total += y.sum(axis=0)
        total_sq += (y * y).sum(axis=0)
        done, seed = done + c, seed + 1
    mean_pos = total / per_position
    var_pos = np.maximum(total_sq - per_position * mean_pos ** 2, 0.0) / (per_position - 1)
    mean = mean_pos.reshape(h, w, n * n, 3).mean(axis=2)
    variance = var_pos.reshape(h, w, n * n, 3).mean(axis=2)
    settings = {"integrator": integrator_dict(scene.pbr), "sampler": "independent",
                "positions": f"ordered {n}x{n} grid per pixel (as the book pass)",
                "samples_per_position": per_position, "spp": per_position * n * n,
                "seeds": list(range(seed)), "emitter_scale": "pi",
                "variance": "unbiased per-sample variance at each grid position, averaged over the pixel",
                "background": "samples that hit nothing take the background colour"}
    return mean.astype(np.float32), variance.astype(np.float32), settings
