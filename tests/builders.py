"""Builders the test modules share (``from builders import ...``; ``tests/`` is on ``sys.path``
through pytest's ``pythonpath`` ini option, and a subprocess script gets it with
:func:`subprocess_env`):

* scenes built from ``impl.scene.model`` dataclasses directly, so a test does not depend on the
  fixture loader: :func:`make_material`, :func:`make_object`, :func:`make_scene`,
  :func:`quad_object`;
* the compiled rasteriser run on plain clip-space arrays: :func:`raster_direct`,
  :func:`screen_to_clip`;
* fixture TOML text (``tests/scenes/README.md`` is the key reference): :func:`fixture_toml`,
  :func:`write_fixture`, :func:`obj`;
* a throw-away harness project for pytester with a fake loader and renderer:
  :data:`FAKES`, :data:`FAKE_INI`, :func:`add_scene`, :func:`results` (the ``project`` fixture
  is in ``tests/harness/conftest.py``);
* negative controls, real scenes made wrong on purpose: :data:`CONTROLS`, :data:`CASES`.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import textwrap
import tomllib
from pathlib import Path

import numpy as np

from impl.scene.model import Camera, Image, Lighting, Material, Object, Scene

TESTS = Path(__file__).resolve().parent


def subprocess_env(**extra) -> dict:
    """The environment for a Python child process that imports these builders (``tests/`` in
    front of ``PYTHONPATH``)."""
    path = os.pathsep.join(p for p in (str(TESTS), os.environ.get("PYTHONPATH", "")) if p)
    return dict(os.environ, PYTHONPATH=path, **extra)


# ---------------------------------------------------------------- scenes from the model

def make_material(diffuse=(1.0, 1.0, 1.0), specular=(0.0, 0.0, 0.0), shininess=1.0, **kw):
    return Material(np.asarray(diffuse, float), np.asarray(specular, float), shininess, **kw)


def make_object(positions, indices, *, normals=None, uvs=None, position=(0, 0, 0), scale=1.0,
                orientation=None, quaternion=None, material=None, shading="phong", cull="back",
                name="obj"):
    return Object(name=name, positions=np.asarray(positions, float),
                  indices=np.asarray(indices, np.int32),
                  normals=None if normals is None else np.asarray(normals, float),
                  uvs=None if uvs is None else np.asarray(uvs, float),
                  position=np.asarray(position, float),
                  orientation=None if orientation is None else np.asarray(orientation, float),
                  quaternion=None if quaternion is None else np.asarray(quaternion, float),
                  scale=np.broadcast_to(np.asarray(scale, float), (3,)).copy(),
                  material=material or make_material(), shading=shading, cull=cull)


def make_scene(objects, *, width=64, height=48, fov_x=90.0, position=(0, 0, 0), target=(0, 0, 1),
               orientation=None, lights=(), ambient=(1.0, 1.0, 1.0), fog=None, ssaa=1,
               near=0.1, far=100.0, background=(0.0, 0.0, 0.0), lighting=None, clip_style="opengl",
               pixel_aspect=1.0, visibility=None):
    cam = Camera(position=np.asarray(position, float),
                 target=None if orientation is not None else np.asarray(target, float),
                 up=None if orientation is not None else np.array([0.0, 1.0, 0.0]),
                 orientation=None if orientation is None else np.asarray(orientation, float),
                 fov_x=fov_x, near=near, far=far, pixel_aspect=pixel_aspect, clip_style=clip_style)
    return Scene(name="test", chapter=15, description="", path=Path("test.toml"), sha256="",
                 image=Image(width, height, np.asarray(background, float), ssaa), camera=cam,
                 objects=tuple(objects), lights=tuple(lights), ambient=np.asarray(ambient, float),
                 fog=fog, lighting=lighting or Lighting(), pbr=None, compare={},
                 visibility=visibility or {})


def quad_object(x0, y0, x1, y1, z, **kw):
    """A camera-facing rectangle at depth z (clockwise seen from a camera looking along +z),
    uv (0,0) at its top-left corner."""
    return make_object([[x0, y1, z], [x1, y1, z], [x1, y0, z], [x0, y0, z]], [[0, 1, 2], [0, 2, 3]],
                       uvs=[[0, 0], [1, 0], [1, 1], [0, 1]], **kw)


# ---------------------------------------------------------------- the rasteriser on clip-space arrays

def one_object(clip, tris, cull):
    """(Geometry, Materials) of clip-space vertices drawn as one opaque untextured object."""
    from impl.render.layout import (OBJ_FLOAT_COLUMNS, OBJ_INT_COLUMNS, O_CULL, O_OPACITY, O_TEX,
                                    Geometry, Materials, read_only)
    from impl.render.pattern import BARYCENTRIC_COLOURS
    from impl.render.texture import pack_textures

    clip = np.ascontiguousarray(clip, dtype=np.float64)
    tris = np.ascontiguousarray(tris, dtype=np.int32)
    obj_int = np.zeros((1, OBJ_INT_COLUMNS), np.int64)
    obj_int[0, O_CULL], obj_int[0, O_TEX] = cull, -1
    obj_f = np.zeros((1, OBJ_FLOAT_COLUMNS))
    obj_f[0, O_OPACITY] = 1.0
    texels, info = pack_textures([])
    nv = len(clip)
    geometry = read_only(Geometry(clip, np.zeros((nv, 3)), np.zeros((nv, 3)), np.zeros((nv, 2)), tris,
                                  np.zeros(len(tris), np.int32)))
    return geometry, read_only(Materials(obj_int, obj_f, texels, info, np.zeros((1, 4, 3)), BARYCENTRIC_COLOURS))


def raster_direct(clip, tris, width, height, cull=0, n_ss=1, scissor=None, directx=False):
    """Run the kernel on clip-space vertices; returns (depth, tri, b1, b2, drawn)."""
    from impl.render.layout import DrawnMarks, Fragments, SampleBuffers, Viewport
    from impl.render.raster import rasterize

    geometry, materials = one_object(clip, tris, cull)
    hn, wn = height * n_ss, width * n_ss
    buf = SampleBuffers(np.full((hn, wn), np.inf), np.full((hn, wn), -1, np.int32), np.zeros((hn, wn)),
                        np.zeros((hn, wn)))
    sc = np.array(scissor if scissor is not None else (0, 0, width, height), np.int64)
    marks = DrawnMarks(np.zeros(len(geometry.tris), np.uint8), np.zeros(len(geometry.clip), np.uint8))
    no_fragments = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))
    drawn, _ = rasterize(geometry, materials, np.arange(len(geometry.tris), dtype=np.int64),
                         Viewport(directx, n_ss, sc), buf, False, no_fragments, marks)
    return buf.depth, buf.tri, buf.b1, buf.b2, drawn


def screen_to_clip(points, width, height, w=1.0, z=0.5):
    """Screen (x, y) -> clip (x, y, z, w) for eq. 15.6 inverted (exact for dyadic values)."""
    p = np.asarray(points, dtype=np.float64)
    x = (p[:, 0] / width * 2.0 - 1.0) * w
    y = (1.0 - p[:, 1] / height * 2.0) * w
    return np.stack([x, y, np.full(len(p), z * w), np.full(len(p), w)], axis=1)


# ---------------------------------------------------------------- fixture TOML text

def toml_value(v) -> str:
    """A Python value as a TOML value: numbers as written by ``repr`` (``60``, ``1.0``), lists
    ``[a, b]``, dicts as inline tables ``{ k = v, ... }``, strings double-quoted."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


