"""Parsers of the fixture tables other than ``[[objects]]``: [scene], [image], [camera],
[ambient], [lighting], [fog], [[lights]] and [pbr] (book sections cited per table)."""
from __future__ import annotations

import numpy as np

from .model import Attenuation, Camera, Fog, Image, Light, Lighting, Pbr, SpotPyramid
from .limits import MAX_RESOLUTION, MAX_SAMPLES, MAX_SSAA
from .schema import Checker

LIGHTING_TERMS = ("ambient", "diffuse", "specular")
CLIP_MIN = float(np.finfo(np.float32).tiny)     # camera.near / far limits: positive normal float32
CLIP_MAX = float(np.finfo(np.float32).max)


def parse_header(ck: Checker, table: dict, stem: str) -> tuple[str, int, str]:
    """[scene]: name (optional, must equal the file stem), chapter, description."""
    t = ck.table("scene", table, {"name", "chapter", "description"})
    name = ck.string("scene.name", t.get("name", stem))
    if name != stem:
        ck.fail("scene.name", f'the file name "{stem}"', name,
                f'Rename the file to {name}.toml or set name = "{stem}" (or drop the key).')
    chapter = ck.integer("scene.chapter", ck.require(t, "scene", "chapter", "an integer in [1, 17]",
                         "Add chapter = N, the book chapter the scene illustrates."), lo=1, hi=17)
    return name, chapter, ck.string("scene.description", t.get("description", ""))


def parse_image(ck: Checker, table: dict) -> Image:
    """[image]: resolution (1..MAX_RESOLUTION), background, NxN supersampling (15.10)."""
    t = ck.table("image", table, {"width", "height", "background", "ssaa"})
    limit = f"Use 1..{MAX_RESOLUTION} pixels (about 256x192 for goldens)."
    width = ck.integer("image.width", t.get("width", 256), lo=1, hi=MAX_RESOLUTION, fix=limit)
    height = ck.integer("image.height", t.get("height", 192), lo=1, hi=MAX_RESOLUTION, fix=limit)
    background = ck.color("image.background", t.get("background", [0.0, 0.0, 0.0]))
    ssaa = ck.integer("image.ssaa", t.get("ssaa", 1), lo=1, hi=MAX_SSAA,
                      fix=f"Use N in 1..{MAX_SSAA} for an NxN grid of samples per pixel (1 = pixel centres).")
    if width * height * ssaa * ssaa > MAX_SAMPLES:
        ck.fail("image.ssaa", f"at most {MAX_SAMPLES} samples (width x height x ssaa^2)",
                f"{width} x {height} x {ssaa}^2 = {width * height * ssaa * ssaa}",
                "Lower ssaa or the resolution.", described=True)
    return Image(width, height, background, ssaa)


def parse_orientation(ck: Checker, key: str, value) -> np.ndarray:
    """{heading, pitch, bank} in degrees (10.3), missing angles = 0."""
    t = ck.table(key, value, {"heading", "pitch", "bank"})
    return np.array([ck.number(f"{key}.{a}", t.get(a, 0.0)) for a in ("heading", "pitch", "bank")])


