"""14.1.1: the indexed triangle mesh (TriMesh) and its validation."""

import numpy as np
import pytest

from impl.mesh.trimesh import TriMesh


def square():
    return TriMesh([[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0], [9, 9, 9]], [[0, 1, 2], [0, 2, 3]],
                   uvs=np.zeros((5, 2)))


def test_arrays_are_coerced_to_the_contract_dtypes():
    mesh = square()
    assert mesh.positions.dtype == np.float64 and mesh.indices.dtype == np.int32
    assert mesh.positions.flags.c_contiguous and mesh.indices.shape == (2, 3)
    assert (mesh.vertex_count, mesh.triangle_count) == (5, 2)


def test_triangle_soup_expands_the_indices():
    mesh = square()
    np.testing.assert_array_equal(mesh.triangles()[1], [[0, 0, 0], [1, 1, 0], [1, 0, 0]])


def test_empty_triangle_list_is_allowed():
    mesh = TriMesh(np.zeros((3, 3)), [])
    assert mesh.indices.shape == (0, 3)


@pytest.mark.parametrize("kwargs,match", [
    (dict(positions=np.zeros((3, 2)), indices=[[0, 1, 2]]), r"positions: expected an array of shape \(N, 3\)"),
    (dict(positions=np.zeros((3, 3)), indices=[[0, 1, 3]]), r"indices in \[0, 2\]"),
    (dict(positions=np.zeros((3, 3)), indices=[[0, 1, -1]]), r"indices in \[0, 2\]"),
    (dict(positions=np.zeros((3, 3)), indices=[[0, 1.5, 2]]), "expected integers"),
    (dict(positions=np.zeros((3, 3)), indices=[[0, 1, 2]], normals=np.zeros((2, 3))), "one row per vertex"),
    (dict(positions=np.zeros((3, 3)), indices=[[0, 1, 2]], uvs=np.zeros((3, 3))), r"uvs: expected an array of shape \(N, 2\)"),
])
def test_malformed_meshes_raise_value_errors_naming_the_field(kwargs, match):
    with pytest.raises(ValueError, match=match):
        TriMesh(**kwargs)


def test_remove_unused_vertices_keeps_order_and_attributes():
    mesh = square().remove_unused_vertices()
    assert mesh.vertex_count == 4 and mesh.uvs.shape == (4, 2)
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 2], [0, 2, 3]])


def test_subset_vertices_refuses_to_orphan_triangles():
    with pytest.raises(ValueError, match="delete those triangles first"):
        square().subset_vertices([True, False, True, True, True])
    with pytest.raises(ValueError, match="bool mask of shape"):
        square().subset_vertices([True])


def test_copy_is_independent():
    mesh = square()
    other = mesh.copy()
    other.positions[0, 0] = 5.0
    other.uvs[0, 0] = 1.0
    assert mesh.positions[0, 0] == 0.0 and mesh.uvs[0, 0] == 0.0
