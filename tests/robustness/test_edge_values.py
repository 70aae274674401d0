"""Issue 11 (6): edge values in fixtures and in the math. Every number in a fixture is finite
and bounded (so derived quantities stay finite), nesting is depth-limited, every path operation
is guarded; NaN in a ray-box test is a miss like in the other ray tests; magnitudes of vectors
with an infinite component are inf, not NaN."""
from __future__ import annotations

import os

import numpy as np
import pytest

import impl.geometry as g
from impl.math import quaternion as Q, vector as V
from impl.mesh.normals import vertex_normals
from impl.mesh.weld import weld_map
from impl.scene import SceneError, load_scene
from builders import obj, write_fixture

CASES = {   # body -> the key the error must name
    "weld_1e308": (obj("sphere", "weld = 1e308\n"), "objects[0].weld"),
    "weld_collapses_all": (obj("sphere", 'weld = 100\nnormals = "angle"\n'), "objects[0].mesh"),
    "pattern_1e308": (obj("sphere", '[objects.material.pattern]\ntype = "barycentric"\n'
                                    'triangle = [[0, 0, 0], [1e308, 0, 0], [0, 1e308, 0]]\n'),
                      "objects[0].material.pattern.triangle"),
    "light_direction_1e308": (obj() + '[[lights]]\ntype = "directional"\ndirection = [1e308, 1e308, 1e308]\n',
                              "lights[0].direction"),
    "quaternion_1e308": (obj("sphere", "quaternion = [1e308, 1e308, 0, 0]\n"), "objects[0].quaternion"),
    "position_1e13": (obj("sphere", "position = [1e13, 0, 0]\n"), "objects[0].position"),
    "nested_5000": (obj("sphere", "params = {radius = " + "[" * 5000 + "]" * 5000 + "}\n"), "(toml)"),
    "nested_100": (obj("sphere", "params = {radius = " + "[" * 100 + "]" * 100 + "}\n"), "objects[0].params.radius"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_edge_values_give_a_scene_error_naming_the_key(tmp_path, name):
    body, key = CASES[name]
    with pytest.raises(SceneError) as err:
        load_scene(write_fixture(tmp_path, body))
    assert err.value.key.startswith(key), str(err.value)
    assert "\n" not in str(err.value)


def test_camera_far_away_is_refused_with_its_own_key(tmp_path):
    path = write_fixture(tmp_path, obj(), "far", camera={"position": [0, 0, -1e308], "target": [0, 0, 0]})
    with pytest.raises(SceneError, match=r"camera\.position: expected a list of 3 numbers \(finite, \|x\| <= 1e\+12\)"):
        load_scene(path)


def test_symlink_loops_and_long_names_are_scene_errors(tmp_path):
    os.symlink("b.ply", tmp_path / "a.ply")
    os.symlink("a.ply", tmp_path / "b.ply")
    with pytest.raises(SceneError, match=r'objects\[0\]\.file: expected a path the file system can open, got "a.ply" \(a symbolic link loop\)'):
        load_scene(write_fixture(tmp_path, obj("file", 'file = "a.ply"\n')))
    with pytest.raises(SceneError, match=r"objects\[0\]\.file: expected a path the file system can open"):
        load_scene(write_fixture(tmp_path, obj("file", f'file = "{"a" * 300}.ply"\n')))
    os.symlink("loop2.toml", tmp_path / "loop1.toml")
    os.symlink("loop1.toml", tmp_path / "loop2.toml")
    with pytest.raises(SceneError, match=r"\(file\): expected a readable scene fixture"):
        load_scene(tmp_path / "loop1.toml")
    with pytest.raises(SceneError, match=r"\(file\): expected a readable scene fixture"):
        load_scene(tmp_path / ("x" * 300 + ".toml"))


def test_weld_with_huge_tolerance_and_normals_of_no_triangles_do_not_raise():
    rep = weld_map(np.array([[0.0, 0, 0], [1, 0, 0]]), 1e308)
    np.testing.assert_array_equal(rep, [0, 0])
    normals = vertex_normals(np.zeros((3, 3)), np.zeros((0, 3), np.int32), weighting="angle")
    np.testing.assert_array_equal(normals, np.zeros((3, 3)))


def test_magnitudes_with_an_infinite_component_are_infinite():
    inf = np.inf
    assert V.magnitude([inf, 1, 0]) == inf
    assert V.magnitude([-inf, inf, 0]) == inf
    assert Q.magnitude([inf, 0, 0, 1]) == inf
    assert V.distance([0, 0, 0], [inf, 0, 0]) == inf
    np.testing.assert_array_equal(V.magnitude(np.array([[inf, 1, 0], [3, 4, 0], [0, 0, 0]])), [inf, 5, 0])
    assert np.isnan(V.magnitude([np.nan, 1, 0]))             # NaN stays NaN
    assert V.magnitude([1e200, 1e200, 0]) == pytest.approx(2 ** 0.5 * 1e200, rel=1e-15)   # still scaled


NAN = np.nan
RAYS = [([NAN, 0, 0], [0, 0, 10], [-1, -1, 1], [1, 1, 2]),     # NaN origin
        ([0, 0, 0], [0, 0, NAN], [-1, -1, 1], [1, 1, 2]),      # NaN delta
        ([0, 0, 0], [0, 0, 10], [-1, -1, NAN], [1, 1, 2]),     # NaN box corner
        ([0, 0, 1.5], [NAN, 0, 0], [-1, -1, 1], [1, 1, 2]),    # NaN delta, origin inside
        ([0, 0, 0], [0, 0, 10], [-1, -1, 1], [1, NAN, 2])]


@pytest.mark.parametrize("org, delta, lo, hi", RAYS)
def test_nan_in_a_ray_box_test_is_a_miss_like_the_other_ray_tests(org, delta, lo, hi):
    hits = g.intersect_rays_aabbs(org, delta, lo, hi)
    assert not hits.hit and hits.t == np.inf
    assert g.AABB3(lo, hi).ray_intersect(org, delta) == np.inf
    t, normal = g.AABB3(lo, hi).ray_intersect(org, delta, return_normal=True)
    assert t == np.inf and not np.any(normal)
    if np.isnan(np.r_[org, delta]).any():                      # the triangle test agrees: a miss
        assert not np.isfinite(g.ray_triangle_intersect(org, delta, [-1, -1, 1.5], [-1, 1, 1.5], [1, -1, 1.5]))


def test_the_ray_box_test_without_nan_is_unchanged():
    assert g.AABB3([-1, -1, 1], [1, 1, 2]).ray_intersect([0, 0, 0], [0, 0, 10]) == pytest.approx(0.1)
    assert g.AABB3([-1, -1, 1], [1, 1, 2]).ray_intersect([0, 0, 1.5], [0, 0, 10]) == 0.0
