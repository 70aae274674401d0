"""Scene loading: every fixture loads into well-formed plain data; hashing, array expansion,
strips, placement fields, normals, built-in and file textures."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from builders import fixture_toml
from impl.scene import Scene, SceneError, list_fixtures, load_scene
from impl.scene.loader import is_convex
from impl.scene.texture_images import BUILTINS, MARKER_COLOR, QUADRANT_COLORS, checker, cutout, quadrants, uvgrid

SCENES = Path(__file__).resolve().parents[1] / "scenes"
FIXTURES = list_fixtures(SCENES)


def fixture(tmp_path, text, name="s"):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


HEADER = fixture_toml(camera={"position": [0, 0, -3], "target": [0, 0, 0]})
TRI = ('[[objects]]\nmesh = "triangles"\nvertices = [[-1, -1, 0], [0, 1, 0], [1, -1, 0]]\n'
       "indices = [[0, 1, 2]]\n")


def test_list_fixtures_sorted_and_relative_root_fallback(monkeypatch, tmp_path):
    assert FIXTURES == sorted(FIXTURES) and len(FIXTURES) >= 40
    assert all(p.suffix == ".toml" for p in FIXTURES)
    monkeypatch.chdir(tmp_path)           # tests/scenes does not exist here: repository fallback
    assert [p.name for p in list_fixtures()] == [p.name for p in FIXTURES]


@pytest.mark.parametrize("path", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_every_fixture_loads_into_plain_arrays(path):
    scene = load_scene(path)
    assert isinstance(scene, Scene) and scene.name == path.stem and scene.path == path
    assert len(scene.sha256) == 64 and int(scene.sha256, 16) >= 0
    assert 1 <= scene.image.width <= 4096 and 1 <= scene.image.height <= 4096
    assert scene.objects, "a fixture without objects renders nothing"
    cam = scene.camera
    assert (cam.target is None) != (cam.orientation is None)
    for obj in scene.objects:
        assert obj.positions.dtype == np.float64 and obj.positions.shape[1] == 3
        assert obj.indices.dtype == np.int32 and obj.indices.shape[1] == 3 and len(obj.indices)
        assert obj.indices.min() >= 0 and obj.indices.max() < len(obj.positions)
        assert np.isfinite(obj.positions).all()
        if obj.normals is not None:       # unit vertex normals, one per vertex
            assert obj.normals.shape == obj.positions.shape
            np.testing.assert_allclose(np.linalg.norm(obj.normals, axis=1), 1.0, atol=1e-9)
        if obj.uvs is not None:
            assert obj.uvs.shape == (len(obj.positions), 2)
        assert (obj.orientation is None) != (obj.quaternion is None)
        assert obj.scale.shape == (3,) and np.all(obj.scale != 0)
        tex = obj.material.texture
        if tex is not None:
            assert tex.texels.dtype == np.float32 and tex.texels.ndim == 3 and tex.texels.shape[2] in (3, 4)
    for light in scene.lights:
        if light.direction is not None:
            assert abs(np.linalg.norm(light.direction) - 1) < 1e-12
    assert load_scene(path).sha256 == scene.sha256          # deterministic


def test_scene_arrays_are_read_only():
    scene = load_scene(SCENES / "ch15_texture_quad_nearest.toml")
    obj = scene.objects[0]
    for arr in (obj.positions, obj.indices, obj.normals, obj.uvs, obj.material.texture.texels):
        with pytest.raises(ValueError):
            arr[0] = 0


def test_defaults(tmp_path):
    scene = load_scene(fixture(tmp_path, HEADER + TRI))
    assert (scene.image.width, scene.image.height, scene.image.ssaa) == (256, 192, 1)
    np.testing.assert_array_equal(scene.image.background, [0, 0, 0])
    cam = scene.camera
    assert (cam.fov_x, cam.near, cam.far, cam.pixel_aspect, cam.clip_style) == (60, 0.1, 1000, 1, "opengl")
    np.testing.assert_array_equal(cam.up, [0, 1, 0])
    obj = scene.objects[0]
    assert (obj.name, obj.shading, obj.cull, obj.group, obj.mesh_kind) == ("object1", "gouraud", "back", "", "triangles")
    np.testing.assert_array_equal(obj.orientation, [0, 0, 0])
    np.testing.assert_array_equal(obj.scale, [1, 1, 1])
    m = obj.material
    assert (m.shininess, m.opacity, m.alpha_cutoff, m.texture) == (1.0, 1.0, 0.0, None)
    np.testing.assert_array_equal(m.diffuse, [1, 1, 1])
    np.testing.assert_array_equal(m.specular, [0, 0, 0])
    assert scene.fog is None and scene.pbr is None and scene.lights == ()
    lt = scene.lighting
    assert (lt.specular_model, lt.ambient_term, lt.diffuse_term, lt.specular_term, lt.clamp) == (
        "blinn", True, True, True, True)
    assert scene.compare == {} and scene.visibility == {} and scene.files == ()


def test_lights_parsed(tmp_path):
    text = HEADER + TRI + (
        '[[lights]]\ntype = "directional"\ndirection = [0, -2, 0]\ncolor = [0.5, 0.5, 0.5]\n'
        '[[lights]]\ntype = "spot"\nposition = [0, 4, 0]\ntarget = [3, 0, 0]\nspecular = [1, 0, 0]\n'
        'hotspot = 10\nfalloff = 20\nattenuation = { model = "linear", d_min = 1, d_max = 9 }\n')
    directional, spot = load_scene(fixture(tmp_path, text)).lights
    np.testing.assert_array_equal(directional.direction, [0, -1, 0])
    np.testing.assert_array_equal(directional.specular, directional.color)   # default = color
    np.testing.assert_allclose(spot.direction, np.array([3, -4, 0]) / 5)    # from target
    assert (spot.hotspot, spot.falloff) == (10, 20)
    assert (spot.attenuation.model, spot.attenuation.d_min, spot.attenuation.d_max) == ("linear", 1, 9)
    np.testing.assert_array_equal(spot.specular, [1, 0, 0])


def test_lighting_terms_and_checked_tables_kept_as_written(tmp_path):
    text = ('[compare]\nbook = { ssim = 0.99 }\n[visibility]\nmethod = "grid"\ncell_size = 2\n'
            '[lighting]\nterms = ["specular"]\nclamp = false\nspecular = "phong"\n' + HEADER + TRI)
    scene = load_scene(fixture(tmp_path, text))
    lt = scene.lighting
    assert (lt.ambient_term, lt.diffuse_term, lt.specular_term, lt.clamp, lt.specular_model) == (
        False, False, True, False, "phong")
    assert scene.compare == {"book": {"ssim": 0.99}}
    assert scene.visibility == {"method": "grid", "cell_size": 2}      # unknown keys: tests/robustness


# ---- Scene.sha256 ---------------------------------------------------------------------------

def copy_fixture(tmp_path, name, *folders):
    for folder in folders:
        shutil.copytree(SCENES / folder, tmp_path / folder)
    shutil.copy(SCENES / f"{name}.toml", tmp_path)
    return tmp_path / f"{name}.toml"


def test_hash_changes_when_a_referenced_mesh_changes(tmp_path):
    path = copy_fixture(tmp_path, "ch14_primitives", "meshes")
    before = load_scene(path)
    assert {p.name for p in before.files} == {"tetrahedron.ply", "wedge.obj"}
    obj = tmp_path / "meshes" / "wedge.obj"
    obj.write_text(obj.read_text().replace("v 0 0.8 -0.5", "v 0 0.9 -0.5"))
    after = load_scene(path)
    assert after.sha256 != before.sha256
    assert after.objects[-1].positions.max() == pytest.approx(0.9)


def test_hash_changes_when_a_referenced_texture_changes(tmp_path):
    import OpenImageIO as oiio

    path = copy_fixture(tmp_path, "ch15_pbr_plane_point", "textures")
    before = load_scene(path).sha256
    png = tmp_path / "textures" / "quadrants.png"
    data = (quadrants() * 255).round().astype(np.uint8)
    data[0, 0] = 0
    out = oiio.ImageOutput.create(str(png))
    out.open(str(png), oiio.ImageSpec(64, 64, 3, "uint8"))
    out.write_image(data)
    out.close()
    assert load_scene(path).sha256 != before


def test_hash_covers_the_fixture_bytes_and_builtin_textures(tmp_path):
    a = load_scene(fixture(tmp_path, HEADER + TRI, "a")).sha256
    b = load_scene(fixture(tmp_path, HEADER + TRI + "# a comment\n", "b")).sha256
    c = load_scene(fixture(tmp_path, HEADER + TRI, "c")).sha256
    assert a != b and a == c                 # the name is not hashed, the bytes are
    t1 = load_scene(fixture(tmp_path, HEADER + TRI + 'material = { texture = "builtin:checker" }\n', "t")).sha256
    import hashlib

    plain = hashlib.sha256((HEADER + TRI + 'material = { texture = "builtin:checker" }\n').encode()).hexdigest()
    assert t1 != plain                       # the built-in's name and version are hashed too


# ---- array expansion ------------------------------------------------------------------------

def test_array_expansion_names_positions_order(tmp_path):
    text = HEADER + TRI + 'name = "c"\nposition = [1, 2, 3]\narray = { count = [3, 2, 2], spacing = [10, 20, 30] }\n' + TRI
    scene = load_scene(fixture(tmp_path, text))
    assert len(scene.objects) == 13
    names = [o.name for o in scene.objects[:12]]
    expected = [(i, j, k) for k in range(2) for j in range(2) for i in range(3)]    # x fastest
    assert names == [f"c[{i},{j},{k}]" for i, j, k in expected]
    for obj, (i, j, k) in zip(scene.objects, expected):
        np.testing.assert_array_equal(obj.position, [1 + 10 * i, 2 + 20 * j, 3 + 30 * k])
        assert obj.positions is scene.objects[0].positions      # identical copies share the mesh
    assert scene.objects[12].name == "object13"                # ids continue after the copies


def test_cartesia_blocks_are_an_array():
    scene = load_scene(SCENES / "ch02_cartesia_city.toml")
    blocks = [o for o in scene.objects if o.name.startswith("block[")]
    assert len(blocks) == 28 * 13
    assert blocks[1].name == "block[1,0,0]" and blocks[28].name == "block[0,0,1]"


# ---- strips, fans and lists -----------------------------------------------------------------

def test_strip_fixture_equals_the_list_fixture():
    strip = load_scene(SCENES / "ch14_strip_vs_list_strip.toml").objects[0]
    listed = load_scene(SCENES / "ch14_strip_vs_list_list.toml").objects[0]
    assert len(strip.indices) == 9                      # 13 strip triangles, 4 degenerate dropped
    np.testing.assert_array_equal(strip.indices, listed.indices)
    np.testing.assert_array_equal(strip.positions, listed.positions)
    np.testing.assert_array_equal(strip.uvs, listed.uvs)
    assert (strip.mesh_kind, listed.mesh_kind) == ("strip", "triangles")


def test_fan_loading(tmp_path):
    text = HEADER + ('[[objects]]\nmesh = "fan"\nvertices = [[0, 0, 0], [-1, 1, 0], [0, 1.2, 0], [1, 1, 0]]\n'
                     "indices = [0, 1, 2, 3]\n")
    obj = load_scene(fixture(tmp_path, text)).objects[0]
    np.testing.assert_array_equal(obj.indices, [[0, 1, 2], [0, 2, 3]])


def test_inline_uvs_and_vertex_normals(tmp_path):
    text = HEADER + TRI + "uvs = [[0, 1], [0.5, 0], [1, 1]]\nvertex_normals = [[0, 0, -2], [0, 0, -1], [0, 1, -1]]\n"
    obj = load_scene(fixture(tmp_path, text)).objects[0]
    np.testing.assert_array_equal(obj.uvs, [[0, 1], [0.5, 0], [1, 1]])
    np.testing.assert_allclose(obj.normals, [[0, 0, -1], [0, 0, -1], [0, 2 ** -0.5, -(2 ** -0.5)]])


# ---- placement --------------------------------------------------------------------------------

def test_euler_and_quaternion_placement_fields(tmp_path):
    text = HEADER + TRI + "orientation = { heading = 30, bank = -10 }\nscale = [1, -2, 3]\n" + TRI + \
        "quaternion = [2, 0, 0, 0]\nposition = [1, 2, 3]\nscale = 0.5\n"
    euler, quat = load_scene(fixture(tmp_path, text)).objects
    np.testing.assert_array_equal(euler.orientation, [30, 0, -10])          # degrees, as written
    assert euler.quaternion is None
    np.testing.assert_array_equal(euler.scale, [1, -2, 3])                  # mirroring allowed
    assert quat.orientation is None
    np.testing.assert_array_equal(quat.quaternion, [1, 0, 0, 0])            # normalised
    np.testing.assert_array_equal(quat.position, [1, 2, 3])
    np.testing.assert_array_equal(quat.scale, [0.5, 0.5, 0.5])


def test_camera_orientation_form(tmp_path):
    text = ('[scene]\nchapter = 15\n[camera]\nposition = [0, 1, 0]\norientation = { heading = 90, pitch = 10 }\n'
            "fov_x = 70\nnear = 0.5\nfar = 50\npixel_aspect = 1.2\nclip_style = \"directx\"\n" + TRI)
    cam = load_scene(fixture(tmp_path, text)).camera
    assert cam.target is None and cam.up is None
    np.testing.assert_array_equal(cam.orientation, [90, 10, 0])
    assert (cam.fov_x, cam.near, cam.far, cam.pixel_aspect, cam.clip_style) == (70, 0.5, 50, 1.2, "directx")


# ---- meshes: generators, files, normals, weld ---------------------------------------------------

def test_generator_params_are_passed(tmp_path):
    text = HEADER + '[[objects]]\nmesh = "sphere"\nparams = { radius = 2.0, rings = 4, segments = 8 }\n'
    obj = load_scene(fixture(tmp_path, text)).objects[0]
    np.testing.assert_allclose(np.linalg.norm(obj.positions, axis=1), 2.0)
    assert obj.mesh_kind == "sphere" and obj.normals is not None and obj.uvs is not None


def test_normals_modes_and_weld(tmp_path):
    box = '[[objects]]\nmesh = "box"\nparams = { size = 2.0 }\n'
    text = (HEADER + box + box + 'normals = "none"\n' + box + 'weld = 1e-6\nnormals = "angle"\n'
            + box + 'weld = 1e-6\nnormals = "average"\n')
    detached, none, welded, averaged = load_scene(fixture(tmp_path, text)).objects
    assert detached.positions.shape == (24, 3) and detached.normals is not None
    assert none.normals is None
    assert welded.positions.shape == (8, 3) and len(welded.indices) == 12
    # angle-weighted corner normals of a cube point exactly along the diagonals (3 x 90 degrees)
    diagonals = welded.positions / np.linalg.norm(welded.positions, axis=1)[:, None]
    np.testing.assert_allclose(welded.normals, diagonals, atol=1e-12)
    # the plain average is biased toward the face split into two triangles at that corner
    np.testing.assert_allclose(np.linalg.norm(averaged.normals, axis=1), 1.0)
    assert np.all(np.einsum("ij,ij->i", averaged.normals, diagonals) > 0.9)
    assert not np.allclose(averaged.normals, diagonals, atol=1e-3)


def test_mesh_files_are_read(tmp_path):
    scene = load_scene(SCENES / "ch14_primitives.toml")
    tet = next(o for o in scene.objects if o.name == "tetrahedron")
    assert tet.positions.shape == (4, 3) and tet.indices.shape == (4, 3) and tet.mesh_kind == "file"
    assert is_convex(tet.positions, tet.indices)       # outward (clockwise) winding as documented


def test_is_convex():
    from impl.mesh.generators import box, torus

    b = box()
    assert is_convex(b.positions, b.indices)
    assert not is_convex(b.positions, b.indices[:, ::-1])      # inside-out: every vertex in front
    t = torus()
    assert not is_convex(t.positions, t.indices)


# ---- textures -------------------------------------------------------------------------------

def test_builtin_quadrants_orientation_and_marker():
    img = quadrants(64)
    assert img.shape == (64, 64, 3) and img.dtype == np.float32
    corners = {"top_left": img[20, 20], "top_right": img[8, 56], "bottom_left": img[56, 8],
               "bottom_right": img[56, 56]}
    for name, texel in corners.items():
        np.testing.assert_allclose(texel, QUADRANT_COLORS[name], rtol=1e-6)
    marker = np.all(img == np.float32(MARKER_COLOR), axis=2)
    rows, cols = np.nonzero(marker)
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (4, 11, 4, 19)
    # any mirror, flip or transpose moves the marker
    for moved in (img[:, ::-1], img[::-1], img.transpose(1, 0, 2), img[::-1, ::-1]):
        assert not np.array_equal(np.all(moved == np.float32(MARKER_COLOR), axis=2), marker)
    assert np.array_equal(quadrants(), quadrants())


def test_builtin_checker_uvgrid_cutout():
    c = checker(64, 8)
    assert c[0, 0, 0] == np.float32(0.9) and c[0, 8, 0] == np.float32(0.1) and c[8, 8, 0] == np.float32(0.9)
    g = uvgrid(64, 8)
    np.testing.assert_allclose(g[3, 5, :2], [(5 + 0.5) / 64, (3 + 0.5) / 64])   # red = u, green = v
    assert np.all(g[8, :] == 1) and np.all(g[:, 16] == 1)
    a = cutout(64, 4)
    assert a.shape == (64, 64, 4) and a[0, 0, 3] == 1 and a[0, 16, 3] == np.float32(0.1)
    assert set(BUILTINS) >= {"quadrants", "checker", "uvgrid", "cutout"}


def write_png(path, data):
    import OpenImageIO as oiio

    spec = oiio.ImageSpec(data.shape[1], data.shape[0], data.shape[2], "uint8")
    spec.attribute("oiio:UnassociatedAlpha", 1)       # store the bytes as given (straight alpha)
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), spec)
    out.write_image(data)
    out.close()


def test_png_textures_are_read_raw(tmp_path):
    """byte/255 exactly; an sRGB decode would turn byte 128 into 0.2159."""
    data = np.zeros((2, 3, 3), np.uint8)
    data[0, 0] = 128
    data[1, 2] = (255, 64, 0)
    write_png(tmp_path / "t.png", data)
    scene = load_scene(fixture(tmp_path, HEADER + TRI + 'material = { texture = "t.png" }\n'))
    texels = scene.objects[0].material.texture.texels
    assert texels.shape == (2, 3, 3)
    np.testing.assert_array_equal(texels, (data / 255.0).astype(np.float32))      # row 0 = top
    assert scene.files == (tmp_path / "t.png",)


@pytest.mark.parametrize("channels, out", [(1, 3), (2, 4), (4, 4)])
def test_png_channel_layouts(tmp_path, channels, out):
    data = (np.arange(2 * 2 * channels).reshape(2, 2, channels) * 30).astype(np.uint8)
    write_png(tmp_path / "g.png", data)
    texels = load_scene(fixture(tmp_path, HEADER + TRI + 'material = { texture = "g.png" }\n')
                        ).objects[0].material.texture.texels
    assert texels.shape == (2, 2, out)
    np.testing.assert_array_equal(texels[..., 0], data[..., 0] / np.float32(255))
    if channels in (1, 2):
        np.testing.assert_array_equal(texels[..., 1], texels[..., 0])             # grey -> RGB
    if channels in (2, 4):
        np.testing.assert_array_equal(texels[..., 3], data[..., -1] / np.float32(255))  # alpha kept


def test_texture_is_shared_between_objects(tmp_path):
    mat = 'material = { texture = "builtin:uvgrid", texture_filter = "nearest", texture_wrap = "mirror" }\n'
    a, b = load_scene(fixture(tmp_path, HEADER + TRI + mat + TRI + mat)).objects
    assert a.material.texture.texels is b.material.texture.texels
    assert (a.material.texture.filter, a.material.texture.wrap) == ("nearest", "mirror")
    assert str(a.material.texture.path) == "builtin:uvgrid"


def test_scene_error_is_a_value_error_with_parts(tmp_path):
    with pytest.raises(ValueError) as info:
        load_scene(fixture(tmp_path, HEADER + TRI + 'shading = "soft"\n'))
    err = info.value
    assert isinstance(err, SceneError)
    assert (err.key, err.got) == ("objects[0].shading", '"soft"')
    assert err.file.endswith("s.toml") and "phong" in err.expected and err.fix
