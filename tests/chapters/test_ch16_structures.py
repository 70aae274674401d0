"""Chapter 16.3-16.5 on plain arrays: grid, quadtree/octree (listing 16.2), loose trees, BSPs."""
import numpy as np
import pytest

from impl.geometry import intersect_rays_aabbs, intersect_rays_triangles
from impl.scene.model import Camera
from impl.visibility.bsp import build_triangle_bsp, split_triangles
from impl.visibility.frustum import boxes_visible, frustum_corners
from impl.visibility.grid import Grid
from impl.visibility.object_bsp import ObjectBSP, candidate_normals, critical_values
from impl.visibility.octree import Octree
from impl.visibility.quadtree import Quadtree
from impl.visibility.view import view_from_camera


def city(n, spacing=4.0, size=2.0, seed=0):
    """An n x n city of boxes on the x-z ground plane (one building per block)."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    centers = np.stack([i.ravel() * spacing, np.zeros(n * n), j.ravel() * spacing], 1)
    heights = rng.uniform(1, 6, n * n)
    lo = centers - [size / 2, 0, size / 2]
    hi = centers + np.stack([np.full(n * n, size / 2), heights, np.full(n * n, size / 2)], 1)
    return lo, hi


def street_view(x=10.0, z=-5.0, far=40.0):
    cam = Camera(position=np.array([x, 2.0, z]), target=np.array([x + 3, 1.0, z + 10]),
                 up=np.array([0.0, 1.0, 0.0]), orientation=None, fov_x=60, near=0.5, far=far)
    return view_from_camera(cam, 256, 192)


# -- grid (16.3) ------------------------------------------------------------------------------
def test_grid_visited_cells_stay_constant_as_the_city_grows():
    view = street_view()
    corners = frustum_corners(view)
    visited = []
    for n in (20, 40, 80):
        lo, hi = city(n)
        grid = Grid(lo, hi, cell_size=4.0)
        q = grid.query(corners.min(0), corners.max(0))
        visited.append(q.cells_visited)
        brute = np.flatnonzero(boxes_visible(view, lo, hi, exact=False))
        chosen = q.objects[boxes_visible(view, lo[q.objects], hi[q.objects], exact=False)]
        np.testing.assert_array_equal(chosen, brute)
    assert visited[0] == visited[1] == visited[2] > 0


def test_grid_nearest_cell_with_ring_never_misses_a_cell_sized_object():
    rng = np.random.default_rng(1)
    centers = rng.uniform(0, 50, (400, 3))
    half = rng.uniform(0.01, 2.5, (400, 3))           # extents <= 5 = one cell
    lo, hi = centers - half, centers + half
    grid = Grid(lo, hi, cell_size=5.0, axes=(0, 2))
    assert len(grid.unbinned) == 0
    for _ in range(50):
        qlo = rng.uniform(-5, 50, 3)
        qhi = qlo + rng.uniform(0, 12, 3)
        overlapping = np.flatnonzero(np.all((lo[:, [0, 2]] <= qhi[[0, 2]]) & (hi[:, [0, 2]] >= qlo[[0, 2]]), 1))
        found = set(grid.query(qlo, qhi).objects)
        assert set(overlapping) <= found
        without_ring = set(grid.query(qlo, qhi, ring=0).objects)
        assert without_ring <= found


def test_3d_grid_over_all_three_axes():
    """16.3's grid in 3D (axes = (0, 1, 2)): cells are boxes, a cell-sized object is found from any
    query box it overlaps (with the one-cell ring), the visited block is the product of the per-axis
    ranges, and a box query equals brute force after the exact overlap test."""
    rng = np.random.default_rng(7)
    centers = rng.uniform(0, 40, (600, 3))
    half = rng.uniform(0.01, 2.0, (600, 3))            # extents <= 4 = one cell
    lo, hi = centers - half, centers + half
    grid = Grid(lo, hi, cell_size=4.0, axes=(0, 1, 2))
    assert len(grid.shape) == 3 and grid.cell_count == int(np.prod(grid.shape)) and len(grid.unbinned) == 0
    assert grid.cell_of(centers[17]) == tuple(np.floor((centers[17] - grid.origin) / 4.0).astype(int))
    assert 17 in grid.objects_in_cell(grid.cell_of(centers[17]))
    for _ in range(40):
        qlo = rng.uniform(-4, 40, 3)
        qhi = qlo + rng.uniform(0, 10, 3)
        q = grid.query(qlo, qhi)
        overlap = np.flatnonzero(np.all((lo <= qhi) & (hi >= qlo), axis=1))
        assert set(overlap) <= set(q.objects)
        chosen = q.objects[np.all((lo[q.objects] <= qhi) & (hi[q.objects] >= qlo), axis=1)]
        np.testing.assert_array_equal(chosen, overlap)
        assert q.cells_visited == int(np.prod([b - a for a, b in q.cell_range])) and len(q.cell_range) == 3
    # the y axis matters in 3D: a query above everything finds nothing, the 2D ground grid finds all below
    above = grid.query([0, 100, 0], [40, 101, 40])
    assert above.objects.size == 0
    assert Grid(lo, hi, cell_size=4.0).query([0, 100, 0], [40, 101, 40]).objects.size > 0


def test_grid_keeps_oversized_and_outside_objects_unbinned():
    lo = np.array([[0, 0, 0], [0, 0, 0], [100, 0, 100]], float)
    hi = np.array([[1, 1, 1], [30, 1, 1], [101, 1, 101]], float)
    grid = Grid(lo, hi, cell_size=2.0, origin=[0, 0], shape=[5, 5])
    assert list(grid.unbinned) == [1, 2]
    assert list(grid.query([0, 0, 0], [0.5, 0, 0.5]).objects) == [0, 1, 2]
    assert Grid(np.zeros((0, 3)), np.zeros((0, 3)), 1.0).query([0, 0, 0], [1, 1, 1]).objects.size == 0
    with pytest.raises(ValueError, match="cell_size"):
        Grid(lo, hi, cell_size=0.0)


# -- quadtree / octree (16.4) -----------------------------------------------------------------
def test_placement_rule_straddlers_stay_at_the_parent():
    lo = np.array([[0, 0, 0], [1, 0, 1], [7, 0, 7], [1.5, 0, 1], [3.5, 0, 1]], float)
    hi = np.array([[8, 1, 8], [2, 1, 2], [7.5, 1, 7.5], [2.5, 1, 2], [4.5, 1, 2]], float)
    tree = Quadtree(lo, hi, max_depth=2)                 # uniform: 1 + 4 + 16 nodes
    assert tree.node_count == 21 and sum(tree.is_leaf(k) for k in range(21)) == 16
    where = tree.node_of_object()
    assert where[0] == 0                                  # the whole map: at the root
    assert tree.depth[where[1]] == 2 and tree.depth[where[2]] == 2   # small: deepest leaf
    assert tree.depth[where[3]] == 1                      # straddles x = 2 inside the sw child
    assert where[4] == 0                                  # straddles the root centre x = 4
    # the node holding each object contains it
    for k, node in enumerate(where):
        assert np.all(tree.node_min[node] <= lo[k]) and np.all(hi[k] <= tree.node_max[node])


def test_adaptive_stop_rules():
    lo, hi = city(16, spacing=4.0, size=1.0)
    shallow = Quadtree(lo, hi, max_depth=8, max_objects=4)
    assert all(len(shallow.node_objects(k)) <= 4 for k in range(shallow.node_count) if shallow.is_leaf(k))
    capped = Quadtree(lo, hi, max_depth=2, max_objects=1)
    assert capped.depth.max() == 2
    sized = Quadtree(lo, hi, max_depth=8, max_objects=1, min_size=10.0)
    widths = (sized.node_max - sized.node_min)[:, 0]
    assert widths.min() >= 10.0
    few = Quadtree(lo[:3], hi[:3], max_depth=8, max_objects=4)
    assert few.node_count == 1


def test_child_order_is_exactly_listing_16_2():
    lo, hi = np.array([[0.0, 0, 0]]), np.array([[8.0, 1, 8]])
    tree = Quadtree(lo, hi, max_depth=1)
    assert tree.named_child_order(0, [1, 0, 1]) == ["sw", "se", "nw", "ne"]
    assert tree.named_child_order(0, [1, 0, 7]) == ["nw", "ne", "sw", "se"]
    assert tree.named_child_order(0, [7, 0, 1]) == ["se", "sw", "ne", "nw"]
    assert tree.named_child_order(0, [7, 0, 7]) == ["ne", "nw", "se", "sw"]
    assert tree.named_child_order(0, [4, 0, 4]) == ["ne", "nw", "se", "sw"]   # x < xCenter is false


def box_hit(lo, hi):
    def hit(k, org, delta, min_t):
        t = intersect_rays_aabbs(org, delta, lo[k], hi[k]).t
        return float(t) if t <= min_t else np.inf
    return hit


@pytest.mark.parametrize("tree_cls,looseness", [(Quadtree, 1.0), (Octree, 1.0), (Octree, 2.0)])
def test_ray_trace_equals_brute_force_from_all_quadrants(tree_cls, looseness):
    lo, hi = city(12, spacing=4.0, size=2.0, seed=2)
    tree = tree_cls(lo, hi, max_depth=5, max_objects=3, looseness=looseness)
    rng = np.random.default_rng(5)
    pruned = unpruned = 0
    for k in range(120):
        org = rng.uniform([-5, 0.5, -5], [50, 7, 50])
        delta = rng.normal(size=3) * 60
        res = tree.ray_trace(org, delta, box_hit(lo, hi))
        t = intersect_rays_aabbs(org, delta, lo, hi).t
        best = min(1.0, float(t.min()))
        assert res.t == pytest.approx(best, abs=1e-12)
        if best < 1.0:
            assert t[res.object] == pytest.approx(best, abs=1e-12)
        else:
            assert res.object == -1 and res.t == 1.0             # no hit -> 1.0
        pruned += res.nodes_visited
        unpruned += tree.ray_trace(org, delta, box_hit(lo, hi), prune=False).nodes_visited
    assert pruned < unpruned


def test_ray_trace_passes_min_t_to_objects():
    """The corrected listing: the object test sees the shrinking minT (the printed call drops it)."""
    lo, hi = city(6, seed=3)
    tree = Quadtree(lo, hi, max_depth=3)
    calls = []

    def recording(k, org, delta, min_t):
        t = box_hit(lo, hi)(k, org, delta, min_t)
        calls.append((min_t, t))
        return t

    res = tree.ray_trace([-3, 1, 1], [40, 0, 0], recording)
    assert res.object >= 0 and res.t < 1.0
    best = 1.0
    for passed, returned in calls:
        assert passed == best                  # each test sees the nearest hit so far
        best = min(best, returned)
    assert best == res.t and any(passed < 1.0 for passed, _ in calls)


def test_loose_octree_sinks_centre_objects_and_queries_agree():
    # Small objects on the root's centre lines: the tight tree keeps them at the root.
    lo = np.array([[3.9, 0.1, 3.9], [3.9, 3.9, 0.2], [1, 1, 1]], float)
    hi = lo + 0.2
    root = dict(root_min=np.zeros(3), root_max=np.full(3, 8.0), max_depth=4)
    tight, loose = Octree(lo, hi, **root), Octree(lo, hi, looseness=2.0, **root)
    dt, dl = tight.depth[tight.node_of_object()], loose.depth[loose.node_of_object()]
    assert dt[0] == 0 and dl[0] > dt[0] and dl[1] > dt[1]
    lo, hi = city(10, seed=4)
    view = street_view()
    a = Octree(lo, hi, max_depth=5, max_objects=2).frustum_query(view).objects
    b = Octree(lo, hi, max_depth=5, max_objects=2, looseness=2.0).frustum_query(view).objects
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, np.flatnonzero(boxes_visible(view, lo, hi, exact=False)))


def test_objects_outside_the_root_and_empty_trees():
    lo, hi = city(4)
    outside_lo, outside_hi = np.vstack([lo, [[500, 0, 500]]]), np.vstack([hi, [[501, 1, 501]]])
    tree = Quadtree(outside_lo, outside_hi, root_min=lo.min(0), root_max=hi.max(0), max_depth=3)
    assert tree.node_of_object()[-1] == 0
    res = tree.ray_trace([499, 0.5, 499], [10, 0, 10], box_hit(outside_lo, outside_hi))
    assert res.object == len(lo)
    empty = Octree(np.zeros((0, 3)), np.zeros((0, 3)), max_depth=3)
    assert empty.frustum_query(street_view()).objects.size == 0
    assert empty.ray_trace([0, 0, 0], [1, 1, 1], box_hit(lo, hi)).object == -1


# -- triangle BSP (16.5.1) --------------------------------------------------------------------
def random_triangles(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-6, 6, (n, 1, 3)) + rng.normal(0, 1.2, (n, 3, 3))


def test_split_triangles_keeps_area_sides_and_winding():
    tris = np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]],          # one vertex alone: 1 + 2 pieces
                     [[1, 0, 0], [3, 1, 0], [-1, 2, 0]],         # a vertex on the plane: 1 + 1
                     [[0, 0, 0], [0, 1, 0], [-2, 0, 0]]], float)  # (not straddling: kept whole)
    dist = tris[..., 0] - 1.0                                    # the plane x = 1
    front, front_of, back, back_of = split_triangles(tris[:2], dist[:2], 1e-12)
    area = lambda t: np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1) / 2
    assert sorted(front_of.tolist()) == [0, 1] and sorted(back_of.tolist()) == [0, 0, 1]
    for k in (0, 1):
        total = area(front[front_of == k]).sum() + area(back[back_of == k]).sum()
        assert total == pytest.approx(area(tris[k:k + 1])[0])
    assert np.all(front[..., 0] >= 1 - 1e-12) and np.all(back[..., 0] <= 1 + 1e-12)
    for pieces, owner in ((front, front_of), (back, back_of)):
        n0 = np.cross(tris[owner, 1] - tris[owner, 0], tris[owner, 2] - tris[owner, 0])
        n = np.cross(pieces[:, 1] - pieces[:, 0], pieces[:, 2] - pieces[:, 0])
        assert np.all(np.einsum("ij,ij->i", n, n0) > 0)          # winding kept


def test_every_fragment_lies_in_the_half_spaces_of_its_path():
    bsp = build_triangle_bsp(random_triangles(150, 1), candidates=6, seed=2)
    assert bsp.splits > 0
    stack = [(0, [])]
    while stack:
        k, path = stack.pop()
        for f in bsp.fragments_at(k):
            for node, side in path:
                dist = bsp.fragments[f] @ bsp.normal[node] - bsp.d[node]
                assert np.all(dist >= -1e-7) if side == "front" else np.all(dist <= 1e-7)
        for child, side in ((bsp.front[k], "front"), (bsp.back[k], "back")):
            if child >= 0:
                stack.append((child, path + [(k, side)]))


def test_bsp_ray_cast_equals_brute_force():
    tris = random_triangles(200, 3)
    bsp = build_triangle_bsp(tris, candidates=8, seed=0)
    rng = np.random.default_rng(4)
    for _ in range(150):
        org, delta = rng.uniform(-9, 9, 3), rng.normal(size=3) * 25
        t, src, _ = bsp.ray_cast(org, delta)
        brute = intersect_rays_triangles(org, delta, tris[:, 0], tris[:, 1], tris[:, 2], cull="none").t
        assert t == pytest.approx(min(1.0, brute.min()), abs=1e-9)
        if src >= 0:
            assert brute[src] == pytest.approx(t, abs=1e-9)


def test_painters_order_is_consistent_along_rays_from_the_eye():
    tris = random_triangles(120, 5)
    bsp = build_triangle_bsp(tris, candidates=4, seed=1)
    eye = np.array([0.5, 0.2, -0.3])
    order = bsp.back_to_front(eye)
    assert sorted(order) == list(range(len(bsp.fragments)))
    rank = np.empty(len(order), int)
    rank[order] = np.arange(len(order))
    np.testing.assert_array_equal(bsp.front_to_back(eye), order[::-1])
    rng = np.random.default_rng(6)
    frags = bsp.fragments
    for _ in range(200):
        delta = rng.normal(size=3) * 30
        t = intersect_rays_triangles(eye, delta, frags[:, 0], frags[:, 1], frags[:, 2], cull="none").t
        hit = np.flatnonzero(np.isfinite(t))
        hit = hit[np.argsort(-t[hit])]                         # farthest first
        strictly = np.diff(t[hit]) < -1e-9                     # (exact ties may go either way)
        assert np.all(np.diff(rank[hit])[strictly] > 0)        # drawn in that order


def test_score_prefers_no_splits_and_balance_and_random_choice_is_seeded():
    walls = np.array([[[x, 0, 0], [x, 1, 0], [x, 0, 1]] for x in range(-3, 4)], float)
    scored = build_triangle_bsp(walls, candidates=len(walls))
    assert scored.splits == 0 and scored.depth() == 3            # the median wall at the root
    assert scored.d[0] == pytest.approx(0.0, abs=1e-12)               # the wall x = 0
    a = build_triangle_bsp(random_triangles(60, 7), candidates=1, seed=11)
    b = build_triangle_bsp(random_triangles(60, 7), candidates=1, seed=11)
    np.testing.assert_array_equal(a.d, b.d)


def test_coplanar_and_degenerate_triangles_do_not_crash():
    flat = np.array([[[0, 0, 0], [1, 0, 0], [0, 0, 1]], [[2, 0, 0], [3, 0, 0], [2, 0, 1]],
                     [[0, 0, 0], [1, 0, 0], [2, 0, 0]]], float)   # two coplanar, one degenerate
    bsp = build_triangle_bsp(flat)
    assert bsp.node_count == 1 and list(bsp.dropped) == [2] and len(bsp.fragments_at(0)) == 2
    t, src, _ = bsp.ray_cast([2.2, 1, 0.2], [0, -2, 0])
    assert src == 1 and t == pytest.approx(0.5)
    empty = build_triangle_bsp(np.zeros((0, 3, 3)))
    assert empty.node_count == 0 and empty.ray_cast([0, 0, 0], [1, 0, 0])[1] == -1
    assert empty.back_to_front([0, 0, 0]).size == 0


# -- object BSP (16.5.2) ----------------------------------------------------------------------
def test_candidate_normals_are_deduplicated():
    n = candidate_normals([[1, 0, 0], [-1, 0, 0], [0, 2, 0], [0, 0, 1], [1e-12, 0, -1], [1, 1, 0]])
    assert len(n) == 4
    np.testing.assert_allclose(n[:3], np.eye(3)[[0, 1, 2]])


def test_critical_values_are_min_max_projections():
    verts = [np.array([[0, 0, 0], [1, 2, 3]], float), np.array([[-1, 5, 2]], float)]
    lo, hi = critical_values(np.eye(3), verts)
    np.testing.assert_array_equal(lo, [[0, -1], [0, 5], [0, 2]])
    np.testing.assert_array_equal(hi, [[1, -1], [2, 5], [3, 2]])


def test_object_bsp_score_prefers_zero_split_balanced_planes():
    boxes = [np.array([[x, 0, 0], [x + 1, 1, 1]], float) for x in (0, 2, 4, 6)]
    bsp = ObjectBSP(boxes, max_objects=1)
    k, d, score, (nf, nb, ns) = bsp.best_plane(np.arange(4))
    assert (k, ns, nf, nb) == (0, 0, 2, 2) and 3 <= d <= 4 and score == 0
    for obj, path in bsp.paths().items():                    # every object on its path's sides
        for node, side in path:
            proj = boxes[obj] @ bsp.normals[bsp.nodes[node].normal] - bsp.nodes[node].d
            assert np.all(proj >= 0) if side == "front" else np.all(proj <= 0)


def test_object_bsp_point_location():
    """descend finds the leaf holding each box's centre (the box is stored there, max_objects
    = 1 and no splits) and records the root on every path; points on a plane go to the front."""
    boxes = [np.array([[x, 0, 0], [x + 1, 1, 1]], float) for x in (0, 2, 4, 6)]
    bsp = ObjectBSP(boxes, max_objects=1)
    leaf, visited = bsp.descend([b.mean(0) for b in boxes])
    assert [bsp.nodes[k].objects.tolist() for k in leaf] == [[0], [1], [2], [3]]
    assert visited[:, 0].all() and visited.sum(1).tolist() == [3, 3, 3, 3]
    root = bsp.nodes[0]
    on_plane = np.zeros(3)
    on_plane[root.normal] = root.d
    assert bsp.descend(on_plane)[1][0, root.front]
    leaf, visited = ObjectBSP([]).descend(np.zeros((2, 3)))     # one empty leaf: the root
    assert leaf.tolist() == [0, 0] and visited.shape == (2, 1) and visited.all()


def test_bsp_region_map_rejects_a_missing_node():
    from impl.visibility.debug import bsp_region_map
    bsp = ObjectBSP([np.array([[x, 0, 0], [x + 1, 1, 1]], float) for x in (0, 2)], max_objects=1)
    with pytest.raises(ValueError, match=r"highlight_node in \[0, 3\)"):
        bsp_region_map(bsp, size=8, highlight_node=3)


def test_object_bsp_frustum_query_and_painters_order():
    lo, hi = city(16, seed=6)
    verts = [np.stack([a, b]) for a, b in zip(lo, hi)]
    bsp = ObjectBSP(verts, max_objects=2)
    view = street_view()
    found, visited = bsp.frustum_query(view)
    np.testing.assert_array_equal(found, np.flatnonzero(boxes_visible(view, lo, hi, exact=False)))
    assert visited < bsp.node_count
    order = bsp.back_to_front(view.eye)
    assert sorted(order) == list(range(len(lo)))


def test_tree_map_draws_higher_levels_thicker():
    from impl.visibility.debug import tree_map
    lo, hi = np.array([[0.0, 0, 0], [1, 0, 1]]), np.array([[16.0, 1, 16], [2, 1, 2]])
    image = tree_map(Quadtree(lo, hi, max_depth=2), size=64, highlight=[1])
    dark = image.sum(axis=2) < 1.5
    runs, count = [], 0                                # dark runs along a row between lines
    for v in list(dark[40]) + [False]:
        if v:
            count += 1
        elif count:
            runs.append(count)
            count = 0
    # 4 px per unit; borders of neighbours add up: root edge 3, leaf seams 1 + 1, centre 2 + 2
    assert runs == [3, 2, 4, 2, 3]
    orange = np.all(np.isclose(image, [1.0, 0.55, 0.1]), axis=2)
    assert orange[58:61, 4:8].any() and orange.sum() < 40
