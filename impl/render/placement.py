"""Model->world placement of a scene object (15.3.1, the placement row of the impl/__init__.py
conventions):
``p_world = (p_model * scale) @ R + position`` with R the object->world rotation from
heading-pitch-bank (eq. 10.22) or from a quaternion (eq. 10.23); normals by the inverse
transpose ``diag(1/scale) @ R``; a mirroring placement (det < 0) flips the triangle winding.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from impl._kernel_cache import kernel_input
from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix
from impl.render.threads import runs


def object_rotations(objects) -> np.ndarray:
    """``(N, 3, 3)`` object->world rotations of scene objects: heading-pitch-bank (eq. 10.22) or
    a quaternion (eq. 10.23, normalised here), the identity when neither is set; one batched call
    per kind (the visibility structures place thousands of objects at once)."""
    rotations = np.broadcast_to(np.eye(3), (len(objects), 3, 3)).copy()
    euler = [k for k, o in enumerate(objects) if o.quaternion is None and o.orientation is not None]
    quats = [k for k, o in enumerate(objects) if o.quaternion is not None]
    if euler:
        hpb = np.radians(np.array([objects[k].orientation for k in euler], dtype=np.float64))
        rotations[euler] = object_to_inertial_matrix(hpb[:, 0], hpb[:, 1], hpb[:, 2])
    if quats:
        q = np.array([objects[k].quaternion for k in quats], dtype=np.float64)
        norm = np.linalg.norm(q, axis=1, keepdims=True)
        if not np.all(norm > 0.0):
            bad = objects[quats[int(np.flatnonzero(~(norm[:, 0] > 0.0))[0])]]
            raise ValueError(f"object {bad.name!r}: expected a non-zero quaternion [w, x, y, z], got "
                             f"{bad.quaternion}")
        rotations[quats] = to_matrix(q / norm)
    return rotations


def object_rotation(obj) -> np.ndarray:
    """The 3x3 object->world rotation of one scene object (see :func:`object_rotations`)."""
    return object_rotations([obj])[0]


@dataclass(frozen=True)
class Placements:
    """The model->world placement of N objects as arrays (15.3.1): ``linear = diag(scale) @ R``
    (rows act on row vectors), ``translation`` = position, ``normal_matrix`` = the inverse
    transpose ``diag(1/scale) @ R`` (for a similarity just ``diag(sign(scale)) @ R``: the normals
    only rotate and stay unit), ``renormalise`` where it is not a similarity, ``mirrored`` where
    ``det(diag(scale) @ R) < 0`` (the caller reverses those triangles' index order so that front
    faces stay the outside: the mirroring row of the impl/__init__.py conventions)."""
    linear: np.ndarray          # (N, 3, 3)
    translation: np.ndarray     # (N, 3)
    normal_matrix: np.ndarray   # (N, 3, 3)
    renormalise: np.ndarray     # (N,) bool
    mirrored: np.ndarray        # (N,) bool

    def take(self, order) -> "Placements":
        order = np.asarray(order, np.int64)
        return Placements(self.linear[order], self.translation[order], self.normal_matrix[order],
                          self.renormalise[order], self.mirrored[order])


def place_objects(objects) -> Placements:
    """:class:`Placements` of scene objects, batched (one rotation call per kind)."""
    n = len(objects)
    scale = np.array([np.broadcast_to(np.asarray(o.scale, dtype=np.float64), (3,)) for o in objects],
                     dtype=np.float64).reshape(n, 3)
    zero = np.flatnonzero(np.any(scale == 0.0, axis=1))
    if len(zero):
        bad = objects[int(zero[0])]
        raise ValueError(f"object {bad.name!r}: expected a non-zero scale on every axis, got "
                         f"{scale[zero[0]]}; use a small non-zero value")
    rot = object_rotations(objects)
    translation = np.array([np.asarray(o.position, dtype=np.float64) for o in objects],
                           dtype=np.float64).reshape(n, 3)
    similarity = np.all(np.abs(scale) == np.abs(scale[:, :1]), axis=1)
    factor = np.where(similarity[:, None], np.sign(scale), 1.0 / scale)
    mirrored = np.prod(np.sign(scale), axis=1) * np.linalg.det(rot) < 0 if n else np.zeros(0, bool)
    return Placements(np.ascontiguousarray(scale[:, :, None] * rot), translation,
                      np.ascontiguousarray(rot * factor[:, :, None]), ~similarity, mirrored)


@njit(cache=True, no_cfunc_wrapper=True, error_model="numpy", nogil=True)
def transform_vertices(positions, normals, vert_start, linear, translation, normal_matrix, renormalise,
                       view_clip, out_world, out_normals, out_clip, v_lo, v_hi, m, nm, t):
    """One pass over the vertices v_lo <= v < v_hi of many objects (object o owns the vertices
    ``vert_start[o]:vert_start[o + 1]``): ``world = p @ linear[o] + translation[o]``,
    ``clip = [world 1] @ view_clip``, ``n_world = n @ normal_matrix[o]`` (renormalised where
    asked; zero normals stay zero). ``m``, ``nm`` (3, 3) and ``t`` (3,): scratch (allocated by the
    caller: np.empty in a kernel costs compiles of its own)."""
    for o in range(vert_start.shape[0] - 1):
        if vert_start[o + 1] <= v_lo or vert_start[o] >= v_hi:
            continue
        for i in range(3):
            t[i] = translation[o, i]
            for j in range(3):
                m[i, j] = linear[o, i, j]
                nm[i, j] = normal_matrix[o, i, j]
        again = renormalise[o] != 0
        for v in range(max(vert_start[o], v_lo), min(vert_start[o + 1], v_hi)):
            x, y, z = positions[v, 0], positions[v, 1], positions[v, 2]
            for c in range(3):
                out_world[v, c] = x * m[0, c] + y * m[1, c] + z * m[2, c] + t[c]
            wx, wy, wz = out_world[v, 0], out_world[v, 1], out_world[v, 2]
            for c in range(4):
                out_clip[v, c] = wx * view_clip[0, c] + wy * view_clip[1, c] + wz * view_clip[2, c] + view_clip[3, c]
            x, y, z = normals[v, 0], normals[v, 1], normals[v, 2]
            nx = x * nm[0, 0] + y * nm[1, 0] + z * nm[2, 0]
            ny = x * nm[0, 1] + y * nm[1, 1] + z * nm[2, 1]
            nz = x * nm[0, 2] + y * nm[1, 2] + z * nm[2, 2]
            if again:
                length = math.sqrt(nx * nx + ny * ny + nz * nz)
                if length > 0.0:
                    nx, ny, nz = nx / length, ny / length, nz / length
                else:
                    nx = ny = nz = 0.0
            out_normals[v, 0], out_normals[v, 1], out_normals[v, 2] = nx, ny, nz


def _scratch():
    return np.empty((3, 3)), np.empty((3, 3)), np.empty(3)


def transform_objects(positions, normals, counts, placements: Placements, view_clip=None, pool=None, threads=1):
    """(world (V,3), world normals (V,3), clip (V,4)) of the concatenated model-space vertices of
    several objects (``counts[o]`` consecutive vertices per object of ``placements``); clip
    coordinates of ``view_clip`` (the identity when None). With a ``pool`` the vertices are
    split into ``threads`` runs transformed by its threads (the same values)."""
    positions = kernel_input(positions, np.float64)
    world = np.empty(positions.shape)
    out_normals = np.empty(positions.shape)
    clip = np.empty((len(positions), 4))
    args = (positions, kernel_input(normals, np.float64),
            kernel_input(np.concatenate([[0], np.cumsum(counts)]), np.int64), kernel_input(placements.linear),
            kernel_input(placements.translation), kernel_input(placements.normal_matrix),
            kernel_input(placements.renormalise, np.uint8),
            kernel_input(np.eye(4) if view_clip is None else view_clip, np.float64), world, out_normals, clip)
    n = len(positions)
    if pool is None or threads < 2:
        transform_vertices(*args, 0, n, *_scratch())
    else:
        list(pool.map(lambda r: transform_vertices(*args, r[0], r[1], *_scratch()), runs(n, threads)))
    return world, out_normals, clip


def model_to_world(obj, view_clip=None):
    """(world positions (V,3), world unit normals (V,3) or None, clip coordinates (V,4) or None,
    mirrored) of one scene object; clip coordinates when the world->clip matrix ``view_clip`` is
    given (see :class:`Placements` for ``mirrored``)."""
    place = place_objects([obj])
    normals = np.zeros((len(obj.positions), 3)) if obj.normals is None else obj.normals
    world, out_normals, clip = transform_objects(obj.positions, normals, [len(obj.positions)], place, view_clip)
    return (world, None if obj.normals is None else out_normals, None if view_clip is None else clip,
            bool(place.mirrored[0]))
