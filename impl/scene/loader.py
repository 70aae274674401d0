"""Load a scene fixture (TOML) into the plain data of :mod:`impl.scene.model`.

``load_scene`` reads the file with :mod:`tomllib`, validates every table, tessellates the
meshes through :mod:`impl.mesh`, reads the textures and hashes the fixture together with every
file it references (``Scene.sha256``, which decides when goldens are stale).
"""
from __future__ import annotations

import copy
import hashlib
import tomllib
from pathlib import Path

import numpy as np

from .compare_table import validate as validate_compare
from .errors import SceneError
from .files import file_problem
from .limits import FIXTURE_BYTES, MAX_NESTING
from .model import Scene
from .objects import Context, parse_objects
from .pbr_rules import check_lit_per_point, check_nothing_culled_in_view
from .pbr_smooth import check_smooth_normals
from .schema import Checker
from .sections import (parse_ambient, parse_camera, parse_fog, parse_header, parse_image,
                       parse_light, parse_lighting, parse_pbr)
from .texture_images import BUILTIN_VERSION
from .visibility_table import check_rooms, parse_visibility

TOP_LEVEL_KEYS = {"scene", "image", "camera", "ambient", "lighting", "fog", "objects", "lights",
                  "pbr", "compare", "visibility"}
DEFAULT_ROOT = "tests/scenes"


def load_scene(path: str | Path, root: str | Path | None = None) -> Scene:
    """Load, validate and tessellate the fixture at ``path``.

    ``root`` is the fixtures folder that referenced files may not leave (default: the
    fixture's own folder). Raises :class:`SceneError` (a ``ValueError``) naming the file, the
    key, the expected and the actual value, and the fix.
    """
    path = Path(path)
    ck = Checker(path)
    data, doc = read_document(path)
    ck.table("", doc, TOP_LEVEL_KEYS)
    ctx = Context(ck, path.parent.resolve(), Path(root).resolve() if root else path.parent.resolve())
    name, chapter, description = parse_header(ck, ck.require(
        doc, "", "scene", "a [scene] table", "Add [scene] with chapter = N."), path.stem)
    image = parse_image(ck, doc.get("image", {}))
    camera = parse_camera(ck, ck.require(doc, "", "camera", "a [camera] table",
                                         "Add [camera] with position and target (or orientation)."))
    entries = ck.table_list("objects", ck.require(doc, "", "objects", "at least one [[objects]] table",
                                                  'Add [[objects]] with mesh = "sphere".'))
    if not entries:
        ck.fail("objects", "at least one [[objects]] table", entries, 'Add [[objects]] with mesh = "sphere".')
    compare = doc.get("compare", {})
    validate_compare(compare, "pbr" in doc, str(path))
    visibility = copy.deepcopy(parse_visibility(ck, doc.get("visibility", {})))
    ctx.camera, ctx.width = camera, image.width
    objects = parse_objects(ctx, entries)                # the expensive part: tables checked first
    lights = [parse_light(ck, f"lights[{k}]", t)
              for k, t in enumerate(ck.table_list("lights", doc.get("lights", [])))]
    scene = Scene(
        name=name, chapter=chapter, description=description, path=path,
        sha256=fixture_hash(data, ctx),
        image=image, camera=camera, objects=tuple(objects), lights=tuple(lights),
        ambient=parse_ambient(ck, doc.get("ambient", {})),
        fog=parse_fog(ck, doc["fog"]) if "fog" in doc else None,
        lighting=parse_lighting(ck, doc.get("lighting", {})),
        pbr=parse_pbr(ck, doc["pbr"]) if "pbr" in doc else None,
        compare=copy.deepcopy(compare),
        visibility=visibility,
        files=tuple(ctx.files),
    )
    check_rooms(ck, scene.visibility, [o.group for o in scene.objects])
    if scene.pbr is not None:
        check_pbr(ck, scene)
    return scene


