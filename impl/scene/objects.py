"""Parser of ``[[objects]]``: the mesh (tessellated through :mod:`impl.mesh`), its placement
(position, heading-pitch-bank or quaternion, scale: 10.3, 10.4, 8.3), its material and
texture (15.4, 15.6), and ``array`` expansion into identical copies."""
from __future__ import annotations

import inspect
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from impl.mesh.generators import GENERATORS, triangle_count
from impl.mesh.normals import vertex_normals
from impl.mesh.strips import fan_to_triangles, strip_to_triangles
from impl.mesh.trimesh import TriMesh
from impl.mesh.uv_projection import UV_PROJECTIONS, project_uvs
from impl.mesh.weld import weld

from .files import resolve_inside
from .limits import MAX_ARRAY_COPIES, MESH_FACES, MESH_VERTICES, OBJECT_TRIANGLES, SCENE_TRIANGLES, TEXTURE_PIXELS
from .lod import apply_lod, parse_lod
from .model import BLEND_MODES, BarycentricPattern, Material, Object, Texture
from .errors import SceneError
from .schema import Checker
from .sections import parse_orientation
from .texture_images import BUILTINS, TexturePixelsError, builtin, read_texture

GENERATOR_NAMES = tuple(sorted(GENERATORS))     # the fixture format's mesh names: box, cone, ..., torus
INLINE_KINDS = ("triangles", "strip", "fan")
MESH_KINDS = GENERATOR_NAMES + ("file",) + INLINE_KINDS

OBJECT_KEYS = {"name", "group", "mesh", "params", "file", "vertices", "indices", "uvs",
               "vertex_normals", "normals", "weld", "position", "orientation", "quaternion",
               "scale", "shading", "cull", "array", "material", "uv_projection", "lod"}
MATERIAL_KEYS = {"diffuse", "specular", "shininess", "texture", "texture_filter", "texture_wrap",
                 "opacity", "alpha_cutoff", "pattern", "blend"}
PATTERN_KEYS = {"type", "triangle"}
# keys that only apply to some mesh kinds
KIND_KEYS = {"params": GENERATOR_NAMES, "file": ("file",), "vertices": INLINE_KINDS,
             "indices": INLINE_KINDS, "uvs": INLINE_KINDS, "vertex_normals": INLINE_KINDS}


@dataclass
class Context:
    """What object parsing needs besides the table: the checker, the folders, and the
    referenced files and texture cache it fills."""
    ck: Checker
    base: Path                                     # folder of the fixture
    root: Path                                     # fixtures folder (paths may not leave it)
    files: list[Path] = field(default_factory=list)   # referenced files, first-use order
    builtins: list[str] = field(default_factory=list)  # builtin textures used
    textures: dict = field(default_factory=dict)       # source -> texels
    camera: object = None                          # for level of detail (15.7.1): the camera
    width: int = 0                                 # and the image width in pixels

    def use_file(self, path: Path) -> None:
        if path not in self.files:
            self.files.append(path)


def parse_objects(ctx: Context, entries: list[dict]) -> list[Object]:
    """All ``[[objects]]`` entries, arrays expanded, in fixture order (id = index + 1)."""
    objects: list[Object] = []
    ids: dict[str, int] = {}                       # name -> object id (1-based, arrays expanded)
    triangles = 0
    for k, table in enumerate(entries):
        copies = parse_object(ctx, f"objects[{k}]", table, default_name=f"object{len(objects) + 1}")
        triangles += sum(len(c.indices) for c in copies)
        SCENE_TRIANGLES.check(ctx.ck.file, f"objects[{k}]", triangles, "triangles up to this object")
        for obj in copies:
            if obj.name in ids:
                ctx.ck.fail(f"objects[{k}].name", "a name not used by another object", obj.name,
                            f"Object {ids[obj.name]} already has this name; pick another one.")
            objects.append(obj)
            ids[obj.name] = len(objects)
    return objects


