"""Splitting static objects along grid lines (16.3), node boundaries (16.4) or BSP planes
(16.5.2): ``[visibility] split_static = true``.

The pieces partition the objects' triangles (their areas add up to each triangle's area, in
closed form for the fixtures' ground planes), each piece lies in its cell, leaf or half-space,
and culling by pieces never changes the image (objects are drawn whole when a piece is
potentially visible) while it can only keep fewer objects.
"""
import dataclasses
from collections import defaultdict
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from impl.render import render
from impl.scene import load_scene
from impl.visibility import Quadtree, select_objects
from impl.visibility.bounds import object_boxes
from impl.visibility.driver import render_scene
from impl.visibility.select import _built, resolved
from impl.visibility.split import (split_along_grid, split_by_plane, split_into_tree, triangle_areas,
                                   world_triangles)

SCENES = Path(__file__).resolve().parents[1] / "scenes"
SPLITTABLE = [n for n in sorted(p.stem for p in SCENES.glob("ch16_*.toml"))
              if load_scene(SCENES / f"{n}.toml").visibility["method"] in ("grid", "quadtree", "octree", "bsp")]
#: rounding of the cut points (coordinates of size 20 cut at fractions): relative area error
AREA_RTOL = 1e-12


@lru_cache(maxsize=None)
def scene(name):
    return load_scene(SCENES / f"{name}.toml")


def structure(sc, **keys):
    given = {**sc.visibility, **keys}
    return _built(sc, given["method"], given, resolved(given))[0]


def assert_partition(pieces, tris, source, owner):
    """Per (object, triangle) the fragments' areas add up to the triangle's area."""
    total = defaultdict(float)
    areas = triangle_areas(pieces.fragments)
    frag_owner = np.repeat(pieces.owner, np.diff(pieces.start))
    for o, s, a in zip(frag_owner, pieces.source, areas):
        total[int(o), int(s)] += a
    original = triangle_areas(tris)
    for o, s, a in zip(owner, source, original):
        if a > 0:
            assert total[int(o), int(s)] == pytest.approx(a, rel=AREA_RTOL, abs=1e-12)


# -- the cut ------------------------------------------------------------------------------------
def test_split_by_plane_partitions_every_triangle():
    rng = np.random.default_rng(163)
    tris = rng.normal(size=(400, 3, 3)) * 5
    tris[:40, :, 2] = 0.25                        # in the plane z = 0.25: front only
    tris[40:80, 0, 2] = 0.25                      # one vertex on the plane
    source = np.arange(len(tris))
    front, f_src, back, b_src = split_by_plane(tris, source, [0, 0, 1], 0.25)
    area = np.bincount(f_src, triangle_areas(front), len(tris)) + np.bincount(b_src, triangle_areas(back), len(tris))
    np.testing.assert_allclose(area, triangle_areas(tris), rtol=AREA_RTOL)
    assert np.all(front[..., 2] >= 0.25 - 1e-12) and np.all(back[..., 2] <= 0.25 + 1e-12)
    assert set(range(40)) <= set(f_src) and not set(range(40)) & set(b_src)
    crossing = (tris[..., 2].min(1) < 0.25) & (tris[..., 2].max(1) > 0.25)
    assert set(np.flatnonzero(crossing)) <= set(f_src) & set(b_src)


def test_grid_split_cuts_the_ground_into_its_cells():
    """Closed form: the 34 x 34 ground of the grid city from -17 to 17 in a grid of unit cells
    starting at -17 becomes 34 * 34 unit squares, one per cell, each of area exactly 1; every
    piece's box lies in its cell."""
    sc = scene("ch16_grid_city")
    built = structure(sc, split_static=True)
    pieces, grid = built["pieces"], built["grid"]
    ground = np.flatnonzero(pieces.owner == 0)
    assert len(ground) == 34 * 34
    areas = [triangle_areas(pieces.fragments_of(p)).sum() for p in ground]
    np.testing.assert_allclose(areas, 1.0, rtol=AREA_RTOL)
    lo, hi = pieces.boxes()
    cell = np.array(np.unravel_index(pieces.region, grid.shape)).T
    cell_lo = grid.origin + cell * grid.cell_size
    assert np.all(lo[:, [0, 2]] >= cell_lo - 1e-9) and np.all(hi[:, [0, 2]] <= cell_lo + grid.cell_size + 1e-9)
    assert len(grid.unbinned) == 0                  # every piece fits its cell
    assert_partition(pieces, *world_triangles(sc))


