"""Wavefront OBJ reading: ``v x y z``, ``vt u v``, ``vn x y z`` and ``f`` lines with corners
``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` (1-based; negative = relative to the end so far).
Other statements (``o``, ``g``, ``s``, ``usemtl``, ``mtllib``, ``l``, ``p``) are ignored.

Positions are parsed as float64 (exactly as written). Where every corner of a vertex uses the
same texture coordinate and normal, vertex k is the file's k-th ``v``; otherwise each distinct
(v, vt, vn) corner becomes its own vertex, in order of first use.
"""
from __future__ import annotations

from array import array
from pathlib import Path

import numpy as np

from .mesh_files import MeshFileError, assemble
from .trimesh import TriMesh


def read_obj(path: Path, max_vertices: int | None = None, max_faces: int | None = None) -> TriMesh:
    """Read the OBJ file at ``path``; raises :class:`MeshFileError` for anything malformed."""
    data = {b"v": array("d"), b"vt": array("d"), b"vn": array("d")}
    width = {b"v": 3, b"vt": 2, b"vn": 3}
    counts, corners = array("q"), array("q")          # corners: (v, vt, vn) triples, -1 = absent
    with open(path, "rb") as file:
        for number, line in enumerate(file, start=1):
            words = line.split()
            if not words or words[0].startswith(b"#"):
                continue
            key = words[0]
            try:
                if key in data:
                    values = [float(w) for w in words[1:1 + width[key]]]
                    if len(values) < width[key] - (1 if key == b"vt" else 0):
                        raise ValueError(f"expected {width[key]} numbers")
                    data[key].extend(values + [0.0] * (width[key] - len(values)))
                    if key == b"v" and max_vertices is not None and len(data[key]) > 3 * max_vertices:
                        raise MeshFileError(path, f"the file has more than {max_vertices} vertices (the limit)",
                                            "Decimate the mesh or raise the limit.", limit="vertices",
                                            asked=len(data[key]) // 3)
                elif key == b"f":
                    if len(words) < 4:
                        raise ValueError("a face needs at least 3 corners")
                    for word in words[1:]:
                        corners.extend(_corner(word, len(data[b"v"]) // 3, len(data[b"vt"]) // 2,
                                               len(data[b"vn"]) // 3))
                    counts.append(len(words) - 1)
                    if max_faces is not None and len(counts) > max_faces:
                        raise MeshFileError(path, f"the file has more than {max_faces} faces (the limit)",
                                            "Decimate the mesh or raise the limit.", limit="faces",
                                            asked=len(counts))
            except (ValueError, OverflowError) as err:
                if isinstance(err, MeshFileError):
                    raise
                text = line.decode("utf-8", "replace").strip()[:60]
                raise MeshFileError(path, f"line {number} ({text!r}): {err}",
                                    "Fix that line or re-export the mesh.") from None
    positions = np.frombuffer(data[b"v"], np.float64).reshape(-1, 3)
    uv_table = np.frombuffer(data[b"vt"], np.float64).reshape(-1, 2)
    normal_table = np.frombuffer(data[b"vn"], np.float64).reshape(-1, 3)
    corners = np.frombuffer(corners, np.int64).reshape(-1, 3)
    counts = np.frombuffer(counts, np.int64)
    _check_ranges(path, corners, (len(positions), len(uv_table), len(normal_table)))
    for k, name in ((1, "texture coordinate (vt)"), (2, "normal (vn)")):
        given = corners[:, k] >= 0
        if given.any() and not given.all():
            raise MeshFileError(path, f"some face corners name a {name} and others do not",
                                f"Give every corner a {name.split()[-1][1:-1]} index or none.")
    flat, rows = _vertices(corners)
    has_uv, has_normal = (bool(len(corners)) and corners[0, k] >= 0 for k in (1, 2))
    if rows is not None:                                  # split: one vertex per distinct corner
        positions = positions[corners[rows, 0]]
        uvs = uv_table[corners[rows, 1]] if has_uv else None
        normals = normal_table[corners[rows, 2]] if has_normal else None
    else:
        uvs = _per_vertex(uv_table, corners, 1, len(positions)) if has_uv else None
        normals = _per_vertex(normal_table, corners, 2, len(positions)) if has_normal else None
    return assemble(path, positions, counts, flat, normals, uvs)


def _corner(word: bytes, nv: int, nvt: int, nvn: int) -> tuple[int, int, int]:
    """One face corner ``v[/vt[/vn]]`` -> 0-based (v, vt, vn), -1 where absent."""
    parts = word.split(b"/")
    if len(parts) > 3 or not parts[0]:
        raise ValueError(f"bad face corner {word.decode('utf-8', 'replace')!r}")
    out = []
    for k, (part, n) in enumerate(zip(parts + [b""] * (3 - len(parts)), (nv, nvt, nvn))):
        if not part:
            out.append(-1)
            continue
        i = int(part)
        if i == 0:
            raise ValueError("OBJ indices start at 1 (0 is not an index)")
        out.append(i - 1 if i > 0 else n + i)
        if out[-1] < 0:
            raise ValueError(f"the relative index {i} points before the first {('v', 'vt', 'vn')[k]}")
    return tuple(out)


def _check_ranges(path, corners: np.ndarray, sizes) -> None:
    for k, (name, size) in enumerate(zip(("vertex (v)", "texture coordinate (vt)", "normal (vn)"), sizes)):
        used = corners[:, k][corners[:, k] >= 0]
        if used.size and used.max() >= size:
            raise MeshFileError(path, f"a face refers to {name} {int(used.max()) + 1}, but the file has "
                                f"{size}", "Fix the face's indices or re-export the mesh.")


def _vertices(corners: np.ndarray):
    """-> (face corner vertex indices, None) when each v has one (vt, vn) pair; otherwise
    (indices into the distinct corners, the first corner row of each distinct corner)."""
    if not len(corners):
        return np.zeros(0, np.int64), None
    v = corners[:, 0]
    first = np.full(v.max() + 1, -1, np.int64)
    first[v[::-1]] = np.arange(len(v))[::-1]            # first corner of each used vertex
    if np.all(corners[first[v], 1:] == corners[:, 1:]):
        return v, None
    _, start, inverse = np.unique(corners, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(start, kind="stable")             # distinct corners in order of first use
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[inverse.ravel()], start[order]


def _per_vertex(table: np.ndarray, corners: np.ndarray, k: int, count: int) -> np.ndarray:
    """The table row each vertex's corners use (unused vertices: zeros)."""
    out = np.zeros((count, table.shape[1]))
    out[corners[:, 0]] = table[corners[:, k]]
    return out
