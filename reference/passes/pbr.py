"""The ``pbr`` pass: Mitsuba's stock ``direct``/``path`` integrators on Lambert surfaces.

Emitters are scaled by pi so that Mitsuba's ``rho/pi·E·cos`` means the book's
``max(n·l, 0)·s_diff (*) m_diff``: directional ``irradiance = pi·colour``, point and spot
``intensity = pi·colour`` (inverse-square, the only falloff Mitsuba has), spot
``cutoff_angle = falloff``, ``beam_width = hotspot`` (linear in angle, as contract D); the
ambient term ``g_amb (*) m_diff`` is a ``constant`` emitter of radiance ``g_amb`` (a Lambert
surface under uniform radiance L reflects rho·L where the hemisphere is unoccluded, i.e. on
convex objects). Box filter, ``independent`` sampler.

Variance: the moment integrator reports XYZ, not RGB moments, so the pass renders K
independent images with seeds 0..K-1 (spp/K samples each); the mean is their average and the
per-pixel variance of ONE sample is ``(spp/K)·var_k`` (unbiased over the K images). Mitsuba
leaves pixels without a hit at 0; the film's alpha (coverage of each pixel's samples) adds the
book's background colour: ``rgb + (1 - alpha)·background`` per image, before the statistics.
"""
from __future__ import annotations

import numpy as np

from ..scene_builder import build_scene
from ..variant import mitsuba

VARIANCE_IMAGES = 16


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
    for k, light in enumerate(scene.lights):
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


def render_pbr(scene, images: int = VARIANCE_IMAGES):
    """(mean (H, W, 3), variance of one sample (H, W, 3), settings for meta.json)."""
    if scene.pbr is None:
        raise ValueError(f"scene {scene.name!r}: the pbr pass needs a [pbr] table")
    why = unsupported(scene)
    if why:
        raise ValueError(f"scene {scene.name!r}: [pbr] cannot be rendered by Mitsuba's stock integrators: "
                         + "; ".join(why) + ". Remove the [pbr] table or those features.")
    mi = mitsuba()
    spp = int(scene.pbr.spp)
    images = max(2, min(images, spp))
    per_image = -(-spp // images)           # ceil: total spp >= the fixture's
    built = build_scene(scene, emitters=emitters(scene), pbr=True,
                        sampler={"type": "independent", "sample_count": per_image})
    integrator = mi.load_dict(integrator_dict(scene.pbr))
    bg = np.asarray(scene.image.background, np.float64)
    stack = []
    for seed in range(images):
        img = np.array(mi.render(built.mi_scene, integrator=integrator, spp=per_image, seed=seed), np.float64)
        stack.append(img[..., :3] + (1.0 - img[..., 3:4]) * bg)
    stack = np.stack(stack)
    mean = stack.mean(axis=0)
    variance = per_image * stack.var(axis=0, ddof=1)
    settings = {"integrator": integrator_dict(scene.pbr), "sampler": "independent", "spp": per_image * images,
                "images": images, "spp_per_image": per_image, "seeds": list(range(images)),
                "variance": "per-sample variance = spp_per_image * unbiased variance of the K image means",
                "emitter_scale": "pi", "background": "rgb + (1 - alpha) * background"}
    return mean.astype(np.float32), variance.astype(np.float32), settings
