"""Occlusion queries and occlusion culling (16.1.2): ``[visibility] method = "occlusion"``.

The query rasterises a bounding box against the z-buffer with the chapter 15 rasteriser and
counts the samples that pass; the method culls an object only when none does. Culling must
never change the image, so besides the fixture, every test here compares the culled render
with the full one bit for bit (colour and G-buffer) from many viewpoints, sample grids and
materials.
"""
import dataclasses
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from impl.render import render
from impl.render.camera import world_to_clip
from impl.scene import SceneError, load_scene
from impl.visibility import select_objects
from impl.visibility.driver import render_scene
from impl.visibility.occlusion_culling import MARGIN, grown_boxes, nearest_depths, occlusion_cull
from impl.visibility.occlusion_query import DepthQuery, box_corners

FIXTURE = Path(__file__).resolve().parents[1] / "scenes" / "ch16_occlusion.toml"


@lru_cache(maxsize=None)
def fixture():
    return load_scene(FIXTURE)


def variant(tmp_path, replace=(), before_wall=""):
    """The fixture's text with ``replace`` (old, new) pairs applied and ``before_wall`` objects
    inserted in front of the wall in fixture order."""
    text = FIXTURE.read_text()
    for old, new in replace:
        assert old in text
        text = text.replace(old, new)
    text = text.replace('[[objects]]\nname = "wall"', before_wall + '[[objects]]\nname = "wall"')
    path = tmp_path / "occlusion_variant.toml"
    path.write_text(text)
    return load_scene(path)


def with_camera(sc, position, target, ssaa=None):
    cam = dataclasses.replace(sc.camera, position=np.asarray(position, float),
                              target=np.asarray(target, float), orientation=None)
    image = sc.image if ssaa is None else dataclasses.replace(sc.image, ssaa=ssaa)
    return dataclasses.replace(sc, camera=cam, image=image)


def assert_same_image(sc, **kwargs):
    culled = render_scene(sc, **kwargs)
    full = render(sc, **kwargs)
    np.testing.assert_array_equal(culled.color, full.color)
    for key in full.gbuffer:
        np.testing.assert_array_equal(culled.gbuffer[key], full.gbuffer[key], err_msg=key)
    return culled, full


def seen_indices(result):
    ids = result.gbuffer["object_id"]
    return np.unique(ids[ids > 0]) - 1


def names(sc, indices):
    return {sc.objects[int(k)].name for k in indices}


# -- the query ----------------------------------------------------------------------------------
def test_query_counts_the_samples_of_a_box_seen_face_on():
    """Closed form: from a camera on the box's axis, its silhouette is the projected front face,
    an axis-aligned rectangle; with an empty z-buffer the count is the number of sample centres
    inside it (none lies on its edges here), on the 1x1 grid and the 3x3 grid plus centres."""
    sc = with_camera(fixture(), [0.3, 0.2, -5.0], [0.3, 0.2, 0.0])
    lo, hi = np.array([-1.0, -1.0, 0.0]), np.array([1.0, 1.0, 1.0])
    _, _, matrix = world_to_clip(sc.camera, sc.image.width, sc.image.height)
    clip = np.hstack([box_corners(lo, hi)[[0, 3]], np.ones((2, 1))]) @ matrix      # front corners
    x = (clip[:, 0] / clip[:, 3] * 0.5 + 0.5) * sc.image.width
    y = (0.5 - clip[:, 1] / clip[:, 3] * 0.5) * sc.image.height

    def inside(n):
        cx = (np.arange(sc.image.width * n) + 0.5) / n
        cy = (np.arange(sc.image.height * n) + 0.5) / n
        assert not np.isin(cx, x).any() and not np.isin(cy, y).any()
        return int(((cx > x.min()) & (cx < x.max())).sum() * ((cy > y.min()) & (cy < y.max())).sum())

    assert DepthQuery(sc).count(lo, hi) == inside(1) > 1000
    assert DepthQuery(sc, ssaa=3).count(lo, hi) == inside(3) + inside(1)