def _body(table) -> str:
    """A table's lines: a dict as ``key = value`` lines, a string verbatim (newline-ended)."""
    if isinstance(table, str):
        return table if not table or table.endswith("\n") else table + "\n"
    return "".join(f"{k} = {toml_value(v)}\n" for k, v in table.items())


#: The look-at camera most small fixtures use.
CAMERA = {"position": [0, 0, -4], "target": [0, 0, 0]}
#: A coarse unit sphere and one directional light, the smallest lit fixture's content.
SPHERE = {"mesh": "sphere", "params": {"radius": 1.0, "rings": 6, "segments": 12}}
DIRECTIONAL = {"type": "directional", "direction": [1, -1, 1]}


def fixture_toml(*, scene=None, image=None, camera=CAMERA, ambient=None, objects=(), lights=(),
                 extra="") -> str:
    """The text of a scene fixture: ``[scene]`` (default ``chapter = 15``), then ``[image]``,
    ``[camera]``, ``[ambient]`` where given, one ``[[objects]]`` / ``[[lights]]`` table per
    entry, then ``extra`` verbatim. Each table is a dict (``key = value`` lines) or a string
    (its body, verbatim, for what a dict cannot say: sub-tables, deliberate mistakes)."""
    parts = ["[scene]\n" + _body({"chapter": 15} if scene is None else scene)]
    for name, table in (("image", image), ("camera", camera), ("ambient", ambient)):
        if table is not None:
            parts.append(f"[{name}]\n" + _body(table))
    parts += ["[[objects]]\n" + _body(o) for o in objects]
    parts += ["[[lights]]\n" + _body(lt) for lt in lights]
    return "".join(parts) + extra


