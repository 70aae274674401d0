"""The canonical fixtures show what they claim: computed values match impl.math, paired
fixtures differ only in the one setting they compare, and the geometry of each scene has the
property its comment states (checked by projecting with the camera basis of the impl/__init__.py conventions, in test code)."""
from __future__ import annotations

import copy
import functools
import tomllib
from pathlib import Path

import numpy as np
import pytest

from impl.math.euler import object_to_inertial_matrix, object_to_inertial_quaternion
from impl.math.quaternion import slerp, to_matrix
from impl.scene import list_fixtures, load_scene

SCENES = Path(__file__).resolve().parents[1] / "scenes"
OWN = [p for p in list_fixtures(SCENES) if not p.name.startswith("ch16_")]


@functools.cache
def cached(path):
    """Scenes are immutable (frozen dataclasses, read-only arrays): load each once."""
    return load_scene(path)


def scene(name):
    return cached(SCENES / f"{name}.toml")


def raw(name):
    return tomllib.loads((SCENES / f"{name}.toml").read_text())


def obj(sc, name):
    return next(o for o in sc.objects if o.name == name)


def rotation(o):
    return (object_to_inertial_matrix(*np.radians(o.orientation)) if o.orientation is not None
            else to_matrix(o.quaternion))


def world(o, points=None):
    """Contract D: p_world = (p_model * scale) @ R + position."""
    points = o.positions if points is None else points
    return (points * o.scale) @ rotation(o) + o.position


def camera_basis(cam):
    if cam.target is not None:
        f = (cam.target - cam.position) / np.linalg.norm(cam.target - cam.position)
        r = np.cross(cam.up, f)
        r /= np.linalg.norm(r)
        return np.stack([r, np.cross(f, r), f])
    return object_to_inertial_matrix(*np.radians(cam.orientation))


def project(sc, p):
    """Screen coordinates (x right, y down, pixels) and camera z of world points."""
    cam, img = sc.camera, sc.image
    c = (np.atleast_2d(p) - cam.position) @ camera_basis(cam).T
    zoom_x = 1 / np.tan(np.radians(cam.fov_x) / 2)
    zoom_y = zoom_x * img.width / img.height * cam.pixel_aspect
    with np.errstate(divide="ignore", invalid="ignore"):
        x = (1 + zoom_x * c[:, 0] / c[:, 2]) * img.width / 2
        y = (1 - zoom_y * c[:, 1] / c[:, 2]) * img.height / 2
    return x, y, c[:, 2]


def visible_samples(sc, o, n=6):
    """How many barycentric sample points of o's triangles land inside the image and depth range."""
    tri = world(o)[o.indices]
    w = np.array([(i, j, n - i - j) for i in range(n + 1) for j in range(n + 1 - i)], float) / n
    pts = np.einsum("sk,fkd->fsd", w, tri).reshape(-1, 3)
    x, y, z = project(sc, pts)
    inside = ((z > sc.camera.near) & (z < sc.camera.far) & (x >= 0) & (x < sc.image.width)
              & (y >= 0) & (y < sc.image.height))
    return int(inside.sum())


@pytest.mark.parametrize("path", OWN, ids=[p.stem for p in OWN])
def test_every_object_is_in_view(path):
    sc = cached(path)
    hidden = [o.name for o in sc.objects if visible_samples(sc, o) == 0]
    assert not hidden, f"{path.name}: objects outside the view: {hidden[:5]}"


@pytest.mark.parametrize("path", OWN, ids=[p.stem for p in OWN])
def test_fixture_is_described_and_small(path):
    sc = cached(path)
    assert len(sc.description) > 20 and path.read_text().startswith("#")
    assert (sc.image.width, sc.image.height) == (256, 192)


# ---- pairs and families that differ in exactly one setting ----------------------------------

def lookup(doc, dotted):
    node = doc
    for part in dotted.split(".") if dotted else ():
        if isinstance(node, list):
            node = node[int(part)]
        elif isinstance(node, dict):
            node = node.get(part)
        else:
            return None
    return node


