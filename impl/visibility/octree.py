"""Quadtrees and octrees (16.4): one implementation over 2 or 3 world axes.

* **Subdivision.** Fixed depth (``max_objects=None``: every node splits until ``max_depth``, a
  uniform tree, fig. 16.4) or adaptive (fig. 16.6): a node splits only while it holds more than
  ``max_objects`` objects, its depth is below ``max_depth`` and its children would be at least
  ``min_size`` wide. Splits are at the midpoint.
* **Placement** (fig. 16.5): starting at the root, an object descends into the child that wholly
  contains it and stops at the node where it straddles children, or at a leaf.
* **Loose trees** (``looseness = k``, [DERIVED] k = 2): each node's bounds are its nominal cell
  scaled by k about its centre, so an object descends into the child holding its centre whenever
  it fits in that child's loose bounds; more objects sink deeper, at the cost of overlap.
* **Root**: by default the square (quadtree) or cube (octree) from the objects' minimum corner
  whose side is their largest extent; objects outside a given root stay at the root (the root
  "holds the whole scene").
* **Ray trace** (listing 16.2, corrected: the object test receives and updates ``min_t``): prune
  nodes the segment ``[0, min_t]`` misses, test the node's objects, then visit the children
  near-first: the child holding the ray origin, then its neighbour across the first axis, then
  the others (child ``o ^ 0, o ^ 1, o ^ 2, ...``, exactly the listing's order for a quadtree).
* **Frustum query** (16.2): rejected nodes drop their whole subtree, trivially accepted nodes
  accept their whole subtree without further tests, straddling nodes test their own objects.

Nodes are stored in depth-first order, so the objects of a subtree are one contiguous slice.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from impl.geometry import intersect_rays_aabbs

from .frustum import ACCEPTED, CLIPPED, boxes_visible, classify_boxes
from .view import View

__all__ = ["SpatialTree", "Octree", "TreeQuery", "RayResult"]


@dataclass(frozen=True)
class TreeQuery:
    objects: np.ndarray         # (K,) potentially visible object indices, ascending
    nodes_visited: int
    objects_tested: int         # objects that needed their own box test


@dataclass(frozen=True)
class RayResult:
    t: float                    # parametric t of the nearest hit; the initial min_t if none
    object: int                 # index of the object hit, -1 if none
    nodes_visited: int


class SpatialTree:
    """A quadtree/octree over world ``axes`` of objects given by world AABBs ``(N, 3)``."""

    def __init__(self, box_min, box_max, *, axes=(0, 1, 2), root_min=None, root_max=None,
                 max_depth: int = 5, max_objects: int | None = None, min_size: float = 0.0,
                 looseness: float = 1.0):
        box_min = np.asarray(box_min, float).reshape(-1, 3)
        box_max = np.asarray(box_max, float).reshape(-1, 3)
        if max_depth < 0 or looseness < 1.0 or (max_objects is not None and max_objects < 0):
            raise ValueError(f"SpatialTree: expected max_depth >= 0, looseness >= 1 and "
                             f"max_objects >= 0, got {max_depth}, {looseness}, {max_objects}")
        self.axes = np.array(axes, int)
        self.looseness = float(looseness)
        self.box_min, self.box_max = box_min, box_max
        valid = np.all(box_min <= box_max, axis=1)
        if root_min is None:                 # a square / cube over the tree axes (16.4)
            root_min = box_min[valid].min(axis=0) if valid.any() else np.zeros(3)
            root_max = box_max[valid].max(axis=0) if valid.any() else np.zeros(3)
            side = float((root_max - root_min)[self.axes].max())
            root_max = root_max.copy()
            root_max[self.axes] = root_min[self.axes] + side
        self._build(np.asarray(root_min, float), np.asarray(root_max, float), np.flatnonzero(valid),
                    max_depth, max_objects, min_size)

    # -- construction -------------------------------------------------------------------------
    def _child_box(self, lo, hi, slot):
        mid = (lo + hi) / 2.0
        clo, chi = lo.copy(), hi.copy()
        for bit, axis in enumerate(self.axes):
            if (slot >> bit) & 1:
                clo[axis] = mid[axis]
            else:
                chi[axis] = mid[axis]
        return clo, chi

    def _loose(self, lo, hi):
        """Loose bounds (16.4): boxes ``(..., 3)`` scaled by ``looseness`` about their centres
        along the tree axes."""
        c, h = (lo + hi) / 2.0, (hi - lo) / 2.0
        h[..., self.axes] *= self.looseness
        return c - h, c + h

    def _build(self, root_min, root_max, objects, max_depth, max_objects, min_size):
        n_children = 1 << len(self.axes)
        node_min, node_max, depth, child_index, node_objects = [], [], [], [], []
        # Objects outside the root stay at the root (placement never descends for them).
        inside = np.all((self.box_min[objects] >= root_min) & (self.box_max[objects] <= root_max), 1)
        stack = [(root_min, root_max, 0, objects[inside], objects[~inside], -1, 0)]
        while stack:                         # depth-first, children in slot order
            lo, hi, d, objs, pinned, parent, slot = stack.pop()
            k = len(node_min)
            if parent >= 0:
                child_index[parent][slot] = k
            node_min.append(lo), node_max.append(hi), depth.append(d)
            child_index.append([-1] * n_children)
            child_size = ((hi - lo) / 2.0)[self.axes]
            split = d < max_depth and np.all(child_size >= min_size) and (
                max_objects is None or len(objs) + len(pinned) > max_objects)
            if not split:
                node_objects.append(np.concatenate([pinned, objs]))
                continue
            centers = (self.box_min[objs] + self.box_max[objs]) / 2.0
            mid = (lo + hi) / 2.0
            slots = ((centers[:, self.axes] >= mid[self.axes]) << np.arange(len(self.axes))).sum(1)
            children = [self._child_box(lo, hi, s) for s in range(n_children)]
            fits = np.zeros(len(objs), bool)
            for s, (clo, chi) in enumerate(children):
                llo, lhi = self._loose(clo, chi)
                sel = slots == s
                fits[sel] = np.all((self.box_min[objs[sel]] >= llo) & (self.box_max[objs[sel]] <= lhi), 1)
            node_objects.append(np.concatenate([pinned, objs[~fits]]))
            for s in reversed(range(n_children)):
                stack.append((*children[s], d + 1, objs[fits & (slots == s)], objects[:0], k, s))
        self.node_min, self.node_max = np.array(node_min), np.array(node_max)
        self.depth = np.array(depth, int)
        self.child_index = np.array(child_index, int).reshape(-1, n_children)
        # Subtree end (exclusive) of each node in depth-first order.
        self.subtree_end = np.arange(1, len(depth) + 1)
        for k in range(len(depth) - 1, -1, -1):
            if self.child_index[k, -1] >= 0:
                self.subtree_end[k] = self.subtree_end[self.child_index[k, -1]]
        self._store(node_objects)

    def _store(self, node_objects):
        """The objects of each node (CSR) and the query bounds: loose bounds, the root's grown
        to cover objects outside it."""
        counts = np.array([len(o) for o in node_objects], int)
        self.node_start = np.concatenate([[0], np.cumsum(counts)])
        self.objects = np.concatenate(node_objects).astype(int) if node_objects else np.zeros(0, int)
        self.bound_min, self.bound_max = self._loose(self.node_min, self.node_max)
        root_objs = self.node_objects(0)
        if len(root_objs):
            self.bound_min[0] = np.minimum(self.bound_min[0], self.box_min[root_objs].min(0))
            self.bound_max[0] = np.maximum(self.bound_max[0], self.box_max[root_objs].max(0))

    def with_items(self, box_min, box_max, node_of_item) -> "SpatialTree":
        """The same nodes holding other items, each at a given node: the pieces of split static
        objects (16.4, :func:`impl.visibility.split.split_into_tree`), by their AABBs."""
        tree = copy.copy(self)
        tree.box_min = np.asarray(box_min, float).reshape(-1, 3)
        tree.box_max = np.asarray(box_max, float).reshape(-1, 3)
        node_of_item = np.asarray(node_of_item, int)
        order = np.argsort(node_of_item, kind="stable")
        counts = np.bincount(node_of_item, minlength=self.node_count)
        tree._store(np.split(order, np.cumsum(counts)[:-1]))
        return tree

    # -- inspection ---------------------------------------------------------------------------
    @property
    def node_count(self) -> int:
        return len(self.depth)

    def is_leaf(self, node: int) -> bool:
        return self.child_index[node, 0] < 0

    def children(self, node: int) -> list[int]:
        """Child node indices in slot order (slot bit b set = upper half along ``axes[b]``)."""
        return [] if self.is_leaf(node) else [int(c) for c in self.child_index[node]]

    def node_objects(self, node: int) -> np.ndarray:
        return self.objects[self.node_start[node]:self.node_start[node + 1]]

    def node_of_object(self) -> np.ndarray:
        """``(N,)`` the node each object is stored at (-1 for objects with empty boxes)."""
        where = np.full(len(self.box_min), -1, int)
        for k in range(self.node_count):
            where[self.node_objects(k)] = k
        return where

    def child_order(self, node: int, org) -> list[int]:
        """Near-first visiting order of a node's children for a ray starting at ``org``."""
        mid = (self.node_min[node] + self.node_max[node]) / 2.0
        org = np.asarray(org, float)
        origin_slot = sum(1 << b for b, a in enumerate(self.axes) if org[a] >= mid[a])
        return [int(self.child_index[node, origin_slot ^ k]) for k in range(1 << len(self.axes))]

    # -- queries ------------------------------------------------------------------------------
    def ray_trace(self, org, delta, hit_object, min_t: float = 1.0, prune: bool = True) -> RayResult:
        """Listing 16.2 ``rayTraceWorld`` (corrected). ``hit_object(index, org, delta, min_t)``
        returns the object's hit t (anything >= min_t for a miss); ``min_t`` must be finite.
        ``prune=False`` tests the node
        boxes against the whole segment ``[0, initial min_t]`` (for counting what pruning saves)."""
        org, delta = np.asarray(org, float), np.asarray(delta, float)
        state = {"t": float(min_t), "obj": -1, "visits": 0}
        limit = float(min_t)

        def visit(node):
            state["visits"] += 1
            reach = state["t"] if prune else limit
            # Woo's test (13.17) on the segment clipped to [0, reach]: hit iff entry t <= 1.
            if not intersect_rays_aabbs(org, delta * reach, self.bound_min[node],
                                        self.bound_max[node]).hit:
                return
            for obj in self.node_objects(node):
                t = hit_object(int(obj), org, delta, state["t"])
                if t < state["t"]:
                    state["t"], state["obj"] = float(t), int(obj)
            if self.is_leaf(node):
                return
            for child in self.child_order(node, org):
                visit(child)

        visit(0)
        return RayResult(state["t"], state["obj"], state["visits"])

    def frustum_query(self, view: View, exact: bool = False) -> TreeQuery:
        """Potentially visible objects (16.1 tests down the hierarchy, 16.2), one level of the
        tree at a time (one batched box test per level)."""
        selected, visited, tested = [], 0, 0
        frontier = np.zeros(1, int) if self.node_count else np.zeros(0, int)
        while len(frontier):
            visited += len(frontier)
            cls = classify_boxes(view, self.bound_min[frontier], self.bound_max[frontier], exact=False)
            for node in frontier[cls == ACCEPTED]:          # whole subtree, no further tests
                selected.append(self.objects[self.node_start[node]:self.node_start[self.subtree_end[node]]])
            straddling = frontier[cls == CLIPPED]
            objs = np.concatenate([self.node_objects(k) for k in straddling]) if len(straddling) \
                else np.zeros(0, int)
            if len(objs):
                tested += len(objs)
                selected.append(objs[boxes_visible(view, self.box_min[objs], self.box_max[objs], exact)])
            children = self.child_index[straddling].ravel()
            frontier = children[children >= 0]
        found = np.sort(np.concatenate(selected)).astype(int) if selected else np.zeros(0, int)
        return TreeQuery(found, visited, tested)


class Octree(SpatialTree):
    """An octree over x, y, z (16.4); see :class:`SpatialTree` for the keywords."""

    def __init__(self, box_min, box_max, **kwargs):
        super().__init__(box_min, box_max, axes=(0, 1, 2), **kwargs)
