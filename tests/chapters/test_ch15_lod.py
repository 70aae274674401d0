"""15.7.1 level of detail: the projected size that picks a level, the level boundaries, and
loading (each copy of an object draws the decimated version its size selects, the same mesh
decimate gives). The size is checked against a render: the silhouette width of a sphere in
the middle of the image, to within 1.5 px (the edge pixels and the faceting of the mesh)."""
import math

import numpy as np
import pytest

from impl.mesh import decimate, icosphere
from impl.mesh.weld import weld
from impl.render import render
from impl.scene import SceneError, load_scene
from impl.scene.lod import choose_level, projected_size
from builders import fixture_toml, make_object, make_scene


@pytest.mark.parametrize("distance", [4.0, 9.0, 20.0])
def test_projected_size_matches_the_rendered_silhouette(distance):
    ball = weld(icosphere(radius=1.0, subdivisions=4), 1e-9)
    obj = make_object(ball.positions, ball.indices, normals=ball.normals, position=(0, 0, distance))
    width = 200
    res = render(make_scene([obj], width=width, height=150, fov_x=50.0))
    row = res.gbuffer["object_id"][75] == 1
    measured = np.count_nonzero(row)
    predicted = projected_size((0, 0, distance), 1.0, (0, 0, 0), 50.0, width)
    assert measured == pytest.approx(predicted, abs=1.5)
    # the closed form: W zoom tan(asin(r/D)), zoom = 1/tan(fov/2) (eq. 15.2)
    zoom = 1 / math.tan(math.radians(25))
    assert predicted == pytest.approx(width * zoom / math.sqrt(distance ** 2 - 1), rel=1e-12)


def test_levels_switch_at_the_thresholds():
    pixels = [70.0, 40.0, 22.0]
    assert [choose_level(s, pixels) for s in (500, 70, 69.9, 40, 39.9, 22, 21.9, 0)] == [0, 0, 1, 1, 2, 2, 3, 3]
    assert projected_size((0, 0, 0.5), 1.0, (0, 0, 0), 60, 100) == math.inf     # the eye inside


def _fixture(tmp_path, lod, count=6, extra=""):
    path = tmp_path / "lod.toml"
    path.write_text(fixture_toml(
        scene={"chapter": 15, "description": "lod"}, image={"width": 256, "height": 192},
        camera={"position": [0, 0, -3], "target": [0, 0, 1], "fov_x": 60},
        objects=[f'mesh = "icosphere"\nparams = {{ radius = 1.0, subdivisions = 3 }}\nweld = 1e-9\n'
                 f'array = {{ count = [1, 1, {count}], spacing = [0, 0, 6] }}\nlod = {lod}\n{extra}']))
    return path


def test_each_copy_draws_the_decimated_version_its_size_selects(tmp_path):
    scene = load_scene(_fixture(tmp_path, "{ triangles = [1280, 320, 80], min_pixels = [60, 25] }"))
    full = weld(icosphere(radius=1.0, subdivisions=3), 1e-9)
    counts = []
    for obj in scene.objects:
        size = projected_size(obj.position, 1.0, scene.camera.position, 60.0, 256)
        level = choose_level(size, [60, 25])
        expect = full if level == 0 else decimate(full, [1280, 320, 80][level])
        np.testing.assert_array_equal(obj.indices, expect.indices)
        np.testing.assert_array_equal(obj.positions, expect.positions)
        counts.append(len(obj.indices))
    assert counts == sorted(counts, reverse=True) and set(counts) == {1280, 320, 80}


@pytest.mark.parametrize("lod, message", [
    ("{ triangles = [100] , min_pixels = [] }", "at least 2"),
    ("{ triangles = [100, 200], min_pixels = [10] }", "decreasing"),
    ("{ triangles = [200, 100], min_pixels = [10, 5] }", "one fewer"),
    ("{ triangles = [200, 100], min_pixels = [0] }", "> 0"),
    ("{ triangles = [200, 100] }", "min_pixels"),
    ("{ triangles = [200, 100], min_pixel = [10] }", "min_pixels"),
])
def test_bad_lod_tables_name_the_problem(tmp_path, lod, message):
    with pytest.raises(SceneError, match=message):
        load_scene(_fixture(tmp_path, lod, count=1))


def test_the_size_is_the_world_bounding_sphere(tmp_path):
    """Scale and the mesh's own offset count: a copy scaled by 2 measures twice the radius, and a
    mesh whose vertices sit away from its origin is measured where its vertices are."""
    lod = "{ triangles = [1280, 320, 80], min_pixels = [60, 25] }"
    plain = [len(o.indices) for o in load_scene(_fixture(tmp_path, lod)).objects]
    scaled_scene = load_scene(_fixture(tmp_path, lod, extra="scale = 2.0"))
    scaled = [len(o.indices) for o in scaled_scene.objects]
    assert plain != scaled and all(s >= p for s, p in zip(scaled, plain))
    for obj in scaled_scene.objects:
        size = projected_size(obj.position, 2.0, scaled_scene.camera.position, 60.0, 256)
        assert len(obj.indices) == [1280, 320, 80][choose_level(size, [60, 25])]
    # the same ball modelled 30 units off its origin, placed back: same levels as the plain one
    plain_scene = load_scene(_fixture(tmp_path, lod))
    path = tmp_path / "off.toml"
    text = _fixture(tmp_path, lod).read_text().replace('mesh = "icosphere"\nparams = { radius = 1.0, subdivisions = 3 }\nweld = 1e-9',
                                                       'mesh = "file"\nfile = "ball.ply"')
    from impl.mesh.io import write_mesh
    ball = weld(icosphere(radius=1.0, subdivisions=3), 1e-9)
    ball.positions = ball.positions + [0.0, 0.0, 30.0]
    write_mesh(tmp_path / "ball.ply", ball)
    path.write_text(text.replace("lod = ", "position = [0, 0, -30]\nlod = "))
    off = [len(o.indices) for o in load_scene(path).objects]
    assert off == [len(o.indices) for o in plain_scene.objects]
    # turned by heading 180 deg the offset points the other way (object -> world rotation counts)
    path.write_text(text.replace("lod = ", "position = [0, 0, 30]\norientation = { heading = 180 }\nlod = "))
    turned = [len(o.indices) for o in load_scene(path).objects]
    assert turned == [len(o.indices) for o in plain_scene.objects]
