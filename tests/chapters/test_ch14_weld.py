"""14.4.2-14.4.3: welding with a tolerance (and its pitfalls) and detaching faces."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from impl.mesh.generators import GENERATORS, box, uv_sphere
from impl.mesh.trimesh import TriMesh
from impl.mesh.weld import detach, weld, weld_map


def brute_force_weld_map(positions, tolerance):
    """The documented rule, O(n^2): join the lowest earlier representative within tolerance."""
    rep = np.arange(len(positions))
    for i in range(len(positions)):
        for j in range(i):
            if rep[j] == j and np.linalg.norm(positions[i] - positions[j]) <= tolerance:
                rep[i] = j
                break
    return rep


def test_triangle_soup_weld_expand_round_trip():
    mesh = uv_sphere(rings=6, segments=8)
    soup = mesh.triangles()
    indexed = weld(detach(mesh), 1e-9)
    assert indexed.vertex_count < 3 * mesh.triangle_count
    np.testing.assert_array_equal(indexed.triangles(), soup)


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_welding_then_detaching_round_trips(name):
    mesh = GENERATORS[name]()
    welded = weld(mesh, 1e-9)
    np.testing.assert_array_equal(detach(welded).triangles(), mesh.triangles())
    again = weld(detach(welded), 1e-9)
    assert again.vertex_count == welded.vertex_count          # same vertices, maybe renumbered
    np.testing.assert_array_equal(again.triangles(), welded.triangles())


def test_duplicates_within_tolerance_merge_and_indices_are_fixed_up():
    positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1.0005, 0, 0], [1, 1, 0]], float)
    mesh = TriMesh(positions, [[0, 1, 2], [2, 3, 4]])
    welded = weld(mesh, 1e-3)
    assert welded.vertex_count == 4
    np.testing.assert_array_equal(welded.indices, [[0, 1, 2], [2, 1, 3]])   # 3 -> 1, 4 -> 3
    np.testing.assert_array_equal(welded.positions[1], [1, 0, 0])            # no averaging
    assert weld(mesh, 1e-4).vertex_count == 5


def test_isolated_vertex_does_not_capture_used_ones():
    # Fig. 14.10: X (unused, index 0) sits between A and B, each within tolerance of X but
    # not of each other. Welding without removing X first would merge A and B through X.
    positions = np.array([[0.5, 0, 0], [0, 0, 0], [1, 0, 0], [0, 5, 0], [1, 5, 0]], float)
    mesh = TriMesh(positions, [[1, 3, 4], [2, 4, 3]])
    welded = weld(mesh, 0.6)
    assert welded.vertex_count == 4
    assert {tuple(p) for p in welded.positions} == {(0, 0, 0), (1, 0, 0), (0, 5, 0), (1, 5, 0)}


def test_weld_that_makes_a_sliver_degenerate_deletes_it():
    positions = np.array([[0, 0, 0], [1, 0, 0], [1, 1e-4, 0], [0, 1, 0]], float)
    mesh = TriMesh(positions, [[0, 2, 1], [0, 3, 2]])
    welded = weld(mesh, 1e-3)
    assert welded.triangle_count == 1 and welded.vertex_count == 3
    np.testing.assert_array_equal(welded.indices, [[0, 2, 1]])


def test_chain_a_b_c_welds_b_to_a_and_leaves_c():
    # |AB| = |BC| = 0.8 <= tol = 1 < |AC| = 1.6; no averaging, no domino (fig. 14.12).
    positions = np.array([[0, 0, 0], [0.8, 0, 0], [1.6, 0, 0], [0, 9, 0]], float)
    mesh = TriMesh(positions, [[0, 3, 1], [1, 3, 2]])
    welded = weld(mesh, 1.0)
    np.testing.assert_array_equal(welded.positions, [[0, 0, 0], [1.6, 0, 0], [0, 9, 0]])
    np.testing.assert_array_equal(welded.indices, [[0, 2, 1]])   # first triangle became degenerate
    np.testing.assert_array_equal(weld_map(positions, 1.0), [0, 0, 2, 3])


def test_box_welds_to_8_corners_unless_uvs_or_normals_must_match():
    mesh = box()
    assert weld(mesh, 1e-9).vertex_count == 8
    assert weld(mesh, 1e-9, match_uvs=True).vertex_count == 24 - 4    # some corners share uvs
    assert weld(mesh, 1e-9, min_normal_cos=np.cos(np.radians(80))).vertex_count == 24


def test_bad_tolerance_raises():
    with pytest.raises(ValueError, match="tolerance"):
        weld(box(), -1.0)
    with pytest.raises(ValueError, match="no uvs"):
        weld(TriMesh(np.eye(3), [[0, 1, 2]]), 0.1, match_uvs=True)


@settings(max_examples=40, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 40), st.just(3)),
              elements=st.sampled_from([0.0, 0.05, 0.1, 0.3, 1.0, 1.02])),
       st.sampled_from([0.0, 0.06, 0.25]))
def test_weld_map_matches_the_brute_force_rule_with_coincident_points(points, tolerance):
    rep = weld_map(points, tolerance)
    np.testing.assert_array_equal(rep, brute_force_weld_map(points, tolerance))
    kept = np.flatnonzero(rep == np.arange(len(points)))
    distance = np.linalg.norm(points[kept][:, None] - points[kept][None], axis=-1)
    assert np.all(distance[~np.eye(len(kept), dtype=bool)] > tolerance)   # representatives stay apart