def parse_object(ctx: Context, key: str, table: dict, default_name: str) -> list[Object]:
    """One ``[[objects]]`` table -> one Object, or its copies when ``array`` is given."""
    ck = ctx.ck
    t = ck.table(key, table, OBJECT_KEYS)
    name = ck.string(f"{key}.name", t.get("name", default_name))
    group = ck.string(f"{key}.group", t.get("group", ""))
    kind = ck.choice(f"{key}.mesh", ck.require(t, key, "mesh", "a mesh kind",
                     'Add mesh = "sphere" (or another generator), "file", "triangles", "strip" or "fan".'),
                     MESH_KINDS)
    for name_, kinds in KIND_KEYS.items():
        if name_ in t and kind not in kinds:
            ck.fail(f"{key}.{name_}", f'no {name_} with mesh = "{kind}"', t[name_],
                    f"Remove it; {name_} applies to mesh = {' | '.join(kinds)}.")
    positions, indices, normals, uvs = build_mesh(ctx, key, t, kind)
    position = ck.vector(f"{key}.position", t.get("position", [0.0, 0.0, 0.0]), 3)
    orientation, quaternion = parse_rotation(ck, key, t)
    scale = parse_scale(ck, f"{key}.scale", t.get("scale", 1.0))
    material = parse_material(ctx, f"{key}.material", t.get("material", {}))
    shading = ck.choice(f"{key}.shading", t.get("shading", "gouraud"), ("flat", "gouraud", "phong"))
    cull = ck.choice(f"{key}.cull", t.get("cull", "back"), ("back", "front", "none"))
    for arr in (positions, indices, normals, uvs):
        if arr is not None:
            arr.setflags(write=False)
    obj = Object(name, positions, indices, normals, uvs, position, orientation, quaternion, scale,
                 material, shading, cull, kind, group)
    copies = [obj]
    if "array" in t:
        count, spacing = parse_array(ck, f"{key}.array", t["array"])
        copies = [replace(obj, name=f"{name}[{i},{j},{k}]", position=position + spacing * (i, j, k))
                  for k in range(count[2]) for j in range(count[1]) for i in range(count[0])]
    if "lod" in t:                # 15.7.1: each copy draws the level its projected size selects
        spec = parse_lod(ck, f"{key}.lod", t["lod"])
        copies = [apply_lod(c, spec, ctx.camera, ctx.width) for c in copies]
    return copies


def parse_rotation(ck: Checker, key: str, t: dict) -> tuple[np.ndarray | None, np.ndarray | None]:
    """orientation = {heading, pitch, bank} (deg) or quaternion = [w, x, y, z] (normalised)."""
    if "orientation" in t and "quaternion" in t:
        ck.fail(f"{key}.quaternion", "either orientation or quaternion, not both", "both",
                "Remove one of them.", described=True)
    if "quaternion" in t:
        q = ck.vector(f"{key}.quaternion", t["quaternion"], 4)
        norm = float(np.linalg.norm(q))
        if norm < 1e-12:
            ck.fail(f"{key}.quaternion", "a non-zero quaternion [w, x, y, z]", t["quaternion"],
                    "Use [1, 0, 0, 0] for no rotation.")
        return None, q / norm
    return parse_orientation(ck, f"{key}.orientation", t.get("orientation", {})), None


def parse_scale(ck: Checker, key: str, value) -> np.ndarray:
    """A uniform number or [sx, sy, sz]; no zero (negative = mirror, which flips winding)."""
    if isinstance(value, list):
        scale = ck.vector(key, value, 3)
    else:
        scale = np.full(3, ck.number(key, value))
    if np.any(np.abs(scale) < 1e-12):
        ck.fail(key, "non-zero scale factors", value,
                "A zero scale flattens the object; use a small value or remove the object.")
    return scale