def read_document(path: Path) -> tuple[bytes, dict]:
    """The fixture's bytes and its TOML document, checked for size (limit fixture_bytes),
    UTF-8, TOML syntax and nesting depth (MAX_NESTING) before any other code walks it."""
    try:
        size = path.stat().st_size
        FIXTURE_BYTES.check(path, "(file)", size, "bytes")
        data = path.read_bytes()
    except (OSError, RuntimeError, ValueError) as err:
        if isinstance(err, SceneError):
            raise
        raise SceneError(path, "(file)", "a readable scene fixture", file_problem(err),
                         "Check the path; fixtures live in tests/scenes/NAME.toml.") from None
    try:
        doc = tomllib.loads(data.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise SceneError(path, "(toml)", "valid UTF-8 TOML", f"a syntax error: {err}",
                         "Fix the syntax at the position shown (see https://toml.io).") from None
    except RecursionError:
        raise SceneError(path, "(toml)", f"arrays and tables nested at most {MAX_NESTING} deep",
                         "deeper nesting", "Flatten the nested arrays.") from None
    check_nesting(path, doc)
    return data, doc


def check_nesting(path: Path, doc: dict) -> None:
    """Reject values nested deeper than MAX_NESTING (walked without recursion)."""
    stack = [(doc, "", 0)]
    while stack:
        value, key, depth = stack.pop()
        if depth > MAX_NESTING:
            raise SceneError(path, key or "(toml)", f"arrays and tables nested at most {MAX_NESTING} deep",
                             f"more than {MAX_NESTING} levels", "Flatten the nested arrays.")
        items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
        for name, child in items:
            if isinstance(child, (dict, list)):
                child_key = f"{key}[{name}]" if isinstance(name, int) else f"{key}.{name}".lstrip(".")
                stack.append((child, child_key, depth + 1))


def fixture_hash(data: bytes, ctx: Context) -> str:
    """sha256 over the fixture bytes, then per referenced file its path relative to the root and
    its bytes, then the names of the built-in textures used with their version."""
    h = hashlib.sha256(data)
    for file in ctx.files:
        h.update(b"\0file\0" + file.relative_to(ctx.root).as_posix().encode() + b"\0")
        h.update(file.read_bytes())
    for name in ctx.builtins:
        h.update(f"\0builtin\0{name}\0{BUILTIN_VERSION}".encode())
    return h.hexdigest()


def check_pbr(ck: Checker, scene: Scene) -> None:
    """A [pbr] scene must be something Mitsuba's stock integrators render as the book's Lambert
    model: no clamping, specular, fog, linear or missing distance attenuation, transparency,
    blend modes other than alpha (Mitsuba has no add / subtract / multiply frame buffer), alpha
    test, pattern, and no shadows (one convex object, since Mitsuba always traces shadows);
    then lit per point and nothing culled in view (:mod:`impl.scene.pbr_rules`), and smooth
    normals close enough to the facets (:mod:`impl.scene.pbr_smooth`)."""
    why = "Mitsuba's stock integrators cannot represent it"
    if scene.lighting.clamp:
        ck.fail("lighting.clamp", "clamp = false in a [pbr] scene", True,
                "Add [lighting] clamp = false: Mitsuba does not clamp, so a clamped image differs "
                "wherever a colour exceeds 1.")
    if scene.fog is not None:
        ck.fail("fog", "no [fog] in a [pbr] scene", "a [fog] table",
                f"Remove [fog] or [pbr]: {why} (no fog).", described=True)
    for k, light in enumerate(scene.lights):
        if light.pyramid is not None:
            ck.fail(f"lights[{k}].shape", 'shape = "cone" in a [pbr] scene', "pyramid",
                    f"Mitsuba's spot emitter is round (a cone); {why} as a rectangular spot. Use a "
                    "cone spot, or drop [pbr] (the book pass still checks the pyramid).")
        if light.type != "directional" and light.attenuation.model != "inverse_square":
            ck.fail(f"lights[{k}].attenuation.model", 'model = "inverse_square" in a [pbr] scene',
                    light.attenuation.model,
                    f"Mitsuba's point and spot lights always fall off as 1/d^2; {why} otherwise.")
    if len(scene.objects) != 1:
        ck.fail("objects", "exactly one (convex) object in a [pbr] scene", f"{len(scene.objects)} objects",
                "Mitsuba traces shadows and the book's model has none; keep one convex object "
                "so that no surface shadows another.", described=True)
    obj = scene.objects[0]
    m = obj.material
    checks = [("specular", np.any(m.specular != 0), m.specular.tolist(), "m_spec = [0, 0, 0] (Lambert only)"),
              ("opacity", m.opacity < 1, m.opacity, "opacity = 1"),
              ("blend", m.blend != "alpha", m.blend, 'blend = "alpha"'),
              ("alpha_cutoff", m.alpha_cutoff > 0, m.alpha_cutoff, "alpha_cutoff = 0"),
              ("pattern", m.pattern is not None, "a pattern table", "no pattern")]
    for name, bad, got, want in checks:
        if bad:
            ck.fail(f"objects[0].material.{name}", f"{want} in a [pbr] scene", got,
                    f"Set {want} or remove [pbr]: {why}.")
    if not is_convex(obj.positions, obj.indices):
        ck.fail("objects[0].mesh", "a convex mesh in a [pbr] scene", obj.mesh_kind,
                "Use a convex shape (sphere, box, plane, ...): a concave mesh shadows itself in "
                "Mitsuba but not in the book's model.")
    check_lit_per_point(ck, scene)
    check_nothing_culled_in_view(ck, scene)
    check_smooth_normals(ck, scene)


CONVEX_BATCH = 1 << 22      # vertex-face heights per batch in is_convex (32 MB, not V x F at once)


def is_convex(positions: np.ndarray, indices: np.ndarray, rel_tol: float = 1e-6) -> bool:
    """True when no vertex lies in front of any face plane (front = the face normal side):
    the surface then bounds a convex region and cannot shadow itself (affine maps keep this)."""
    p0, p1, p2 = (positions[indices[:, i]] for i in range(3))
    n = np.cross(p1 - p0, p2 - p0)
    area = np.linalg.norm(n, axis=1)
    keep = area > 1e-12 * max(area.max(initial=0.0), 1e-300)
    n = n[keep] / area[keep, None]
    offset = np.einsum("ij,ij->i", p0[keep], n)
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    step = max(1, CONVEX_BATCH // max(len(positions), 1))     # V x step heights at a time
    for s in range(0, len(n), step):
        if (positions @ n[s:s + step].T - offset[s:s + step]).max(initial=0.0) > rel_tol * max(extent, 1e-300):
            return False
    return True


def list_fixtures(root: str | Path = DEFAULT_ROOT) -> list[Path]:
    """The fixture files ``root/*.toml``, sorted. A relative ``root`` that does not exist
    from the working directory is taken relative to the repository checkout."""
    folder = Path(root)
    if not folder.is_absolute() and not folder.is_dir():
        folder = Path(__file__).resolve().parents[2] / folder
    return sorted(folder.glob("*.toml"))
