"""Constant-time adjacency (14.1.2): an explicit edge list and a half-edge structure.

14.1.1's indexed mesh keeps adjacency implicit (found by searching the triangle list); 14.1.2
stores it: every edge with its 2 endpoints and the triangles that share it, every triangle as its
3 edge indices, and per vertex an edge that uses it (the winged-edge idea). Here that is a
half-edge structure built once in O(F log F): half-edge ``h = 3 f + k`` runs from corner k of
triangle f to corner k + 1 (clockwise from the front); ``next(h)`` is implicit, ``twin(h)`` is
the opposite half-edge of the neighbouring triangle (-1 on an open edge), ``edge_of(h)`` its
edge. Then "the triangle across edge k of f", "the triangles of edge e" and "an edge at v" are
single array reads, and the triangles around a vertex cost O(its degree).
Edges used by more than 2 triangles, or twice in the same direction (inconsistent winding),
have no half-edge twin: ``HalfEdgeMesh`` raises ValueError naming one.
"""
from __future__ import annotations

import numpy as np

from .trimesh import TriMesh

__all__ = ["HalfEdgeMesh"]


class HalfEdgeMesh:
    """Adjacency of a triangle mesh (F, 3) with V vertices; arrays, no Python objects per element.

    ``origin[h]``, ``twin[h]`` (-1: open edge), ``edge_of[h]``; ``edges (E, 2)`` endpoints,
    ``edge_faces (E, 2)`` the triangles sharing each edge (-1 where open), ``face_edges (F, 3)``
    (edge k of f runs from corner k to k + 1), ``vertex_half_edge[v]`` one half-edge leaving v
    (-1 if v is unused; on the boundary the one whose walk around v starts at the boundary)."""

    def __init__(self, indices, vertex_count=None):
        tri = np.asarray(indices.indices if isinstance(indices, TriMesh) else indices)
        if tri.ndim != 2 or tri.shape[1] != 3:
            raise ValueError(f"HalfEdgeMesh: expected triangles of shape (F, 3), got {tri.shape}")
        tri = tri.astype(np.int64)
        if isinstance(indices, TriMesh) and vertex_count is None:
            vertex_count = indices.vertex_count
        v_count = int(vertex_count if vertex_count is not None else (tri.max() + 1 if tri.size else 0))
        if tri.size and (tri.min() < 0 or tri.max() >= v_count):
            raise ValueError(f"HalfEdgeMesh: vertex indices must lie in [0, {v_count - 1}]")
        if np.any((tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 2] == tri[:, 0])):
            raise ValueError("HalfEdgeMesh: a triangle uses a vertex twice (degenerate); remove it first "
                             "(impl.mesh.check_topology lists them)")
        f = len(tri)
        self.triangles = tri
        self.vertex_count = v_count
        self.origin = tri.reshape(-1)
        dest = np.roll(tri, -1, axis=1).reshape(-1)
        lo, hi = np.minimum(self.origin, dest), np.maximum(self.origin, dest)
        key = lo * max(v_count, 1) + hi
        order = np.argsort(key, kind="stable")
        sorted_key = key[order]
        starts = np.flatnonzero(np.r_[True, sorted_key[1:] != sorted_key[:-1]]) if f else np.zeros(0, np.int64)
        counts = np.diff(np.r_[starts, len(sorted_key)])
        if np.any(counts > 2):
            e = int(order[starts[np.argmax(counts > 2)]])
            raise ValueError(f"HalfEdgeMesh: edge ({lo[e]}, {hi[e]}) is shared by more than 2 triangles "
                             "(non-manifold); a half-edge structure needs at most 2")
        edge_id = np.repeat(np.arange(len(starts)), counts)
        self.edge_of = np.empty(3 * f, np.int64)
        self.edge_of[order] = edge_id
        self.edges = np.stack([lo[order[starts]], hi[order[starts]]], -1) if f else np.zeros((0, 2), np.int64)
        self.twin = np.full(3 * f, -1, np.int64)
        pair = starts[counts == 2]
        a, b = order[pair], order[pair + 1]
        same_way = self.origin[a] == self.origin[b]
        if np.any(same_way):
            e = int(a[np.argmax(same_way)])
            raise ValueError(f"HalfEdgeMesh: edge ({self.origin[e]}, {dest[e]}) is used twice in the same "
                             "direction (the two triangles are wound inconsistently, 14.3)")
        self.twin[a], self.twin[b] = b, a
        self.edge_faces = np.full((len(starts), 2), -1, np.int64)
        first = order[starts]
        self.edge_faces[:, 0] = first // 3
        self.edge_faces[counts == 2, 1] = order[pair + 1] // 3
        self.face_edges = self.edge_of.reshape(f, 3)
        self.vertex_half_edge = np.full(v_count, -1, np.int64)
        self.vertex_half_edge[self.origin[::-1]] = np.arange(3 * f)[::-1]
        # on the boundary start at the open half-edge leaving v: no step of the walk leads to it,
        # so one walk covers the whole fan
        open_out = np.flatnonzero(self.twin == -1)
        self.vertex_half_edge[self.origin[open_out]] = open_out

    # ---- O(1) queries ----------------------------------------------------------------------
    @staticmethod
    def next(h):
        """The next half-edge around the same triangle."""
        return h - h % 3 + (h % 3 + 1) % 3

    @staticmethod
    def prev(h):
        """The previous half-edge around the same triangle."""
        return h - h % 3 + (h % 3 + 2) % 3

    def destination(self, h):
        return self.origin[self.next(h)]

    def face_neighbours(self, f):
        """The 3 triangles across the edges of triangle f (edge k: corner k -> k + 1); -1 where open."""
        t = self.twin[3 * f + np.arange(3)]
        return np.where(t >= 0, t // 3, -1)

    def faces_of_edge(self, e):
        """The triangles sharing edge e (one is -1 on an open edge)."""
        return self.edge_faces[e]

    def is_boundary_edge(self, e):
        return self.edge_faces[e, 1] == -1

    # ---- O(degree) queries -----------------------------------------------------------------
    def _fan(self, v) -> list[int]:
        """The half-edges leaving v, walking h -> twin(prev(h)) from ``vertex_half_edge[v]``."""
        start = int(self.vertex_half_edge[v])
        out, h = [], start
        while h >= 0:
            out.append(h)
            h = int(self.twin[self.prev(h)])
            if h == start:
                break
            if len(out) > len(self.origin):
                raise RuntimeError("HalfEdgeMesh: a vertex fan walk did not close (corrupt structure)")
        return out

    def vertex_faces(self, v) -> list[int]:
        """The triangles around vertex v, in rotational order (consecutive ones share an edge)."""
        return [h // 3 for h in self._fan(v)]

    def vertex_neighbours(self, v) -> list[int]:
        """The vertices joined to v by an edge, in the same rotational order."""
        fan = self._fan(v)
        out = [int(self.destination(h)) for h in fan]
        if fan and self.twin[self.prev(fan[-1])] < 0:          # an open fan: one more at its end
            out.append(int(self.origin[self.prev(fan[-1])]))
        return out

    def euler_characteristic(self) -> int:
        """v - e + f over the used vertices (14.3)."""
        used = int(np.count_nonzero(self.vertex_half_edge >= 0))
        return used - len(self.edges) + len(self.triangles)