def parse_array(ck: Checker, key: str, value) -> tuple[tuple[int, int, int], np.ndarray]:
    """array = {count = [nx, ny, nz], spacing = [dx, dy, dz]}."""
    t = ck.table(key, value, {"count", "spacing"})
    raw = ck.require(t, key, "count", "a list of 3 integers >= 1", "Add count = [nx, ny, nz].")
    if not isinstance(raw, list) or len(raw) != 3:
        ck.fail(f"{key}.count", "a list of 3 integers >= 1", raw, "Write count = [nx, ny, nz].")
    count = tuple(ck.integer(f"{key}.count[{i}]", c, lo=1) for i, c in enumerate(raw))
    if count[0] * count[1] * count[2] > MAX_ARRAY_COPIES:
        ck.fail(f"{key}.count", f"at most {MAX_ARRAY_COPIES} copies", raw, "Use fewer copies.")
    spacing = ck.vector(f"{key}.spacing", ck.require(t, key, "spacing", "a list of 3 numbers",
                                                     "Add spacing = [dx, dy, dz]."), 3)
    return count, spacing


def build_mesh(ctx: Context, key: str, t: dict, kind: str):
    """Tessellate the object's mesh -> (positions, indices, normals | None, uvs | None)."""
    ck = ctx.ck
    if kind in INLINE_KINDS:
        positions, indices, normals, uvs = inline_mesh(ck, key, t, kind)
    elif kind == "file":
        path = resolve_inside(ck, f"{key}.file", ck.require(t, key, "file", "a mesh file path",
                              'Add file = "meshes/name.ply" (or .obj).'), ctx.base, ctx.root, (".ply", ".obj"))
        ctx.use_file(path)
        from impl.mesh.io import MeshFileError, read_mesh  # only scenes with mesh files pay for it
        try:
            mesh = read_mesh(path, max_vertices=MESH_VERTICES.value(), max_faces=MESH_FACES.value())
        except MeshFileError as err:
            if err.limit is not None:
                (MESH_VERTICES if err.limit == "vertices" else MESH_FACES).check(
                    ck.file, f"{key}.file", err.asked, f'declared by "{t["file"]}"')
            ck.fail(f"{key}.file", "a readable OBJ or PLY triangle mesh", f'"{t["file"]}" ({err.problem})',
                    err.fix, described=True)
        positions, indices, normals, uvs = mesh.positions, mesh.indices, mesh.normals, mesh.uvs
    else:
        mesh = generate(ck, key, kind, t.get("params", {}))
        positions, indices, normals, uvs = mesh.positions, mesh.indices, mesh.normals, mesh.uvs
    mode = ck.choice(f"{key}.normals", t.get("normals", "auto"), ("auto", "none", "average", "angle"))
    if "vertex_normals" in t and mode in ("average", "angle"):
        ck.fail(f"{key}.normals", '"auto" (keep vertex_normals) or "none"', mode,
                "Remove vertex_normals or let normals recompute them, not both.")
    if "weld" in t:
        tol = ck.number(f"{key}.weld", t["weld"], lo=0, fix="Use a welding distance >= 0, e.g. 1e-6.")
        welded = weld(TriMesh(positions, indices, normals, uvs), tol)
        positions, indices, normals, uvs = welded.positions, welded.indices, welded.normals, welded.uvs
    if len(indices) == 0:
        ck.fail(f"{key}.mesh", "a mesh with at least one triangle", "no triangles" + (
            f" (welding with weld = {t['weld']} merged every triangle away)" if "weld" in t else ""),
                "Use a smaller weld tolerance, or give the object non-degenerate triangles.", described=True)
    OBJECT_TRIANGLES.check(ck.file, f"{key}.mesh", len(indices))
    if mode == "none":
        normals = None
    elif mode in ("average", "angle"):
        normals = vertex_normals(positions, indices, weighting=mode)
    if "uv_projection" in t:      # 15.6: uvs by projection, seams duplicated (impl.mesh.uv_projection)
        method = ck.choice(f"{key}.uv_projection", t["uv_projection"], UV_PROJECTIONS)
        projected = project_uvs(TriMesh(positions, indices, normals, uvs), method)
        positions, indices, normals, uvs = projected.positions, projected.indices, projected.normals, projected.uvs
    as_array = lambda a, dt: None if a is None else np.ascontiguousarray(a, dtype=dt)  # noqa: E731
    return (as_array(positions, np.float64), as_array(indices, np.int32),
            as_array(normals, np.float64), as_array(uvs, np.float64))


