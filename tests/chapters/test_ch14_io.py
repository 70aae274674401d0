"""Mesh I/O: OBJ and PLY round trips (impl.mesh.obj / impl.mesh.ply) and pyvista's bundled examples."""

import numpy as np
import pytest

from impl.mesh.generators import box, teapot, uv_sphere
from impl.mesh.io import PYVISTA_EXAMPLES, load_pyvista_example, read_mesh, write_mesh
from impl.mesh.topology import check_topology

# Positions and indices come back exactly; normals are re-normalised and v is flipped twice
# (1 - (1 - v)) on the way, which moves them by a few ulps.
ULPS = 1e-15


@pytest.mark.parametrize("suffix", [".obj", ".ply"])
@pytest.mark.parametrize("make", [box, lambda: uv_sphere(rings=5, segments=7), lambda: teapot(3)])
def test_round_trip_keeps_positions_order_normals_and_uvs(tmp_path, suffix, make):
    mesh = make()
    path = tmp_path / f"mesh{suffix}"
    write_mesh(path, mesh)
    back = read_mesh(path)
    np.testing.assert_array_equal(back.indices, mesh.indices)
    np.testing.assert_array_equal(back.positions, mesh.positions)
    np.testing.assert_allclose(back.normals, mesh.normals, rtol=0, atol=ULPS)
    np.testing.assert_allclose(back.uvs, mesh.uvs, rtol=0, atol=ULPS)


def test_obj_texture_coordinates_are_flipped_to_top_left(tmp_path):
    path = tmp_path / "tri.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    mesh = read_mesh(path)
    np.testing.assert_allclose(mesh.uvs, [[0, 1], [1, 1], [0, 0]])     # file v up -> v down
    assert mesh.normals is None


def test_quads_are_triangulated(tmp_path):
    path = tmp_path / "quad.obj"
    path.write_text("v 0 0 0\nv 0 1 0\nv 1 1 0\nv 1 0 0\nf 1 2 3 4\n")
    mesh = read_mesh(path)
    assert mesh.triangle_count == 2 and mesh.vertex_count == 4


def test_bad_paths_raise_value_errors(tmp_path):
    with pytest.raises(ValueError, match="not found"):
        read_mesh(tmp_path / "missing.obj")
    with pytest.raises(ValueError, match=".obj or .ply"):
        write_mesh(tmp_path / "mesh.stl", box())


@pytest.mark.parametrize("name", PYVISTA_EXAMPLES)
def test_pyvista_bundled_examples_load_offline(name):
    mesh = load_pyvista_example(name)
    assert mesh.triangle_count > 500 and mesh.vertex_count > 300
    report = check_topology(mesh.positions, mesh.indices)
    assert np.all(np.isfinite(mesh.positions))
    assert len(report.degenerate_triangles) < mesh.triangle_count // 50   # the globe has 9 at its poles
    if name == "globe":
        assert mesh.uvs is not None and 0 <= mesh.uvs.min() and mesh.uvs.max() <= 1


def test_unknown_example_name_raises():
    with pytest.raises(ValueError, match="expected one of"):
        load_pyvista_example("bunny")
