"""Splitting static objects into pieces (16.3, 16.4, 16.5.2): along grid lines, node boundaries
or BSP planes, so that every piece lies in one cell, node or half-space.

A piece is the part of one object's world triangles inside one region: its fragments (clipped
triangles, :func:`split_by_plane`), the object it came from and, per fragment, the source
triangle. Splitting never moves a point: the pieces of a triangle partition it (their areas add
up to its area, up to rounding), so culling pieces by their boxes is as conservative as culling
whole objects, only tighter. The culling methods select an object when any of its pieces is
potentially visible and render it whole, so the image stays the full render's bit for bit;
rendering the pieces themselves would add vertices along the cuts (T-junctions) whose rounding
moves depths and interpolated attributes by ulps (measured in the tests).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from impl.render.placement import object_rotations

from .bounds import world_vertices
from .bsp import split_triangles

__all__ = ["Pieces", "split_by_plane", "split_along_grid", "split_into_tree", "triangle_areas", "world_triangles"]


@dataclass(frozen=True)
class Pieces:
    """Pieces of objects: piece p has fragments ``fragments[start[p]:start[p + 1]]``."""
    fragments: np.ndarray       # (F, 3, 3) world triangles
    source: np.ndarray          # (F,) source triangle (row of the input triangles) of each fragment
    start: np.ndarray           # (P + 1,) CSR of the fragments of each piece
    owner: np.ndarray           # (P,) object of each piece
    region: np.ndarray          # (P,) cell / node / leaf of each piece (-1: unsplit)

    @property
    def count(self) -> int:
        return len(self.owner)

    def boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """``(P, 3), (P, 3)`` the AABBs of the pieces."""
        if not len(self.owner):
            return np.zeros((0, 3)), np.zeros((0, 3))
        lo = np.minimum.reduceat(self.fragments.min(axis=1), self.start[:-1], axis=0)
        hi = np.maximum.reduceat(self.fragments.max(axis=1), self.start[:-1], axis=0)
        return lo, hi

    def fragments_of(self, piece: int) -> np.ndarray:
        return self.fragments[self.start[piece]:self.start[piece + 1]]


def world_triangles(scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every object's world triangles ``(m, 3, 3)``, each one's row in its object's index list,
    and its object."""
    tris, rows, owner = [np.zeros((0, 3, 3))], [np.zeros(0, int)], [np.zeros(0, int)]
    for k, (obj, rotation) in enumerate(zip(scene.objects, object_rotations(scene.objects))):
        if len(obj.positions) and len(obj.indices):
            tris.append(world_vertices(obj, rotation)[np.asarray(obj.indices)])
            rows.append(np.arange(len(obj.indices)))
            owner.append(np.full(len(obj.indices), k))
    return np.concatenate(tris), np.concatenate(rows), np.concatenate(owner)


def triangle_areas(tris) -> np.ndarray:
    """``(m,)`` areas of world triangles ``(m, 3, 3)``: half the cross product's length (12.6.2)."""
    tris = np.asarray(tris, float).reshape(-1, 3, 3)
    return 0.5 * np.linalg.norm(np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]), axis=1)


def split_by_plane(tris, source, normal, d):
    """Split triangles ``(m, 3, 3)`` along the plane ``p . normal = d``: ``(front, front_source,
    back, back_source)``. A triangle lying in the plane goes to the front only, so the two sides
    partition every triangle (12.5; :func:`impl.visibility.bsp.split_triangles` cuts the rest)."""
    tris, source = np.asarray(tris, float).reshape(-1, 3, 3), np.asarray(source, int)
    dist = tris @ np.asarray(normal, float) - float(d)
    in_plane = np.all(dist == 0.0, axis=1)
    front, f_row, back, b_row = split_triangles(tris[~in_plane], dist[~in_plane], 0.0)
    rows = np.flatnonzero(~in_plane)
    front = np.concatenate([tris[in_plane], front])
    f_src = np.concatenate([source[in_plane], source[rows[f_row]]])
    return front, f_src, back, source[rows[b_row]]


def _drop_slivers(tris, source):
    """Zero-area fragments (a triangle touching a cut with one edge or vertex) draw nothing."""
    keep = triangle_areas(tris) > 0.0
    return tris[keep], source[keep]


