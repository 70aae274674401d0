"""Object-level BSP with arbitrary dividing planes (16.5.2), for rendering: objects stay whole (or,
static, are split along the planes).

1. Candidate normals: the world axes, or the face normals of every object's oriented bounding
   box (its model axes in world space), **deduplicated**: ``n`` and ``-n`` give the same planes,
   and near-duplicates (``|n . m| > 1 - 1e-9``) are merged.
2. Critical d values per (normal, object): min and max of ``n . vertex``, the planes that just
   touch the object on either side.
3. Each (normal, critical d) is scored ``-w_split * n_split - w_balance * |n_front - n_back|``
   ([DERIVED]); ties go to the earlier normal, then the smaller d. An object with
   ``d_min >= d`` is in front, ``d_max <= d`` behind, else it straddles.
4. The best plane splits the node; straddling objects stay at the node (they may be dynamic),
   or, given their ``triangles`` (static objects), are split along the plane into a front and a
   back piece with their own critical values; items are then the objects and those pieces
   (``source``: the object of each item).
   Recursion stops at ``max_objects`` objects, at ``max_depth``, or when no plane separates
   anything (every candidate leaves one side empty).

Queries: frustum culling (a child is skipped when the frustum's 8 corners are all strictly on
the other side of the plane), back-to-front object order from an eye point, and point location
(the leaf of a point and the nodes on its path).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frustum import boxes_visible, frustum_corners
from .split import split_by_plane, triangle_areas
from .view import View

__all__ = ["ObjectBSP", "candidate_normals", "critical_values"]


def candidate_normals(normals, tolerance: float = 1e-9) -> np.ndarray:
    """Unit candidate normals with ``n == -n`` and near-duplicates removed, first kept; each is
    flipped so its first non-zero component is positive."""
    normals = np.asarray(normals, float).reshape(-1, 3)
    length = np.linalg.norm(normals, axis=1)
    if np.any(length == 0):
        raise ValueError(f"candidate_normals: expected non-zero normals, got {normals[length == 0][0]}")
    normals = normals / length[:, None]
    first = np.argmax(np.abs(normals) > tolerance, axis=1)
    normals *= np.sign(normals[np.arange(len(normals)), first])[:, None]
    kept: list[np.ndarray] = []
    for n in normals:
        if all(abs(n @ m) <= 1 - tolerance for m in kept):
            kept.append(n)
    return np.array(kept).reshape(-1, 3)


def critical_values(normals, vertices_per_object) -> tuple[np.ndarray, np.ndarray]:
    """``(K, N)`` min and max of ``n_k . v`` over the vertices of each object (16.5.2 step 2)."""
    normals = np.asarray(normals, float).reshape(-1, 3)
    lo = np.full((len(normals), len(vertices_per_object)), np.inf)
    hi = np.full_like(lo, -np.inf)
    for i, verts in enumerate(vertices_per_object):
        if len(verts):
            proj = np.asarray(verts, float) @ normals.T
            lo[:, i], hi[:, i] = proj.min(axis=0), proj.max(axis=0)
    return lo, hi


@dataclass(frozen=True)
class _Node:
    normal: int                 # index into ObjectBSP.normals, -1 for a leaf
    d: float
    objects: np.ndarray         # stored at this node (straddlers, or all of a leaf's)
    front: int = -1
    back: int = -1


class ObjectBSP:
    """``ObjectBSP(vertices_per_object, normals=None, frames=None, ...)``.

    ``vertices_per_object``: a list of world-space ``(V, 3)`` vertex arrays. ``normals``: explicit
    candidate normals; else the face normals of the objects' boxes (rows of each ``frames[i]``
    rotation, default the world axes).
    """

    def __init__(self, vertices_per_object, *, normals=None, frames=None, max_objects: int = 2,
                 max_depth: int = 16, w_split: float = 3.0, w_balance: float = 1.0, triangles=None):
        if normals is None:
            normals = np.eye(3) if frames is None else np.concatenate(
                [np.eye(3)] + [np.asarray(f, float).reshape(3, 3) for f in frames])
        self.normals = candidate_normals(normals)
        self.vertices = list(vertices_per_object)
        self.d_min, self.d_max = critical_values(self.normals, self.vertices)
        self.w_split, self.w_balance = float(w_split), float(w_balance)
        self.nodes: list[_Node] = []
        #: items: the objects, then the pieces of split ones; ``source[i]`` = the item's object
        self.source = np.arange(len(self.vertices))
        self.triangles = None if triangles is None else [np.asarray(t, float).reshape(-1, 3, 3) for t in triangles]
        self.splits = 0
        valid = np.flatnonzero(np.isfinite(self.d_min[0])) if len(self.normals) else np.zeros(0, int)
        self._build(valid, max_objects, max_depth)
        self.source = np.asarray(self.source, int)
        self.box_min = np.array([np.min(v, 0) if len(v) else np.full(3, np.inf) for v in self.vertices]).reshape(-1, 3)
        self.box_max = np.array([np.max(v, 0) if len(v) else np.full(3, -np.inf) for v in self.vertices]).reshape(-1, 3)

    def _split(self, items, normal: int, d: float) -> tuple[np.ndarray, np.ndarray]:
        """Split static items straddling the plane (16.5.2 step 4): each becomes a front and a
        back piece (new items with their own critical values). Returns (front, back) items."""
        front, back, new_vertices, new_source = [], [], [], []
        first = len(self.vertices)
        for item in items:
            f, f_src, b, b_src = split_by_plane(self.triangles[item], np.zeros(len(self.triangles[item]), int),
                                                self.normals[normal], d)
            for piece, side in ((f, front), (b, back)):
                piece = piece[triangle_areas(piece) > 0.0]
                if len(piece):
                    side.append(first + len(new_vertices))
                    new_vertices.append(piece.reshape(-1, 3))
                    new_source.append(self.source[item])
                    self.triangles.append(piece)
        self.splits += len(items)
        self.vertices += new_vertices
        self.source = np.concatenate([self.source, np.array(new_source, int)])
        lo, hi = critical_values(self.normals, new_vertices)
        self.d_min, self.d_max = np.hstack([self.d_min, lo]), np.hstack([self.d_max, hi])
        return np.array(front, int), np.array(back, int)

    def best_plane(self, objects: np.ndarray) -> tuple[int, float, float, tuple[int, int, int]]:
        """The best (normal index, d, score, (n_front, n_back, n_split)) for ``objects``."""
        best = (-1, 0.0, -np.inf, (0, 0, 0))
        n = len(objects)
        for k in range(len(self.normals)):
            lo, hi = self.d_min[k, objects], self.d_max[k, objects]
            cands = np.unique(np.concatenate([lo, hi]))                 # sorted: ties -> smaller d
            n_front = n - np.searchsorted(np.sort(lo), cands, side="left")   # d_min >= d
            flat = np.sort(lo[lo == hi])                   # flat objects on the plane count as front
            n_back = np.searchsorted(np.sort(hi), cands, side="right") \
                - (np.searchsorted(flat, cands, side="right") - np.searchsorted(flat, cands, side="left"))
            n_split = n - n_front - n_back
            score = -self.w_split * n_split - self.w_balance * np.abs(n_front - n_back)
            useful = (n_front > 0) & (n_back > 0)
            if not useful.any():
                continue
            score = np.where(useful, score, -np.inf)
            j = int(np.argmax(score))
            if score[j] > best[2]:
                best = (k, float(cands[j]), float(score[j]),
                        (int(n_front[j]), int(n_back[j]), int(n_split[j])))
        return best

    def _build(self, objects, max_objects, max_depth):
        stack = [(objects, 0, -1, "")]
        while stack:
            objs, depth, parent, side = stack.pop()
            k = len(self.nodes)
            if parent >= 0:
                p = self.nodes[parent]
                self.nodes[parent] = _Node(p.normal, p.d, p.objects,
                                           k if side == "front" else p.front,
                                           k if side == "back" else p.back)
            normal, d = -1, 0.0
            if len(objs) > max_objects and depth < max_depth:
                normal, d, _, _ = self.best_plane(objs)
            if normal < 0:
                self.nodes.append(_Node(-1, 0.0, objs))
                continue
            lo, hi = self.d_min[normal, objs], self.d_max[normal, objs]
            is_front = lo >= d
            is_back = (hi <= d) & ~is_front
            straddling = objs[~(is_front | is_back)]
            front, back = objs[is_front], objs[is_back]
            if self.triangles is not None and len(straddling):
                f, b = self._split(straddling, normal, d)
                front, back, straddling = np.concatenate([front, f]), np.concatenate([back, b]), straddling[:0]
            self.nodes.append(_Node(normal, d, straddling))
            stack.append((back, depth + 1, k, "back"))
            stack.append((front, depth + 1, k, "front"))

    @property
    def node_count(self) -> int:
        return len(self.nodes)

    def paths(self) -> dict[int, list[tuple[int, str]]]:
        """For each object, the (node, side) path from the root to the node storing it."""
        out, stack = {}, [(0, [])] if self.nodes else []
        while stack:
            k, path = stack.pop()
            node = self.nodes[k]
            for obj in node.objects:
                out[int(obj)] = path
            for child, side in ((node.front, "front"), (node.back, "back")):
                if child >= 0:
                    stack.append((child, path + [(k, side)]))
        return out

    def descend(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Point location (16.5): ``(leaf, visited)`` for points (N, 3): the leaf node each point
        falls in (front = ``p . n >= d``) and the (N, node_count) mask of the nodes on its path.
        The region of node k (fig. 16.9) is the set of points whose path visits k."""
        points = np.asarray(points, float).reshape(-1, 3)
        visited = np.zeros((len(points), self.node_count), bool)
        current = np.zeros(len(points), int)
        active = np.arange(len(points)) if self.nodes else np.zeros(0, int)
        normal = np.array([n.normal for n in self.nodes], int)
        d = np.array([n.d for n in self.nodes])
        front = np.array([n.front for n in self.nodes], int)
        back = np.array([n.back for n in self.nodes], int)
        while len(active):
            k = current[active]
            visited[active, k] = True
            inner = normal[k] >= 0
            active, k = active[inner], k[inner]
            in_front = np.einsum("ij,ij->i", points[active], self.normals[normal[k]]) >= d[k]
            current[active] = np.where(in_front, front[k], back[k])
        return current, visited

    def frustum_query(self, view: View, exact: bool = False) -> tuple[np.ndarray, int]:
        """Potentially visible objects and the number of nodes visited (16.5 traversal)."""
        corners = frustum_corners(view)
        found, visited, stack = [], 0, [0] if self.nodes else []
        while stack:
            node = self.nodes[stack.pop()]
            visited += 1
            if len(node.objects):
                objs = node.objects
                found.append(objs[boxes_visible(view, self.box_min[objs], self.box_max[objs], exact)])
            if node.normal < 0:
                continue
            dist = corners @ self.normals[node.normal] - node.d
            if node.front >= 0 and dist.max() > 0:
                stack.append(node.front)
            if node.back >= 0 and dist.min() < 0:
                stack.append(node.back)
        objects = np.sort(np.concatenate(found)) if found else np.zeros(0, int)
        return objects, visited

    def back_to_front(self, eye) -> np.ndarray:
        """Objects in painter's order from ``eye``: far child, the node's objects, near child."""
        eye = np.asarray(eye, float)
        order, stack = [], [("node", 0)] if self.nodes else []
        while stack:
            kind, k = stack.pop()
            node = self.nodes[k]
            if kind == "emit":
                order.extend(node.objects.tolist())
                continue
            if node.normal < 0:
                order.extend(node.objects.tolist())
                continue
            in_front = eye @ self.normals[node.normal] >= node.d
            near, far = (node.front, node.back) if in_front else (node.back, node.front)
            for item in (("node", near), ("emit", k), ("node", far)):
                if item[0] == "emit" or item[1] >= 0:
                    stack.append(item)
        return np.array(order, int)