def write_fixture(folder: Path, body: str, name: str = "scene", *,
                  camera={"position": [0, 0, -5], "target": [0, 0, 0]}) -> Path:
    """``folder/NAME.toml``: a chapter 15 fixture with a look-at camera and ``body`` (objects
    and other tables) after it."""
    path = Path(folder) / f"{name}.toml"
    path.write_text(fixture_toml(camera=camera, extra=body))
    return path


def obj(mesh: str = "sphere", extra: str = "") -> str:
    """An ``[[objects]]`` table of ``mesh`` with ``extra`` lines."""
    return f'[[objects]]\nmesh = "{mesh}"\n{extra}'


# ---------------------------------------------------------------- a harness project for pytester

FAKES = textwrap.dedent('''
    """Fake scene loader and renderer: a fixture's [fake] table sets the picture."""
    import hashlib, tomllib
    from pathlib import Path
    from types import SimpleNamespace
    import numpy as np

    def load_scene(path, root=None):
        data = Path(path).read_bytes()
        raw = tomllib.loads(data.decode())
        fake = raw.get("fake", {})
        objects = tuple(SimpleNamespace(indices=np.zeros((n, 3), np.int32))
                        for n in fake.get("triangles", []))
        return SimpleNamespace(name=Path(path).stem, path=Path(path), compare=raw.get("compare", {}),
                               sha256=hashlib.sha256(data).hexdigest(), pbr=raw.get("pbr"),
                               image=SimpleNamespace(ssaa=1), fake=fake, objects=objects)

    def picture(fake, h=24, w=32):
        y, x = np.mgrid[0:h, 0:w]
        b = fake.get("brightness", 0.5)
        color = np.stack([b * x / w, b * y / h, np.full((h, w), b)], -1).astype(np.float32)
        obj = ((x > 8) & (x < 24)).astype(np.int32)
        n = np.zeros((h, w, 3), np.float32); n[..., 2] = -obj
        gb = {"depth": np.where(obj > 0, 3.0, np.inf).astype(np.float32), "normal": n, "geo_normal": n,
              "uv": np.stack([x / w, y / h], -1).astype(np.float32) * obj[..., None],
              "object_id": obj, "triangle_id": np.where(obj > 0, 0, -1).astype(np.int32),
              "albedo": (0.5 * obj[..., None] * np.ones(3)).astype(np.float32)}
        return SimpleNamespace(color=color, gbuffer=gb, stats={})

    def render(scene):
        with open(Path(scene.path).parent.parent / "renders.log", "a") as f:
            f.write(scene.name + "\\n")
        if scene.fake.get("raise"):
            raise RuntimeError("renderer exploded")
        result = picture(scene.fake)
        result.stats = scene.fake.get("stats", {})      # [fake.stats]: impl.scene.results.RENDER_STATS
        return result
''')

