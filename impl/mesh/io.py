"""Reading and writing triangle meshes as OBJ and PLY (own readers: :mod:`impl.mesh.ply`,
:mod:`impl.mesh.obj`); pyvista's bundled example meshes through pyvista.

Positions and triangle index order are kept exactly as stored (a PLY double stays a double,
a PLY float is its float32 value, OBJ numbers are parsed as float64). Quads are split along
their shorter diagonal, larger polygons as fans. A broken file (truncated, a header whose counts
do not fit the file, out-of-range indices, NaN or inf values) raises :class:`MeshFileError`
(a ``ValueError``) before anything large is allocated; no input crashes the process.
A file written by a right-handed tool with counter-clockwise front faces already satisfies
this package's rule numerically (``cross(p1 - p0, p2 - p0)`` points outward); read in the
left-handed frame the model appears mirrored in z, which is harmless for tests and golden images.
Texture coordinates in OBJ/PLY have their origin bottom-left: v is flipped on read and
write (``v_top_left = 1 - v_file``, 15.6). pyvista is imported lazily.
"""

from pathlib import Path

import numpy as np

from ..atomic import write_bytes, write_text
from ..optional import require
from .mesh_files import MeshFileError
from .obj import read_obj
from .ply import read_ply
from .trimesh import TriMesh

__all__ = ["MeshFileError", "PYVISTA_EXAMPLES", "load_pyvista_example", "read_mesh", "write_mesh"]

#: pyvista's example meshes that ship inside the package (no download needed).
PYVISTA_EXAMPLES = ("airplane", "ant", "nut", "sphere", "globe")
READERS = {".ply": read_ply, ".obj": read_obj}


def _from_polydata(data, source):
    pyvista = require("pyvista", "loading pyvista's example meshes")

    if not isinstance(data, pyvista.PolyData):
        data = data.extract_surface()
    if data.n_cells == 0:
        raise ValueError(f"{source}: expected a surface with triangles or polygons, got no cells")
    if not data.is_all_triangles:
        data = data.triangulate()
    faces = data.faces.reshape(-1, 4)
    positions = np.asarray(data.points, dtype=np.float64)
    normals = data.point_data.get("Normals")
    if normals is not None:
        normals = np.asarray(normals, dtype=np.float64)
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    uvs = data.active_texture_coordinates
    if uvs is not None:
        uvs = np.asarray(uvs, dtype=np.float64).copy()
        uvs[:, 1] = 1.0 - uvs[:, 1]
    return TriMesh(positions, faces[:, 1:], normals, uvs)


def read_mesh(path, *, max_vertices: int | None = None, max_faces: int | None = None) -> TriMesh:
    """Read an OBJ or PLY triangle mesh; polygons are triangulated. ``max_vertices`` /
    ``max_faces`` reject larger files before they are read. Raises :class:`MeshFileError`
    (also for a missing file or another suffix)."""
    path = Path(path)
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        raise MeshFileError(path, "expected a file ending in .obj or .ply",
                            "Convert the mesh to PLY or OBJ (e.g. with meshio or Blender).")
    try:
        if not path.is_file():
            raise MeshFileError(path, "no such mesh file (not found)", "Check the path.")
        return reader(path, max_vertices, max_faces)
    except OSError as err:
        raise MeshFileError(path, f"cannot be read ({err.strerror or err})",
                            "Check the file and its permissions.") from None


def write_mesh(path, mesh: TriMesh) -> None:
    """Write OBJ or PLY (by suffix), with normals and uvs where the format carries them."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".obj", ".ply"):
        raise ValueError(f"write_mesh: expected a path ending in .obj or .ply, got {str(path)!r}")
    (_write_ply if suffix == ".ply" else _write_obj)(path, mesh)


def _write_ply(path, mesh):
    """Binary little-endian PLY with double properties (VTK's writer mangles normals)."""
    names = ["x", "y", "z"]
    columns = [mesh.positions]
    if mesh.normals is not None:
        names += ["nx", "ny", "nz"]
        columns.append(mesh.normals)
    if mesh.uvs is not None:
        names += ["u", "v"]
        columns.append(np.stack([mesh.uvs[:, 0], 1.0 - mesh.uvs[:, 1]], 1))
    vertices = np.ascontiguousarray(np.hstack(columns), dtype="<f8")
    faces = np.zeros(mesh.triangle_count, dtype=[("n", "u1"), ("i", "<i4", (3,))])
    faces["n"], faces["i"] = 3, mesh.indices
    header = ["ply", "format binary_little_endian 1.0", f"element vertex {mesh.vertex_count}"]
    header += [f"property double {name}" for name in names]
    header += [f"element face {mesh.triangle_count}", "property list uchar int vertex_indices", "end_header"]
    write_bytes(path, ("\n".join(header) + "\n").encode("ascii") + vertices.tobytes() + faces.tobytes())


def _write_obj(path, mesh):
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in mesh.positions]
    if mesh.uvs is not None:
        lines += [f"vt {u:.17g} {1.0 - v:.17g}" for u, v in mesh.uvs]
    if mesh.normals is not None:
        lines += [f"vn {x:.17g} {y:.17g} {z:.17g}" for x, y, z in mesh.normals]
    tag = "{0}/{0}/{0}" if mesh.uvs is not None and mesh.normals is not None else (
        "{0}/{0}" if mesh.uvs is not None else ("{0}//{0}" if mesh.normals is not None else "{0}"))
    lines += ["f " + " ".join(tag.format(i + 1) for i in tri) for tri in mesh.indices]
    write_text(path, "\n".join(lines) + "\n")


def load_pyvista_example(name) -> TriMesh:
    """One of pyvista's bundled example meshes (``PYVISTA_EXAMPLES``), offline."""
    if name not in PYVISTA_EXAMPLES:
        raise ValueError(f"load_pyvista_example: expected one of {PYVISTA_EXAMPLES}, got {name!r}")
    require("pyvista", "loading pyvista's example meshes")
    from pyvista import examples

    return _from_polydata(getattr(examples, f"load_{name}")(), f"pyvista example {name!r}")
