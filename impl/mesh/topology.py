"""Topology and consistency checks of 14.3 (Euler's formula, closed meshes, anomalies).

An edge is an unordered vertex pair; a *directed* edge (a, b) is how a triangle lists it.
In a closed, consistently wound mesh every edge is used by exactly two triangles, once in
each direction.
"""

from dataclasses import dataclass, field

import numpy as np

from .normals import face_cross


def repeats_a_vertex(indices):
    """Mask ``(F,)`` of the triangles that list a vertex more than once (degenerate, 14.3)."""
    i = np.asarray(indices).reshape(-1, 3)
    return (i[:, 0] == i[:, 1]) | (i[:, 1] == i[:, 2]) | (i[:, 0] == i[:, 2])


def directed_edges(indices):
    """(3F, 2) directed edges (v0,v1), (v1,v2), (v2,v0) of every triangle, triangle-major."""
    i = np.asarray(indices).reshape(-1, 3)
    return np.stack([i, np.roll(i, -1, axis=1)], axis=-1).reshape(-1, 2)


def edges(indices):
    """Unique undirected edges (E, 2) (sorted pairs) and how many triangles use each (E,)."""
    d = np.sort(directed_edges(indices), axis=1)
    unique, counts = np.unique(d, axis=0, return_counts=True)
    return unique.reshape(-1, 2), counts


def boundary_edges(indices):
    """Open edges: used by exactly one triangle (14.3)."""
    unique, counts = edges(indices)
    return unique[counts == 1]


def non_manifold_edges(indices):
    """Edges shared by more than two triangles (14.3)."""
    unique, counts = edges(indices)
    return unique[counts > 2]


def inconsistent_edges(indices):
    """Edges two triangles list in the same direction (their windings disagree)."""
    d = directed_edges(indices)
    unique, counts = np.unique(d, axis=0, return_counts=True)
    return unique.reshape(-1, 2)[counts > 1]


def is_consistently_wound(indices) -> bool:
    return len(inconsistent_edges(indices)) == 0


def is_closed(indices) -> bool:
    """Closed ("manifold" in the book): every edge used by exactly two triangles."""
    _, counts = edges(indices)
    return counts.size > 0 and bool(np.all(counts == 2))


def euler_characteristic(indices, vertex_count=None) -> int:
    """v - e + f (14.3); v counts used vertices unless ``vertex_count`` is given."""
    i = np.asarray(indices).reshape(-1, 3)
    v = len(np.unique(i)) if vertex_count is None else vertex_count
    return int(v - len(edges(i)[0]) + len(i))


def signed_volume(positions, indices) -> float:
    """Volume enclosed by a closed mesh; positive when the triangles face outward."""
    p = np.asarray(positions, dtype=np.float64)[np.asarray(indices)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


@dataclass
class TopologyReport:
    """Every anomaly of 14.3 found in a mesh (arrays of vertex / triangle / edge indices)."""

    isolated_vertices: np.ndarray
    duplicate_vertices: np.ndarray       # (k, 2) pairs (first, later) with equal positions
    degenerate_triangles: np.ndarray     # a vertex used twice, or zero area
    open_edges: np.ndarray
    non_manifold_edges: np.ndarray
    inconsistent_edges: np.ndarray
    duplicate_faces: np.ndarray          # later triangles using the same vertex set as an earlier one
    euler_characteristic: int = 0
    problems: list = field(default_factory=list)

    @property
    def is_clean(self) -> bool:
        return not self.problems


def check_topology(positions, indices, area_tolerance=0.0) -> TopologyReport:
    """Detect isolated and duplicate vertices, degenerate triangles, open and >2-triangle
    edges, inconsistent winding and duplicate faces (14.3)."""
    positions = np.asarray(positions, dtype=np.float64)
    i = np.asarray(indices).reshape(-1, 3)
    used = np.zeros(len(positions), dtype=bool)
    used[i.ravel()] = True
    isolated = np.flatnonzero(~used)
    _, first, inverse = np.unique(positions, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    later = np.flatnonzero(first[inverse] != np.arange(len(positions)))
    duplicates = np.stack([first[inverse[later]], later], 1) if len(later) else np.zeros((0, 2), int)
    area2 = np.linalg.norm(face_cross(positions, i), axis=1)
    degenerate = np.flatnonzero(repeats_a_vertex(i) | (area2 <= 2 * area_tolerance))
    _, face_first, face_inverse = np.unique(np.sort(i, axis=1), axis=0, return_index=True, return_inverse=True)
    duplicate_faces = np.flatnonzero(face_first[face_inverse.ravel()] != np.arange(len(i)))
    report = TopologyReport(isolated, duplicates, degenerate, boundary_edges(i), non_manifold_edges(i),
                            inconsistent_edges(i), duplicate_faces, euler_characteristic(i, len(positions)))
    for name in ("isolated_vertices", "duplicate_vertices", "degenerate_triangles", "open_edges",
                 "non_manifold_edges", "inconsistent_edges", "duplicate_faces"):
        if len(getattr(report, name)):
            report.problems.append(f"{len(getattr(report, name))} {name.replace('_', ' ')}")
    return report
