"""Chapter 14: triangle meshes (indexed meshes, half-edge adjacency, strips and fans, vertex
cache, normals, uv projections, topology checks, welding and detaching, edge collapse, decimation and
progressive meshes, EditTriMesh, generators, OBJ/PLY I/O).

Winding: triangles are clockwise seen from outside in the left-handed frame, i.e.
``cross(p1 - p0, p2 - p0)`` points outward. UV origin top-left (15.6).
"""

from .collapse import collapse_edge, collapse_sequence, decimate, vertex_split
from .edit_tri_mesh import EditTriMesh, Material, OptimizationParameters, Tri, Vert, Vertex
from .half_edge import HalfEdgeMesh
from .generators import GENERATORS, box, cone, cylinder, icosphere, plane, quad, teapot, torus, uv_sphere
from .io import load_pyvista_example, read_mesh, write_mesh
from .normals import face_normals, vertex_normals
from .progressive import ProgressiveMesh
from .strips import fan_to_triangles, join_strips, strip_to_triangles, triangles_to_fan, triangles_to_strip, \
    triangles_to_strips
from .topology import check_topology, euler_characteristic, is_closed, is_consistently_wound
from .trimesh import TriMesh
from .uv_projection import UV_PROJECTIONS, project_uvs
from .vertex_cache import optimize_triangle_order, simulate_fifo_cache
from .weld import detach  # weld() itself: ``from impl.mesh.weld import weld`` (the module keeps its name)

__all__ = [
    "GENERATORS", "UV_PROJECTIONS", "EditTriMesh", "HalfEdgeMesh", "Material", "OptimizationParameters", "ProgressiveMesh", "Tri",
    "TriMesh", "Vert", "Vertex", "box", "check_topology", "collapse_edge", "collapse_sequence", "cone", "cylinder", "decimate", "detach", "euler_characteristic",
    "face_normals", "fan_to_triangles", "icosphere", "is_closed", "is_consistently_wound", "join_strips",
    "load_pyvista_example", "optimize_triangle_order", "plane", "project_uvs", "quad", "read_mesh", "simulate_fifo_cache",
    "strip_to_triangles", "teapot", "torus", "triangles_to_fan", "triangles_to_strip", "triangles_to_strips",
    "uv_sphere", "vertex_normals", "vertex_split", "write_mesh",
]