def parse_camera(ck: Checker, table: dict) -> Camera:
    """[camera]: look-at (target + up) or heading-pitch-bank, fov and clip planes (15.2-15.3)."""
    t = ck.table("camera", table, {"position", "target", "up", "orientation", "fov_x", "near",
                                   "far", "pixel_aspect", "clip_style"})
    position = ck.vector("camera.position", ck.require(
        t, "camera", "position", "a list of 3 numbers", "Add position = [x, y, z] (the eye)."), 3)
    target = up = orientation = None
    if "target" in t and "orientation" in t:
        ck.fail("camera.orientation", "either target (look-at) or orientation, not both",
                "both", "Remove one of them.", described=True)
    if "target" in t:
        target = ck.vector("camera.target", t["target"], 3)
        forward = target - position
        if np.linalg.norm(forward) < 1e-12:
            ck.fail("camera.target", "a point different from camera.position", t["target"],
                    "Move the target: the view direction is target - position.")
        up = ck.vector("camera.up", t.get("up", [0.0, 1.0, 0.0]), 3)
        cross = np.cross(up, forward)
        if np.linalg.norm(cross) <= 1e-9 * np.linalg.norm(up) * np.linalg.norm(forward):
            ck.fail("camera.up", "an up vector not parallel to the view direction "
                    f"{(forward / np.linalg.norm(forward)).round(6).tolist()}", t.get("up", [0, 1, 0]),
                    "Choose another up, e.g. [0, 0, 1] when looking straight down.")
    elif "orientation" in t:
        orientation = parse_orientation(ck, "camera.orientation", t["orientation"])
        if "up" in t:
            ck.fail("camera.up", "no up with an orientation", t["up"],
                    "Remove up; it only applies together with target.")
    else:
        ck.fail("camera", "target = [x, y, z] or orientation = {heading, pitch, bank}",
                "neither", "Add one of them to aim the camera.", described=True)
    fov_x = ck.number("camera.fov_x", t.get("fov_x", 60.0), lo=0, hi=180, lo_open=True, hi_open=True,
                      fix="Use a full horizontal field of view in degrees, 0 < fov_x < 180.")
    near = ck.number("camera.near", t.get("near", 0.1), lo=CLIP_MIN, fix=(
        f"Use a near clip distance > 0 that float32 can hold (>= {CLIP_MIN:.3g}), e.g. 0.1: the "
        f"Mitsuba reference keeps clip distances as float32, where smaller values are 0."))
    far = ck.number("camera.far", t.get("far", 1000.0), hi=CLIP_MAX, fix=(
        f"Use a far clip distance <= {CLIP_MAX:.3g} (float32's largest number), e.g. 1000."))
    if np.float32(far) <= np.float32(near):
        ck.fail("camera.far", f"a number > near = {near:g} (also in float32)", t.get("far", 1000.0),
                "Make far larger than near.")
    pixel_aspect = ck.number("camera.pixel_aspect", t.get("pixel_aspect", 1.0), lo=0, lo_open=True)
    clip_style = ck.choice("camera.clip_style", t.get("clip_style", "opengl"), ("opengl", "directx"))
    return Camera(position, target, up, orientation, fov_x, near, far, pixel_aspect, clip_style)


def parse_ambient(ck: Checker, table: dict) -> np.ndarray:
    """[ambient]: the global ambient colour g_amb (15.4.6)."""
    t = ck.table("ambient", table, {"color"})
    return ck.color("ambient.color", t.get("color", [0.0, 0.0, 0.0]))


def parse_lighting(ck: Checker, table: dict) -> Lighting:
    """[lighting]: Blinn (15.9) or Phong (15.8) specular, the enabled terms, clamping (15.4.1)."""
    t = ck.table("lighting", table, {"specular", "terms", "clamp"})
    model = ck.choice("lighting.specular", t.get("specular", "blinn"), ("blinn", "phong"))
    terms = t.get("terms", list(LIGHTING_TERMS))
    if (not isinstance(terms, list) or len(set(map(str, terms))) != len(terms)
            or not all(isinstance(x, str) and x in LIGHTING_TERMS for x in terms)):
        ck.fail("lighting.terms", 'a list of distinct terms from "ambient", "diffuse", "specular"',
                terms, 'Write e.g. terms = ["diffuse"] to render the diffuse part only.')
    clamp = ck.boolean("lighting.clamp", t.get("clamp", True))
    return Lighting(model, "ambient" in terms, "diffuse" in terms, "specular" in terms, clamp)


def parse_fog(ck: Checker, table: dict) -> Fog:
    """[fog]: linear fog between d_min and d_max (eq. 15.15) on radial distance or depth."""
    t = ck.table("fog", table, {"color", "d_min", "d_max", "distance"})
    color = ck.color("fog.color", ck.require(t, "fog", "color", "an RGB colour",
                                             "Add color = [r, g, b], the fog colour g_fog."))
    d_min = ck.number("fog.d_min", ck.require(t, "fog", "d_min", "a number >= 0",
                                              "Add d_min, where the fog starts."), lo=0)
    d_max = ck.number("fog.d_max", ck.require(t, "fog", "d_max", "a number > d_min",
                                              "Add d_max, where the fog is total."))
    if d_max <= d_min:
        ck.fail("fog.d_max", f"a number > d_min = {d_min:g}", t["d_max"], "Make d_max larger than d_min.")
    distance = ck.choice("fog.distance", t.get("distance", "radial"), ("radial", "depth"))
    return Fog(color, d_min, d_max, distance)