def inline_mesh(ck: Checker, key: str, t: dict, kind: str):
    """mesh = "triangles" | "strip" | "fan" with inline vertices (strips/fans by impl.mesh.strips)."""
    positions = ck.rows(f"{key}.vertices", ck.require(t, key, "vertices", "a list of [x, y, z] rows",
                        "Add vertices = [[x, y, z], ...]."), 3, min_rows=3)
    n = len(positions)
    raw = ck.require(t, key, "indices", "vertex indices", "Add indices = [...] (0-based).")
    if kind == "triangles":
        indices = ck.rows(f"{key}.indices", raw, 3, integer=True)
    else:
        indices = ck.index_list(f"{key}.indices", raw, min_len=3)
    if indices.min() < 0 or indices.max() >= n:
        ck.fail(f"{key}.indices", f"0-based indices in [0, {n - 1}]", raw,
                f"There are {n} vertices; fix the out-of-range index.")
    if kind != "triangles":
        indices = (strip_to_triangles if kind == "strip" else fan_to_triangles)(indices.astype(np.int32))
    uvs = normals = None
    if "uvs" in t:
        uvs = ck.rows(f"{key}.uvs", t["uvs"], 2)
        if len(uvs) != n:
            ck.fail(f"{key}.uvs", f"{n} rows, one per vertex", t["uvs"], "Give one [u, v] per vertex.")
    if "vertex_normals" in t:
        normals = ck.rows(f"{key}.vertex_normals", t["vertex_normals"], 3)
        lengths = np.linalg.norm(normals, axis=1) if len(normals) == n else None
        if lengths is None or np.any(lengths < 1e-12):
            ck.fail(f"{key}.vertex_normals", f"{n} non-zero [x, y, z] rows, one per vertex",
                    t["vertex_normals"], "Give one non-zero normal per vertex.")
        normals = normals / lengths[:, None]
    return positions, indices, normals, uvs


def generate(ck: Checker, key: str, kind: str, params):
    """Call the impl.mesh generator ``kind`` with the fixture's ``params`` (keyword arguments)."""
    gen = GENERATORS[kind]
    t = ck.table(f"{key}.params", params, inspect.signature(gen).parameters)
    kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in t.items()}
    try:
        OBJECT_TRIANGLES.check(ck.file, f"{key}.params", triangle_count(kind, **kwargs),
                               f"triangles the {kind} generator makes for these params")
        return gen(**kwargs)
    except (ValueError, TypeError) as err:
        if isinstance(err, SceneError):
            raise
        ck.fail(f"{key}.params", f"valid arguments of the {kind} generator", params,
                f"The generator said: {err}")


