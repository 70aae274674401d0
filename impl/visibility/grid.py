"""Grid systems (16.3): uniform cells over the ground plane (or 3D), pigeonholed objects.

* Each object is assigned to its **nearest cell** (the cell holding its box centre) and must be
  no larger than one cell; a query then widens the cells it picks by **one ring**, so an object
  that overlaps the query box is never missed. Objects larger than a cell, or whose centre lies
  outside the grid, go to an ``unbinned`` list that every query returns (tested individually).
* Cell lists are stored CSR style (``cell_start``, ``cell_objects``): constant memory per cell,
  like the book's intrusive lists, and cheap to rebuild when objects move.
* The cells visited by a query are those overlapping the query box (for culling: the frustum's
  AABB, fig. 16.3) plus the ring, so their number depends on the frustum only, never on the size
  of the world.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Grid", "GridQuery"]


@dataclass(frozen=True)
class GridQuery:
    """Result of :meth:`Grid.query`: candidate objects and the cells visited."""
    objects: np.ndarray         # (K,) object indices, ascending
    cells_visited: int
    cell_range: tuple           # per grid axis (first, last + 1) after the ring, clipped


class Grid:
    """A uniform grid over the world ``axes`` (default x and z: the ground plane, 16.3).

    ``Grid(box_min, box_max, cell_size, origin=None, shape=None, axes=(0, 2))``: objects are
    world AABBs ``(N, 3)``. Without ``origin``/``shape`` the grid covers the box centres.
    """

    def __init__(self, box_min, box_max, cell_size, origin=None, shape=None, axes=(0, 2)):
        box_min = np.atleast_2d(np.asarray(box_min, float)).reshape(-1, 3)
        box_max = np.atleast_2d(np.asarray(box_max, float)).reshape(-1, 3)
        self.axes = tuple(int(a) for a in axes)
        dims = len(self.axes)
        cell = np.broadcast_to(np.asarray(cell_size, float), (dims,)).copy()
        if not np.all(cell > 0):
            raise ValueError(f"Grid: expected cell_size > 0, got {cell_size}. Use a positive "
                             f"cell edge length in world units.")
        valid = np.all(box_min <= box_max, axis=1)
        centers = ((box_min + box_max) / 2.0)[:, self.axes]
        if (origin is None) != (shape is None):
            raise ValueError(f"Grid: expected both origin and shape or neither, got origin="
                             f"{origin}, shape={shape}. Give both to fix the grid's extent.")
        if origin is None:
            lo = centers[valid].min(axis=0) if valid.any() else np.zeros(dims)
            hi = centers[valid].max(axis=0) if valid.any() else np.zeros(dims)
            origin = lo
            shape = np.floor((hi - lo) / cell).astype(int) + 1
        self.origin = np.broadcast_to(np.asarray(origin, float), (dims,)).copy()
        self.shape = tuple(int(s) for s in np.broadcast_to(np.asarray(shape), (dims,)))
        if min(self.shape) < 1:
            raise ValueError(f"Grid: expected at least one cell per axis, got shape {self.shape}")
        self.cell_size = cell
        # Nearest cell = the cell containing the box centre.
        idx = np.floor((centers - self.origin) / cell).astype(np.int64)
        size = (box_max - box_min)[:, self.axes]
        inside = valid & np.all((idx >= 0) & (idx < self.shape), axis=1)
        fits = np.all(size <= cell * (1 + 1e-12), axis=1)
        binned = inside & fits
        self.unbinned = np.flatnonzero(valid & ~binned)
        flat = np.ravel_multi_index(tuple(idx[binned].T), self.shape) if binned.any() \
            else np.zeros(0, np.int64)
        order = np.argsort(flat, kind="stable")
        self.cell_objects = np.flatnonzero(binned)[order]
        counts = np.bincount(flat, minlength=int(np.prod(self.shape)))
        self.cell_start = np.concatenate([[0], np.cumsum(counts)])

    @property
    def cell_count(self) -> int:
        return int(np.prod(self.shape))

    def cell_of(self, point) -> tuple:
        """Grid cell indices of a world point (may lie outside ``shape``)."""
        point = np.asarray(point, float)[list(self.axes)]
        return tuple(np.floor((point - self.origin) / self.cell_size).astype(int))

    def objects_in_cell(self, cell) -> np.ndarray:
        flat = np.ravel_multi_index(tuple(int(c) for c in cell), self.shape)
        return self.cell_objects[self.cell_start[flat]:self.cell_start[flat + 1]]

    def query(self, query_min, query_max, ring: int = 1) -> GridQuery:
        """Objects pigeonholed in the cells overlapping the world box ``[query_min, query_max]``
        widened by ``ring`` cells, plus the unbinned objects (16.3, fig. 16.3)."""
        qmin = np.asarray(query_min, float)[list(self.axes)]
        qmax = np.asarray(query_max, float)[list(self.axes)]
        first = np.floor((qmin - self.origin) / self.cell_size).astype(np.int64) - ring
        last = np.floor((qmax - self.origin) / self.cell_size).astype(np.int64) + ring + 1
        first = np.clip(first, 0, self.shape)
        last = np.clip(last, 0, self.shape)
        cell_range = tuple((int(a), int(b)) for a, b in zip(first, last))
        if np.any(last <= first):
            return GridQuery(np.sort(self.unbinned), 0, cell_range)
        # Cells of the block are contiguous along the last axis: one slice per row.
        ranges = [np.arange(a, b) for a, b in cell_range]
        rows = np.stack(np.meshgrid(*ranges[:-1], indexing="ij"), -1).reshape(-1, len(ranges) - 1) \
            if len(ranges) > 1 else np.zeros((1, 0), np.int64)
        lo, hi = cell_range[-1]
        parts = [self.unbinned]
        for row in rows:
            start = np.ravel_multi_index(tuple(row) + (lo,), self.shape)
            parts.append(self.cell_objects[self.cell_start[start]:self.cell_start[start + hi - lo]])
        visited = int(np.prod([b - a for a, b in cell_range]))
        return GridQuery(np.sort(np.concatenate(parts)), visited, cell_range)
