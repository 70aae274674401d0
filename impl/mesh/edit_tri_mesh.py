"""The ``EditTriMesh`` class of 14.5 (listing 14.3), method by method in snake_case.

The book prints only the header; behaviour left open there is decided here and marked
[AMBIG] in the docstrings. The class is for easy editing, not speed: vertices, triangles
and materials are Python lists of small objects; the heavy lifting (welding, normals) goes
through the batched functions of ``impl.mesh``. Convert with :meth:`EditTriMesh.to_trimesh`
and :meth:`EditTriMesh.from_trimesh`. Accessors are bounds-checked and return the live
object (like the C++ references); do not keep one across a list-changing call.
"""

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from .normals import face_normals, vertex_normals
from .trimesh import TriMesh
from .weld import weld_map


class MeshIndexError(IndexError, ValueError):
    """An index outside a list of the mesh."""


@dataclass
class Vertex:
    """Position, per-vertex uv and normal (these "may be invalid"; the true uvs live in
    the triangles), and a scratch ``mark``."""

    p: np.ndarray = field(default_factory=lambda: np.zeros(3))
    u: float = 0.0
    v: float = 0.0
    normal: np.ndarray = field(default_factory=lambda: np.zeros(3))
    mark: int = 0

    def set_defaults(self):
        self.p, self.u, self.v, self.normal, self.mark = np.zeros(3), 0.0, 0.0, np.zeros(3), 0


@dataclass
class Vert:
    """One corner of a triangle: the vertex index and that corner's uv."""

    index: int = 0
    u: float = 0.0
    v: float = 0.0


@dataclass
class Tri:
    """Three corners (clockwise from the front), face normal, part, material, mark."""

    v: list = field(default_factory=lambda: [Vert(), Vert(), Vert()])
    normal: np.ndarray = field(default_factory=lambda: np.zeros(3))
    part: int = 0
    material: int = 0
    mark: int = 0

    def set_defaults(self):
        self.v, self.normal, self.part, self.material, self.mark = [Vert(), Vert(), Vert()], np.zeros(3), 0, 0, 0

    def is_degenerate(self) -> bool:
        """True if a vertex index is used more than once."""
        a, b, c = (corner.index for corner in self.v)
        return a == b or b == c or a == c

    def find_vertex(self, vertex_index) -> int:
        """The corner slot 0..2 that uses ``vertex_index``, or -1."""
        for slot, corner in enumerate(self.v):
            if corner.index == vertex_index:
                return slot
        return -1


@dataclass
class Material:
    diffuse_texture_name: str = ""
    mark: int = 0

    def set_defaults(self):
        self.diffuse_texture_name, self.mark = "", 0


@dataclass
class OptimizationParameters:
    """Weld tolerances (the book's declaration misspells it ``OptimationParameters``).

    [AMBIG] The book gives no defaults: 0.001 units and 80 degrees are used here.
    """

    coincident_vertex_tolerance: float = 0.001
    cos_of_edge_angle_tolerance: float = math.cos(math.radians(80.0))

    def set_edge_angle_tolerance_in_degrees(self, degrees):
        """Store cos(degrees): normals further apart than this keep their vertices apart."""
        self.cos_of_edge_angle_tolerance = math.cos(math.radians(degrees))

    def set_defaults(self):
        self.coincident_vertex_tolerance = 0.001
        self.set_edge_angle_tolerance_in_degrees(80.0)


def _checked(items, i, what):
    if not isinstance(i, (int, np.integer)) or not 0 <= i < len(items):
        raise MeshIndexError(f"{what} index: expected an integer in [0, {len(items) - 1}], got {i!r}")
    return items[i]


