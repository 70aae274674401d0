"""What every mesh-file reader shares (14.1: an indexed triangle mesh read from a file):
the error type, the checks of what a file declares and holds, and polygon triangulation.

A reader never trusts a count from a header: :func:`check_declared` compares it with the
bytes that follow and with the caller's limit *before* anything is allocated, and
:func:`assemble` rejects non-finite values and out-of-range indices, so a broken file ends in
one :class:`MeshFileError` (a ``ValueError``) naming the file, the problem and the fix.
"""
from __future__ import annotations

import numpy as np

from .trimesh import TriMesh


class MeshFileError(ValueError):
    """A mesh file that cannot be read: ``str(err)`` = ``<file>: <problem>. <fix>``; the parts
    are kept as ``file``, ``problem`` and ``fix``. Past a caller's limit, ``limit`` names it
    ("vertices" or "faces") and ``asked`` is the count the file declares (or has read so far)."""

    def __init__(self, file, problem: str, fix: str, *, limit: str | None = None, asked: int = 0):
        self.file, self.problem, self.fix, self.limit, self.asked = str(file), problem, fix, limit, asked
        super().__init__(f"{file}: {problem}. {fix}")


def check_declared(file, what: str, count: int, limit: int | None, *, needs: int, available: int) -> None:
    """A header's ``count`` of ``what`` must fit the ``available`` bytes (``needs`` = the least
    bytes those elements take) and the caller's ``limit``; raises :class:`MeshFileError`."""
    if count < 0:
        raise MeshFileError(file, f"the header declares {count} {what}", "Write a count >= 0.")
    if limit is not None and count > limit:
        raise MeshFileError(file, f"the header declares {count} {what}, more than the limit of {limit}",
                            "Decimate the mesh or raise the limit.", limit=what, asked=count)
    if needs > available:
        raise MeshFileError(file, f"the header declares {count} {what}, which (with the elements before "
                            f"them) take at least {needs} bytes, "
                            f"but only {available} bytes follow the header (truncated file or wrong count)",
                            "Re-export the mesh; the file is cut short or its header is wrong.")


def triangulate(file, counts: np.ndarray, flat: np.ndarray) -> np.ndarray:
    """Polygons (``counts[k]`` corners each, corners concatenated in ``flat``) -> (F, 3) triangles
    in polygon order. Quads are split along the diagonal 0-2 when it is shorter, else along
    1-3 (``positions`` are needed for that: see :func:`split_quads`); larger polygons as a fan
    from their first corner, keeping the winding."""
    counts = np.asarray(counts, np.int64)
    if len(counts) and counts.min() < 3:
        k = int(np.argmax(counts < 3))
        raise MeshFileError(file, f"face {k} has {counts[k]} corners; a face needs at least 3",
                            "Remove points and lines from the mesh, or re-export it as triangles.")
    if len(counts) and counts.min() == counts.max():             # the usual case: one polygon size
        corners = flat.reshape(len(counts), int(counts[0]))
        return _fan(corners)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    out_starts = np.concatenate([[0], np.cumsum(counts - 2)[:-1]])
    out = np.empty((int((counts - 2).sum()), 3), np.int64)
    for size in np.unique(counts):
        pick = np.flatnonzero(counts == size)
        corners = flat[starts[pick, None] + np.arange(size)]
        tris = _fan(corners).reshape(len(pick), size - 2, 3)
        out[(out_starts[pick, None] + np.arange(size - 2)).ravel()] = tris.reshape(-1, 3)
    return out


def _fan(corners: np.ndarray) -> np.ndarray:
    """(P, k) polygon corners -> (P * (k-2), 3) fan triangles (0, j, j+1); quads are marked for
    :func:`split_quads` by keeping them as fans here."""
    k = corners.shape[1]
    j = np.arange(1, k - 1)
    tris = np.stack([np.broadcast_to(corners[:, :1], (len(corners), k - 2)), corners[:, j], corners[:, j + 1]], -1)
    return tris.reshape(-1, 3)


def split_quads(counts: np.ndarray, triangles: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Re-split each quad's two fan triangles (0,1,2),(0,2,3) into (0,1,3),(1,2,3) unless the
    diagonal 0-2 is strictly shorter (the shorter diagonal gives better-shaped triangles;
    on a tie, 1-3, as VTK's triangle filter does for rectangles)."""
    counts = np.asarray(counts, np.int64)
    first = np.concatenate([[0], np.cumsum(counts - 2)[:-1]])[counts == 4]
    if not len(first):
        return triangles
    a, b, c = triangles[first].T
    d = triangles[first + 1, 2]
    d02 = np.sum((positions[a] - positions[c]) ** 2, axis=1)
    d13 = np.sum((positions[b] - positions[d]) ** 2, axis=1)
    flip = ~(d02 < d13)
    out = triangles.copy()
    out[first[flip]] = np.stack([a, b, d], 1)[flip]
    out[first[flip] + 1] = np.stack([b, c, d], 1)[flip]
    return out


def assemble(file, positions, counts, flat, normals=None, uvs=None) -> TriMesh:
    """Check the values and indices a reader found and build the TriMesh: positions, normals
    and uvs finite (normals normalised, zero ones kept), every index in [0, V), polygons
    triangulated; uvs flipped to the top-left origin (``v = 1 - v_file``, 15.6)."""
    positions = np.asarray(positions, np.float64)
    for name, values in (("vertex position", positions), ("vertex normal", normals),
                         ("texture coordinate", uvs)):
        if values is not None and not np.all(np.isfinite(values)):
            row = int(np.argmax(~np.all(np.isfinite(values), axis=1)))
            raise MeshFileError(file, f"{name} {row} is not finite ({np.asarray(values)[row].tolist()})",
                                "Every value must be a finite number; fix or remove that vertex.")
    flat = np.asarray(flat)
    if flat.size:
        if not np.issubdtype(flat.dtype, np.integer) and not np.all(np.mod(flat, 1) == 0):
            raise MeshFileError(file, "a face index is not a whole number", "Write vertex indices as integers.")
        lo, hi = flat.min(), flat.max()
        if lo < 0 or hi >= len(positions):
            bad = lo if lo < 0 else hi
            raise MeshFileError(file, f"a face refers to vertex {int(bad)}, but the file has {len(positions)} "
                                f"vertices (valid: 0..{len(positions) - 1})",
                                "Fix the face's vertex indices or re-export the mesh.")
    flat = flat.astype(np.int64)
    if len(counts) == 0:
        raise MeshFileError(file, "the file has no faces", "Export the surface with its faces (triangles).")
    triangles = split_quads(counts, triangulate(file, counts, flat), positions)
    if normals is not None:
        normals = np.asarray(normals, np.float64)
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    if uvs is not None:
        uvs = np.array(uvs, np.float64)
        uvs[:, 1] = 1.0 - uvs[:, 1]
    return TriMesh(positions, triangles, normals, uvs)