def strip_keys(doc, keys):
    """A copy of the parsed fixture without the description and the given dotted keys."""
    doc = copy.deepcopy(doc)
    del doc["scene"]["description"]
    for dotted in keys:
        head, _, last = dotted.rpartition(".")
        lookup(doc, head).pop(last, None)
    return doc


FAMILIES = [
    (["ch15_teapot_flat", "ch15_teapot_gouraud", "ch15_teapot_phong"], ["objects.0.shading"]),
    (["ch15_components_ambient", "ch15_components_diffuse", "ch15_components_specular",
      "ch15_components_combined"], ["lighting.terms"]),
    (["ch15_specular_grid_blinn", "ch15_specular_grid_phong"], ["lighting.specular"]),
    (["ch15_box_detached", "ch15_box_welded"], ["objects.0.weld", "objects.0.normals"]),
    (["ch15_fog_radial", "ch15_fog_depth"], ["fog.distance"]),
    (["ch15_clipping", "ch15_clipping_directx"], ["camera.clip_style"]),
    (["ch15_texture_quad_nearest", "ch15_texture_quad_bilinear"], ["objects.0.material.texture_filter"]),
    (["ch15_backface_cull_back", "ch15_backface_cull_none", "ch15_backface_cull_front"],
     ["objects.0.cull", "objects.1.cull"]),
    (["ch14_strip_vs_list_strip", "ch14_strip_vs_list_list"], ["objects.0.mesh", "objects.0.indices"]),
    (["ch02_cartesia_city", "ch02_cartesia_topdown"], ["camera"]),
]


@pytest.mark.parametrize("names, keys", FAMILIES, ids=[f[0][0] for f in FAMILIES])
def test_families_differ_only_in_their_setting(names, keys):
    docs = [raw(n) for n in names]
    first = strip_keys(docs[0], keys)
    for name, doc in zip(names[1:], docs[1:]):
        assert strip_keys(doc, keys) == first, name
    settings = [repr([lookup(doc, k) for k in keys]) for doc in docs]
    assert len(set(settings)) == len(names)        # and the setting differs in each of them


def test_component_terms_cover_the_combined_image():
    terms = [set(raw(f"ch15_components_{p}")["lighting"]["terms"]) for p in ("ambient", "diffuse", "specular")]
    combined = set(raw("ch15_components_combined")["lighting"]["terms"])
    assert terms == [{"ambient"}, {"diffuse"}, {"specular"}] and combined == set().union(*terms)
    assert all(scene(f"ch15_components_{p}").lighting.clamp is False
               for p in ("ambient", "diffuse", "specular", "combined"))   # unclamped sum is checkable


# ---- computed values against impl.math ------------------------------------------------------

NESTED_FRAMES = [  # name, parent, local position, heading/pitch/bank (deg), uniform scale
    ("house", None, (0.0, 0.0, 3.0), (30, 0, 0), 1.0),
    ("table", "house", (1.2, 0.5, 0.0), (-60, 0, 10), 0.8),
    ("teapot", "table", (0.0, 0.05, 0.2), (45, 0, 0), 0.12),
]


def test_nested_spaces_world_transforms():
    sc = scene("ch03_nested_spaces")
    frames = {}
    for name, parent, t, hpb, s in NESTED_FRAMES:
        r, t = object_to_inertial_matrix(*np.radians(hpb)), np.array(t)
        if parent is not None:
            rp, tp, sp = frames[parent]
            r, t, s = r @ rp, (t * sp) @ rp + tp, s * sp       # child first, then the parent
        frames[name] = (r, t, s)
        o = obj(sc, name)
        np.testing.assert_allclose(to_matrix(o.quaternion), r, atol=2e-8)   # 8 decimals written
        np.testing.assert_allclose(o.position, t, atol=1e-8)
        np.testing.assert_allclose(o.scale, s, atol=1e-8)
    # a point of the teapot's frame composed frame by frame lands where the fixture puts it
    p_local = np.array([0.3, 0.2, -0.1])
    p = p_local
    for name in ("teapot", "table", "house"):
        _, parent, t, hpb, s = next(f for f in NESTED_FRAMES if f[0] == name)
        p = (p * s) @ object_to_inertial_matrix(*np.radians(hpb)) + np.array(t)
    np.testing.assert_allclose(world(obj(sc, "teapot"), p_local[None]), p[None], atol=1e-7)


