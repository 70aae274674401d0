"""Random valid scene fixtures drawn from the whole fixture schema (tests/scenes/README.md).

``draw_fixture(seed, index, options)`` returns one fixture as a TOML document (nested dicts
and lists, written with :func:`to_toml`). Scene ``index`` of ``seed`` depends on nothing else
(its generator is seeded with ``[seed, index]``), so the same seed always gives the same scenes
whatever ``--count`` is. Every draw is valid for ``impl.scene.load_scene`` and *testable*: the
objects sit in front of the camera, lights reach them, and nothing is drawn that makes both
renderers legitimately disagree over whole areas (coplanar copies in an array are spaced apart).

Feature groups (``FEATURES``) can be switched off (``Options.features``); what stays is always
drawn from: generated meshes, look-at cameras, directional lights, plain materials.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

import numpy as np

FEATURES = {
    "file_mesh": 'mesh = "file" (the PLY and OBJ meshes in meshes/)',
    "inline_mesh": 'mesh = "triangles" | "strip" | "fan" with uvs and vertex_normals',
    "camera_orientation": "camera.orientation (heading, pitch, bank) instead of target/up",
    "pixel_aspect": "camera.pixel_aspect != 1",
    "clip_style": 'camera.clip_style = "opengl" | "directx"',
    "extreme_clip": "near/far planes that cut the objects, or 1e-3 / 1e5",
    "extreme_fov": "fov_x of 5-15 or 120-160 degrees",
    "point": "point lights",
    "spot": "spot lights (hotspot, falloff, direction or target)",
    "spot_pyramid": 'rectangular spot lights: shape = "pyramid", falloff_x/y, hotspot_x/y, up',
    "attenuation": "linear and inverse-square attenuation",
    "lighting": "[lighting] specular model, terms, clamp",
    "texture": "built-in, PNG and generated textures, filters, wraps, uv projections",
    "pattern": "material.pattern (barycentric tiling)",
    "opacity": "material.opacity < 1 (blending in fixture order)",
    "blend": 'material.blend = "add" | "subtract" | "multiply" (opacity 1, in fixture order)',
    "alpha_test": "material.alpha_cutoff (alpha test)",
    "fog": "[fog] radial or depth",
    "ssaa": "image.ssaa 2..3",
    "transform": "orientation, unnormalised quaternions, non-uniform scale",
    "mirror": "negative scale factors (mirrored objects)",
    "array": "objects[].array copies",
    "normals": "normals = none | average | angle, weld",
    "pbr": "[pbr] scenes (statistical Mitsuba pass), within the loader's [pbr] rules",
    "visibility": "[visibility] culling (frustum, grid, quadtree, octree, bsp)",
}

GENERATED_KINDS = ("box", "plane", "quad", "sphere", "icosphere", "cylinder", "cone", "torus", "teapot")
CONVEX_KINDS = ("box", "plane", "quad", "sphere", "icosphere", "cylinder", "cone")
MESH_FILES = ("meshes/fuzz_dome.ply", "meshes/fuzz_prism.obj")   # see generated_meshes()
BUILTIN_TEXTURES = ("builtin:quadrants", "builtin:checker", "builtin:uvgrid", "builtin:cutout")
#: PNG textures the runner provides next to the fixtures (see :func:`generated_textures`).
FILE_TEXTURES = ("textures/fuzz_noise.png", "textures/fuzz_alpha.png")
UV_PROJECTIONS = ("planar_x", "planar_y", "planar_z", "spherical", "cylindrical", "cubic")
VISIBILITY_METHODS = ("frustum", "grid", "quadtree", "octree", "bsp")


@dataclass(frozen=True)
class Options:
    """Image size (``None``: drawn per scene from ``SIZE_RANGE``) and the enabled features."""
    width: int | None = None
    height: int | None = None
    features: frozenset = field(default_factory=lambda: frozenset(FEATURES))


SIZE_RANGE = ((96, 192), (64, 144))   # drawn width, height ranges of the default size


def generated_textures() -> dict[str, np.ndarray]:
    """The fuzzer's own PNG textures (uint8, fixed content): odd-sized RGB noise (texel
    boundaries everywhere, non-power-of-two sizes) and an RGBA texture with graded alpha."""
    rng = np.random.default_rng(20260101)
    noise = rng.integers(0, 256, size=(23, 37, 3), dtype=np.uint8)
    yy, xx = np.mgrid[0:16, 0:16]
    alpha = np.stack([xx * 16, yy * 16, 255 - xx * 8, ((xx + yy) * 8) % 256], -1).astype(np.uint8)
    return {"textures/fuzz_noise.png": noise, "textures/fuzz_alpha.png": alpha}


def generated_meshes() -> dict[str, str]:
    """The fuzzer's own mesh files (text, fixed content), faces clockwise seen from outside:
    an ASCII PLY dome (hemisphere grid with a flat base) with vertex normals and uvs, and an
    OBJ hexagonal prism with texture coordinates whose caps are hexagons and sides quads."""
    rings, segments = 4, 8
    verts, normals, uvs, faces = [], [], [], []
    for i in range(rings + 1):
        polar = (math.pi / 2) * i / rings
        for j in range(segments):
            a = 2 * math.pi * j / segments
            n = (math.sin(polar) * math.cos(a), math.cos(polar), math.sin(polar) * math.sin(a))
            verts.append(n)
            normals.append(n)
            uvs.append((j / segments, i / rings))
    ring = lambda i, j: i * segments + j % segments           # noqa: E731
    for i in range(rings):
        for j in range(segments):
            a, b, c, e = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            faces += [(a, b, e), (a, e, c)] if i else [(a, e, c)]
    base = [ring(rings, j) for j in range(segments)]
    faces += [(base[0], base[k], base[k + 1]) for k in range(1, segments - 1)]
    ply = ["ply", "format ascii 1.0", f"element vertex {len(verts)}",
           *[f"property float {c}" for c in ("x", "y", "z", "nx", "ny", "nz", "s", "t")],
           f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header"]
    ply += [" ".join(f"{x:.6f}" for x in (*p, *n, *uv)) for p, n, uv in zip(verts, normals, uvs)]
    ply += ["3 " + " ".join(map(str, f)) for f in faces]
    obj = []
    for y in (0.0, 1.0):
        obj += [f"v {math.cos(k * math.pi / 3):.6f} {y - 0.5:.6f} {math.sin(k * math.pi / 3):.6f}" for k in range(6)]
    obj += [f"vt {k / 6:.6f} {y:.6f}" for y in (0.0, 1.0) for k in range(6)]
    obj.append("f " + " ".join(f"{k}/{k}" for k in (1, 2, 3, 4, 5, 6)))          # bottom cap
    obj.append("f " + " ".join(f"{k}/{k}" for k in (12, 11, 10, 9, 8, 7)))       # top cap
    for k in range(6):
        a, b = k + 1, (k + 1) % 6 + 1
        obj.append(f"f {a}/{a} {a + 6}/{a + 6} {b + 6}/{b + 6} {b}/{b}")
    return {"meshes/fuzz_dome.ply": "\n".join(ply) + "\n", "meshes/fuzz_prism.obj": "\n".join(obj) + "\n"}


def fixture_name(seed: int, index: int) -> str:
    return f"fuzz_s{seed}_{index:04d}"


# ------------------------------------------------------------------------------ helpers

class Draw:
    """Thin helpers over one ``numpy.random.Generator``; floats rounded for short fixtures."""

    def __init__(self, seed: int, index: int, options: Options):
        self.rng = np.random.default_rng([seed, index])
        self.options = options

    def has(self, feature: str) -> bool:
        return feature in self.options.features

    def chance(self, p: float, feature: str | None = None) -> bool:
        return (feature is None or self.has(feature)) and bool(self.rng.random() < p)

    def num(self, lo: float, hi: float, digits: int = 3) -> float:
        return round(float(self.rng.uniform(lo, hi)), digits)

    def vec(self, lo, hi, n: int = 3, digits: int = 3) -> list[float]:
        return [self.num(lo, hi, digits) for _ in range(n)]

    def int(self, lo: int, hi: int) -> int:
        """An integer in [lo, hi]."""
        return int(self.rng.integers(lo, hi + 1))

    def pick(self, options, weights=None):
        options = list(options)
        if weights is not None:
            w = np.asarray(weights, float)
            return options[int(self.rng.choice(len(options), p=w / w.sum()))]
        return options[int(self.rng.integers(len(options)))]

    def unit(self) -> np.ndarray:
        v = self.rng.normal(size=3)
        return v / np.linalg.norm(v)

    def colour(self, lo: float = 0.05, hi: float = 1.0) -> list[float]:
        return self.vec(lo, hi)


def _r(v, digits: int = 3) -> list[float]:
    return [round(float(x), digits) for x in v]


# ------------------------------------------------------------------------------ the scene

def draw_fixture(seed: int, index: int, options: Options = Options()) -> dict:
    """Scene ``index`` of ``seed``: a TOML document (see the module docstring)."""
    d = Draw(seed, index, options)
    pbr = d.chance(0.1, "pbr")
    (w_lo, w_hi), (h_lo, h_hi) = SIZE_RANGE
    size = d.int(w_lo, w_hi), d.int(h_lo, h_hi)       # always drawn: a size option keeps the scene
    image = {"width": options.width or size[0], "height": options.height or size[1]}
    if d.chance(0.4) and not pbr:   # [pbr]: Mitsuba shows a plane's back black where impl culls it
        image["background"] = d.colour(0.0, 0.4)
    if d.chance(0.2, "ssaa"):
        image["ssaa"] = d.pick((2, 3))
    focus = d.vec(-0.5, 0.5)
    doc = {"scene": {"chapter": 15, "description": f"fuzz scene {index} of seed {seed}"}, "image": image}
    if pbr:
        obj, radius = draw_pbr_object(d, focus)
        view = PBR_OPEN_VIEWS.get(obj["mesh"], {})
        doc["camera"], eye = draw_camera(d, focus, fit_radius=radius, **view)
        doc.update(draw_pbr_tables(d, obj, radius, focus, eye))
        return doc
    doc["camera"], eye = draw_camera(d, focus)
    if d.chance(0.6):
        doc["ambient"] = {"color": d.colour(0.0, 0.3)}
    if d.chance(0.5, "lighting"):
        doc["lighting"] = draw_lighting(d)
    if d.chance(0.2, "fog"):
        distance = float(np.linalg.norm(np.asarray(focus) - eye))
        d_min = d.num(0.0, distance)
        doc["fog"] = {"color": d.colour(0.2, 0.9), "d_min": d_min,
                      "d_max": round(d_min + d.num(1.0, 10.0), 3)}
        if d.chance(0.6):
            doc["fog"]["distance"] = d.pick(("radial", "depth"))
    n_objects = d.pick((1, 2, 3, 4, 5), (3, 3, 2, 1, 1))
    doc["objects"] = [draw_object(d, k, focus) for k in range(n_objects)]
    n_lights = d.pick((0, 1, 2, 3), (1, 4, 3, 2))
    if n_lights:
        doc["lights"] = [draw_light(d, focus, eye) for _ in range(n_lights)]
    if d.chance(0.1, "visibility"):
        doc["visibility"] = {"method": d.pick(VISIBILITY_METHODS)}
    return doc


def draw_camera(d: Draw, focus, *, fit_radius: float | None = None, azimuth=(-180, 180),
                elevation=(-30, 70)) -> tuple[dict, np.ndarray]:
    """A camera aimed at ``focus`` from 3-9 units, from the given ranges of azimuth (from +z
    towards +x) and elevation (degrees); returns (table, eye).

    With ``fit_radius`` (a [pbr] scene's object) the distance makes the object's bounding
    sphere span 25-70 % of the image width, so that the statistical gates see enough pixels,
    and the near plane never cuts the object open (Mitsuba does not cull: it would show the
    inside, black under one-sided Lambert, where impl culls to the background)."""
    fov = None
    if d.chance(0.15, "extreme_fov"):
        fov = d.pick((d.num(5, 15), d.num(120, 160)))
    elif d.chance(0.7):
        fov = d.num(30, 90)
    distance = d.num(3.0, 9.0)
    if fit_radius is not None:
        half = math.atan(d.num(0.25, 0.7) * math.tan(math.radians(fov or 60.0) / 2))
        distance = round(max(fit_radius / math.sin(half), 1.5 * fit_radius + 0.6), 3)
    azimuth, elevation = math.radians(d.num(*azimuth)), math.radians(d.num(*elevation))
    forward = np.array([math.sin(azimuth) * math.cos(elevation), -math.sin(elevation),
                        math.cos(azimuth) * math.cos(elevation)])
    eye = np.asarray(focus) - forward * distance
    cam = {"position": _r(eye)}
    if d.chance(0.35, "camera_orientation"):
        # forward = (sin h cos p, -sin p, cos h cos p) for the book's heading-pitch-bank (10.3)
        cam["orientation"] = {"heading": round(math.degrees(azimuth), 3),
                              "pitch": round(math.degrees(elevation), 3),
                              "bank": d.num(-180, 180) if d.chance(0.5) else d.num(-30, 30)}
        eye = np.asarray(cam["position"])
    else:
        cam["target"] = focus
        if d.chance(0.4):          # a tilted up vector (bank), never parallel to the view
            up = np.array([0.0, 1.0, 0.0]) + 0.8 * d.unit()
            if np.linalg.norm(np.cross(up, forward)) > 0.2 * np.linalg.norm(up):
                cam["up"] = _r(up)
    if fov is not None:
        cam["fov_x"] = fov
    if d.chance(0.25, "extreme_clip"):
        style = d.pick(("cut_near", "cut_far", "wide"))
        if fit_radius is not None and style == "cut_near":
            style = "wide"
        if style == "cut_near":                    # the near plane slices the nearest objects
            cam["near"], cam["far"] = round(distance * d.num(0.55, 0.9), 3), d.num(30, 100)
        elif style == "cut_far":                   # the far plane slices the farthest ones
            near = d.num(0.05, 0.5)
            cam["near"] = near if fit_radius is None else round(min(near, distance - fit_radius - 0.1), 3)
            cam["far"] = round(distance * d.num(0.9, 1.3), 3)
        else:
            cam["near"], cam["far"] = 1e-3, 1e5
    elif d.chance(0.4):
        cam["near"], cam["far"] = d.num(0.02, 0.5), round(distance + d.num(15, 200), 3)
    if d.chance(0.3, "pixel_aspect"):
        cam["pixel_aspect"] = d.num(0.6, 1.6)
    if d.chance(0.5, "clip_style"):
        cam["clip_style"] = d.pick(("opengl", "directx"))
    return cam, eye


def draw_lighting(d: Draw) -> dict:
    t = {}
    if d.chance(0.7):
        t["specular"] = d.pick(("blinn", "phong"))
    if d.chance(0.3):
        terms = [x for x in ("ambient", "diffuse", "specular") if d.chance(0.7)]
        t["terms"] = terms or ["diffuse"]
    if d.chance(0.5):
        t["clamp"] = d.chance(0.5)
    return t


def draw_light(d: Draw, focus, eye, *, pbr: bool = False, clearance: float = 0.0) -> dict:
    """A directional, point or spot light aimed at the scene, mostly (always for [pbr]) from
    the camera's side, so that what the camera sees is lit; point and spot lights at least
    ``clearance`` + 2 from ``focus``."""
    kinds = ["directional"] + [k for k in ("point", "spot") if d.has(k)]
    kind = d.pick(kinds)
    light = {"type": kind}
    strength = d.num(0.4, 1.2)
    light["color"] = _r(strength * np.asarray(d.colour(0.6, 1.0)))
    if not pbr and d.chance(0.3):
        light["specular"] = d.colour(0.2, 1.0)
    towards_light = d.unit()
    if pbr or d.chance(0.7):
        to_eye = np.asarray(eye, float) - focus
        towards_light = towards_light * 0.8 + to_eye / np.linalg.norm(to_eye)
        towards_light /= np.linalg.norm(towards_light)
    if kind == "directional":
        light["direction"] = _r(-towards_light)
        return light
    position = np.asarray(focus) + towards_light * (d.num(2.0, 6.0) + clearance)
    light["position"] = _r(position)
    reach = float(np.linalg.norm(position - focus))
    model = "inverse_square" if pbr else d.pick(("none", "linear", "inverse_square"), (2, 1, 1)) \
        if d.has("attenuation") else "none"
    if model == "linear":
        d_min = round(reach * d.num(0.2, 0.9), 3)
        light["attenuation"] = {"model": "linear", "d_min": d_min,
                                "d_max": round(d_min + reach * d.num(0.3, 1.5), 3)}
    elif model == "inverse_square":
        light["attenuation"] = {"model": "inverse_square"}
        light["color"] = _r(np.asarray(light["color"]) * reach ** 2)
    if kind == "spot":
        aim = np.asarray(focus) + d.vec(-1.0, 1.0)
        if d.chance(0.5):
            light["target"] = _r(aim)
        else:
            light["direction"] = _r(aim - position)
        if not pbr and d.chance(0.3, "spot_pyramid"):     # [pbr] refuses pyramids (Mitsuba's is a cone)
            light["shape"] = "pyramid"
            for axis in ("x", "y"):
                falloff = d.num(10, 60)
                light[f"falloff_{axis}"] = falloff
                if d.chance(0.6):
                    light[f"hotspot_{axis}"] = round(falloff * d.num(0.0, 0.9), 3)
            if d.chance(0.7):                               # else the default +y (never exactly parallel
                side = np.cross(aim - position, d.unit())     # to a drawn direction)
                light["up"] = _r(side / np.linalg.norm(side))
            return light
        falloff = d.num(10, 70)
        light["falloff"] = falloff
        if d.chance(0.7):
            light["hotspot"] = round(falloff * d.num(0.0, 0.9), 3)
    return light


# ------------------------------------------------------------------------------ objects

def generator_params(d: Draw, kind: str) -> tuple[dict, float]:
    """(params, bounding radius of the unscaled mesh) for a generated mesh."""
    s = d.num(0.5, 1.5)
    if kind == "box":
        size = d.vec(0.4, 1.6)
        return {"size": size}, float(np.linalg.norm(size)) / 2
    if kind in ("plane", "quad"):
        size = [d.num(1.0, 4.0), d.num(1.0, 4.0)]
        params = {"size": size}
        if kind == "plane" and d.chance(0.5):
            params["segments"] = [d.int(1, 6), d.int(1, 6)]
        return params, float(np.linalg.norm(size)) / 2
    if kind == "sphere":
        return {"radius": s, "rings": d.int(4, 20), "segments": d.int(6, 32)}, s
    if kind == "icosphere":
        return {"radius": s, "subdivisions": d.int(0, 3)}, s
    if kind in ("cylinder", "cone"):
        h = d.num(0.5, 2.5)
        return {"radius": s * 0.7, "height": h, "segments": d.int(5, 32)}, math.hypot(s * 0.7, h / 2)
    if kind == "torus":
        minor = round(s * d.num(0.15, 0.45), 3)
        return ({"major_radius": s, "minor_radius": minor, "major_segments": d.int(6, 32),
                 "minor_segments": d.int(4, 16)}, s + minor)
    return {"subdivisions": d.int(2, 6)}, 3.5      # teapot: y-up, about 3.5 x 1.6 x 2


def inline_mesh(d: Draw, kind: str) -> tuple[dict, float]:
    """Inline vertices and indices for triangles / strip / fan, with uvs and normals sometimes."""
    if kind == "triangles":
        n = d.int(1, 6)
        vertices = [d.vec(-1.2, 1.2) for _ in range(3 * n)]
        indices = [[3 * k, 3 * k + 1, 3 * k + 2] for k in range(n)]
        if d.chance(0.5):                          # share some vertices between triangles
            indices = [[d.int(0, 3 * n - 1) for _ in range(3)] for _ in range(n)]
            indices = [row for row in indices if len(set(row)) == 3] or [[0, 1, 2]]
    elif kind == "strip":
        m = d.int(2, 8)
        vertices = []
        for k in range(m + 1):
            x = -1.2 + 2.4 * k / m
            wave = 0.4 * math.sin(3 * x + d.num(0, 1))
            vertices += [[round(x, 3), round(0.6 + wave, 3), d.num(-0.3, 0.3)],
                         [round(x, 3), round(-0.6 + wave, 3), d.num(-0.3, 0.3)]]
        indices = list(range(len(vertices)))
    else:
        m = d.int(3, 10)
        vertices = [[0.0, 0.0, d.num(-0.5, 0.5)]]
        sweep = d.num(math.pi, 2 * math.pi)
        for k in range(m + 1):
            a = sweep * k / m
            r = d.num(0.6, 1.3)
            vertices.append([round(r * math.cos(a), 3), round(r * math.sin(a), 3), d.num(-0.2, 0.2)])
        indices = list(range(len(vertices)))
        if d.chance(0.5):
            indices = indices[::-1][:-1]
            indices = [0] + indices
    t = {"vertices": vertices, "indices": indices}
    if d.chance(0.6):
        t["uvs"] = [[round((v[0] + 1.2) / 2.4, 3), round((1.2 - v[1]) / 2.4, 3)] for v in vertices]
    if d.chance(0.4):
        normals = []
        for _ in vertices:
            n = d.unit() * 0.3 + np.array([0.0, 0.0, -1.0])
            normals.append(_r(n / np.linalg.norm(n)))
        t["vertex_normals"] = normals
    radius = float(np.max(np.linalg.norm(np.asarray(vertices, float), axis=1)))
    return t, radius


def draw_material(d: Draw, *, pbr: bool = False) -> dict:
    m = {"diffuse": d.colour(0.1, 1.0)}
    if not pbr and d.chance(0.5):
        m["specular"] = d.colour(0.1, 1.0)
        m["shininess"] = d.pick((d.num(1, 8), d.num(8, 128)))
    textured = d.chance(0.12 if pbr else 0.35, "texture")
    if textured:
        m["texture"] = d.pick(BUILTIN_TEXTURES + FILE_TEXTURES)
        if d.chance(0.6):
            m["texture_filter"] = d.pick(("bilinear", "nearest"))
        if d.chance(0.6):
            m["texture_wrap"] = d.pick(("repeat", "clamp", "mirror"))
    if pbr:
        return m
    if not textured and d.chance(0.1, "pattern"):
        m["pattern"] = {"type": "barycentric", "triangle": [d.vec(-1.5, 1.5) for _ in range(3)]}
    if d.chance(0.15, "opacity"):
        m["opacity"] = d.num(0.2, 0.95)
    elif d.chance(0.12, "blend"):
        m["blend"] = d.pick(("add", "subtract", "multiply"))
    if d.chance(0.15, "alpha_test"):
        m["alpha_cutoff"] = d.num(0.05, 0.95)
        if "texture" not in m and "pattern" not in m and d.chance(0.7, "texture"):
            m["texture"] = d.pick(("builtin:cutout", "textures/fuzz_alpha.png"))
    return m


def draw_placement(d: Draw, t: dict, radius: float, *, turn: bool = True) -> float:
    """Adds rotation (``turn``) and scale to object table ``t``, mirrored only with ``turn``;
    returns the scaled bounding radius."""
    rotation = d.pick(("none", "orientation", "quaternion"), (2, 2, 1)) if d.has("transform") else "none"
    rotation = rotation if turn else "none"
    if rotation == "orientation":
        t["orientation"] = {"heading": d.num(-180, 180), "pitch": d.num(-90, 90), "bank": d.num(-180, 180)}
    elif rotation == "quaternion":                  # deliberately not normalised
        t["quaternion"] = _r(d.unit().tolist() + [d.num(-1, 1)], 3)
        t["quaternion"] = _r(np.asarray(t["quaternion"]) * d.num(0.3, 3.0))
        if np.linalg.norm(t["quaternion"]) < 1e-3:
            t["quaternion"] = [1.0, 0.0, 0.0, 0.0]
    scale = 1.0
    if d.chance(0.5, "transform"):
        if d.chance(0.5):
            scale = d.num(0.4, 1.5)
            t["scale"] = scale
        else:
            factors = d.vec(0.4, 1.5)
            t["scale"], scale = factors, max(factors)
    if turn and d.chance(0.2, "mirror"):
        factors = np.broadcast_to(np.asarray(t.get("scale", 1.0), float), (3,)).copy()
        flips = d.pick(([-1, 1, 1], [1, -1, 1], [1, 1, -1], [-1, -1, -1], [-1, -1, 1]))
        t["scale"] = _r(factors * flips)
        scale = float(np.max(np.abs(factors)))
    return radius * scale


def draw_object(d: Draw, k: int, focus) -> dict:
    """One ``[[objects]]`` entry placed around ``focus``."""
    kinds = list(GENERATED_KINDS) + (["file"] if d.has("file_mesh") else []) \
        + (["triangles", "strip", "fan"] if d.has("inline_mesh") else [])
    weights = [3 if kind in GENERATED_KINDS else 2 for kind in kinds]
    kind = d.pick(kinds, weights)
    t = {"name": f"o{k}", "mesh": kind}
    if kind in GENERATED_KINDS:
        t["params"], radius = generator_params(d, kind)
    elif kind == "file":
        t["file"], radius = d.pick(MESH_FILES), 1.0
    else:
        mesh, radius = inline_mesh(d, kind)
        t.update(mesh)
    spread = 0.3 if k == 0 else 1.6
    t["position"] = _r(np.asarray(focus) + d.vec(-spread, spread))
    radius = draw_placement(d, t, radius)
    if d.chance(0.8):
        t["shading"] = d.pick(("flat", "gouraud", "phong"))
    if d.chance(0.5):
        t["cull"] = d.pick(("back", "front", "none"), (1, 1, 2))
    if d.chance(0.2, "normals"):
        if kind in ("triangles", "strip", "fan") and "vertex_normals" in t:
            t["normals"] = d.pick(("auto", "none"))
        else:
            t["normals"] = d.pick(("none", "average", "angle"))
        if kind != "teapot" and d.chance(0.4):
            t["weld"] = d.pick((1e-9, 1e-6, 1e-3))
    t["material"] = draw_material(d)
    if d.chance(0.12, "texture"):
        t["uv_projection"] = d.pick(UV_PROJECTIONS)
    if d.chance(0.15, "array"):
        count = [d.int(1, 3), d.int(1, 2), d.int(1, 3)]
        if count == [1, 1, 1]:
            count[0] = 2
        # copies never overlap: every axis with copies is spaced by more than a diameter
        spacing = [round((2.2 * radius + d.num(0.1, 1.0)) * d.pick((-1, 1)), 3) if c > 1 else d.num(-1, 1)
                   for c in count]
        t["array"] = {"count": count, "spacing": spacing}
        t["position"] = _r(np.asarray(t["position"]) - 0.5 * np.asarray(spacing) * (np.asarray(count) - 1))
    return t


#: [pbr] open meshes stay unturned and are seen from their front side only (the loader's rule:
#: Mitsuba shows a back face black, impl culls it): the plane faces +y, the quad -z
PBR_OPEN_VIEWS = {"plane": {"elevation": (20, 70)}, "quad": {"azimuth": (-60, 60), "elevation": (-30, 45)}}


def draw_pbr_object(d: Draw, focus) -> tuple[dict, float]:
    """The one object of a [pbr] scene (convex, Phong-shaded; the loader's [pbr] rules) and
    its bounding radius around ``focus``."""
    kind = d.pick(CONVEX_KINDS)
    params, radius = generator_params(d, kind)
    obj = {"name": "o0", "mesh": kind, "params": params, "position": _r(np.asarray(focus) + d.vec(-0.3, 0.3)),
           "shading": "phong"}
    if kind in ("sphere", "icosphere", "cylinder", "cone"):
        # Mitsuba blocks light below a facet's plane even where the interpolated normal faces
        # it (terminator facets go black, the ambient hemisphere loses a sliver on every facet);
        # the book's model does not. Keep shading normals close to the facet normals (within
        # the loader's rule, impl.scene.pbr_smooth; test_fuzz_generator checks every draw).
        if d.chance(0.5):
            obj["normals"] = "none"
        elif kind == "icosphere":
            params["subdivisions"] = 4
        else:
            params["segments"] = max(params["segments"], 64)
            if kind == "sphere":
                params["rings"] = max(params["rings"], 32)
    radius = draw_placement(d, obj, radius, turn=kind not in PBR_OPEN_VIEWS) + 0.5   # + the offset from focus
    obj["material"] = draw_material(d, pbr=True)
    return obj, radius


#: [pbr] samples per pixel: on scenes with two lights (Mitsuba picks one emitter per sample) and
#: little coverage the golden's mean is noisy at 256 spp (the bias gate counts only a bias
#: significant against that noise, but detects a small one better with more samples); with
#: the object filling 25-70 % of the width, 512 spp kept the bias <= 2.1e-3 (16 scenes, 128x96)
PBR_SPP = (512,)


def draw_pbr_tables(d: Draw, obj: dict, radius: float, focus, eye) -> dict:
    """The tables of a [pbr] scene around ``obj``: Lambert only, inverse-square point/spot
    lights (or directional), no fog, no transparency, clamp off (the loader's [pbr] rules)."""
    tables = {"objects": [obj], "lighting": {"clamp": False}}
    n_lights = d.pick((0, 1, 2), (1, 3, 1))
    if n_lights:
        tables["lights"] = [draw_light(d, focus, eye, pbr=True, clearance=radius) for _ in range(n_lights)]
    ambient_lit = n_lights == 0 or d.chance(0.3)
    tables["pbr"] = {"integrator": "path" if ambient_lit else "direct", "spp": d.pick(PBR_SPP)}
    if ambient_lit:
        tables["pbr"]["max_depth"] = 2
        tables["ambient"] = {"color": d.colour(0.2, 0.6)}
    return tables


# ------------------------------------------------------------------------------ TOML

def _value(v) -> str:
    """One TOML value, inline (arrays in brackets, tables in braces)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"to_toml: a fixture has no non-finite numbers, got {v}")
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)             # a JSON string is a valid TOML basic string
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"to_toml: cannot write {type(v).__name__} {v!r}")


def to_toml(doc: dict) -> str:
    """The fixture as compact TOML: one ``[table]`` or ``[[array]]`` entry per top-level key
    (in document order), each key on one line with nested tables inline."""
    lines = []
    for name, table in doc.items():
        entries = table if isinstance(table, list) else [table]
        for entry in entries:
            lines.append(f"[[{name}]]" if isinstance(table, list) else f"[{name}]")
            lines += [f"{k} = {_value(v)}" for k, v in entry.items()]
            lines.append("")
    return "\n".join(lines)