def split_along_grid(tris, source, owner, origin, cell, shape, axes) -> Pieces:
    """Cut each object's triangles along the grid lines ``origin[i] + k * cell[i]`` (k = 1 ..
    shape[i] - 1) of the grid ``axes`` (16.3) and group the fragments by object and cell.
    ``tris`` (m, 3, 3) world triangles, ``source`` (m,) their rows, ``owner`` (m,) their objects."""
    tris, source, owner = np.asarray(tris, float).reshape(-1, 3, 3), np.asarray(source, int), np.asarray(owner, int)
    origin, cell = np.asarray(origin, float), np.asarray(cell, float)
    tag = np.arange(len(tris))                       # which input row each fragment came from
    for i, axis in enumerate(axes):
        normal = np.zeros(3)
        normal[axis] = 1.0
        for k in range(1, int(shape[i])):
            line = origin[i] + k * cell[i]
            coords = tris[:, :, axis]
            crosses = (coords.min(axis=1) < line) & (coords.max(axis=1) > line)
            if not crosses.any():
                continue
            front, f_tag, back, b_tag = split_by_plane(tris[crosses], tag[crosses], normal, line)
            tris = np.concatenate([tris[~crosses], front, back])
            tag = np.concatenate([tag[~crosses], f_tag, b_tag])
    tris, tag = _drop_slivers(tris, tag)
    centroid = tris.mean(axis=1)[:, list(axes)]
    index = np.clip(np.floor((centroid - origin) / cell).astype(np.int64), 0, np.asarray(shape) - 1)
    cells = np.ravel_multi_index(tuple(index.T), tuple(int(s) for s in shape)) if len(tris) else np.zeros(0, np.int64)
    return _group(tris, source[tag], owner[tag], cells)


def split_into_tree(tree, tris, source, owner) -> Pieces:
    """Cut each object stored at an inner node of a quadtree/octree (a straddler, 16.4) along
    that node's midplanes, and each part again at every inner node below, so that every piece
    lies in one leaf (its region). Objects at leaves, and objects outside the root (kept at the
    root), stay whole."""
    tris, source, owner = np.asarray(tris, float).reshape(-1, 3, 3), np.asarray(source, int), np.asarray(owner, int)
    where = tree.node_of_object()
    root_min, root_max = tree.node_min[0], tree.node_max[0]
    out_tris, out_src, out_owner, out_region = [], [], [], []
    for obj in np.unique(owner):
        rows = np.flatnonzero(owner == obj)
        node = int(where[obj])
        box_lo, box_hi = tris[rows].min(axis=(0, 1)), tris[rows].max(axis=(0, 1))
        if node < 0:
            continue
        if not (np.all(box_lo >= root_min) and np.all(box_hi <= root_max)):
            stack = [(-1, tris[rows], source[rows])]            # outside the root: whole, at the root
        else:
            stack = [(node, tris[rows], source[rows])]
        while stack:
            node, t, s = stack.pop()
            if node < 0 or tree.is_leaf(node):
                out_tris.append(t), out_src.append(s)
                out_owner.append(np.full(len(t), obj)), out_region.append(np.full(len(t), max(node, 0)))
                continue
            mid = (tree.node_min[node] + tree.node_max[node]) / 2.0
            parts = [(t, s, 0)]
            for bit, axis in enumerate(tree.axes):
                normal = np.zeros(3)
                normal[axis] = 1.0
                cut = []
                for pt, ps, slot in parts:
                    front, f_src, back, b_src = split_by_plane(pt, ps, normal, mid[axis])
                    cut += [(back, b_src, slot), (front, f_src, slot | (1 << bit))]
                parts = cut
            for pt, ps, slot in parts:
                pt, ps = _drop_slivers(pt, ps)
                if len(pt):
                    stack.append((int(tree.child_index[node, slot]), pt, ps))
    if not out_tris:
        return _group(np.zeros((0, 3, 3)), np.zeros(0, int), np.zeros(0, int), np.zeros(0, int))
    return _group(np.concatenate(out_tris), np.concatenate(out_src), np.concatenate(out_owner),
                  np.concatenate(out_region))


def _group(tris, source, owner, region) -> Pieces:
    """Pieces = fragments grouped by (object, region), objects in order."""
    order = np.lexsort((region, owner))
    tris, source, owner, region = tris[order], source[order], owner[order], region[order]
    new = np.ones(len(owner), bool)
    new[1:] = (owner[1:] != owner[:-1]) | (region[1:] != region[:-1])
    first = np.flatnonzero(new)
    return Pieces(tris, source, np.concatenate([first, [len(owner)]]).astype(np.int64), owner[first], region[first])