def test_slerp_strip_matches_impl_math():
    sc = scene("ch10_slerp_strip")
    q0 = object_to_inertial_quaternion(0.0, 0.0, 0.0)
    q1 = object_to_inertial_quaternion(*np.radians([150, 40, 30]))
    for k in range(7):
        np.testing.assert_allclose(obj(sc, f"slerp_{k}").quaternion, slerp(q0, q1, k / 6), atol=1e-8)
    xs = [obj(sc, f"slerp_{k}").position[0] for k in range(7)]
    assert xs == sorted(xs)                                            # t grows left to right


def test_orientation_rows_match():
    sc = scene("ch10_orientations")
    for k in range(6):
        euler, quat = obj(sc, f"euler_{k}"), obj(sc, f"quat_{k}")
        np.testing.assert_allclose(to_matrix(quat.quaternion), rotation(euler), atol=2e-8)
        assert euler.position[0] == quat.position[0]


# ---- geometry claims --------------------------------------------------------------------------

def frustum_corners(sc, z):
    cam, img = sc.camera, sc.image
    hx = np.tan(np.radians(cam.fov_x) / 2) * z
    hy = hx * img.height / img.width / cam.pixel_aspect
    return {(sx, sy): np.array([sx * hx, sy * hy, z]) for sx in (-1, 1) for sy in (-1, 1)}


@pytest.mark.parametrize("name", ["ch15_clipping", "ch15_clipping_directx"])
def test_clipping_triangle_crosses_all_six_planes(name):
    sc = scene(name)
    o = sc.objects[0]
    assert np.allclose(camera_basis(sc.camera), np.eye(3)) and not sc.camera.position.any()
    p = world(o)
    n = np.cross(p[1] - p[0], p[2] - p[0])
    side = lambda q: np.dot(q - p[0], n)                        # noqa: E731
    near, far = frustum_corners(sc, sc.camera.near), frustum_corners(sc, sc.camera.far)
    faces = {"near": list(near.values()), "far": list(far.values())}
    for label, (axis, sign) in {"left": (0, -1), "right": (0, 1), "bottom": (1, -1), "top": (1, 1)}.items():
        faces[label] = [c[k] for c in (near, far) for k in c if k[axis] == sign]
    for label, corners in faces.items():
        signs = {np.sign(side(c)) for c in corners}
        assert signs == {-1.0, 1.0}, f"the triangle's plane does not cross the {label} plane"
    assert p[0, 2] < 0 < p[1, 2] and p[2, 2] > sc.camera.far      # one vertex behind the eye
    assert np.dot(n, sc.camera.position - p[0]) > 0               # front face toward the eye
    # the hexagon lies inside the triangle: its centre of mass (near the view axis) is covered
    centre = np.array([0, 0, (sc.camera.near + sc.camera.far) / 2])
    centre -= side(centre) / np.dot(n, n) * n
    b = np.linalg.lstsq(np.stack([p[1] - p[0], p[2] - p[0]], 1), centre - p[0], rcond=None)[0]
    assert b.min() > 0 and b.sum() < 1


