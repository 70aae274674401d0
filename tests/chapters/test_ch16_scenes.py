"""Chapter 16 inside the renderer: culling never changes the image and does less work.

Every ``tests/scenes/ch16_*.toml`` fixture is rendered twice with ``impl.render.render``: once
culled by its ``[visibility]`` method and once with every object submitted. The two must be
pixel-identical (colour and G-buffer), while fewer objects are submitted.
"""
import dataclasses
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from impl.geometry import intersect_rays_triangles
from impl.render import render
from impl.scene import SceneError, load_scene
from impl.visibility import build_triangle_bsp, classify_boxes, select_objects, view_from_camera
from impl.visibility.bounds import object_boxes, object_rotations, world_vertices
from impl.visibility.debug import bsp_region_map
from impl.visibility.frustum import ACCEPTED, CLIPPED, CLIPPED_AWAY, REJECTED
from impl.visibility.object_bsp import ObjectBSP
from impl.visibility.driver import render_scene
from impl.visibility.pvs import sample_ids
from impl.visibility.select import render_object_ids
from impl.visibility.quadtree import Quadtree

SCENES = Path(__file__).resolve().parents[1] / "scenes"
FIXTURES = sorted(p.stem for p in SCENES.glob("ch16_*.toml"))


@lru_cache(maxsize=None)
def scene(name):
    return load_scene(SCENES / f"{name}.toml")


def with_camera(sc, position, target):
    cam = dataclasses.replace(sc.camera, position=np.asarray(position, float),
                              target=np.asarray(target, float), orientation=None)
    return dataclasses.replace(sc, camera=cam)


def assert_same_image(sc):
    culled = render_scene(sc)
    full = render(sc, objects=range(len(sc.objects)))
    np.testing.assert_array_equal(culled.color, full.color)
    for key in ("object_id", "depth", "triangle_id"):
        np.testing.assert_array_equal(culled.gbuffer[key], full.gbuffer[key])
    return culled, full


def test_every_visibility_method_has_a_fixture():
    methods = {scene(n).visibility["method"] for n in FIXTURES}
    assert methods == {"frustum", "grid", "quadtree", "octree", "bsp", "pvs", "occlusion", "portals"}


@pytest.mark.parametrize("name", FIXTURES)
def test_culling_never_changes_the_image_and_does_less_work(name):
    sc = scene(name)
    culled, full = assert_same_image(sc)
    stats = culled.stats
    assert stats["visibility"]["method"] == sc.visibility["method"]
    assert stats["objects_submitted"] == stats["visibility"]["objects_selected"]
    assert stats["objects_submitted"] < full.stats["objects_submitted"] == len(sc.objects)
    assert stats["triangles_submitted"] < full.stats["triangles_submitted"]
    # every object that shows up in the full render was selected
    seen = set(np.unique(full.gbuffer["object_id"])) - {0}
    selected = set(select_objects(sc).indices + 1)
    assert seen <= selected


# -- frustum vs boxes (fig. 16.1) -------------------------------------------------------------
def test_frustum_fixture_classifications():
    sc = scene("ch16_frustum_boxes")
    view = view_from_camera(sc.camera, sc.image.width, sc.image.height)
    lo, hi = object_boxes(sc.objects)
    got = dict(zip((o.name for o in sc.objects), classify_boxes(view, lo, hi)))
    assert got == {"accepted near": ACCEPTED, "accepted left": ACCEPTED, "accepted far": ACCEPTED,
                   "rejected left": REJECTED, "rejected behind": REJECTED,
                   "false positive right/far": CLIPPED_AWAY,
                   "straddles left": CLIPPED, "straddles far": CLIPPED}
    names = [sc.objects[k].name for k in select_objects(sc).indices]
    assert "false positive right/far" not in names
    assert "false positive right/far" in [sc.objects[k].name
                                          for k in select_objects(sc, exact_clipping=False).indices]


