"""14.5: the EditTriMesh class (listing 14.3), method by method."""

import math

import numpy as np
import pytest

from impl.mesh import edit_tri_mesh as etm
from impl.mesh.edit_tri_mesh import EditTriMesh, Material, MeshIndexError, OptimizationParameters, Tri, Vert, Vertex
from impl.mesh.generators import box, uv_sphere
from impl.mesh.topology import is_closed


def two_triangles():
    """A unit square split into 2 triangles sharing vertices 0 and 2, two materials."""
    mesh = EditTriMesh()
    for p in ([0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]):
        mesh.add_vertex(Vertex(np.array(p, float)))
    mesh.add_material(Material("a.png"))
    mesh.add_material(Material("b.png"))
    mesh.add_tri(Tri([Vert(0, 0, 1), Vert(1, 0, 0), Vert(2, 1, 0)], material=1))
    mesh.add_tri(Tri([Vert(0, 0, 1), Vert(2, 1, 0), Vert(3, 1, 1)], material=0))
    return mesh


def test_erratum_class_is_spelled_optimization_parameters():
    assert hasattr(etm, "OptimizationParameters") and not hasattr(etm, "OptimationParameters")


def test_optimization_parameters_store_the_cosine():
    opt = OptimizationParameters()
    opt.set_edge_angle_tolerance_in_degrees(60.0)
    assert opt.cos_of_edge_angle_tolerance == pytest.approx(0.5)
    opt.set_defaults()
    assert opt.cos_of_edge_angle_tolerance == pytest.approx(math.cos(math.radians(80)))


def test_counts_accessors_and_bounds_checks():
    mesh = two_triangles()
    assert (mesh.vertex_count(), mesh.tri_count(), mesh.material_count()) == (4, 2, 2)
    assert mesh.vertex(2).p.tolist() == [1, 1, 0] and mesh.material(1).diffuse_texture_name == "b.png"
    mesh.tri(0).mark = 7                               # accessors return the live object
    assert mesh.tri(0).mark == 7
    for call in (lambda: mesh.vertex(4), lambda: mesh.tri(-1), lambda: mesh.material(2)):
        with pytest.raises(MeshIndexError, match="expected an integer in"):
            call()


def test_copy_is_deep():
    mesh = two_triangles()
    other = EditTriMesh(mesh)
    other.vertex(0).p[0] = 9.0
    other.tri(0).v[0].index = 3
    assert mesh.vertex(0).p[0] == 0.0 and mesh.tri(0).v[0].index == 0
    assert EditTriMesh().assign(mesh).vertex_count() == 4 and mesh.copy().tri_count() == 2


def test_set_counts_grow_with_defaults_and_shrink():
    mesh = two_triangles()
    mesh.set_vertex_count(6)
    assert mesh.vertex_count() == 6 and mesh.vertex(5).p.tolist() == [0, 0, 0]
    mesh.set_tri_count(1)
    mesh.set_material_count(3)
    assert mesh.tri_count() == 1 and mesh.material(2).diffuse_texture_name == ""
    mesh.empty()
    assert (mesh.vertex_count(), mesh.tri_count(), mesh.material_count()) == (0, 0, 0)


def test_tri_helpers_degenerate_and_find_vertex():
    t = Tri([Vert(4), Vert(5), Vert(4)])
    assert t.is_degenerate() and t.find_vertex(5) == 1 and t.find_vertex(9) == -1
    t.set_defaults()
    assert [c.index for c in t.v] == [0, 0, 0]


def test_dup_vertex_and_marks():
    mesh = two_triangles()
    k = mesh.dup_vertex(2)
    assert k == 4 and mesh.vertex(4).p.tolist() == [1, 1, 0] and mesh.vertex(4) is not mesh.vertex(2)
    mesh.mark_all_vertices(3), mesh.mark_all_tris(4), mesh.mark_all_materials(5)
    assert {v.mark for v in mesh.v_list} == {3} and {t.mark for t in mesh.t_list} == {4}
    assert {m.mark for m in mesh.m_list} == {5}


def test_delete_vertex_renumbers_and_drops_its_triangles():
    mesh = two_triangles()
    mesh.delete_vertex(1)                              # only triangle 0 used it
    assert mesh.vertex_count() == 3 and mesh.tri_count() == 1
    assert [c.index for c in mesh.tri(0).v] == [0, 1, 2]  # 2 -> 1, 3 -> 2
    assert mesh.validity_check()


def test_delete_material_renumbers_and_unused_materials_go():
    mesh = two_triangles()
    mesh.add_material(Material("unused.png"))
    mesh.delete_unused_materials()
    assert mesh.material_count() == 2
    mesh.delete_material(0)
    assert [t.material for t in mesh.t_list] == [0, -1]
    assert mesh.material(0).diffuse_texture_name == "b.png"


def test_delete_tri_marked_and_degenerate():
    mesh = two_triangles()
    mesh.add_tri(Tri([Vert(1), Vert(1), Vert(2)]))
    mesh.delete_degenerate_tris()
    assert mesh.tri_count() == 2
    mesh.tri(1).mark = 9
    mesh.delete_marked_tris(9)
    assert mesh.tri_count() == 1
    mesh.delete_tri(0)
    assert mesh.tri_count() == 0