def test_offaxis_triangles_of_fig_15_24():
    sc = scene("ch15_backface_offaxis")
    eye = sc.camera.position
    for name, facing in (("front_facing_nz_positive", True), ("back_facing_nz_negative", False)):
        o = obj(sc, name)
        p = world(o)
        n = np.cross(p[1] - p[0], p[2] - p[0])
        n /= np.linalg.norm(n)
        nz = (n @ camera_basis(sc.camera).T)[2]
        assert (nz > 0) == facing                 # the naive n_z test gets both wrong
        assert (np.dot(n, eye - p[0]) > 0) == facing
        assert o.cull == "back"


def test_inside_out_cube_faces_inward():
    sc = scene("ch15_backface_cull_back")
    cube, inverted = obj(sc, "cube"), obj(sc, "inside_out_cube")
    for o, outward in ((cube, True), (inverted, False)):
        p = o.positions[o.indices]
        n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        assert np.all((np.einsum("ij,ij->i", n, p.mean(1)) > 0) == outward)


def test_depth_interpenetration_line_at_the_centre():
    sc = scene("ch15_depth_interpenetration")
    red, blue = obj(sc, "red"), obj(sc, "blue")
    plane = lambda o: np.linalg.lstsq(np.c_[o.positions[:, :2], np.ones(3)], o.positions[:, 2], rcond=None)[0]  # noqa: E731
    zr, zb = plane(red), plane(blue)                           # z = a x + b y + c
    for x, nearer in ((-1.0, "red"), (1.0, "blue")):
        z_red, z_blue = zr @ [x, 0, 1], zb @ [x, 0, 1]
        assert (z_red < z_blue) == (nearer == "red")
    np.testing.assert_allclose(zr @ [0, 0.3, 1], zb @ [0, 0.3, 1])   # they meet on x = 0
    assert project(sc, [[0, 0, 4]])[0][0] == sc.image.width / 2


def test_cartesia_layout_and_handedness():
    sc = scene("ch02_cartesia_city")
    shop, police = obj(sc, "doughnut_shop"), obj(sc, "police_station")
    np.testing.assert_array_equal(shop.position[[0, 2]], [-22, 4])     # (W22, N4)
    np.testing.assert_array_equal(police.position[[0, 2]], [0, -3])    # (Division, S3)
    np.testing.assert_array_equal(shop.position[[0, 2]] + [22, -7], police.position[[0, 2]])
    forward = camera_basis(sc.camera)[2]
    assert forward[2] > 0 and abs(forward[0]) < 1e-12                # looking north
    xs, _, _ = project(sc, np.stack([shop.position, police.position]))
    assert xs[0] < xs[1]                                              # east is to the right


def test_cartesia_top_down_reads_like_the_map():
    sc = scene("ch02_cartesia_topdown")
    np.testing.assert_allclose(camera_basis(sc.camera)[2], [0, -1, 0])     # straight down
    x, y, _ = project(sc, np.stack([obj(sc, "doughnut_shop").position, obj(sc, "police_station").position,
                                    [0, 0, 5], [5, 0, 0]]))
    assert x[0] < x[1] and y[0] < y[1]                  # shop west (left) and north (up) of the police
    origin = project(sc, [[0, 0, 0]])
    assert y[2] < origin[1][0] and x[3] > origin[0][0]   # north is up, east is right


def test_handedness_markers_on_screen():
    sc = scene("ch02_handedness_markers")
    x, y, _ = project(sc, np.stack([obj(sc, n).position for n in ("origin", "marker_x", "marker_y", "marker_z")]))
    assert x[1] > x[0] + 20                # +x to the right
    assert y[2] < y[0] - 20                # +y up (screen y down)
    _, _, z = project(sc, np.stack([obj(sc, "origin").position, obj(sc, "marker_z").position]))
    assert z[1] > z[0]                     # +z recedes


