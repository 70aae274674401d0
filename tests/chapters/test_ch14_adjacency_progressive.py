"""14.1.2 constant-time adjacency (the half-edge structure, checked against the searching of
14.1.1's indexed mesh) and 14.4.5 progressive meshes (recorded collapses replayed both ways,
every level exact). Integer/topology results are exact; positions are compared bit for bit."""

import numpy as np
import pytest

from impl.mesh.collapse import decimate
from impl.mesh.generators import icosphere, plane, torus, uv_sphere
from impl.mesh.half_edge import HalfEdgeMesh
from impl.mesh.progressive import ProgressiveMesh
from impl.mesh.topology import boundary_edges, check_topology, euler_characteristic
from impl.mesh.weld import weld


def _meshes():
    return {"icosphere": (weld(icosphere(subdivisions=1), 1e-9), 2),
            "torus": (weld(torus(major_segments=12, minor_segments=8), 1e-9), 0),
            "plane": (plane(segments=(4, 3)), 1)}


def _brute_neighbour(tri, f, a, b):
    """14.1.1: search the triangle list for the other triangle with edge (a, b)."""
    others = [g for g in range(len(tri)) if g != f and a in tri[g] and b in tri[g]]
    return others[0] if others else -1


@pytest.mark.parametrize("name", ["icosphere", "torus", "plane"])
def test_half_edge_adjacency_equals_searching_the_triangle_list(name):
    mesh, chi = _meshes()[name]
    tri = mesh.indices.tolist()
    he = HalfEdgeMesh(mesh)
    for f, (a, b, c) in enumerate(tri):
        expect = [_brute_neighbour(tri, f, a, b), _brute_neighbour(tri, f, b, c), _brute_neighbour(tri, f, c, a)]
        assert he.face_neighbours(f).tolist() == expect
        for k, e in enumerate(he.face_edges[f]):
            assert sorted(he.edges[e].tolist()) == sorted((tri[f][k], tri[f][(k + 1) % 3]))
            assert f in he.faces_of_edge(e).tolist()
    undirected = {tuple(sorted((t[k], t[(k + 1) % 3]))) for t in tri for k in range(3)}
    assert {tuple(e) for e in he.edges.tolist()} == undirected
    open_edges = {tuple(sorted(e)) for e in boundary_edges(mesh.indices).tolist()}
    assert {tuple(he.edges[e]) for e in range(len(he.edges)) if he.is_boundary_edge(e)} == open_edges
    assert he.euler_characteristic() == chi == euler_characteristic(mesh.indices)


@pytest.mark.parametrize("name", ["icosphere", "torus", "plane"])
def test_vertex_fans_are_complete_and_in_rotational_order(name):
    mesh, _ = _meshes()[name]
    tri = mesh.indices
    he = HalfEdgeMesh(mesh)
    for v in range(mesh.vertex_count):
        fan = he.vertex_faces(v)
        assert sorted(fan) == sorted(np.flatnonzero((tri == v).any(1)).tolist())
        ring = he.vertex_neighbours(v)
        assert sorted(ring) == sorted(set(tri[(tri == v).any(1)].ravel().tolist()) - {v})
        for f, g in zip(fan, fan[1:]):            # consecutive triangles share an edge at v
            assert len(set(tri[f]) & set(tri[g])) == 2
        closed = len(ring) == len(fan)
        if closed:
            assert len(set(tri[fan[0]]) & set(tri[fan[-1]])) == 2


def test_half_edge_rejects_what_has_no_half_edge_structure():
    with pytest.raises(ValueError, match="more than 2 triangles"):
        HalfEdgeMesh([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(ValueError, match="same direction"):
        HalfEdgeMesh([[0, 1, 2], [0, 1, 3]])
    with pytest.raises(ValueError, match="degenerate"):
        HalfEdgeMesh([[0, 0, 2]])
    with pytest.raises(ValueError, match=r"\(F, 3\)"):
        HalfEdgeMesh([[0, 1]])


def test_half_edge_queries_are_array_reads():
    """Constant time: the triangle across an edge is twin[h] // 3, one read whatever the mesh
    size; the structure holds 3 half-edges per triangle and 1 start per vertex."""
    small, big = HalfEdgeMesh(weld(uv_sphere(rings=8, segments=16), 1e-9)), \
        HalfEdgeMesh(weld(uv_sphere(rings=64, segments=128), 1e-9))
    for he in (small, big):
        assert he.twin.shape == (3 * len(he.triangles),) and he.vertex_half_edge.shape == (he.vertex_count,)
        h = np.arange(3 * len(he.triangles))
        assert np.array_equal(he.twin[he.twin], h)                     # twin is an involution
        assert np.array_equal(he.origin[he.twin], he.destination(h))   # opposite directions


@pytest.fixture(scope="module")
def ball():
    return weld(uv_sphere(radius=1.0, rings=10, segments=20), 1e-9)


def test_progressive_mesh_replays_decimate_and_restores_the_full_mesh_exactly(ball):
    pm = ProgressiveMesh.build(ball, 30)
    ref = decimate(ball, 30)
    assert np.array_equal(pm.coarsest.indices, ref.indices) and np.array_equal(pm.coarsest.positions, ref.positions)
    assert pm.triangle_counts == list(range(ball.triangle_count, pm.coarsest.triangle_count - 1, -2))
    coarse = pm.set_level(len(pm))
    assert coarse.triangle_count == pm.coarsest.triangle_count
    full = pm.set_level(0)
    for attr in ("positions", "indices", "normals", "uvs"):
        assert np.array_equal(getattr(full, attr), getattr(ball, attr)), attr


def test_progressive_mesh_every_level_is_the_same_both_ways(ball):
    pm = ProgressiveMesh.build(ball, 30)
    down = [pm.mesh]
    while pm.level < len(pm):
        down.append(pm.coarsen())
    with pytest.raises(ValueError, match="coarsest"):
        pm.coarsen()
    for k in range(len(pm) - 1, -1, -1):
        m = pm.refine()
        assert np.array_equal(m.indices, down[k].indices) and np.array_equal(m.positions, down[k].positions), k
        assert euler_characteristic(m.indices) == 2 and not check_topology(m.positions, m.indices).problems
    with pytest.raises(ValueError, match="full mesh"):
        pm.refine()


def test_progressive_mesh_to_any_triangle_count(ball):
    pm = ProgressiveMesh.build(ball, 30)
    counts = pm.triangle_counts
    rng = np.random.default_rng(5)
    for n in rng.integers(0, ball.triangle_count + 10, 25).tolist() + [counts[-1], counts[0], 31]:
        m = pm.set_triangle_count(int(n))
        finer = [c for c in counts if c > m.triangle_count]
        if n >= counts[-1]:
            assert m.triangle_count <= n and (not finer or min(finer) > n)
        else:
            assert m.triangle_count == counts[-1]
        fresh = ProgressiveMesh(ball, pm.collapses).set_level(pm.level)    # random access = replay
        assert np.array_equal(m.indices, fresh.indices) and np.array_equal(m.positions, fresh.positions)
    with pytest.raises(ValueError, match="integer"):
        pm.set_triangle_count(-1)
    with pytest.raises(ValueError, match=r"\[0, "):
        pm.set_level(len(pm) + 1)
