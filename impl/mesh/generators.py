"""Mesh generators used by the scene fixtures (chapter 14; conventions of 14.1.1 and 15.6).

Every generator returns a :class:`TriMesh` centred at the origin (unless said otherwise),
with triangles clockwise seen from outside in the left-handed frame (``cross(p1 - p0,
p2 - p0)`` points outward), unit vertex normals and uvs with the origin at the top-left.
Curved surfaces duplicate vertices along their uv seams (15.6); ``weld(mesh, 1e-9)``
turns the closed ones into closed manifolds.
"""

import numpy as np

from . import teapot_data as _teapot
from .normals import face_cross, vertex_normals
from .topology import repeats_a_vertex
from .trimesh import TriMesh
from .weld import delete_degenerate_triangles, weld_map


def _positive(name, value, integer=False, minimum=1):
    """Check a size (finite > 0) or a count (integer >= minimum); return it."""
    number = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if integer:
        ok = number and isinstance(value, (int, np.integer)) and value >= minimum
        kind = f"an integer >= {minimum}"
    else:
        ok = number and np.isfinite(value) and value > 0
        kind = "a finite number > 0"
    if not ok:
        raise ValueError(f"{name}: expected {kind}, got {value!r}")
    return value


def _pair(name, value):
    pair = np.broadcast_to(np.asarray(value, dtype=np.float64), (2,)) if np.ndim(value) == 0 \
        else np.asarray(value, dtype=np.float64)
    if pair.shape != (2,) or not np.all(np.isfinite(pair)) or np.any(pair <= 0):
        raise ValueError(f"{name}: expected a positive number or a pair of them, got {value!r}")
    return pair


def _grid_indices(columns, rows):
    """Triangles of a (columns+1) x (rows+1) vertex grid, vertex (i, j) = j*(columns+1) + i.

    With u (i) running right and v (j) running down as seen from the front, the
    triangles (a, b, c), (a, c, d) of the cell a=(i,j), b=(i+1,j), c=(i+1,j+1), d=(i,j+1)
    are clockwise from the front (the quad rule: cross(right, down) = toward the viewer).
    """
    i, j = np.meshgrid(np.arange(columns), np.arange(rows), indexing="xy")
    a = (j * (columns + 1) + i).ravel()
    b, c, d = a + 1, a + columns + 2, a + columns + 1
    # Interleaved per cell, row by row: a cache-friendly order (14.1.4).
    return np.stack([a, b, c, a, c, d], 1).reshape(-1, 3).astype(np.int32)


def _close_seam(values, columns, rows, along_v=False):
    """Make the u = 1 column (or v = 1 row) bit-identical to u = 0 (v = 0): exact seams."""
    grid = values.reshape(rows + 1, columns + 1, -1)
    if along_v:
        grid[-1] = grid[0]
    else:
        grid[:, -1] = grid[:, 0]
    return grid.reshape(values.shape)


def _uv_grid(columns, rows):
    u, v = np.meshgrid(np.linspace(0, 1, columns + 1), np.linspace(0, 1, rows + 1), indexing="xy")
    return u.ravel(), v.ravel()


def _quad_triangles(size=(1.0, 1.0)):
    _pair("size", size)
    return 2


def quad(size=(1.0, 1.0)):
    """Quad in the XY plane at z = 0, front face toward -z; uv (0,0) top-left (+y up, -x left)."""
    w, h = _pair("size", size) / 2
    positions = [[-w, h, 0], [w, h, 0], [w, -h, 0], [-w, -h, 0]]
    uvs = [[0, 0], [1, 0], [1, 1], [0, 1]]
    normals = np.tile([0.0, 0.0, -1.0], (4, 1))
    return TriMesh(positions, [[0, 1, 2], [0, 2, 3]], normals, uvs)


def _plane_segments(segments):
    pair = (segments, segments) if np.ndim(segments) == 0 else tuple(segments)
    if len(pair) != 2:
        raise ValueError(f"segments: expected an integer or a pair (nx, nz), got {segments!r}")
    return _positive("segments[0]", pair[0], integer=True), _positive("segments[1]", pair[1], integer=True)