def test_tree_split_cuts_the_ground_into_the_16_leaves():
    """Closed form: the uniform quadtree of height 3 over the 32 x 32 ground has 16 leaves of
    8 x 8; the ground (at the root before splitting) becomes 16 pieces of area 64, one per leaf,
    and every piece of every object lies in its leaf."""
    sc = scene("ch16_quadtree_uniform")
    built = structure(sc, split_static=True)
    pieces, tree = built["pieces"], built["tree"]
    ground = np.flatnonzero(pieces.owner == 0)
    assert len(ground) == 16 and len(set(pieces.region[ground])) == 16
    np.testing.assert_allclose([triangle_areas(pieces.fragments_of(p)).sum() for p in ground], 64.0,
                               rtol=AREA_RTOL)
    assert all(tree.is_leaf(int(r)) for r in pieces.region)
    lo, hi = pieces.boxes()
    node_lo, node_hi = tree.node_min[pieces.region], tree.node_max[pieces.region]
    assert np.all(lo[:, [0, 2]] >= node_lo[:, [0, 2]] - 1e-9) and np.all(hi[:, [0, 2]] <= node_hi[:, [0, 2]] + 1e-9)
    assert_partition(pieces, *world_triangles(sc))
    placed = tree.node_of_object()
    assert np.array_equal(np.sort(placed), np.sort(pieces.region))   # the items are the pieces


def test_tree_split_of_a_loose_octree_partitions_its_objects():
    sc = scene("ch16_octree_loose")
    built = structure(sc, split_static=True)
    pieces, tree = built["pieces"], built["tree"]
    assert all(tree.is_leaf(int(r)) for r in pieces.region)
    assert_partition(pieces, *world_triangles(sc))


def test_objects_outside_a_given_root_stay_whole():
    sc = scene("ch16_quadtree_uniform")
    lo, hi = object_boxes(sc.objects)
    tree = Quadtree(lo, hi, max_depth=2, root_min=np.array([0.0, -1.0, 0.0]), root_max=np.array([16.0, 9.0, 16.0]))
    tris, source, owner = world_triangles(sc)
    pieces = split_into_tree(tree, tris, source, owner)
    assert np.sum(pieces.owner == 0) == 1 and pieces.region[pieces.owner == 0] == [0]   # the ground
    assert_partition(pieces, tris, source, owner)


def test_bsp_split_pieces_lie_on_their_side_of_every_plane():
    sc = scene("ch16_bsp_map")
    bsp = structure(sc, split_static=True)["bsp"]
    assert bsp.splits > 0 and all(len(n.objects) == 0 for n in bsp.nodes if n.normal >= 0)
    for item, path in bsp.paths().items():
        verts = bsp.vertices[item]
        for node, side in path:
            dist = verts @ bsp.normals[bsp.nodes[node].normal] - bsp.nodes[node].d
            assert np.all(dist >= -1e-9) if side == "front" else np.all(dist <= 1e-9)
    stored = np.concatenate([n.objects for n in bsp.nodes]).astype(int)
    frags = np.concatenate([bsp.triangles[i] for i in stored])
    owners = np.repeat(bsp.source[stored], [len(bsp.triangles[i]) for i in stored])
    tris, _, owner = world_triangles(sc)
    np.testing.assert_allclose(np.bincount(owners, triangle_areas(frags), len(sc.objects)),
                               np.bincount(owner, triangle_areas(tris), len(sc.objects)), rtol=AREA_RTOL)


def test_an_empty_grid_split_has_no_pieces():
    pieces = split_along_grid(np.zeros((0, 3, 3)), np.zeros(0, int), np.zeros(0, int), [0.0, 0.0], [1.0, 1.0],
                              (2, 2), (0, 2))
    assert pieces.count == 0 and pieces.boxes()[0].shape == (0, 3)