def test_sphere_volumes_select_a_superset_that_renders_the_same():
    sc = scene("ch16_frustum_boxes")
    spheres = set(select_objects(sc, volume="sphere").indices)
    boxes = set(select_objects(sc).indices)
    assert boxes <= spheres < set(range(len(sc.objects)))
    assert_same_image(dataclasses.replace(sc, visibility={"method": "frustum", "volume": "sphere"}))


# -- grid (16.3) ------------------------------------------------------------------------------
def grown_city(sc, tiles):
    """The grid city tiled ``tiles`` x ``tiles`` times (the camera stays at the centre tile)."""
    buildings = [o for o in sc.objects if o.name != "ground"]
    objects = [sc.objects[0]]
    half = tiles // 2
    for i in range(-half, tiles - half):
        for j in range(-half, tiles - half):
            shift = np.array([30.0 * i, 0.0, 30.0 * j])
            objects += [dataclasses.replace(o, position=o.position + shift) for o in buildings]
    return dataclasses.replace(sc, objects=tuple(objects))


def test_grid_visits_a_constant_number_of_cells_as_the_city_grows():
    sc = scene("ch16_grid_city")
    stats = [select_objects(grown_city(sc, n)).stats for n in (1, 3, 5)]
    assert [s["objects_total"] for s in stats] == [1001, 9001, 25001]
    assert len({s["cells_visited"] for s in stats}) == 1
    assert stats[0]["cells_visited"] < stats[0]["cells_total"] < stats[2]["cells_total"]
    assert len({s["objects_selected"] for s in stats}) == 1
    assert len({s["objects_tested"] for s in stats}) == 1


# -- quadtree / octree (16.4) -----------------------------------------------------------------
def test_quadtree_fixture_object_placement():
    sc = scene("ch16_quadtree_uniform")
    lo, hi = object_boxes(sc.objects)
    tree = Quadtree(lo, hi, max_depth=sc.visibility["max_depth"])
    assert tree.node_count == 21                                 # height 3: 1 + 4 + 16
    where = dict(zip((o.name for o in sc.objects), tree.node_of_object()))
    assert where["ground"] == 0 and where["stadium on the centre lines"] == 0
    assert tree.depth[where["house[0,0,0]"]] == 2                # small objects sink to the leaves
    assert tree.depth[where["long wall"]] == 1


def test_quadtree_ray_casts_across_the_city_equal_brute_force():
    sc = scene("ch16_quadtree_adaptive")
    tris = [world_vertices(o)[o.indices] for o in sc.objects]
    tree = Quadtree(*object_boxes(sc.objects), max_depth=5, max_objects=4)
    every = np.concatenate(tris)
    owner = np.concatenate([np.full(len(t), k) for k, t in enumerate(tris)])

    def hit(k, org, delta, min_t):
        t = intersect_rays_triangles(org, delta, tris[k][:, 0], tris[k][:, 1], tris[k][:, 2],
                                     t_max=min_t, cull="none").t
        return float(t.min())

    rng = np.random.default_rng(16)
    for _ in range(60):
        org = rng.uniform([-15, 0.2, -15], [15, 4, 15])
        delta = rng.normal(size=3) * [30, 3, 30]
        res = tree.ray_trace(org, delta, hit)
        brute = intersect_rays_triangles(org, delta, every[:, 0], every[:, 1], every[:, 2], cull="none").t
        best = float(brute.min())
        if np.isfinite(best) and best <= 1.0:
            assert res.t == pytest.approx(best, abs=1e-12) and owner[np.argmin(brute)] == res.object
        else:
            assert res.object == -1 and res.t == 1.0


# -- 2D BSP map (figs. 16.7-16.9) -------------------------------------------------------------
def pixel_rays(sc, pixels):
    view = view_from_camera(sc.camera, sc.image.width, sc.image.height)
    zx = 1.0 / np.tan(np.radians(sc.camera.fov_x) / 2)
    zy = zx * sc.image.width / sc.image.height * sc.camera.pixel_aspect
    x = (pixels[:, 0] + 0.5) / sc.image.width * 2 - 1
    y = 1 - (pixels[:, 1] + 0.5) / sc.image.height * 2
    dirs = (x / zx)[:, None] * view.basis[0] + (y / zy)[:, None] * view.basis[1] + view.basis[2]
    return view.eye, dirs * sc.camera.far