def _plane_triangles(size=(1.0, 1.0), segments=(1, 1)):
    _pair("size", size)
    nx, nz = _plane_segments(segments)
    return 2 * int(nx) * int(nz)


def plane(size=(1.0, 1.0), segments=(1, 1)):
    """Grid in the XZ plane at y = 0, front face +y; u grows with +x, v with -z."""
    sx, sz = _pair("size", size)
    nx, nz = _plane_segments(segments)
    u, v = _uv_grid(nx, nz)
    positions = np.stack([(u - 0.5) * sx, np.zeros_like(u), (0.5 - v) * sz], 1)
    normals = np.tile([0.0, 1.0, 0.0], (len(u), 1))
    return TriMesh(positions, _grid_indices(nx, nz), normals, np.stack([u, v], 1))


def _box_half(size):
    try:
        half = np.asarray(size, dtype=np.float64) / 2
    except (TypeError, ValueError):
        half = np.full(2, np.nan)
    if half.shape not in ((), (3,)) or not np.all(np.isfinite(half)) or np.any(half <= 0):
        raise ValueError(f"size: expected a positive number or (sx, sy, sz), got {size!r}")
    return np.broadcast_to(half, (3,))


def _box_triangles(size=1.0):
    _box_half(size)
    return 12


def box(size=1.0):
    """Axis-aligned box, 24 vertices (4 per face, detached), face normals, uv square per face."""
    half = _box_half(size)
    x, y, z = np.eye(3)
    # (outward normal, right, down) as seen by a viewer outside the face: cross(right, down) = n.
    faces = [(-z, x, -y), (z, -x, -y), (x, z, -y), (-x, -z, -y), (y, x, -z), (-y, -x, -z)]
    positions, normals, uvs, indices = [], [], [], []
    for k, (n, right, down) in enumerate(faces):
        centre, r, d = n * half, right * half, down * half
        positions += [centre - r - d, centre + r - d, centre + r + d, centre - r + d]
        normals += [n] * 4
        uvs += [[0, 0], [1, 0], [1, 1], [0, 1]]
        indices += [[4 * k, 4 * k + 1, 4 * k + 2], [4 * k, 4 * k + 2, 4 * k + 3]]
    return TriMesh(positions, indices, normals, uvs)


def _sphere_triangles(radius=1.0, rings=16, segments=32):
    _positive("radius", radius)
    _positive("rings", rings, integer=True, minimum=2)
    _positive("segments", segments, integer=True, minimum=3)
    return 2 * int(rings) * int(segments)


def uv_sphere(radius=1.0, rings=16, segments=32):
    """Latitude-longitude sphere; v = 0 at the north pole (+y), u grows toward +x on the
    -z side; a seam column of duplicated vertices at u = 0 / 1, one pole vertex per segment
    (with the u of its triangle's middle)."""
    _sphere_triangles(radius, rings, segments)
    u, v = _uv_grid(segments, rings)
    theta, phi = np.pi * v, 2 * np.pi * u
    normals = np.stack([np.sin(theta) * np.cos(phi), np.cos(theta), np.sin(theta) * np.sin(phi)], 1)
    # Pole rows: exact poles with the normal straight up / down.
    normals[v == 0] = [0, 1, 0]
    normals[v == 1] = [0, -1, 0]
    normals = _close_seam(normals, segments, rings)
    positions = radius * normals
    u = np.where(v == 0, u + 0.5 / segments, np.where(v == 1, u - 0.5 / segments, u))
    return _drop_degenerate(TriMesh(positions, _grid_indices(segments, rings), normals, np.stack([u, v], 1)))


def _drop_degenerate(mesh):
    """Delete grid triangles that collapse at a pole (two corners at the same point)."""
    p = mesh.positions[mesh.indices]
    keep = ~(np.all(p[:, 0] == p[:, 1], 1) | np.all(p[:, 1] == p[:, 2], 1) | np.all(p[:, 0] == p[:, 2], 1))
    return TriMesh(mesh.positions, mesh.indices[keep], mesh.normals, mesh.uvs).remove_unused_vertices()