#: The ini of a project whose harness uses the fakes (``fakes.py`` next to it).
FAKE_INI = textwrap.dedent("""
    [pytest]
    pythonpath = .
    harness_scenes_dir = scenes
    harness_scene_loader = fakes:load_scene
    harness_renderer = fakes:render
""")


def add_scene(pytester, fakes, name, body="", golden="same", golden_body=None, scenes=None):
    """Write scenes/NAME.toml (or ``scenes``/NAME.toml) and (unless golden is None) its golden,
    rendered by the fake from ``golden_body`` (default: the same fixture). ``golden="stale"``
    records a wrong hash."""
    from reference.goldens import write_golden_folder

    path = (scenes or pytester.path / "scenes") / f"{name}.toml"
    path.write_text(body)
    if golden is None:
        return path
    raw = tomllib.loads(golden_body if golden_body is not None else body)
    pic = fakes.picture(raw.get("fake", {}))
    sha = hashlib.sha256(path.read_bytes()).hexdigest() if golden != "stale" else "0" * 64
    folder = pytester.path / "golden" / name
    folder.mkdir(parents=True)
    pbr = {}
    if "pbr" in raw:       # a noisy mean around the picture, with its per-sample variance
        rng = np.random.default_rng(5)
        var = np.full(pic.color.shape, 0.01, np.float32)
        pbr = {"pbr": (pic.color + rng.normal(0, np.sqrt(0.01 / 64), pic.color.shape)).astype(np.float32),
               "pbr_variance": var}
    write_golden_folder(folder, gbuffer=pic.gbuffer, book=pic.color,
                        meta={"scene_sha256": sha, "spp": 1, "command": "test",
                              "pbr": {"spp": 64, "images": 8}},
                        preview=(pic.color * 255).astype("uint8"), **pbr)
    return path


def results(pytester):
    """The project's ``reports/results.json``."""
    return json.loads((pytester.path / "reports" / "results.json").read_text())


# ---------------------------------------------------------------- negative controls

def camera_shift_1px(scene):
    """Move a look-at camera (position and target) right by one pixel's width at the target."""
    cam = scene.camera
    assert cam.target is not None, "the 1 px control needs a look-at camera"
    forward = cam.target - cam.position
    dist = np.linalg.norm(forward)
    forward = forward / dist
    up = cam.up if cam.up is not None else np.array([0.0, 1.0, 0.0])
    right = np.cross(up, forward)
    right /= np.linalg.norm(right)
    step = right * 2 * dist * math.tan(math.radians(cam.fov_x) / 2) / scene.image.width
    return dataclasses.replace(scene, camera=dataclasses.replace(
        cam, position=cam.position + step, target=cam.target + step))


def albedo_2_percent(scene):
    return dataclasses.replace(scene, objects=tuple(
        dataclasses.replace(o, material=dataclasses.replace(o.material, diffuse=o.material.diffuse * 1.02))
        for o in scene.objects))


def missing_light(scene):
    assert scene.lights, "the missing-light control needs a lit fixture"
    return dataclasses.replace(scene, lights=scene.lights[1:])


def mirrored_handedness(scene):
    """The world mirrored in the x = 0 plane (objects and lights; the camera stays): what a
    renderer with the wrong handedness would draw. R' = D R D with D = diag(-1, 1, 1):
    heading and bank change sign, quaternion [w, x, y, z] -> [w, x, -y, -z]; the scale's x
    sign flips, so the winding rule keeps the outside out."""
    flip = np.array([-1.0, 1.0, 1.0])

    def mirrored(o):
        kw = {"position": o.position * flip, "scale": o.scale * flip}
        if o.orientation is not None:
            kw["orientation"] = o.orientation * np.array([-1.0, 1.0, -1.0])
        if o.quaternion is not None:
            kw["quaternion"] = o.quaternion * np.array([1.0, 1.0, -1.0, -1.0])
        return dataclasses.replace(o, **kw)

    def light(lt):
        return dataclasses.replace(
            lt, position=None if lt.position is None else lt.position * flip,
            direction=None if lt.direction is None else lt.direction * flip)

    return dataclasses.replace(scene, objects=tuple(mirrored(o) for o in scene.objects),
                               lights=tuple(light(lt) for lt in scene.lights))


