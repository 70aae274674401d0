"""Edge collapse and its inverse, the vertex split (14.4.4), and decimation (14.4.5).

Collapsing edge (keep, gone) moves ``keep`` to the new position, replaces ``gone`` by
``keep`` everywhere, deletes the triangles that shared the edge (2 in a closed mesh) and
the now isolated vertex ``gone`` (indices above it shift down): v - 1, e - 3, f - 2, so
Euler's v - e + f is unchanged. Decimation (Hoppe: edge collapses alone) picks edges by
the quadric error metric of Garland and Heckbert and refuses collapses that would make
the mesh non-manifold (link condition) or flip a triangle.
"""

import heapq
from bisect import bisect_left
from dataclasses import dataclass

import numpy as np

from .normals import face_normals
from .trimesh import TriMesh


@dataclass
class CollapseRecord:
    """Everything :func:`vertex_split` needs to undo one :func:`collapse_edge`."""

    keep: int
    gone: int
    keep_position: np.ndarray
    gone_vertex: tuple            # (position, normal or None, uv or None) of the removed vertex
    changed: np.ndarray           # triangle ids (in the collapsed mesh) whose 'gone' became 'keep'
    changed_slots: np.ndarray     # the corner (0..2) that changed in each
    removed: np.ndarray           # original ids of the deleted triangles
    removed_rows: np.ndarray      # their original (F,3) rows


def collapse_edge(mesh: TriMesh, keep: int, gone: int, position=None):
    """Collapse the edge (keep, gone) into ``keep`` (at ``position``, default the midpoint).

    Returns ``(new_mesh, record)``; ``ValueError`` if the two vertices share no triangle.
    """
    i = mesh.indices
    count = mesh.vertex_count
    if not (0 <= keep < count and 0 <= gone < count) or keep == gone:
        raise ValueError(f"collapse_edge: expected two distinct vertex indices in [0, {count - 1}], "
                         f"got {keep} and {gone}")
    has_keep, has_gone = (i == keep).any(1), (i == gone).any(1)
    shared = has_keep & has_gone
    if not shared.any():
        raise ValueError(f"collapse_edge: vertices {keep} and {gone} are not joined by an edge")
    removed = np.flatnonzero(shared)
    positions = mesh.positions.copy()
    keep_position = positions[keep].copy()
    positions[keep] = (positions[keep] + positions[gone]) / 2 if position is None else position
    survivors = i[~shared].copy()
    changed, slots = np.nonzero(survivors == gone)
    survivors[changed, slots] = keep
    survivors -= (survivors > gone)
    gone_vertex = (mesh.positions[gone].copy(),
                   None if mesh.normals is None else mesh.normals[gone].copy(),
                   None if mesh.uvs is None else mesh.uvs[gone].copy())
    keep_mask = np.ones(count, dtype=bool)
    keep_mask[gone] = False
    new = TriMesh(positions[keep_mask], survivors,
                  None if mesh.normals is None else mesh.normals[keep_mask],
                  None if mesh.uvs is None else mesh.uvs[keep_mask])
    record = CollapseRecord(keep, gone, keep_position, gone_vertex, changed, slots, removed, i[shared].copy())
    return new, record


def vertex_split(mesh: TriMesh, record: CollapseRecord) -> TriMesh:
    """Undo :func:`collapse_edge` exactly (the vertex split of 14.4.4, 15.7.1)."""
    gone = record.gone
    indices = mesh.indices.astype(np.int64)
    indices += indices >= gone
    keep = record.keep
    indices[record.changed, record.changed_slots] = gone
    position, normal, uv = record.gone_vertex
    positions = np.insert(mesh.positions, gone, position, axis=0)
    positions[keep] = record.keep_position
    normals = None if mesh.normals is None else np.insert(mesh.normals, gone, normal, axis=0)
    uvs = None if mesh.uvs is None else np.insert(mesh.uvs, gone, uv, axis=0)
    for tri, row in sorted(zip(record.removed.tolist(), record.removed_rows.tolist())):
        indices = np.insert(indices, tri, row, axis=0)
    return TriMesh(positions, indices, normals, uvs)


def _plane_quadrics(positions, indices):
    n = face_normals(positions, indices)
    d = -np.einsum("ij,ij->i", n, positions[indices[:, 0]])
    plane = np.hstack([n, d[:, None]])
    face_q = plane[:, :, None] * plane[:, None, :]
    q = np.zeros((len(positions), 4, 4))
    for k in range(3):
        np.add.at(q, indices[:, k], face_q)
    return q


def decimate(mesh: TriMesh, target_triangles: int) -> TriMesh:
    """Collapse edges (cheapest quadric error first) until at most ``target_triangles``
    remain or no legal collapse is left. Boundary vertices stay put; the result stays
    manifold and consistently wound if the input was. Normals are not recomputed;
    the attributes of the kept vertex survive (14.4.5)."""
    positions, indices, alive, _ = _decimation(mesh, target_triangles)
    result = TriMesh(positions, indices[alive], mesh.normals, mesh.uvs)
    return result.remove_unused_vertices()