# -- culling with pieces ------------------------------------------------------------------------
@pytest.mark.parametrize("name", SPLITTABLE)
def test_split_culling_never_changes_the_image_and_keeps_no_more(name):
    sc = scene(name)
    split = dataclasses.replace(sc, visibility={**sc.visibility, "split_static": True})
    culled = render_scene(split)
    full = render(sc)
    np.testing.assert_array_equal(culled.color, full.color)
    for key in full.gbuffer:
        np.testing.assert_array_equal(culled.gbuffer[key], full.gbuffer[key], err_msg=key)
    stats = culled.stats["visibility"]
    assert stats["pieces_total"] > len(sc.objects) and 0 < stats["objects_split"]
    assert set(select_objects(split).indices) <= set(select_objects(sc).indices)


def test_splitting_drops_a_wall_whose_box_but_no_piece_meets_the_frustum(tmp_path):
    """A long wall just outside the right frustum plane and parallel to it: its AABB reaches
    into the frustum, so the unsplit grid and trees keep it; its pieces, cut along the grid lines
    or the node boundaries, have small boxes outside the frustum, so no piece is kept. (An
    object BSP of these two objects separates them without a cut: nothing to split.)"""
    text = '''[scene]\nchapter = 16\n[image]\nwidth = 128\nheight = 96\n[camera]\nposition = [0.0, 1.0, 0.0]\ntarget = [0.0, 1.0, 10.0]
fov_x = 60\nnear = 0.2\nfar = 30\n[[lights]]\ntype = "directional"\ndirection = [0.3, -1.0, 0.4]
color = [0.8, 0.8, 0.8]\n[visibility]\nmethod = "grid"\ncell_size = 1.0\n[[objects]]\nname = "post"
mesh = "box"\nposition = [0.0, 0.5, 12.0]\n[[objects]]\nname = "wall"\nmesh = "box"
params = { size = [0.2, 2.0, 16.0] }\nposition = [5.5, 1.0, 8.0]\norientation = { heading = 30.0 }\n'''
    path = tmp_path / "wall.toml"
    path.write_text(text)
    sc = load_scene(path)
    full = render(sc)
    assert set(np.unique(full.gbuffer["object_id"])) == {0, 1}               # the wall is not seen
    for keys in ({"method": "grid", "cell_size": 1.0}, {"method": "quadtree", "subdivision": "fixed", "max_depth": 4},
                 {"method": "octree", "subdivision": "fixed", "max_depth": 4}):
        plain = select_objects(dataclasses.replace(sc, visibility=keys))
        split = select_objects(dataclasses.replace(sc, visibility={**keys, "split_static": True}))
        assert plain.indices.tolist() == [0, 1] and split.indices.tolist() == [0], keys
        assert split.stats["objects_split"] >= 1


def test_fragments_stay_in_their_triangles_plane_up_to_rounding():
    """The cut points are computed, not exact: a fragment's vertices lie off its source
    triangle's plane by rounding only (relative 1e-12 here). That rounding, the extra vertices
    along the cuts (T-junctions) and the new triangle ids are why the methods draw the objects
    whole instead of the pieces: the image then stays the full render's bit for bit."""
    sc = scene("ch16_quadtree_uniform")
    pieces = structure(sc, split_static=True)["pieces"]
    tris, source, owner = world_triangles(sc)
    frag_owner = np.repeat(pieces.owner, np.diff(pieces.start))
    whole = {(int(o), int(s)): t for o, s, t in zip(owner, source, tris)}
    moved = []
    rng = np.random.default_rng(4)
    for k in rng.choice(len(pieces.fragments), 200, replace=False):
        frag = pieces.fragments[k]
        tri = whole[int(frag_owner[k]), int(pieces.source[k])]
        n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
        if np.linalg.norm(n) == 0:
            continue
        n /= np.linalg.norm(n)
        moved.append(np.abs((frag - tri[0]) @ n).max() / max(1.0, np.abs(tri).max()))
    assert max(moved) < 1e-12