def light_2_percent(scene):
    """The first light 2 % brighter (on a noisy path-traced golden: the noise-aware bias gate
    must still see it)."""
    first = scene.lights[0]
    return dataclasses.replace(scene, lights=(dataclasses.replace(first, color=first.color * 1.02),)
                               + scene.lights[1:])


def flipped_v(scene):
    def flipped(o):
        return o if o.uvs is None else dataclasses.replace(o, uvs=o.uvs * [1.0, -1.0] + [0.0, 1.0])
    return dataclasses.replace(scene, objects=tuple(flipped(o) for o in scene.objects))


#: How far depth_order_swapped moves the first object back: 0.02 at depth ~4 is 5e-3
#: relative, 50 times the G-buffer's depth tolerance, yet a small offset.
DEPTH_SWAP = 0.02


def depth_order_swapped(scene):
    """The first object moved DEPTH_SWAP back along the camera's view direction: in
    ch15_tie_depth_order red then lies 0.01 behind blue (the overlap shows the wrong quad); in
    ch15_depth_interpenetration the intersection line moves (a band of wrong-object pixels
    whose depths differ by 0 to 0.02)."""
    cam = scene.camera
    forward = cam.target - cam.position
    forward = forward / np.linalg.norm(forward)
    first = scene.objects[0]
    return dataclasses.replace(scene, objects=(
        dataclasses.replace(first, position=first.position + DEPTH_SWAP * forward),) + scene.objects[1:])


CONTROLS = {"camera shift 1 px": camera_shift_1px, "albedo +2 %": albedo_2_percent,
            "missing light": missing_light, "mirrored handedness": mirrored_handedness,
            "flipped v": flipped_v, "depth order swapped": depth_order_swapped,
            "light +2 %": light_2_percent}

#: fixture -> control -> the passes that must reject it
CASES = {
    "ch02_handedness_markers": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "missing light": ("book",), "mirrored handedness": ("gbuffer", "book"),
        "flipped v": ("gbuffer",)},
    "ch15_texture_quad_bilinear": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "mirrored handedness": ("gbuffer", "book"), "flipped v": ("gbuffer", "book")},
    "ch15_pbr_sphere_directional": {
        "camera shift 1 px": ("gbuffer", "book", "pbr"), "albedo +2 %": ("gbuffer", "book", "pbr"),
        "missing light": ("book", "pbr"), "mirrored handedness": ("gbuffer", "book", "pbr")},
    # noisy goldens (path, constant emitter): the bias gate counts only a significant bias
    "ch15_pbr_icosphere_point_ambient": {"albedo +2 %": ("book", "pbr"), "light +2 %": ("book", "pbr")},
    "ch15_pbr_ambient_box": {"albedo +2 %": ("book", "pbr")},
    "ch15_tie_depth_order": {"depth order swapped": ("gbuffer", "book")},
    "ch15_depth_interpenetration": {"depth order swapped": ("gbuffer", "book")},
    "ch15_tie_room_corner": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "missing light": ("book",), "mirrored handedness": ("gbuffer", "book")},
    "ch15_tie_floor_edge": {"albedo +2 %": ("gbuffer", "book"), "missing light": ("book",)},
    "ch15_tie_ssaa_edge": {"albedo +2 %": ("gbuffer", "book"), "missing light": ("book",)},
    "ch15_ssaa": {"camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book")},
    "ch15_tie_texel_edge": {
        "camera shift 1 px": ("gbuffer", "book"), "flipped v": ("gbuffer", "book"),
        "albedo +2 %": ("gbuffer", "book")},
}