def collapse_sequence(mesh: TriMesh, target_triangles: int = 0) -> list[tuple[int, int, np.ndarray]]:
    """The collapses :func:`decimate` makes, in order, as ``(keep, gone, position)`` in the
    numbering of the mesh each is applied to (``collapse_edge`` deletes ``gone`` and shifts the
    indices above it): replaying them with :func:`collapse_edge` from ``mesh`` reproduces the
    decimated mesh (14.4.5: "record the collapses offline and replay them")."""
    _, _, _, log = _decimation(mesh, target_triangles)
    present = list(range(mesh.vertex_count))        # original ids still in the mesh, sorted
    out = []
    for a, b, p in log:
        ka, kb = bisect_left(present, a), bisect_left(present, b)
        out.append((ka, kb, p))
        del present[kb]
    return out


def _decimation(mesh: TriMesh, target_triangles: int):
    """decimate's state: (positions, indices, alive triangles, [(keep, gone, position)] in
    original vertex ids)."""
    if not isinstance(target_triangles, (int, np.integer)) or target_triangles < 0:
        raise ValueError(f"target_triangles: expected an integer >= 0, got {target_triangles!r}")
    positions = mesh.positions.copy()
    indices = mesh.indices.astype(np.int64).copy()
    alive = np.ones(len(indices), dtype=bool)
    tris_of = [set() for _ in range(len(positions))]
    for t, tri in enumerate(indices.tolist()):
        for v in tri:
            tris_of[v].add(t)
    quadric = _plane_quadrics(positions, indices)
    edge_use = {}
    for tri in indices.tolist():
        for k in range(3):
            e = tuple(sorted((tri[k], tri[(k + 1) % 3])))
            edge_use[e] = edge_use.get(e, 0) + 1
    boundary = np.zeros(len(positions), dtype=bool)
    for (a, b), uses in edge_use.items():
        if uses != 2:
            boundary[[a, b]] = True
    version = np.zeros(len(positions), dtype=np.int64)

    def cost(a, b):
        q = quadric[a] + quadric[b]
        candidates = np.ones((3, 4))
        candidates[0, :3], candidates[1, :3] = positions[a], positions[b]
        candidates[2, :3] = (positions[a] + positions[b]) / 2
        errors = np.einsum("ki,ij,kj->k", candidates, q, candidates)
        k = int(np.argmin(errors))
        return float(errors[k]), candidates[k, :3].copy()

    heap = []

    def push(a, b):
        if boundary[a] or boundary[b]:
            return
        error, _ = cost(a, b)
        heapq.heappush(heap, (error, a, b, version[a], version[b]))

    for a, b in edge_use:
        push(a, b)

    def neighbours(v):
        return {u for t in tris_of[v] for u in indices[t]} - {v}

    def legal(a, b, p):
        shared = tris_of[a] & tris_of[b]
        if len(shared) != 2:
            return False
        opposite = {u for t in shared for u in indices[t]} - {a, b}
        around_a, around_b = neighbours(a), neighbours(b)
        if around_a & around_b != opposite:
            return False                                   # link condition (keeps a manifold)
        if len(around_a | around_b) - 2 < 3 or any(len(neighbours(o)) <= 3 for o in opposite):
            return False                                   # would fold a tetrahedron flat
        moving = np.array(sorted((tris_of[a] | tris_of[b]) - shared))
        corners = positions[indices[moving]]
        before = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        corners[(indices[moving] == a) | (indices[moving] == b)] = p
        after = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        return bool(np.all(np.einsum("ij,ij->i", before, after) > 0))   # no flipped triangle

    triangles = int(alive.sum())
    log = []
    while triangles > target_triangles and heap:
        error, a, b, va, vb = heapq.heappop(heap)
        if va != version[a] or vb != version[b] or not tris_of[a] or not tris_of[b]:
            continue
        if not (tris_of[a] & tris_of[b]):
            continue
        _, p = cost(a, b)
        if not legal(a, b, p):
            continue
        shared = tris_of[a] & tris_of[b]
        for t in shared:
            alive[t] = False
            for v in indices[t]:
                tris_of[v].discard(t)
        for t in tris_of[b]:
            indices[t][indices[t] == b] = a
            tris_of[a].add(t)
        tris_of[b] = set()
        positions[a] = p
        log.append((a, b, p.copy()))
        quadric[a] += quadric[b]
        triangles -= len(shared)
        version[a] += 1                   # only the edges at a changed cost
        version[b] += 1
        for u in neighbours(a):
            push(a, u) if a < u else push(u, a)
    return positions, indices, alive, log
