"""The indexed triangle mesh of 14.1.1 (listing 14.2), as numpy arrays.

Triangles are listed clockwise seen from the front (outside): in the left-handed frame
``cross(p1 - p0, p2 - p0)`` points outward (12.5.2, 14.1.1). UV origin is top-left (15.6).
"""

from dataclasses import dataclass

import numpy as np


def _as_array(name, value, columns, dtype):
    array = np.asarray(value)
    if array.ndim != 2 or array.shape[1] != columns:
        raise ValueError(
            f"TriMesh.{name}: expected an array of shape (N, {columns}), got shape {array.shape}; "
            f"pass one row of {columns} numbers per {'triangle' if name == 'indices' else 'vertex'}"
        )
    if dtype is np.int32:
        if array.size and not np.issubdtype(array.dtype, np.integer):
            if not np.all(np.equal(np.mod(array, 1), 0)):
                raise ValueError(f"TriMesh.indices: expected integers, got dtype {array.dtype}")
        return np.ascontiguousarray(array, dtype=np.int32)
    return np.ascontiguousarray(array, dtype=np.float64)


@dataclass
class TriMesh:
    """Vertices ``positions (V,3)``, triangles ``indices (F,3)`` (clockwise from outside),
    optional per-vertex unit ``normals (V,3)`` and ``uvs (V,2)`` (origin top-left)."""

    positions: np.ndarray
    indices: np.ndarray
    normals: np.ndarray | None = None
    uvs: np.ndarray | None = None

    def __post_init__(self):
        self.positions = _as_array("positions", self.positions, 3, np.float64)
        self.indices = _as_array("indices", np.reshape(self.indices, (-1, 3)) if np.size(self.indices) == 0
                                 else self.indices, 3, np.int32)
        count = len(self.positions)
        if self.indices.size and (self.indices.min() < 0 or self.indices.max() >= count):
            raise ValueError(
                f"TriMesh.indices: expected vertex indices in [0, {count - 1}], got values in "
                f"[{self.indices.min()}, {self.indices.max()}]; every index must name a vertex"
            )
        for name, columns in (("normals", 3), ("uvs", 2)):
            value = getattr(self, name)
            if value is None:
                continue
            value = _as_array(name, value, columns, np.float64)
            if len(value) != count:
                raise ValueError(
                    f"TriMesh.{name}: expected one row per vertex ({count} rows), got {len(value)}"
                )
            setattr(self, name, value)

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    @property
    def triangle_count(self) -> int:
        return len(self.indices)

    def triangles(self) -> np.ndarray:
        """The triangle soup ``(F, 3, 3)`` of listing 14.1 (corner positions per triangle)."""
        return self.positions[self.indices]

    def copy(self) -> "TriMesh":
        return TriMesh(
            self.positions.copy(),
            self.indices.copy(),
            None if self.normals is None else self.normals.copy(),
            None if self.uvs is None else self.uvs.copy(),
        )

    def subset_vertices(self, keep) -> "TriMesh":
        """Keep vertices where ``keep`` (bool (V,)) is true, renumbering the triangles.

        Triangles that use a dropped vertex raise ``ValueError`` (drop them first).
        """
        keep = np.asarray(keep, dtype=bool)
        if keep.shape != (self.vertex_count,):
            raise ValueError(f"keep: expected a bool mask of shape ({self.vertex_count},), got {keep.shape}")
        if self.indices.size and not keep[self.indices].all():
            raise ValueError("subset_vertices: some triangles use dropped vertices; delete those triangles first")
        remap = np.cumsum(keep, dtype=np.int64) - 1
        return TriMesh(
            self.positions[keep],
            remap[self.indices],
            None if self.normals is None else self.normals[keep],
            None if self.uvs is None else self.uvs[keep],
        )

    def remove_unused_vertices(self) -> "TriMesh":
        """Drop isolated vertices (14.3), keeping the order of the others."""
        used = np.zeros(self.vertex_count, dtype=bool)
        used[self.indices.ravel()] = True
        return self.subset_vertices(used)