def test_specular_grid_layout():
    for name in ("ch15_specular_grid_blinn", "ch15_specular_grid_phong"):
        sc = scene(name)
        x, y, _ = project(sc, np.stack([o.position for o in sc.objects]))
        spec = np.array([o.material.specular[0] for o in sc.objects])
        gls = np.array([o.material.shininess for o in sc.objects])
        for column in np.unique(spec):         # m_spec grows left to right
            assert np.ptp(x[spec == column]) < 1
        assert np.all(np.diff([x[spec == c].mean() for c in np.unique(spec)]) > 0)
        assert np.all(np.diff([y[gls == g].mean() for g in sorted(np.unique(gls), reverse=True)]) > 0)


def test_attenuation_ring_radii():
    sc = scene("ch15_attenuation_rings")
    light = sc.lights[0]
    height = light.position[1] - obj(sc, "ground").position[1]
    r_full = np.sqrt(light.attenuation.d_min ** 2 - height ** 2)
    r_zero = np.sqrt(light.attenuation.d_max ** 2 - height ** 2)
    assert (round(r_full, 3), round(r_zero, 3)) == (1.732, 3.873)       # as the fixture comment says
    x, _, _ = project(sc, [[r_zero, 0, 0], [-r_zero, 0, 0]])
    assert 0 < x[1] < x[0] < sc.image.width                             # the whole ring is in view


def test_fog_spans_the_corridor():
    sc = scene("ch15_fog_radial")
    pillars = [o for o in sc.objects if o.name.startswith("pillar[")]
    d = np.linalg.norm(np.stack([o.position for o in pillars]) - sc.camera.position, axis=1)
    assert d.min() < sc.fog.d_min and d.max() > sc.fog.d_max


def test_transparent_quads_do_not_overlap_on_screen():
    sc = scene("ch15_alpha_blend")
    boxes = []
    for o in sc.objects:
        if o.material.opacity < 1:
            x, y, _ = project(sc, world(o))
            boxes.append((x.min(), x.max(), y.min(), y.max()))
    assert len(boxes) == 2
    (a0, a1, b0, b1), (c0, c1, d0, d1) = boxes
    assert a1 < c0 or c1 < a0 or b1 < d0 or d1 < b0


def test_mirrored_teapots_have_negative_determinant():
    sc = scene("ch08_transform_gallery")
    det = {o.name: np.linalg.det(np.diag(o.scale) @ rotation(o)) for o in sc.objects}
    assert {n for n, d in det.items() if d < 0} == {"reflect_x", "reflect_x_heading_45"}


def test_receding_cubes_shrink_as_one_over_z():
    sc = scene("ch09_receding_cubes")
    cubes = [o for o in sc.objects if o.name.startswith("cube[0,")]
    assert len(cubes) == 10
    sizes = []
    for o in cubes:
        x, _, _ = project(sc, world(o))
        sizes.append(np.ptp(x))
    assert np.all(np.diff(sizes) < 0)


def test_required_variants_exist():
    names = {p.stem for p in OWN}
    assert scene("ch15_ssaa").image.ssaa == 4
    assert scene("ch15_clipping_directx").camera.clip_style == "directx"
    assert scene("ch15_alpha_test").objects[0].material.alpha_cutoff > 0
    assert scene("ch14_primitives").files and scene("ch15_pbr_plane_point").files
    kinds = {o.mesh_kind for o in scene("ch14_primitives").objects}
    assert kinds >= {"sphere", "icosphere", "box", "cylinder", "cone", "torus", "file"}
    assert {"ch15_fog_radial", "ch15_fog_depth", "ch15_texture_wrap", "ch15_attenuation_rings"} <= names


def test_pbr_scenes_are_shadow_free_lambert():
    pbr = [s for s in map(cached, OWN) if s.pbr is not None]
    assert len(pbr) >= 4
    kinds = set()
    for sc in pbr:
        assert len(sc.objects) == 1 and np.all(sc.objects[0].material.specular == 0)
        assert not sc.lighting.clamp
        kinds |= {light.type for light in sc.lights} | ({"ambient"} if sc.ambient.any() else set())
    assert kinds >= {"directional", "point", "spot", "ambient"}
    assert any(sc.objects[0].material.texture is not None for sc in pbr)