def _disc(y, radius, segments, up):
    """Cap disc at height y facing +y (up) or -y; returns (positions, normals, uvs, indices)."""
    phi = 2 * np.pi * np.arange(segments + 1) / segments
    ring = np.stack([radius * np.cos(phi), np.full_like(phi, y), radius * np.sin(phi)], 1)
    positions = np.vstack([[0.0, y, 0.0], ring[:-1]])
    sign = 1.0 if up else -1.0
    normals = np.tile([0.0, sign, 0.0], (segments + 1, 1))
    uvs = np.stack([0.5 + 0.5 * positions[:, 0] / radius, 0.5 - sign * 0.5 * positions[:, 2] / radius], 1)
    k = np.arange(segments)
    nxt = (k + 1) % segments + 1
    indices = np.stack([np.zeros_like(k), nxt, k + 1] if up else [np.zeros_like(k), k + 1, nxt], 1)
    return positions, normals, uvs, indices


def _merge(parts):
    positions, normals, uvs, indices, offset = [], [], [], [], 0
    for p, n, t, i in parts:
        positions.append(p), normals.append(n), uvs.append(t), indices.append(np.asarray(i) + offset)
        offset += len(p)
    return TriMesh(np.vstack(positions), np.vstack(indices), np.vstack(normals), np.vstack(uvs))


def _cylinder_triangles(radius=1.0, height=2.0, segments=32):
    _positive("radius", radius), _positive("height", height)
    return 4 * int(_positive("segments", segments, integer=True, minimum=3))


def cylinder(radius=1.0, height=2.0, segments=32):
    """Cylinder along y from -height/2 to height/2 with flat caps (hard edges: the caps have
    their own vertices); the side's u wraps around like ``uv_sphere``, v = 0 at the top."""
    _cylinder_triangles(radius, height, segments)
    u, v = _uv_grid(segments, 1)
    phi = 2 * np.pi * u
    normals = _close_seam(np.stack([np.cos(phi), np.zeros_like(phi), np.sin(phi)], 1), segments, 1)
    positions = normals * radius + np.stack([0 * u, height / 2 - v * height, 0 * u], 1)
    side = (positions, normals, np.stack([u, v], 1), _grid_indices(segments, 1))
    return _merge([side, _disc(height / 2, radius, segments, True), _disc(-height / 2, radius, segments, False)])


def _cone_triangles(radius=1.0, height=2.0, segments=32):
    _positive("radius", radius), _positive("height", height)
    return 2 * int(_positive("segments", segments, integer=True, minimum=3))


def cone(radius=1.0, height=2.0, segments=32):
    """Cone along y: apex at +height/2, base disc at -height/2. The side has one apex vertex
    per segment (normal of the slant at the segment's middle) so Gouraud shading is smooth."""
    _cone_triangles(radius, height, segments)
    slant = np.hypot(radius, height)
    k = np.arange(segments + 1)
    phi_base = 2 * np.pi * k / segments
    phi_apex = 2 * np.pi * (k[:-1] + 0.5) / segments

    def slant_normal(phi):
        return np.stack([height * np.cos(phi), np.full_like(phi, radius), height * np.sin(phi)], 1) / slant

    base = np.stack([radius * np.cos(phi_base), np.full_like(phi_base, -height / 2), radius * np.sin(phi_base)], 1)
    base[-1] = base[0]
    apex = np.tile([0.0, height / 2, 0.0], (segments, 1))
    positions = np.vstack([apex, base])
    normals = np.vstack([slant_normal(phi_apex), slant_normal(phi_base)])
    normals[-1] = normals[segments]
    uvs = np.vstack([np.stack([(k[:-1] + 0.5) / segments, np.zeros(segments)], 1),
                     np.stack([k / segments, np.ones(segments + 1)], 1)])
    s = np.arange(segments)
    side = (positions, normals, uvs, np.stack([s, segments + s + 1, segments + s], 1))
    return _merge([side, _disc(-height / 2, radius, segments, False)])


