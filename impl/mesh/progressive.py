"""Progressive meshes (14.4.5, Hoppe): a recorded, replayable sequence of edge collapses.

14.4.5: decimate offline by edge collapses, record them, replay them at run time, and invert them
with vertex splits for a continuous level of detail (15.7.1). ``ProgressiveMesh.build`` records
the collapses :func:`impl.mesh.collapse.decimate` chooses (quadric error, manifold-preserving)
together with the :class:`~impl.mesh.collapse.CollapseRecord` that undoes each one; the mesh can
then be moved to any triangle count between the coarsest and the full mesh, in either
direction, one collapse or split at a time. Every level is reproduced exactly: refining all
the way gives the input arrays back bit for bit.
"""
from __future__ import annotations

import numpy as np

from .collapse import CollapseRecord, collapse_edge, collapse_sequence, vertex_split
from .trimesh import TriMesh

__all__ = ["ProgressiveMesh"]


class ProgressiveMesh:
    """The full mesh, the recorded collapses and a current level (0 = full, ``len(self)`` =
    coarsest). ``triangle_counts[k]`` is the triangle count after k collapses."""

    def __init__(self, full: TriMesh, collapses: list[tuple[int, int, np.ndarray]]):
        self.full = full
        self.collapses = [(int(a), int(b), np.asarray(p, float).copy()) for a, b, p in collapses]
        self._records: list[CollapseRecord] = []
        counts = [full.triangle_count]
        mesh = full
        for a, b, p in self.collapses:                      # replay once to record the splits
            mesh, record = collapse_edge(mesh, a, b, p)
            self._records.append(record)
            counts.append(mesh.triangle_count)
        self.triangle_counts = counts
        self.coarsest = mesh
        self._mesh, self._level = full, 0

    @classmethod
    def build(cls, mesh: TriMesh, min_triangles: int = 0) -> "ProgressiveMesh":
        """Record the collapses that decimate ``mesh`` towards ``min_triangles`` (it stops earlier
        when no legal collapse is left, as :func:`decimate` does)."""
        return cls(mesh, collapse_sequence(mesh, min_triangles))

    def __len__(self) -> int:
        return len(self.collapses)

    @property
    def level(self) -> int:
        return self._level

    @property
    def mesh(self) -> TriMesh:
        """The mesh at the current level."""
        return self._mesh

    def coarsen(self) -> TriMesh:
        """Replay the next collapse (ValueError at the coarsest level)."""
        if self._level == len(self):
            raise ValueError(f"ProgressiveMesh.coarsen: already at the coarsest level "
                             f"({self.triangle_counts[-1]} triangles)")
        a, b, p = self.collapses[self._level]
        self._mesh, _ = collapse_edge(self._mesh, a, b, p)
        self._level += 1
        return self._mesh

    def refine(self) -> TriMesh:
        """Undo the last collapse by its vertex split (ValueError at the full mesh)."""
        if self._level == 0:
            raise ValueError("ProgressiveMesh.refine: already at the full mesh")
        self._level -= 1
        self._mesh = vertex_split(self._mesh, self._records[self._level])
        return self._mesh

    def set_level(self, level: int) -> TriMesh:
        """Collapse or split until ``level`` collapses are applied."""
        if not isinstance(level, (int, np.integer)) or not 0 <= level <= len(self):
            raise ValueError(f"ProgressiveMesh.set_level: expected an integer in [0, {len(self)}], got {level!r}")
        while self._level < level:
            self.coarsen()
        while self._level > level:
            self.refine()
        return self._mesh

    def set_triangle_count(self, triangles: int) -> TriMesh:
        """The finest level with at most ``triangles`` triangles (each collapse removes 2, so an
        odd count gets one fewer); below the coarsest level's count, the coarsest mesh."""
        if not isinstance(triangles, (int, np.integer)) or triangles < 0:
            raise ValueError(f"ProgressiveMesh.set_triangle_count: expected an integer >= 0, got {triangles!r}")
        counts = self.triangle_counts
        level = next((k for k, c in enumerate(counts) if c <= triangles), len(counts) - 1)
        return self.set_level(level)
