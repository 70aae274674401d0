"""Welding vertices (14.4.2) and detaching faces (14.4.3).

The weld follows the book's rules: isolated vertices are removed first so they cannot
capture used ones (fig. 14.10); positions are never averaged (fig. 14.12) and each vertex
is compared with the *original* position of earlier representatives only, so a chain
A-B-C with |AB|, |BC| <= tol < |AC| welds B to A and leaves C on its own; triangles made
degenerate by the weld are deleted (fig. 14.11). Vertices are visited in index order and
join the lowest-index representative within the tolerance (a spatial hash keeps the
neighbour search expected linear, as the book's class promises; building the hash sorts the
cell keys, n log n: tests/benchmarks/bench_mesh.py measures the time per corner by size).
"""

import math

import numba
import numpy as np

from .topology import repeats_a_vertex
from .trimesh import TriMesh


def _cell_neighbours(positions, cell_size):
    """Vertex -> cell id, CSR of cell members (ascending vertex index), 27-neighbour table."""
    lo = positions.min(axis=0)
    coords = np.floor((positions - lo) / cell_size).astype(np.int64) + 1
    dims = coords.max(axis=0) + 2
    keys = (coords[:, 0] * dims[1] + coords[:, 1]) * dims[2] + coords[:, 2]
    cell_keys, cell_of = np.unique(keys, return_inverse=True)
    order = np.argsort(cell_of, kind="stable")
    starts = np.searchsorted(cell_of[order], np.arange(len(cell_keys) + 1))
    offsets = np.array([(dx * dims[1] + dy) * dims[2] + dz
                        for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)])
    wanted = cell_keys[:, None] + offsets[None, :]
    slot = np.clip(np.searchsorted(cell_keys, wanted), 0, len(cell_keys) - 1)
    neighbours = np.where(cell_keys[slot] == wanted, slot, -1)
    return cell_of.ravel(), order, starts, neighbours


@numba.njit(cache=True, no_cfunc_wrapper=True)
def _representatives(positions, extra, extra_tol, normals, min_cos, cell_of, order, starts,
                     neighbours, tol2, rep):
    """``rep`` (V,) int64, given as 0, 1, ..., V - 1 (from numpy: a compiled np.arange would cost
    a compile of its own), gets each vertex's representative."""
    for i in range(positions.shape[0]):
        best = i
        for k in range(neighbours.shape[1]):
            cell = neighbours[cell_of[i], k]
            if cell < 0:
                continue
            for m in range(starts[cell], starts[cell + 1]):
                j = order[m]
                if j >= best:
                    break
                if rep[j] != j:
                    continue
                d2 = 0.0
                for c in range(3):
                    d = positions[i, c] - positions[j, c]
                    d2 += d * d
                if d2 > tol2:
                    continue
                ok = True
                for c in range(extra.shape[1]):
                    if abs(extra[i, c] - extra[j, c]) > extra_tol:
                        ok = False
                if ok and normals.shape[1] == 3:
                    dot = 0.0
                    for c in range(3):
                        dot += normals[i, c] * normals[j, c]
                    ok = dot >= min_cos
                if ok:
                    best = j
                    break
        rep[i] = best
    return rep


def weld_map(positions, tolerance, *, uvs=None, normals=None, min_normal_cos=None):
    """Representative ``(V,)`` of every vertex: the lowest earlier representative within
    ``tolerance`` (and with uvs within ``tolerance`` / normals with cosine >= ``min_normal_cos``
    when given), else itself."""
    positions = np.ascontiguousarray(positions, dtype=np.float64)
    if not np.isfinite(tolerance) or tolerance < 0:
        raise ValueError(f"tolerance: expected a finite number >= 0, got {tolerance!r}")
    if len(positions) == 0:
        return np.zeros(0, dtype=np.int64)
    if not np.all(np.isfinite(positions)):
        raise ValueError("weld: expected finite vertex positions, got NaN or infinity; "
                         "remove or repair those vertices first")
    extent = float(np.ptp(positions, axis=0).max())
    cell_size = max(tolerance, extent * 1e-6, 1e-300)
    cell_of, order, starts, neighbours = _cell_neighbours(positions, cell_size)
    extra = np.zeros((len(positions), 0)) if uvs is None else np.ascontiguousarray(uvs, dtype=np.float64)
    use_normals = normals is not None and min_normal_cos is not None
    normal_array = (np.ascontiguousarray(normals, dtype=np.float64) if use_normals
                    else np.zeros((len(positions), 0)))
    rep = np.arange(len(positions), dtype=np.int64)
    _representatives(positions, extra, float(tolerance), normal_array,
                     float(min_normal_cos) if use_normals else -2.0,
                     cell_of, order, starts, neighbours,
                     math.inf if tolerance > 1e150 else float(tolerance) ** 2, rep)
    return rep


def delete_degenerate_triangles(mesh: TriMesh) -> TriMesh:
    """Drop triangles that use a vertex more than once (14.3, fig. 14.11)."""
    return TriMesh(mesh.positions, mesh.indices[~repeats_a_vertex(mesh.indices)], mesh.normals, mesh.uvs)


def weld(mesh: TriMesh, tolerance: float, *, match_uvs=False, min_normal_cos=None) -> TriMesh:
    """Weld vertices closer than ``tolerance`` (14.4.2); see the module docstring.

    UVs are ignored unless ``match_uvs`` (as EditTriMesh, 14.4.2); ``min_normal_cos`` keeps
    vertices with normals further apart than that angle separate (sharp edges).
    """
    mesh = mesh.remove_unused_vertices()
    if match_uvs and mesh.uvs is None:
        raise ValueError("weld(match_uvs=True): the mesh has no uvs; pass match_uvs=False")
    if min_normal_cos is not None and mesh.normals is None:
        raise ValueError("weld(min_normal_cos=...): the mesh has no normals; compute them first")
    rep = weld_map(mesh.positions, tolerance, uvs=mesh.uvs if match_uvs else None,
                   normals=mesh.normals, min_normal_cos=min_normal_cos)
    welded = TriMesh(mesh.positions, rep[mesh.indices], mesh.normals, mesh.uvs)
    return delete_degenerate_triangles(welded).remove_unused_vertices()


def detach(mesh: TriMesh) -> TriMesh:
    """detachAllFaces (14.4.3): every triangle gets its own three vertices (unused ones go)."""
    corners = mesh.indices.ravel()
    return TriMesh(
        mesh.positions[corners],
        np.arange(len(corners), dtype=np.int32).reshape(-1, 3),
        None if mesh.normals is None else mesh.normals[corners],
        None if mesh.uvs is None else mesh.uvs[corners],
    )