def test_triangle_bsp_of_the_map_agrees_with_the_rendered_ids():
    sc = scene("ch16_bsp_map")
    tris = [world_vertices(o)[o.indices] for o in sc.objects]
    owner = np.concatenate([np.full(len(t), k) for k, t in enumerate(tris)])
    bsp = build_triangle_bsp(np.concatenate(tris), candidates=8, seed=0)
    ids = render(sc, objects=range(len(sc.objects))).gbuffer["object_id"]
    rng = np.random.default_rng(7)
    pixels = np.stack([rng.integers(0, sc.image.width, 150), rng.integers(0, sc.image.height, 150)], 1)
    eye, dirs = pixel_rays(sc, pixels)
    agree = 0
    for (px, py), d in zip(pixels, dirs):
        _, src, _ = bsp.ray_cast(eye, d)
        agree += (owner[src] + 1 if src >= 0 else 0) == ids[py, px]
    assert agree >= 147                   # a few pixels may sit exactly on silhouette edges


def test_bsp_map_point_location_and_painters_order():
    sc = scene("ch16_bsp_map")
    tris = np.concatenate([world_vertices(o)[o.indices] for o in sc.objects])
    bsp = build_triangle_bsp(tris, candidates=8, seed=0)
    for point in ([0.0, 0.5, 0.0], [-5.0, 0.5, 4.0], [5.5, 0.5, -4.5]):
        path = bsp.locate(point)
        assert path and all((bsp.side(k, point) >= 0) == (side == "front") for k, side in path)
    eye = sc.camera.position
    order = bsp.back_to_front(eye)
    rank = np.empty(len(order), int)
    rank[order] = np.arange(len(order))
    f = bsp.fragments
    _, dirs = pixel_rays(sc, np.array([[x, y] for x in range(0, 256, 16) for y in range(0, 192, 16)]))
    for d in dirs:
        t = intersect_rays_triangles(eye, d, f[:, 0], f[:, 1], f[:, 2], cull="none").t
        hit = np.flatnonzero(np.isfinite(t))
        hit = hit[np.argsort(-t[hit])]                       # farthest first
        strictly = np.diff(t[hit]) < -1e-9                     # coplanar ties (wall bottoms on
        assert np.all(np.diff(rank[hit])[strictly] > 0)        # the floor) may go either way


def test_bsp_map_regions_of_fig_16_9():
    """Point location partitions the slice into the leaves' regions; the region of an inner
    node (highlighted, fig. 16.9) is the disjoint union of its children's, and every point in
    it lies on the recorded side of each plane on the path to that node."""
    sc = scene("ch16_bsp_map")
    rotations = object_rotations(sc.objects)
    bsp = ObjectBSP([world_vertices(o, r) for o, r in zip(sc.objects, rotations)], frames=list(rotations),
                    max_objects=1)
    nodes = bsp.nodes
    inner = [k for k, n in enumerate(nodes) if n.normal >= 0 and k > 0]
    node = inner[1]                                    # an inner node below the root's children
    plain, _ = bsp_region_map(bsp, size=96)
    image, leaf = bsp_region_map(bsp, size=96, highlight_node=node)
    assert all(nodes[k].normal < 0 for k in np.unique(leaf))
    assert len(np.unique(leaf)) >= 6

    size, lo, hi = 96, bsp.box_min.min(0), bsp.box_max.max(0)
    span = max(hi[0] - lo[0], hi[2] - lo[2])
    c = (np.arange(size) + 0.5) / size * span
    x, z = np.meshgrid(lo[0] + c, lo[2] + span - c)
    points = np.stack([x, np.full_like(x, 0.5 * (lo[1] + hi[1])), z], -1).reshape(-1, 3)
    _, visited = bsp.descend(points)
    region = visited[:, node]
    front, back = visited[:, nodes[node].front], visited[:, nodes[node].back]
    np.testing.assert_array_equal(region, front | back)
    assert not np.any(front & back) and front.any() and back.any()
    np.testing.assert_array_equal(np.any(image != plain, axis=-1).reshape(-1), region)

    path = next(p for p in _node_paths(nodes) if p[-1][0] == node)[:-1]
    for k, side in path:
        dist = points[region] @ bsp.normals[nodes[k].normal] - nodes[k].d
        assert np.all(dist >= 0) if side == "front" else np.all(dist < 0)


