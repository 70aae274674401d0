"""Chapter 14: triangle meshes (indexed meshes, strips and fans, normals, topology,
welding and detaching, edge collapse and decimation, EditTriMesh, generators, I/O).

Winding: triangles are clockwise seen from outside in the left-handed frame, i.e.
``cross(p1 - p0, p2 - p0)`` points outward. UV origin top-left.
"""

from .generators import GENERATORS, box, cone, cylinder, icosphere, plane, quad, teapot, torus, uv_sphere
from .normals import face_normals, vertex_normals
from .trimesh import TriMesh
from .weld import detach, weld

__all__ = ["GENERATORS", "TriMesh", "box", "cone", "cylinder", "detach", "face_normals", "icosphere",
           "plane", "quad", "teapot", "torus", "uv_sphere", "vertex_normals", "weld"]