class EditTriMesh:
    """An editable indexed triangle mesh with materials (14.5)."""

    def __init__(self, other=None):
        self.v_list, self.t_list, self.m_list = [], [], []
        if other is not None:
            self.assign(other)

    # --- copy (ctor, copy ctor, operator=) ---------------------------------------------
    def assign(self, other: "EditTriMesh") -> "EditTriMesh":
        """operator=: deep copy of ``other``."""
        self.v_list, self.t_list, self.m_list = (copy.deepcopy(other.v_list), copy.deepcopy(other.t_list),
                                                 copy.deepcopy(other.m_list))
        return self

    def copy(self) -> "EditTriMesh":
        return EditTriMesh(self)

    # --- counts and accessors ----------------------------------------------------------
    def vertex_count(self):
        return len(self.v_list)

    def tri_count(self):
        return len(self.t_list)

    def material_count(self):
        return len(self.m_list)

    def vertex(self, i) -> Vertex:
        return _checked(self.v_list, i, "vertex")

    def tri(self, i) -> Tri:
        return _checked(self.t_list, i, "triangle")

    def material(self, i) -> Material:
        return _checked(self.m_list, i, "material")

    # --- growing and shrinking ---------------------------------------------------------
    def empty(self):
        self.v_list, self.t_list, self.m_list = [], [], []

    @staticmethod
    def _resize(items, n, make):
        if not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"count: expected an integer >= 0, got {n!r}")
        del items[n:]
        items.extend(make() for _ in range(n - len(items)))

    def set_vertex_count(self, n):
        """Grow with default vertices, or shrink (no validity check, as the book says)."""
        self._resize(self.v_list, n, Vertex)

    def set_tri_count(self, n):
        self._resize(self.t_list, n, Tri)

    def set_material_count(self, n):
        self._resize(self.m_list, n, Material)

    def add_tri(self, t: Tri | None = None) -> int:
        self.t_list.append(Tri() if t is None else copy.deepcopy(t))
        return len(self.t_list) - 1

    def add_vertex(self, v: Vertex | None = None) -> int:
        self.v_list.append(Vertex() if v is None else copy.deepcopy(v))
        return len(self.v_list) - 1

    def dup_vertex(self, src) -> int:
        """Append a copy of vertex ``src`` (copied before the list grows)."""
        return self.add_vertex(copy.deepcopy(self.vertex(src)))

    def add_material(self, m: Material | None = None) -> int:
        self.m_list.append(Material() if m is None else copy.deepcopy(m))
        return len(self.m_list) - 1

    # --- marks -------------------------------------------------------------------------
    def mark_all_vertices(self, mark):
        for v in self.v_list:
            v.mark = mark

    def mark_all_tris(self, mark):
        for t in self.t_list:
            t.mark = mark

    def mark_all_materials(self, mark):
        for m in self.m_list:
            m.mark = mark

    # --- deletion ----------------------------------------------------------------------
    def delete_vertex(self, i):
        """Remove vertex i and renumber the corners above it. [AMBIG] Triangles that still
        use vertex i are deleted too (they cannot exist without it)."""
        self.vertex(i)
        self.t_list = [t for t in self.t_list if t.find_vertex(i) < 0]
        del self.v_list[i]
        for t in self.t_list:
            for corner in t.v:
                if corner.index > i:
                    corner.index -= 1

    def delete_tri(self, i):
        self.tri(i)
        del self.t_list[i]

    def delete_material(self, i):
        """Remove material i and renumber the triangles above it. [AMBIG] Triangles that
        used it get material -1 (none)."""
        self.material(i)
        del self.m_list[i]
        for t in self.t_list:
            if t.material == i:
                t.material = -1
            elif t.material > i:
                t.material -= 1

    def delete_unused_materials(self):
        used = {t.material for t in self.t_list}
        for i in reversed(range(len(self.m_list))):
            if i not in used:
                self.delete_material(i)

    def delete_marked_tris(self, mark):
        self.t_list = [t for t in self.t_list if t.mark != mark]

    def delete_degenerate_tris(self):
        self.t_list = [t for t in self.t_list if not t.is_degenerate()]

    def detach_all_faces(self):
        """New vertex list in which every vertex is used by exactly one triangle corner;
        unused vertices are dropped (14.4.3)."""
        old = self.v_list
        self.v_list = []
        for t in self.t_list:
            for corner in t.v:
                self.v_list.append(copy.deepcopy(old[corner.index]))
                corner.index = len(self.v_list) - 1

    # --- geometry ----------------------------------------------------------------------
    def transform_vertices(self, m):
        """Apply a 4x3 (or 4x4) row-vector matrix to the positions (``p @ M[:3] + M[3]``).
        [AMBIG] Normals are transformed too, by the inverse transpose, and renormalised."""
        m = np.asarray(m, dtype=np.float64)
        if m.shape not in ((4, 3), (4, 4)):
            raise ValueError(f"transform_vertices: expected a 4x3 or 4x4 matrix, got shape {m.shape}")
        linear, translation = m[:3, :3], m[3, :3]
        normal_matrix = np.linalg.inv(linear).T
        for v in self.v_list:
            v.p = np.asarray(v.p) @ linear + translation
            n = np.asarray(v.normal) @ normal_matrix
            length = np.linalg.norm(n)
            v.normal = n / length if length > 0 else n

    def _positions(self):
        return np.array([v.p for v in self.v_list], dtype=np.float64).reshape(-1, 3)

    def _indices(self):
        return np.array([[c.index for c in t.v] for t in self.t_list], dtype=np.int64).reshape(-1, 3)

    def compute_one_tri_normal(self, t):
        """Face normal (12.5.2) of triangle ``t`` (an index or a Tri); 0 if degenerate."""
        tri = self.tri(t) if isinstance(t, (int, np.integer)) else t
        corners = np.array([self.vertex(c.index).p for c in tri.v])
        tri.normal = face_normals(corners, np.array([[0, 1, 2]]))[0]
        return tri.normal

    def compute_tri_normals(self):
        normals = face_normals(self._positions(), self._indices())
        for t, n in zip(self.t_list, normals):
            t.normal = n

    def compute_vertex_normals(self):
        """Triangle normals first, then each vertex the average of its triangles' (14.2.2)."""
        self.compute_tri_normals()
        normals = vertex_normals(self._positions(), self._indices(), weighting="average")
        for v, n in zip(self.v_list, normals):
            v.normal = n

    # --- optimisation --------------------------------------------------------------------
    def optimize_vertex_order(self, remove_unused_vertices: bool):
        """Renumber vertices in order of first use by the triangles (cache friendly);
        unused vertices go to the end, or are dropped."""
        order, seen = [], set()
        for t in self.t_list:
            for c in t.v:
                if c.index not in seen:
                    seen.add(c.index)
                    order.append(c.index)
        if not remove_unused_vertices:
            order += [i for i in range(len(self.v_list)) if i not in seen]
        new_index = {old: new for new, old in enumerate(order)}
        self.v_list = [self.v_list[i] for i in order]
        for t in self.t_list:
            for c in t.v:
                c.index = new_index[c.index]

    def sort_tris_by_material(self):
        """Group triangles by material (stable)."""
        self.t_list.sort(key=lambda t: t.material)

    def weld_vertices(self, opt: OptimizationParameters):
        """Weld coincident vertices (14.4.2) ignoring uvs; vertices whose averaged normals
        differ by more than the edge-angle tolerance stay apart (sharp edges). Isolated
        vertices are removed first; welds never average positions; degenerate triangles
        made by the weld are deleted."""
        self.optimize_vertex_order(True)
        positions, indices = self._positions(), self._indices()
        normals = vertex_normals(positions, indices, weighting="average")
        rep = weld_map(positions, opt.coincident_vertex_tolerance, normals=normals,
                       min_normal_cos=opt.cos_of_edge_angle_tolerance)
        for t in self.t_list:
            for c in t.v:
                c.index = int(rep[c.index])
        self.delete_degenerate_tris()
        self.optimize_vertex_order(True)

    def copy_uvs_into_vertices(self):
        """Copy each corner's uv into its vertex, duplicating a vertex wherever triangles
        share it with different uvs."""
        owner = {}
        assigned = [False] * len(self.v_list)
        for t in self.t_list:
            for c in t.v:
                key = (c.index, c.u, c.v)
                if key in owner:
                    c.index = owner[key]
                    continue
                if not assigned[c.index]:
                    assigned[c.index] = True
                    target = c.index
                else:
                    target = self.dup_vertex(c.index)
                    assigned.append(True)
                vertex = self.v_list[target]
                vertex.u, vertex.v = c.u, c.v
                owner[key] = target
                c.index = target

    def optimize_for_rendering(self):
        """Everything above, in order: drop degenerate triangles, vertex normals (before
        the uv split, so seam copies share one normal), copy uvs into vertices, sort by
        material, reorder vertices by first use (dropping unused ones)."""
        self.delete_degenerate_tris()
        self.compute_vertex_normals()
        self.copy_uvs_into_vertices()
        self.sort_tris_by_material()
        self.optimize_vertex_order(True)

    # --- checks and conversion -------------------------------------------------------
    def validity_check(self, errors: list | None = None) -> bool:
        """Debug checks: corner indices in range, materials in range (or -1), finite
        positions. Messages are appended to ``errors`` when given."""
        found = []
        for k, t in enumerate(self.t_list):
            for c in t.v:
                if not 0 <= c.index < len(self.v_list):
                    found.append(f"triangle {k}: vertex index {c.index} outside [0, {len(self.v_list) - 1}]")
            if t.material != -1 and not 0 <= t.material < max(len(self.m_list), 1):
                found.append(f"triangle {k}: material {t.material} outside [0, {len(self.m_list) - 1}]")
        for k, v in enumerate(self.v_list):
            if not np.all(np.isfinite(v.p)):
                found.append(f"vertex {k}: position {v.p} is not finite")
        if errors is not None:
            errors.extend(found)
        return not found

    def to_trimesh(self) -> TriMesh:
        """Positions, per-vertex normals and uvs (call copy_uvs_into_vertices first)."""
        return TriMesh(self._positions(), self._indices(),
                       np.array([v.normal for v in self.v_list], dtype=np.float64).reshape(-1, 3),
                       np.array([[v.u, v.v] for v in self.v_list], dtype=np.float64).reshape(-1, 2))

    @classmethod
    def from_trimesh(cls, mesh: TriMesh) -> "EditTriMesh":
        """Vertices and triangles of ``mesh``; corner uvs from the vertex uvs."""
        edit = cls()
        uvs = mesh.uvs if mesh.uvs is not None else np.zeros((mesh.vertex_count, 2))
        normals = mesh.normals if mesh.normals is not None else np.zeros((mesh.vertex_count, 3))
        for p, n, (u, v) in zip(mesh.positions, normals, uvs):
            edit.v_list.append(Vertex(p.copy(), float(u), float(v), n.copy()))
        for tri in mesh.indices.tolist():
            edit.t_list.append(Tri([Vert(i, float(uvs[i, 0]), float(uvs[i, 1])) for i in tri]))
        return edit
