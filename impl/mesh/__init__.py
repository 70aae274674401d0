"""Chapter 14: triangle meshes (indexed meshes, half-edge adjacency, strips and fans, vertex
cache, normals, uv projections, topology checks, welding and detaching, edge collapse, decimation and
progressive meshes, EditTriMesh, generators, OBJ/PLY I/O).

Winding: triangles are clockwise seen from outside in the left-handed frame, i.e.
``cross(p1 - p0, p2 - p0)`` points outward. UV origin top-left (15.6).
"""

from impl._lazy import lazy_exports

# Submodules are imported on first use of one of their names (impl._lazy).
__getattr__, __dir__ = lazy_exports(__name__, {
    '.collapse': ('collapse_edge', 'collapse_sequence', 'decimate', 'vertex_split'),
    '.edit_tri_mesh': ('EditTriMesh', 'Material', 'OptimizationParameters', 'Tri', 'Vert', 'Vertex'),
    '.half_edge': ('HalfEdgeMesh',),
    '.generators': ('GENERATORS', 'box', 'cone', 'cylinder', 'icosphere', 'plane', 'quad', 'teapot', 'torus',
        'uv_sphere'),
    '.io': ('load_pyvista_example', 'read_mesh', 'write_mesh'),
    '.normals': ('face_normals', 'vertex_normals'),
    '.progressive': ('ProgressiveMesh',),
    '.strips': ('fan_to_triangles', 'join_strips', 'strip_to_triangles', 'triangles_to_fan',
        'triangles_to_strip', 'triangles_to_strips'),
    '.topology': ('check_topology', 'euler_characteristic', 'is_closed', 'is_consistently_wound'),
    '.trimesh': ('TriMesh',),
    '.uv_projection': ('UV_PROJECTIONS', 'project_uvs'),
    '.vertex_cache': ('optimize_triangle_order', 'simulate_fifo_cache'),
    '.weld': ('detach',),  # weld() itself: ``from impl.mesh.weld import weld`` (the module keeps its name)
})

__all__ = [
    "GENERATORS", "UV_PROJECTIONS", "EditTriMesh", "HalfEdgeMesh", "Material", "OptimizationParameters", "ProgressiveMesh", "Tri",
    "TriMesh", "Vert", "Vertex", "box", "check_topology", "collapse_edge", "collapse_sequence", "cone", "cylinder", "decimate", "detach", "euler_characteristic",
    "face_normals", "fan_to_triangles", "icosphere", "is_closed", "is_consistently_wound", "join_strips",
    "load_pyvista_example", "optimize_triangle_order", "plane", "project_uvs", "quad", "read_mesh", "simulate_fifo_cache",
    "strip_to_triangles", "teapot", "torus", "triangles_to_fan", "triangles_to_strip", "triangles_to_strips",
    "uv_sphere", "vertex_normals", "vertex_split", "write_mesh",
]