def _torus_triangles(major_radius=1.0, minor_radius=0.25, major_segments=32, minor_segments=16):
    _positive("major_radius", major_radius), _positive("minor_radius", minor_radius)
    return 2 * int(_positive("major_segments", major_segments, integer=True, minimum=3)) * int(
        _positive("minor_segments", minor_segments, integer=True, minimum=3))


def torus(major_radius=1.0, minor_radius=0.25, major_segments=32, minor_segments=16):
    """Torus around the y axis; u follows the major circle like ``uv_sphere``, v the tube
    from its top (v = 0 at the outer top, going outward and down)."""
    _torus_triangles(major_radius, minor_radius, major_segments, minor_segments)
    u, v = _uv_grid(major_segments, minor_segments)
    phi, psi = 2 * np.pi * u, np.pi / 2 - 2 * np.pi * v
    normals = np.stack([np.cos(psi) * np.cos(phi), np.sin(psi), np.cos(psi) * np.sin(phi)], 1)
    normals = _close_seam(_close_seam(normals, major_segments, minor_segments), major_segments, minor_segments, True)
    ring = _close_seam(np.stack([np.cos(phi), 0 * phi, np.sin(phi)], 1) * major_radius, major_segments, minor_segments)
    positions = ring + minor_radius * normals
    return TriMesh(positions, _grid_indices(major_segments, minor_segments), normals, np.stack([u, v], 1))


def _icosahedron():
    t = (1 + 5 ** 0.5) / 2
    p = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], float)
    f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
                  [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
                  [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]])
    return p / np.linalg.norm(p, axis=1, keepdims=True), f


def _orient_outward(positions, indices):
    """Flip triangles of a star-shaped (about the origin) mesh whose normal points inward."""
    inward = np.einsum("ij,ij->i", face_cross(positions, indices), positions[indices].sum(1)) < 0
    indices = indices.copy()
    indices[inward] = indices[inward][:, ::-1]
    return indices


def _icosphere_triangles(radius=1.0, subdivisions=2):
    _positive("radius", radius)
    return 20 * 4 ** int(_positive("subdivisions", subdivisions, integer=True, minimum=0))


def icosphere(radius=1.0, subdivisions=2):
    """Subdivided icosahedron (each level splits a triangle into 4), projected on the sphere.
    Spherical uvs as ``uv_sphere``; vertices are duplicated along the u seam and per pole.
    Triangles crossing the seam keep u continuous by running past 1 (sample with repeat)."""
    _icosphere_triangles(radius, subdivisions)
    positions, faces = _icosahedron()
    for _ in range(subdivisions):
        edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = positions[unique].mean(1)
        positions = np.vstack([positions, mid / np.linalg.norm(mid, axis=1, keepdims=True)])
        m = inverse.ravel().reshape(3, -1).T + len(positions) - len(unique)
        a, b, c = faces.T
        faces = np.concatenate([np.stack([a, m[:, 0], m[:, 2]], 1), np.stack([m[:, 0], b, m[:, 1]], 1),
                                np.stack([m[:, 2], m[:, 1], c], 1), m])
    faces = _orient_outward(positions, faces)
    # Per-corner spherical uvs, then fix the seam and the poles, then weld equal corners.
    n = positions[faces]
    u = np.mod(np.arctan2(n[..., 2], n[..., 0]) / (2 * np.pi), 1.0)
    v = np.arccos(np.clip(n[..., 1], -1, 1)) / np.pi
    wrap = (u.max(1) - u.min(1)) > 0.5
    u[wrap] = np.where(u[wrap] < 0.5, u[wrap] + 1, u[wrap])
    pole = np.abs(n[..., 1]) > 1 - 1e-12
    others = np.where(pole, np.nan, u)
    u = np.where(pole, np.nanmean(others, axis=1, keepdims=True), u)
    corner_normals = n.reshape(-1, 3)
    corner_uvs = np.stack([u, v], -1).reshape(-1, 2)
    rep = weld_map(corner_normals, 1e-12, uvs=corner_uvs)
    mesh = TriMesh(corner_normals * radius, rep.reshape(-1, 3), corner_normals, corner_uvs)
    return mesh.remove_unused_vertices()