def _node_paths(nodes):
    """(node, side) paths from the root to every node, the node itself last with side ''."""
    out, stack = [], [[(0, "")]]
    while stack:
        path = stack.pop()
        out.append(path)
        k = path[-1][0]
        if nodes[k].normal >= 0:
            for child, side in ((nodes[k].front, "front"), (nodes[k].back, "back")):
                stack.append(path[:-1] + [(k, side), (child, "")])
    return out


# -- portals (16.6.2) -------------------------------------------------------------------------
def test_apartment_from_bedroom_1():
    stats = select_objects(scene("ch16_apartment_portals")).stats
    assert stats["viewer_room"] == "bedroom1"
    assert stats["rooms_rendered"] == ["bedroom1", "hallway", "bathroom"]
    assert sorted(stats["rooms_considered"]) == ["closet", "living_room"]     # not traversed
    assert sorted(stats["rooms_untouched"]) == ["dining_room", "kitchen"]     # never touched


def test_closing_the_bedroom_door_leaves_only_bedroom_1():
    stats = select_objects(scene("ch16_apartment_closed_door")).stats
    assert stats["rooms_rendered"] == ["bedroom1"] and stats["closed_portals"] == 1
    assert "hallway" in stats["rooms_untouched"] and "bathroom" in stats["rooms_untouched"]


def test_portal_rectangles_narrow_along_the_path():
    stats = select_objects(scene("ch16_apartment_portals")).stats
    rects = stats["portal_rects"]
    (bx0, by0, bx1, by1), = rects["bathroom"]
    (hx0, hy0, hx1, hy1), = rects["hallway"]
    assert (0, 0, 256, 192) == rects["bedroom1"][0]
    assert hx0 <= bx0 and hy0 <= by0 and bx1 <= hx1 and by1 <= hy1          # never grows
    assert (bx1 - bx0) * (by1 - by0) < (hx1 - hx0) * (hy1 - hy0) < 256 * 192


@pytest.mark.parametrize("position,target,rendered", [
    ((2.5, 1.5, 8.5), (2.5, 1.3, 3.0), ["bathroom", "hallway", "bedroom1"]),     # looking back
    ((8.0, 1.5, 2.5), (5.7, 1.2, 5.5), ["living_room", "hallway", "bathroom"]),
    ((14.0, 1.5, 2.5), (14.0, 1.3, 8.0), ["dining_room", "kitchen"]),
])
def test_moving_the_viewer_changes_the_set_predictably(position, target, rendered):
    sc = with_camera(scene("ch16_apartment_portals"), position, target)
    assert select_objects(sc).stats["rooms_rendered"] == rendered
    assert_same_image(sc)


# -- PVS (16.6.1) -----------------------------------------------------------------------------
def test_pvs_contains_what_is_seen_from_its_viewpoints():
    """From each sampled viewpoint, full-resolution views in four directions see only objects of
    the sampled set, up to slivers: ID sampling is imperfect by nature (16.6.1), and the 64 px
    cube faces can miss door jambs seen edge-on (they measure < 0.5 % of a 256 x 192 view)."""
    sc = scene("ch16_apartment_pvs")
    groups = [o.group for o in sc.objects]
    own = {k for k, g in enumerate(groups) if g == "bedroom1"}
    for point in sc.visibility["viewpoints"]["bedroom1"]:
        cube = sample_ids(sc, point, render_object_ids, resolution=64)
        assert own & cube and not {k for k, g in enumerate(groups) if g == "kitchen"} & cube
        for target in ([0, 0, 5], [0, 0, -5], [5, 0, 0], [-5, 0, 0]):
            view = with_camera(sc, point, np.asarray(point) + np.asarray(target, float))
            ids = render(view, objects=range(len(sc.objects))).gbuffer["object_id"]
            missed = set(np.unique(ids[ids > 0]) - 1) - cube - own
            for k in missed:
                assert "wall" in sc.objects[k].name and (ids == k + 1).mean() < 0.005
    selection = select_objects(sc)
    assert selection.stats["cell"] == "bedroom1"
    assert not {k for k, g in enumerate(groups) if g in ("kitchen", "dining_room")} & set(selection.indices)