def test_detach_all_faces_gives_each_corner_its_own_vertex():
    mesh = two_triangles()
    mesh.add_vertex(Vertex(np.array([5.0, 5, 5])))     # unused: dropped
    mesh.detach_all_faces()
    assert mesh.vertex_count() == 6
    assert sorted(c.index for t in mesh.t_list for c in t.v) == list(range(6))
    assert mesh.vertex(3).p.tolist() == [0, 0, 0]


def test_transform_vertices_moves_points_and_normals():
    mesh = two_triangles()
    mesh.compute_vertex_normals()
    m = np.zeros((4, 3))
    m[:3] = np.diag([2.0, 1.0, 1.0])
    m[3] = [1, 2, 3]
    mesh.transform_vertices(m)
    assert mesh.vertex(2).p.tolist() == [3, 3, 3]
    np.testing.assert_allclose(np.linalg.norm(mesh.vertex(0).normal), 1.0)
    with pytest.raises(ValueError, match="4x3 or 4x4"):
        mesh.transform_vertices(np.eye(3))


def test_triangle_and_vertex_normals():
    mesh = two_triangles()                             # clockwise seen from -z: normals -z
    np.testing.assert_allclose(mesh.compute_one_tri_normal(0), [0, 0, -1])
    np.testing.assert_allclose(mesh.compute_one_tri_normal(mesh.tri(1)), [0, 0, -1])
    mesh.compute_vertex_normals()
    for v in mesh.v_list:
        np.testing.assert_allclose(v.normal, [0, 0, -1])


def test_optimize_vertex_order_by_first_use():
    mesh = two_triangles()
    mesh.add_vertex(Vertex(np.array([7.0, 7, 7])))
    mesh.tri(0).v[0].index, mesh.tri(0).v[2].index = 2, 0  # first use: 2, 1, 0, 3
    kept = mesh.copy()
    mesh.optimize_vertex_order(True)
    assert mesh.vertex_count() == 4 and [c.index for c in mesh.tri(0).v] == [0, 1, 2]
    assert mesh.vertex(0).p.tolist() == [1, 1, 0]
    kept.optimize_vertex_order(False)
    assert kept.vertex_count() == 5 and kept.vertex(4).p.tolist() == [7, 7, 7]


def test_sort_tris_by_material():
    mesh = two_triangles()
    mesh.sort_tris_by_material()
    assert [t.material for t in mesh.t_list] == [0, 1]


def test_weld_vertices_edge_angle_keeps_cube_corners_separate():
    edit = EditTriMesh.from_trimesh(box())
    opt = OptimizationParameters()                     # 80 degrees: cube faces are 90 apart
    sharp = edit.copy()
    sharp.weld_vertices(opt)
    assert sharp.vertex_count() == 24
    opt.set_edge_angle_tolerance_in_degrees(100.0)
    smooth = edit.copy()
    smooth.weld_vertices(opt)
    assert smooth.vertex_count() == 8 and is_closed(smooth.to_trimesh().indices)


def test_weld_vertices_merges_a_sphere_seam_and_ignores_uvs():
    edit = EditTriMesh.from_trimesh(uv_sphere(rings=6, segments=8))
    edit.weld_vertices(OptimizationParameters())
    assert edit.vertex_count() == 8 * 5 + 2 and is_closed(edit.to_trimesh().indices)


def test_copy_uvs_into_vertices_duplicates_shared_vertices_with_different_uvs():
    mesh = two_triangles()
    mesh.tri(1).v[1].u = 0.5                           # vertex 2 now has two different uvs
    mesh.copy_uvs_into_vertices()
    assert mesh.vertex_count() == 5
    assert mesh.tri(1).v[1].index == 4 and (mesh.vertex(4).u, mesh.vertex(4).v) == (0.5, 0.0)
    assert (mesh.vertex(0).u, mesh.vertex(0).v) == (0.0, 1.0)   # shared with equal uvs: not duplicated


def test_optimize_for_rendering_runs_everything_in_order():
    mesh = two_triangles()
    mesh.tri(1).v[1].u = 0.5
    mesh.add_vertex(Vertex(np.array([3.0, 3, 3])))
    mesh.add_tri(Tri([Vert(0), Vert(0), Vert(1)]))
    mesh.optimize_for_rendering()
    assert mesh.tri_count() == 2 and [t.material for t in mesh.t_list] == [0, 1]
    assert mesh.vertex_count() == 5 and mesh.validity_check()
    np.testing.assert_allclose([v.normal for v in mesh.v_list], np.tile([0, 0, -1], (5, 1)))


def test_validity_check_reports_bad_indices():
    mesh = two_triangles()
    mesh.tri(0).v[2].index = 10
    mesh.tri(1).material = 5
    errors = []
    assert not mesh.validity_check(errors)
    assert any("vertex index 10" in e for e in errors) and any("material 5" in e for e in errors)


def test_trimesh_round_trip():
    source = uv_sphere(rings=4, segments=6)
    back = EditTriMesh.from_trimesh(source).to_trimesh()
    np.testing.assert_array_equal(back.positions, source.positions)
    np.testing.assert_array_equal(back.indices, source.indices)
    np.testing.assert_array_equal(back.uvs, source.uvs)
