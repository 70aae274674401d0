"""14.4.4-14.4.5 edge collapse, vertex split, decimation; 14.1.4 vertex cache."""

import numpy as np
import pytest

from impl.mesh.collapse import collapse_edge, decimate, vertex_split
from impl.mesh.generators import icosphere, plane, torus, uv_sphere
from impl.mesh.topology import (check_topology, edges, euler_characteristic, is_closed, is_consistently_wound,
                                signed_volume)
from impl.mesh.vertex_cache import optimize_triangle_order, simulate_fifo_cache
from impl.mesh.weld import weld


@pytest.fixture(scope="module")
def ball():
    return weld(icosphere(subdivisions=2), 1e-9)


def counts(mesh):
    return mesh.vertex_count, len(edges(mesh.indices)[0]), mesh.triangle_count


def test_edge_collapse_on_a_closed_mesh_removes_1_vertex_3_edges_2_faces(ball):
    keep, gone = ball.indices[10, 0], ball.indices[10, 1]
    collapsed, record = collapse_edge(ball, int(keep), int(gone))
    v, e, f = counts(ball)
    assert counts(collapsed) == (v - 1, e - 3, f - 2)
    assert euler_characteristic(collapsed.indices) == euler_characteristic(ball.indices) == 2
    assert is_closed(collapsed.indices) and is_consistently_wound(collapsed.indices)
    new_keep = keep - (keep > gone)
    np.testing.assert_allclose(collapsed.positions[new_keep], (ball.positions[keep] + ball.positions[gone]) / 2)


def test_vertex_split_restores_the_mesh_exactly(ball):
    tri = ball.indices[(ball.indices == 5).any(1)][0]
    collapsed, record = collapse_edge(ball, 5, int(tri[tri != 5][0]), position=[0.0, 0.0, 0.0])
    restored = vertex_split(collapsed, record)
    np.testing.assert_array_equal(restored.positions, ball.positions)
    np.testing.assert_array_equal(restored.indices, ball.indices)
    np.testing.assert_array_equal(restored.uvs, ball.uvs)


def test_collapsing_a_non_edge_raises(ball):
    far = int(np.argmin(ball.positions @ ball.positions[0]))
    with pytest.raises(ValueError, match="not joined by an edge"):
        collapse_edge(ball, 0, far)
    with pytest.raises(ValueError, match="distinct vertex indices"):
        collapse_edge(ball, 3, 3)


@pytest.mark.parametrize("make,target,euler", [(lambda: weld(uv_sphere(), 1e-9), 300, 2),
                                                (lambda: weld(torus(), 1e-9), 400, 0)])
def test_decimation_keeps_the_mesh_closed_manifold_and_outward(make, target, euler):
    mesh = make()
    small = decimate(mesh, target)
    assert target - 2 <= small.triangle_count <= target
    report = check_topology(small.positions, small.indices)
    assert report.is_clean, report.problems                       # manifold, consistent, no degenerates
    assert is_closed(small.indices) and euler_characteristic(small.indices) == euler
    # the shape is kept: volume within 10 % (quadric error metric)
    assert abs(signed_volume(small.positions, small.indices) / signed_volume(mesh.positions, mesh.indices) - 1) < 0.1


def test_decimation_stops_at_a_tetrahedron():
    small = decimate(weld(icosphere(subdivisions=1), 1e-9), 0)
    assert small.triangle_count == 4 and is_closed(small.indices) and euler_characteristic(small.indices) == 2


def test_decimation_keeps_open_boundaries():
    grid = plane(segments=(6, 6))
    small = decimate(grid, 20)
    lo, hi = small.positions.min(0), small.positions.max(0)
    np.testing.assert_allclose([lo[0], lo[2], hi[0], hi[2]], [-0.5, -0.5, 0.5, 0.5])
    assert check_topology(small.positions, small.indices).non_manifold_edges.size == 0


def test_fifo_cache_counts_misses_by_hand():
    # cache of 3: 0 1 2 miss; 2 1 3: 3 misses (evicts 0); 0 1 2: 0 misses (evicts 1)... see below
    stats = simulate_fifo_cache(np.array([[0, 1, 2], [2, 1, 3], [0, 1, 3]]), cache_size=3)
    # misses: 0,1,2 ; 3 (evicts 0) ; 0 (evicts 1), 1 (evicts 2), 3 hit -> 6
    assert stats.misses == 6 and stats.triangles == 3 and stats.acmr == 2.0


def test_reordering_lowers_the_miss_count_and_acmr_drops_below_one_on_a_grid():
    grid = plane(segments=(24, 24))
    shuffled = grid.indices[np.random.default_rng(1).permutation(grid.triangle_count)]
    before = simulate_fifo_cache(shuffled, 16)
    ordered = optimize_triangle_order(shuffled, cache_size=16)
    after = simulate_fifo_cache(ordered, 16)
    assert after.misses < before.misses / 2
    assert after.acmr < 1.0                        # < 1 vertex sent per triangle (14.1.4)
    # the same triangles, each with its vertex order unchanged
    assert sorted(map(tuple, ordered.tolist())) == sorted(map(tuple, shuffled.tolist()))


def test_cache_size_must_be_positive():
    with pytest.raises(ValueError, match="cache_size"):
        simulate_fifo_cache(np.array([[0, 1, 2]]), 0)
    with pytest.raises(ValueError, match="cache_size"):
        optimize_triangle_order(np.array([[0, 1, 2]]), 3)