# -- hostile inputs ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", FIXTURES)
def test_empty_scenes_do_not_crash(name):
    sc = dataclasses.replace(scene(name), objects=())
    if sc.visibility["method"] in ("portals", "pvs"):      # their rooms went with the objects
        sc = dataclasses.replace(sc, visibility={"method": sc.visibility["method"]})
    sel = select_objects(sc)
    assert sel.indices.size == 0 and sel.stats["objects_selected"] == 0


@pytest.mark.parametrize("method", ["frustum", "grid", "quadtree", "octree", "bsp", "portals"])
def test_camera_inside_an_object_keeps_it(method):
    sc = scene("ch16_frustum_boxes")
    inside = with_camera(sc, [0.0, 0.5, 8.0], [0.0, 0.5, 12.0])      # inside "accepted near"
    inside = dataclasses.replace(inside, visibility={"method": method})
    assert 0 in select_objects(inside).indices


def test_camera_outside_every_room_falls_back_to_the_frustum():
    sc = with_camera(scene("ch16_apartment_portals"), [6.0, 12.0, -8.0], [6.0, 0.0, 5.0])
    stats = select_objects(sc).stats
    assert stats["viewer_room"] is None and stats["objects_selected"] > 0
    assert_same_image(sc)


def test_bad_visibility_tables_raise_clear_errors():
    sc = scene("ch16_frustum_boxes")
    with pytest.raises(SceneError, match="visibility.method: expected one of"):
        select_objects(sc, method="octtree")
    with pytest.raises(SceneError, match=r'visibility\.max_dpth: .*Did you mean "max_depth"'):
        select_objects(sc, method="quadtree", max_dpth=3)
    with pytest.raises(SceneError, match=r"visibility\.viewpoints\.garage: expected a room among"):
        select_objects(scene("ch16_apartment_pvs"), viewpoints={"garage": [[0, 1, 0]]})
    with pytest.raises(ValueError, match="expected a room among"):
        select_objects(scene("ch16_apartment_portals"),
                       portals=[{"rooms": ["bedroom1", "garage"], "vertices": [[0, 0, 0]] * 3}])


def test_structures_are_built_once_per_objects_tuple():
    sc = scene("ch16_quadtree_adaptive")
    fresh = dataclasses.replace(sc, objects=tuple(list(sc.objects)))   # a new city for the memo
    first = select_objects(fresh).stats
    moved = select_objects(with_camera(fresh, [0.0, 6.0, -9.0], [0.0, 0.0, 0.0])).stats
    assert not first["structure_cached"] and moved["structure_cached"]
    assert moved["nodes_total"] == first["nodes_total"]
    other = select_objects(fresh, max_objects=1).stats                   # other build keys
    assert not other["structure_cached"] and other["nodes_total"] > first["nodes_total"]
    shifted = dataclasses.replace(fresh, objects=fresh.objects[:-1])
    assert not select_objects(shifted).stats["structure_cached"]


def test_grid_default_cell_size_bins_the_buildings_and_not_the_ground():
    sc = scene("ch16_grid_city")
    sc = dataclasses.replace(sc, visibility={"method": "grid"})
    stats = select_objects(sc).stats
    assert 100 < stats["cells_total"] < 10_000 and stats["cells_visited"] < stats["cells_total"]
    assert_same_image(sc)