def _teapot_triangles(subdivisions=8):
    return 64 * int(_positive("subdivisions", subdivisions, integer=True)) ** 2


def teapot(subdivisions=8):
    """The Utah teapot (Newell's 32 Bezier patches, 306 control points, ``impl.mesh.teapot_data``)
    in its own units (body radius 2, height 3.15), y-up, base at y = 0, spout toward +x.

    Each patch is tessellated into ``subdivisions x subdivisions`` quads; triangles that
    collapse at the poles are removed; coincident vertices are welded where their uvs agree
    (uvs are per part: u around, v down each part's patch grid, not mirrored from outside).
    Vertex normals are the angle-weighted average over *all* coincident corners, so
    shading is smooth across patch seams and at the poles.
    """
    _teapot_triangles(subdivisions)
    n = subdivisions
    grid = _teapot.evaluate_patches(n)                       # (32, n+1, n+1, 3) z-up
    positions = grid[..., [0, 2, 1]].reshape(-1, 3)          # z-up -> y-up (x, z, y)
    s = np.linspace(0, 1, n + 1)
    uvs = np.zeros((32, n + 1, n + 1, 2))
    for first, around, bands in _teapot.PARTS.values():
        for band in range(bands):
            for k in range(around):
                p = first + band * around + k
                uvs[p, :, :, 0] = 1.0 - (k + s[None, :]) / around   # u to the right seen from outside
                uvs[p, :, :, 1] = (band + s[:, None]) / bands
    uvs = uvs.reshape(-1, 2)
    # Patch rows i run down the profile (v) and columns j around (u): grid cell layout.
    cell = _grid_indices(n, n)
    indices = (cell[None] + (np.arange(32) * (n + 1) ** 2)[:, None, None]).reshape(-1, 3)
    # With rows down the profile and columns around, Newell's patches face inward under
    # this winding rule (the frame change x, y, z -> x, z, y mirrors): reverse every triangle.
    indices = indices[:, ::-1]
    tolerance = 1e-9 * np.ptp(positions, axis=0).max()
    by_position = weld_map(positions, tolerance)
    positions = positions[by_position]                       # seam copies bit-identical: no cracks
    welded = by_position[indices]
    area2 = np.linalg.norm(face_cross(positions, welded), axis=1)
    indices = indices[~repeats_a_vertex(welded) & (area2 > tolerance**2)]
    normals = vertex_normals(positions, by_position[indices], weighting="angle")[by_position]
    by_uv = weld_map(positions, tolerance, uvs=uvs)
    mesh = TriMesh(positions, by_uv[indices], normals, uvs)
    mesh = delete_degenerate_triangles(mesh).remove_unused_vertices()
    mesh.positions[:, 1] -= mesh.positions[:, 1].min()
    return mesh


#: generator name -> its argument checks, returning the triangles it makes (an upper bound:
#: before pole and seam triangles are dropped) without building anything.
_TRIANGLE_COUNTS = {"box": _box_triangles, "plane": _plane_triangles, "quad": _quad_triangles,
                    "sphere": _sphere_triangles, "icosphere": _icosphere_triangles,
                    "cylinder": _cylinder_triangles, "cone": _cone_triangles, "torus": _torus_triangles,
                    "teapot": _teapot_triangles}


def triangle_count(kind, **params):
    """Triangles ``GENERATORS[kind](**params)`` would make (at most), checking ``params`` as the
    generator does (ValueError / TypeError), without building the mesh: callers compare it with
    a size limit first (icosphere: 20 * 4^subdivisions, teapot: 64 * subdivisions^2, ...)."""
    return _TRIANGLE_COUNTS[kind](**params)


GENERATORS = {
    "box": box,
    "plane": plane,
    "quad": quad,
    "sphere": uv_sphere,
    "icosphere": icosphere,
    "cylinder": cylinder,
    "cone": cone,
    "torus": torus,
    "teapot": teapot,
}

__all__ = ["GENERATORS", "triangle_count", "box", "cone", "cylinder", "icosphere", "plane", "quad", "teapot", "torus",
           "uv_sphere"]