def parse_material(ctx: Context, key: str, value) -> Material:
    """[objects.material]: m_diff, m_spec, m_gls (15.4), texture (15.6), opacity, alpha test,
    blend mode (15.10)."""
    ck = ctx.ck
    t = ck.table(key, value, MATERIAL_KEYS)
    diffuse = ck.color(f"{key}.diffuse", t.get("diffuse", [1.0, 1.0, 1.0]))
    specular = ck.color(f"{key}.specular", t.get("specular", [0.0, 0.0, 0.0]))
    shininess = ck.number(f"{key}.shininess", t.get("shininess", 1.0), lo=0,
                          fix="Use a glossiness exponent m_gls >= 0.")
    opacity = ck.number(f"{key}.opacity", t.get("opacity", 1.0), lo=0, hi=1, lo_open=True,
                        fix="Use an opacity in (0, 1]; remove the object to make it invisible.")
    alpha_cutoff = ck.number(f"{key}.alpha_cutoff", t.get("alpha_cutoff", 0.0), lo=0, hi=1)
    blend = ck.choice(f"{key}.blend", t.get("blend", "alpha"), BLEND_MODES)
    if blend != "alpha" and opacity < 1.0:
        ck.fail(f"{key}.opacity", f'opacity = 1 with blend = "{blend}"', opacity,
                f'Remove opacity or use blend = "alpha": only alpha blending weights by opacity '
                f'({blend} writes the full colour); scale diffuse to weaken the layer.')
    texture = None
    if "texture" in t:
        filt = ck.choice(f"{key}.texture_filter", t.get("texture_filter", "bilinear"), ("bilinear", "nearest"))
        wrap = ck.choice(f"{key}.texture_wrap", t.get("texture_wrap", "repeat"), ("repeat", "clamp", "mirror"))
        path, texels = load_texture(ctx, f"{key}.texture", t["texture"])
        texture = Texture(path, texels, filt, wrap)
    else:
        for name in ("texture_filter", "texture_wrap"):
            if name in t:
                ck.fail(f"{key}.{name}", f"no {name} without a texture", t[name],
                        'Add texture = "builtin:checker" (or a file) or remove it.')
    pattern = None
    if "pattern" in t:
        if texture is not None:
            ck.fail(f"{key}.pattern", "a texture or a pattern, not both", t["pattern"],
                    "Remove texture or pattern: both would multiply m_diff.")
        pattern = parse_pattern(ck, f"{key}.pattern", t["pattern"])
    return Material(diffuse, specular, shininess, texture, opacity, alpha_cutoff, pattern, blend)


def parse_pattern(ck: Checker, key: str, value) -> BarycentricPattern:
    """material.pattern = { type = "barycentric", triangle = [[x, y, z], x 3] } (fig. 12.20):
    the world-space triangle whose barycentric coordinates colour the surface."""
    t = ck.table(key, value, PATTERN_KEYS)
    ck.choice(f"{key}.type", ck.require(t, key, "type", '"barycentric"', 'Add type = "barycentric".'),
              ("barycentric",))
    triangle = ck.rows(f"{key}.triangle", ck.require(t, key, "triangle", "three [x, y, z] vertices",
                                                     "Add triangle = [[x, y, z], [x, y, z], [x, y, z]]."), 3)
    if len(triangle) != 3:
        ck.fail(f"{key}.triangle", "exactly three [x, y, z] vertices", t["triangle"],
                "Give the triangle's three world-space vertices v1, v2, v3.")
    double_area = np.linalg.norm(np.cross(triangle[1] - triangle[0], triangle[2] - triangle[0]))
    if not double_area > 1e-9 * max(float(np.abs(triangle).max()) ** 2, 1e-300):
        ck.fail(f"{key}.triangle", "a triangle of non-zero area", t["triangle"],
                "Move a vertex off the line through the other two: barycentric coordinates of a "
                "degenerate triangle are undefined (12.6.3).")
    return BarycentricPattern(triangle)


def load_texture(ctx: Context, key: str, value) -> tuple[Path, np.ndarray]:
    """texture = "builtin:<name>" | "textures/x.png" -> (path, read-only float32 texels)."""
    ck = ctx.ck
    source = ck.string(key, value)
    if source.startswith("builtin:"):
        name = source.removeprefix("builtin:")
        ck.choice(key, source, [f"builtin:{n}" for n in BUILTINS])
        path = Path(source)
        if name not in ctx.builtins:
            ctx.builtins.append(name)
    else:
        path = resolve_inside(ck, key, source, ctx.base, ctx.root, (".png", ".exr", ".tif", ".tiff"))
        ctx.use_file(path)
    if source not in ctx.textures:
        try:
            texels = builtin(name) if source.startswith("builtin:") else read_texture(
                path, max_pixels=TEXTURE_PIXELS.value())
        except TexturePixelsError as err:
            TEXTURE_PIXELS.check(ck.file, key, err.pixels, f'{err.width} x {err.height} in "{source}"')
        except (ValueError, OSError) as err:
            ck.fail(key, "a readable image", f'"{source}" ({err})', "Re-save it as 8-bit PNG.",
                    described=True)
        texels.setflags(write=False)
        ctx.textures[source] = texels
    return path, ctx.textures[source]
