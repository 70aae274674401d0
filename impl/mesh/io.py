"""Reading meshes (OBJ, PLY, and what else VTK reads) through pyvista; writing OBJ and PLY.

Positions and triangle index order are kept exactly as stored. A file written by a
right-handed tool with counter-clockwise front faces already satisfies this package's rule
numerically (``cross(p1 - p0, p2 - p0)`` points outward); read in the left-handed frame
the model appears mirrored in z, which is harmless for tests and golden images.
Texture coordinates in OBJ/PLY have their origin bottom-left: v is flipped on read and
write (``v_top_left = 1 - v_file``, 15.6). pyvista is imported lazily.
"""

from pathlib import Path

import numpy as np

from ..optional import require
from .trimesh import TriMesh

#: pyvista's example meshes that ship inside the package (no download needed).
PYVISTA_EXAMPLES = ("airplane", "ant", "nut", "sphere", "globe")


def _from_polydata(data, source):
    pyvista = require("pyvista", "reading and writing mesh files")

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


def read_mesh(path) -> TriMesh:
    """Read a triangle mesh (OBJ, PLY, STL, VTK...); polygons are triangulated (fan)."""
    pyvista = require("pyvista", "reading and writing mesh files")

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"read_mesh: expected an existing mesh file, got {str(path)!r} (not found)")
    try:
        data = pyvista.read(str(path))
    except Exception as error:  # VTK reports unsupported or broken files in many ways
        raise ValueError(f"read_mesh: could not read {str(path)!r} as a mesh ({error}); "
                         "expected an OBJ or PLY file") from error
    return _from_polydata(data, str(path))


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
    with open(path, "wb") as file:
        file.write(("\n".join(header) + "\n").encode("ascii"))
        file.write(vertices.tobytes())
        file.write(faces.tobytes())


def _write_obj(path, mesh):
    lines = [f"v {x:.17g} {y:.17g} {z:.17g}" for x, y, z in mesh.positions]
    if mesh.uvs is not None:
        lines += [f"vt {u:.17g} {1.0 - v:.17g}" for u, v in mesh.uvs]
    if mesh.normals is not None:
        lines += [f"vn {x:.17g} {y:.17g} {z:.17g}" for x, y, z in mesh.normals]
    tag = "{0}/{0}/{0}" if mesh.uvs is not None and mesh.normals is not None else (
        "{0}/{0}" if mesh.uvs is not None else ("{0}//{0}" if mesh.normals is not None else "{0}"))
    lines += ["f " + " ".join(tag.format(i + 1) for i in tri) for tri in mesh.indices]
    path.write_text("\n".join(lines) + "\n")


def load_pyvista_example(name) -> TriMesh:
    """One of pyvista's bundled example meshes (``PYVISTA_EXAMPLES``), offline."""
    if name not in PYVISTA_EXAMPLES:
        raise ValueError(f"load_pyvista_example: expected one of {PYVISTA_EXAMPLES}, got {name!r}")
    require("pyvista", "loading pyvista's example meshes")
    from pyvista import examples

    return _from_polydata(getattr(examples, f"load_{name}")(), f"pyvista example {name!r}")