SPOT_CONE_KEYS = ("hotspot", "falloff")
SPOT_PYRAMID_KEYS = ("up", "hotspot_x", "falloff_x", "hotspot_y", "falloff_y")


def parse_light(ck: Checker, key: str, table: dict) -> Light:
    """One [[lights]] entry (15.4.7-15.4.8): directional, point or spot (linear in angle); a
    spot is round (``shape = "cone"``, the default) or rectangular (``"pyramid"``, 15.4.2)."""
    t = ck.table(key, table, {"type", "color", "specular", "direction", "position", "target",
                              "attenuation", "shape", *SPOT_CONE_KEYS, *SPOT_PYRAMID_KEYS})
    kind = ck.choice(f"{key}.type", ck.require(t, key, "type", '"directional" | "point" | "spot"',
                                               'Add type = "directional", "point" or "spot".'),
                     ("directional", "point", "spot"))
    shape = ck.choice(f"{key}.shape", t.get("shape", "cone"), ("cone", "pyramid")) if kind == "spot" else ""
    allowed = {"directional": {"direction"}, "point": {"position", "attenuation"},
               "spot": {"position", "direction", "target", "attenuation", "shape",
                        *(SPOT_PYRAMID_KEYS if shape == "pyramid" else SPOT_CONE_KEYS)}}[kind]
    for name in ("direction", "position", "target", "attenuation", "shape", *SPOT_CONE_KEYS,
                 *SPOT_PYRAMID_KEYS):
        if name in t and name not in allowed:
            what = f'a spot light of shape = "{shape}"' if kind == "spot" else f"a {kind} light"
            other = {"cone": "pyramid", "pyramid": "cone"}.get(shape)
            switch = (f' (or set shape = "{other}")' if other and name not in allowed
                      and name in (SPOT_PYRAMID_KEYS if other == "pyramid" else SPOT_CONE_KEYS) else "")
            ck.fail(f"{key}.{name}", f"no {name} on {what}", t[name],
                    f"Remove {name}{switch}; {what} uses {', '.join(sorted(allowed))}.")
    color = ck.color(f"{key}.color", t.get("color", [1.0, 1.0, 1.0]))
    specular = ck.color(f"{key}.specular", t["specular"]) if "specular" in t else color.copy()
    position = direction = None
    if kind in ("point", "spot"):
        position = ck.vector(f"{key}.position", ck.require(
            t, key, "position", "a list of 3 numbers", "Add position = [x, y, z]."), 3)
    if kind == "directional":
        direction = ck.direction(f"{key}.direction", ck.require(
            t, key, "direction", "a direction", "Add direction = [x, y, z] (where the light travels)."))
    if kind == "spot":
        if ("direction" in t) == ("target" in t):
            ck.fail(f"{key}.direction", "exactly one of direction and target",
                    "both" if "direction" in t else "neither",
                    "Aim the spot with direction = [x, y, z] or target = [x, y, z].", described=True)
        if "direction" in t:
            direction = ck.direction(f"{key}.direction", t["direction"])
        else:
            aim = ck.vector(f"{key}.target", t["target"], 3) - position
            if np.linalg.norm(aim) < 1e-12:
                ck.fail(f"{key}.target", "a point different from the light position", t["target"],
                        "Move the target away from the light.")
            direction = aim / np.linalg.norm(aim)
    attenuation = parse_attenuation(ck, f"{key}.attenuation", t.get("attenuation", {}))
    hotspot = falloff = 0.0
    pyramid = None
    if shape == "cone":
        hotspot, falloff = parse_spot_angles(ck, key, t, "hotspot", "falloff", "cone")
    elif shape == "pyramid":
        pyramid = parse_pyramid(ck, key, t, direction)
    return Light(kind, color, specular, position, direction, attenuation, hotspot, falloff, pyramid)


