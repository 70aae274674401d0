"""14.2.2 vertex normals (and their pitfalls) and 14.3 topology / consistency checks."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from impl.mesh.generators import _icosahedron, box, icosphere, quad, torus, uv_sphere
from impl.mesh.normals import face_normals, vertex_normals
from impl.mesh.topology import (boundary_edges, check_topology, edges, euler_characteristic, is_closed,
                                is_consistently_wound, repeats_a_vertex, signed_volume)
from impl.mesh.weld import detach, weld

TETRA_P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])  # cross points outward


def cube():
    """8 shared corners, 12 triangles (the welded box)."""
    return weld(box(2.0), 1e-9)


def test_flat_quad_vertex_normals_equal_the_face_normal():
    mesh = quad()
    for weighting in ("average", "angle"):
        np.testing.assert_allclose(vertex_normals(mesh.positions, mesh.indices, weighting), np.tile([0, 0, -1], (4, 1)))


def test_cube_corner_normals_angle_weighted_are_the_diagonals():
    mesh = cube()
    normals = vertex_normals(mesh.positions, mesh.indices, "angle")
    np.testing.assert_allclose(normals, np.sign(mesh.positions) / np.sqrt(3), atol=1e-12)


def test_cube_corner_normal_average_is_biased_toward_the_face_with_two_triangles():
    # 14.2.2 pitfall: with 2 triangles per face, a corner touched by both triangles of a face
    # counts that face twice. Expected value per corner: normalise(sum_f count_f * n_f).
    mesh = cube()
    normals = vertex_normals(mesh.positions, mesh.indices, "average")
    face = face_normals(mesh.positions, mesh.indices)
    biased = 0
    for v in range(8):
        counts = (mesh.indices == v).any(1)
        expected = face[counts].sum(0)
        expected /= np.linalg.norm(expected)
        np.testing.assert_allclose(normals[v], expected, atol=1e-12)
        biased += not np.allclose(normals[v], np.sign(mesh.positions[v]) / np.sqrt(3))
    assert biased > 0
    # a corner used by 2 triangles of one face and 1 of each other face: (2, 1, 1) / sqrt(6)
    v = next(v for v in range(8) if sorted(np.unique(np.abs(np.round(normals[v] * np.sqrt(6), 9)))) == [1, 2])
    assert sorted(np.abs(normals[v] * np.sqrt(6)).round(9).tolist()) == [1.0, 1.0, 2.0]


def test_detached_cube_gives_face_normals():
    mesh = detach(cube())
    normals = vertex_normals(mesh.positions, mesh.indices)
    np.testing.assert_allclose(normals, np.repeat(face_normals(mesh.positions, mesh.indices), 3, axis=0), atol=1e-12)


def test_billboard_normals_cancel_to_zero_without_nan():
    positions = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    indices = np.array([[0, 1, 2], [0, 2, 1]])        # two back-to-back triangles
    normals = vertex_normals(positions, indices)
    assert np.all(np.isfinite(normals))
    np.testing.assert_array_equal(normals[:3], 0.0)   # zero-sum detected: 0, not NaN
    np.testing.assert_array_equal(normals[3], 0.0)    # unused vertex


def test_sphere_vertex_normals_approximate_the_radial_direction():
    mesh = weld(uv_sphere(rings=24, segments=48), 1e-9)
    normals = vertex_normals(mesh.positions, mesh.indices, "angle")
    assert np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", normals, mesh.positions), -1, 1))).max() < 1.0


def test_unknown_weighting_raises():
    with pytest.raises(ValueError, match="'average' or 'angle'"):
        vertex_normals(TETRA_P, TETRA_F, weighting="area")


@settings(max_examples=50, deadline=None)
@given(arrays(np.float64, (5, 3), elements=st.sampled_from([0.0, 1.0, -1.0, 1e-9, 2.5])),
       arrays(np.int64, (6, 3), elements=st.integers(0, 4)))
def test_degenerate_input_gives_finite_unit_or_zero_normals(points, indices):
    # coincident points and zero-area triangles: no crash, no NaN; lengths are 0 or 1.
    for normals in (face_normals(points, indices), vertex_normals(points, indices, "average"),
                    vertex_normals(points, indices, "angle")):
        assert np.all(np.isfinite(normals))
        length = np.linalg.norm(normals, axis=1)
        assert np.all((np.abs(length - 1) < 1e-9) | (length == 0))


# --- 14.3 topology -----------------------------------------------------------------------

@pytest.mark.parametrize("name,positions,indices,counts", [
    ("tetrahedron", TETRA_P, TETRA_F, (4, 6, 4)),
    ("cube", None, None, (8, 18, 12)),
    ("icosahedron", None, None, (12, 30, 20)),
])
def test_euler_formula_on_closed_genus_0_meshes(name, positions, indices, counts):
    if name == "cube":
        positions, indices = cube().positions, cube().indices
    if name == "icosahedron":
        positions, indices = _icosahedron()
    v, e, f = counts
    assert (len(np.unique(indices)), len(edges(indices)[0]), len(indices)) == (v, e, f)
    assert euler_characteristic(indices) == 2 and is_closed(indices) and is_consistently_wound(indices)
    assert signed_volume(positions, indices) > 0


def test_torus_has_euler_characteristic_zero():
    mesh = weld(torus(), 1e-9)
    assert is_closed(mesh.indices) and euler_characteristic(mesh.indices) == 0


def test_after_detaching_every_edge_is_open():
    mesh = detach(cube())
    assert not is_closed(mesh.indices)
    assert len(boundary_edges(mesh.indices)) == 3 * mesh.triangle_count


def test_clean_mesh_reports_nothing():
    report = check_topology(TETRA_P, TETRA_F)
    assert report.is_clean and report.euler_characteristic == 2


@pytest.mark.parametrize("anomaly,field", [
    ("isolated", "isolated_vertices"), ("duplicate_vertex", "duplicate_vertices"),
    ("degenerate", "degenerate_triangles"), ("open_edge", "open_edges"),
    ("three_triangle_edge", "non_manifold_edges"), ("duplicate_face", "duplicate_faces"),
    ("flipped", "inconsistent_edges"),
])
def test_each_anomaly_is_reported(anomaly, field):
    p, f = TETRA_P.copy(), TETRA_F.copy()
    if anomaly == "isolated":
        p = np.vstack([p, [5, 5, 5]])
        expected = [4]
    elif anomaly == "duplicate_vertex":
        p = np.vstack([p, p[1]])
        f = np.vstack([f[:3], [4, 3, 2]])             # face 3 uses the copy of vertex 1
        expected = [[1, 4]]
    elif anomaly == "degenerate":
        f = np.vstack([f, [0, 0, 1]])
        expected = [4]
    elif anomaly == "open_edge":
        f = f[:3]
        expected = [[1, 2], [1, 3], [2, 3]]
    elif anomaly == "three_triangle_edge":
        p = np.vstack([p, [1, 1, 1]])
        f = np.vstack([f, [0, 1, 4]])
        expected = [[0, 1]]
    elif anomaly == "duplicate_face":
        f = np.vstack([f, f[0][[1, 2, 0]]])
        expected = [4]
    else:
        f[3] = f[3][::-1]
        expected = None
    report = check_topology(p, f)
    found = getattr(report, field)
    assert len(found) and not report.is_clean
    if expected is not None:
        np.testing.assert_array_equal(found, expected)
    assert any(field.replace("_", " ") in problem for problem in report.problems)


def test_icosphere_and_sphere_are_clean_after_welding():
    for mesh in (icosphere(subdivisions=3), uv_sphere()):
        welded = weld(mesh, 1e-9)
        assert check_topology(welded.positions, welded.indices).is_clean
        # the unwelded uv seam shows up as duplicate vertices and open edges
        report = check_topology(mesh.positions, mesh.indices)
        assert len(report.duplicate_vertices) and len(report.open_edges)


def test_repeats_a_vertex_marks_each_repeated_pair():
    indices = np.array([[0, 1, 2], [3, 3, 4], [5, 6, 6], [7, 8, 7], [9, 9, 9]])
    assert repeats_a_vertex(indices).tolist() == [False, True, True, True, True]
    assert repeats_a_vertex(np.zeros((0, 3), int)).shape == (0,)


@settings(max_examples=40, deadline=None)
@given(arrays(np.float64, (6, 3), elements=st.sampled_from([0.0, 1.0, 1e-12, -2.0])),
       arrays(np.int64, (5, 3), elements=st.integers(0, 5)))
def test_topology_and_weld_on_degenerate_meshes_report_instead_of_crashing(points, indices):
    from impl.mesh.trimesh import TriMesh

    report = check_topology(points, indices)
    repeated = (indices[:, 0] == indices[:, 1]) | (indices[:, 1] == indices[:, 2]) | (indices[:, 0] == indices[:, 2])
    assert set(np.flatnonzero(repeated)) <= set(report.degenerate_triangles.tolist())
    welded = weld(TriMesh(points, indices), 1e-6)
    assert check_topology(welded.positions, welded.indices).isolated_vertices.size == 0
    assert all(len(set(t)) == 3 for t in welded.indices.tolist())