def test_query_counts_only_samples_nearer_than_the_z_buffer():
    """The box's front face is at camera z 5, its back at 6: a z-buffer at 5.5 passes every
    silhouette sample (front faces only are counted, once each), one just in front of the face
    passes none, and a z-buffer holding 4.9 on the left half passes the right half only."""
    sc = with_camera(fixture(), [0.0, 0.0, -5.0], [0.0, 0.0, 0.0])
    lo, hi = [-1.0, -1.0, 0.0], [1.0, 1.0, 1.0]
    query = DepthQuery(sc)
    everything = query.count(lo, hi)
    query.buffers[0].depth[:] = 5.5
    assert query.count(lo, hi) == everything
    query.buffers[0].depth[:] = 5.0 - 1e-9
    assert query.count(lo, hi) == 0
    query.buffers[0].depth[:] = np.inf
    query.buffers[0].depth[:, :sc.image.width // 2] = 4.9
    assert query.count(lo, hi) == everything // 2


def test_drawn_depth_is_the_renderers_depth():
    """Drawn in two calls, in another order: the same depth as the renderer's (its G-buffer
    stores it as float32)."""
    sc = fixture()
    query = DepthQuery(sc)
    query.draw(range(len(sc.objects) - 1, 8, -1))
    query.draw(range(9))
    np.testing.assert_array_equal(query.buffers[0].depth.astype(np.float32), render(sc).gbuffer["depth"])


# -- the method on its fixture ------------------------------------------------------------------
def test_fixture_culls_what_the_wall_hides_and_keeps_the_rest():
    sc = fixture()
    selection = select_objects(sc)
    hidden = {o.name for o in sc.objects if "behind the wall" in o.name}
    assert len(hidden) == 16
    assert names(sc, selection.indices) == {"ground", "wall", "crate in front", "ball in front",
                                            "tower above the wall", "barrel at the right end",
                                            "cone whose box peeks over the wall"}
    stats = selection.stats
    assert stats["objects_occluded"] == 16 and stats["occluders"] == 4
    assert stats["objects_queried"] == len(sc.objects) - 1 - 4              # the shed: frustum
    assert stats["samples_per_query"] == sc.image.width * sc.image.height
    assert 0 < stats["samples_passed"] < stats["objects_queried"] * stats["samples_per_query"]
    seen = names(sc, seen_indices(render(sc)))
    assert "barrel at the right end" in seen                              # passes by a sliver
    assert "cone whose box peeks over the wall" not in seen               # a kept false positive


@pytest.mark.parametrize("ssaa", [1, 2])
def test_culling_never_changes_the_image_from_anywhere(ssaa):
    """Viewpoints all around the yard (behind the wall, above it, grazing its top, at its end,
    inside a crate, close to the ball): the culled render equals the full one, colour and
    every G-buffer channel, on the NxN grid and at the pixel centres."""
    sc = fixture()
    rng = np.random.default_rng(1612)
    cameras = [([0.0, 3.0, -8.0], [0.0, 3.0, 0.0]), ([0.0, 1.6, 9.0], [0.0, 1.0, 0.0]),
               ([0.0, 10.0, -4.0], [0.0, 0.0, 3.0]), ([4.3, 1.5, -2.0], [4.3, 1.0, 4.0]),
               ([-2.25, 0.5, 2.0], [0.0, 0.5, 6.0]), ([2.2, 0.6, -5.0], [2.2, 0.6, 0.0])]
    cameras += [(rng.uniform([-8, 0.3, -10], [8, 6, 10]), rng.uniform([-4, 0, -2], [4, 2, 6])) for _ in range(6)]
    culled_some = 0
    for position, target in cameras:
        view = with_camera(sc, position, target, ssaa=ssaa)
        culled, full = assert_same_image(view)
        seen = set(np.unique(full.gbuffer["object_id"])) - {0}
        assert seen <= set(select_objects(view).indices + 1)
        culled_some += culled.stats["visibility"]["objects_occluded"] > 0
    assert culled_some >= 3


def test_render_scene_queries_the_grid_it_is_asked_to_draw():
    sc = fixture()
    culled, _ = assert_same_image(sc, ssaa=2)
    assert culled.stats["visibility"]["samples_per_query"] == 256 * 192 * (4 + 1)
    assert culled.stats["visibility"]["objects_occluded"] == 16


@pytest.mark.parametrize("layered", ["opacity = 0.5", 'blend = "add"', 'blend = "multiply"'])
def test_a_layered_wall_hides_nothing(tmp_path, layered):
    """A transparent or blended wall writes no depth: what is behind it is kept."""
    sc = variant(tmp_path, [('material = { diffuse = [0.72, 0.62, 0.52] }',
                             'material = { diffuse = [0.72, 0.62, 0.52], %s }' % layered)])
    _, full = assert_same_image(sc)
    seen = names(sc, seen_indices(full))
    kept = names(sc, select_objects(sc).indices)
    assert seen <= kept and len({n for n in kept if "behind the wall" in n}) >= 12


def test_transparent_objects_behind_the_wall_are_queried_and_culled(tmp_path):
    sc = variant(tmp_path, [('material = { diffuse = [0.6, 0.45, 0.3] }',
                             'material = { diffuse = [0.6, 0.45, 0.3], opacity = 0.4 }')])
    assert select_objects(sc).stats["objects_occluded"] == 16
    assert_same_image(sc)


def test_an_object_on_the_occluders_face_that_wins_the_ties_is_kept(tmp_path):
    """A poster on the wall's front face, earlier in fixture order, wins the equal depths
    (15.5: the first triangle drawn wins). With one object per batch the wall (larger, so its
    grown box is nearer) is drawn first and the poster queried against it: its grown box is in
    front of the wall's face by the margin, so it passes and the image keeps the poster."""
    poster = ('[[objects]]\nname = "poster"\nmesh = "quad"\nparams = { size = [2.0, 1.0] }\n'
              'position = [0.5, 1.5, -0.15]\nshading = "flat"\nmaterial = { diffuse = [0.9, 0.2, 0.2] }\n\n')
    sc = variant(tmp_path, [("batch = 4", "batch = 1")], before_wall=poster)
    culled, full = assert_same_image(sc)
    assert "poster" in names(sc, seen_indices(full))
    assert "poster" in names(sc, select_objects(sc).indices)


def test_a_box_around_the_eye_is_kept_unqueried(tmp_path):
    """A tent around the camera, seen from inside (cull = "front"), covers the whole view. Its
    box holds the eye, so its faces are all clipped or seen from inside: a query would find no
    front face and cull it. With one object per batch the ground (reaching further behind the
    camera) comes first and the tent second: it must be kept by the near-plane rule."""
    tent = ('[[objects]]\nname = "tent"\nmesh = "box"\nparams = { size = [3.0, 3.0, 3.0] }\n'
            'position = [0.0, 1.6, -8.0]\ncull = "front"\nshading = "flat"\n'
            'material = { diffuse = [0.8, 0.8, 0.6] }\n\n')
    sc = variant(tmp_path, [("batch = 4", "batch = 1")], before_wall=tent)
    culled, full = assert_same_image(sc)
    assert names(sc, seen_indices(full)) == {"tent"}
    stats = culled.stats["visibility"]
    assert stats["near_kept"] == 1 and "tent" in names(sc, select_objects(sc).indices)


def test_batches_of_one_query_every_object_but_the_nearest():
    sc = fixture()
    stats = select_objects(sc, batch=1).stats
    assert stats["occluders"] == 1 and stats["objects_queried"] == len(sc.objects) - 2
    assert stats["objects_occluded"] == 16
    big = select_objects(sc, batch=100).stats
    assert big["objects_queried"] == 0 and big["objects_occluded"] == 0 and big["depth_passes"] == 0


def test_bad_batch_is_a_scene_error():
    with pytest.raises(SceneError, match=r"visibility\.batch: expected an integer"):
        select_objects(fixture(), batch=0)


# -- the algorithm, with the z-buffer passed in ---------------------------------------------------
def test_front_to_back_batches_near_boxes_and_transparent_occluders():
    """Objects sorted by their nearest box depth; the first batch is kept unqueried, a box
    reaching the near plane is kept unqueried, each batch's opaque survivors are drawn before
    the next batch (the last one is not drawn: it would occlude nothing)."""
    #            z of the nearest face per object; object 0 (z = 3) is transparent
    box_min = np.array([[0, 0, z] for z in (3, 1, 5, 2, 4, 6)], float)
    box_max = box_min + 0.5
    opaque = [False, True, True, True, True, True]
    matrix = np.zeros((4, 4))
    matrix[2, 3] = 1.0                                  # clip w = world z, the camera at the origin

    def run(near):
        drawn, queried = [], []

        def count(lo, hi):
            queried.append(round(float(lo[2])))
            return 7 if round(float(lo[2])) in (3, 4, 5) else 0
        return occlusion_cull(np.arange(6), box_min, box_max, opaque, matrix, near, 2, drawn.append,
                              count), drawn, queried

    result, drawn, queried = run(near=0.5)
    assert queried == [3, 4, 5, 6]                      # after the first batch (z = 1, 2)
    assert drawn == [[1, 3], [4]]                       # opaque survivors; not the last batch
    assert result.visible.tolist() == [0, 1, 2, 3, 4] and result.occluded.tolist() == [5]
    assert (result.queried, result.occluders, result.near_kept, result.samples_passed,
            result.depth_passes) == (4, 2, 0, 21, 2)
    result, drawn, queried = run(near=4.5)              # boxes at z = 3, 4 reach the near plane
    assert queried == [5, 6] and result.near_kept == 2 and result.visible.tolist() == [0, 1, 2, 3, 4]


def test_query_boxes_are_grown_by_the_margin():
    lo, hi = grown_boxes([[1.0, -2.0, 3.0]], [[2.0, 6.0, 3.0]])      # largest: the y extent 8
    grow = MARGIN * 8.0
    assert np.all(lo < [1.0, -2.0, 3.0]) and np.all(hi > [2.0, 6.0, 3.0])
    np.testing.assert_array_equal(lo, [[1.0 - grow, -2.0 - grow, 3.0 - grow]])
    np.testing.assert_array_equal(hi, [[2.0 + grow, 6.0 + grow, 3.0 + grow]])
    matrix = np.zeros((4, 4))
    matrix[2, 3], matrix[3, 3] = 1.0, -1.0               # w = z - 1
    np.testing.assert_array_equal(nearest_depths(matrix, lo, hi), [(3.0 - grow) - 1.0])