def parse_spot_angles(ck: Checker, key: str, t: dict, hot: str, fall: str, shape: str, axis: str = ""):
    """(hotspot, falloff) half-angles in degrees of a cone or of one axis of a pyramid:
    0 <= hotspot < falloff < 90."""
    falloff = ck.number(f"{key}.{fall}", ck.require(t, key, fall, "an angle in (0, 90)",
                        f"Add {fall}, the half-angle in degrees where the {shape} ends{axis}."),
                        lo=0, hi=90, lo_open=True, hi_open=True)
    hotspot = ck.number(f"{key}.{hot}", t.get(hot, 0.0), lo=0)
    if hotspot >= falloff:
        ck.fail(f"{key}.{hot}", f"an angle in [0, {fall} = {falloff:g})", t[hot],
                f"The full-intensity {shape} must be narrower than the falloff {shape}{axis}.")
    return hotspot, falloff


def parse_pyramid(ck: Checker, key: str, t: dict, direction: np.ndarray) -> SpotPyramid:
    """A rectangular spot (15.4.2): half-angles per axis of the light's frame, whose +y is ``up``
    made perpendicular to the direction (see :class:`impl.scene.model.SpotPyramid`)."""
    hot_x, fall_x = parse_spot_angles(ck, key, t, "hotspot_x", "falloff_x", "pyramid",
                                      " along the light's x axis (horizontal)")
    hot_y, fall_y = parse_spot_angles(ck, key, t, "hotspot_y", "falloff_y", "pyramid",
                                      " along the light's y axis (towards up)")
    up = ck.vector(f"{key}.up", t.get("up", [0.0, 1.0, 0.0]), 3)
    if np.linalg.norm(up) < 1e-12:
        ck.fail(f"{key}.up", "a non-zero up vector", t["up"],
                "Give up = [x, y, z], the side of the light's rectangle that is its +y.")
    if np.linalg.norm(np.cross(up, direction)) <= 1e-9 * np.linalg.norm(up):
        ck.fail(f"{key}.up", "an up vector not parallel to the spot's direction "
                f"{direction.round(6).tolist()}", t.get("up", [0, 1, 0]),
                "Give up = [x, y, z], the side of the light's rectangle that is its +y, "
                "e.g. [0, 0, 1] for a spot pointing straight down.")
    return SpotPyramid(up / np.linalg.norm(up), hot_x, fall_x, hot_y, fall_y)


def parse_attenuation(ck: Checker, key: str, value) -> Attenuation:
    """attenuation = {model, d_min, d_max}: none, linear between d_min and d_max (15.4.7), 1/d^2."""
    t = ck.table(key, value, {"model", "d_min", "d_max"})
    model = ck.choice(f"{key}.model", t.get("model", "none"), ("none", "linear", "inverse_square"))
    if model != "linear":
        for name in ("d_min", "d_max"):
            if name in t:
                ck.fail(f"{key}.{name}", f'no {name} with model = "{model}"', t[name],
                        'Remove it, or use model = "linear".')
        return Attenuation(model)
    d_min = ck.number(f"{key}.d_min", ck.require(t, key, "d_min", "a number >= 0",
                                                 "Add d_min, the radius of full intensity."), lo=0)
    d_max = ck.number(f"{key}.d_max", ck.require(t, key, "d_max", "a number > d_min",
                                                 "Add d_max, the radius beyond which the light is 0."))
    if d_max <= d_min:
        ck.fail(f"{key}.d_max", f"a number > d_min = {d_min:g}", t["d_max"], "Make d_max larger than d_min.")
    return Attenuation(model, d_min, d_max)


def parse_pbr(ck: Checker, table: dict) -> Pbr:
    """[pbr]: Mitsuba stock integrator, samples per pixel, path depth."""
    t = ck.table("pbr", table, {"integrator", "spp", "max_depth"})
    integrator = ck.choice("pbr.integrator", t.get("integrator", "direct"), ("direct", "path"))
    spp = ck.integer("pbr.spp", t.get("spp", 256), lo=1, hi=65536)
    max_depth = ck.integer("pbr.max_depth", t.get("max_depth", 2), lo=2, hi=64,
                           fix="Use max_depth >= 2: Mitsuba's path needs 2 for any direct light.")
    return Pbr(integrator, spp, max_depth)
