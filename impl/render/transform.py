"""Model->world placement of a scene object (15.3.1, contract D):
``p_world = (p_model * scale) @ R + position`` with R the object->world rotation from
heading-pitch-bank (eq. 10.22) or from a quaternion (eq. 10.23); normals by the inverse
transpose ``diag(1/scale) @ R``; a mirroring placement (det < 0) flips the triangle winding.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix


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


@njit(cache=True, error_model="numpy")
def transform_vertices(positions, normals, linear, translation, normal_matrix, renormalise, view_clip,
                       out_world, out_normals, out_clip):
    """One pass over the vertices: ``world = p @ linear + translation``, ``clip = [world 1] @
    view_clip``, ``n_world = n @ normal_matrix`` (renormalised when asked; skipped when
    ``normals`` is empty)."""
    has_normals = normals.shape[0] == positions.shape[0]
    for v in range(positions.shape[0]):
        x, y, z = positions[v, 0], positions[v, 1], positions[v, 2]
        for c in range(3):
            out_world[v, c] = x * linear[0, c] + y * linear[1, c] + z * linear[2, c] + translation[c]
        wx, wy, wz = out_world[v, 0], out_world[v, 1], out_world[v, 2]
        for c in range(4):
            out_clip[v, c] = wx * view_clip[0, c] + wy * view_clip[1, c] + wz * view_clip[2, c] + view_clip[3, c]
        if has_normals:
            x, y, z = normals[v, 0], normals[v, 1], normals[v, 2]
            nx = x * normal_matrix[0, 0] + y * normal_matrix[1, 0] + z * normal_matrix[2, 0]
            ny = x * normal_matrix[0, 1] + y * normal_matrix[1, 1] + z * normal_matrix[2, 1]
            nz = x * normal_matrix[0, 2] + y * normal_matrix[1, 2] + z * normal_matrix[2, 2]
            if renormalise:
                length = math.sqrt(nx * nx + ny * ny + nz * nz)
                if length > 0.0:
                    nx, ny, nz = nx / length, ny / length, nz / length
                else:
                    nx = ny = nz = 0.0
            out_normals[v, 0], out_normals[v, 1], out_normals[v, 2] = nx, ny, nz


def model_to_world(obj, view_clip=None):
    """(world positions (V,3), world unit normals (V,3) or None, clip coordinates (V,4) or None,
    mirrored) of a scene object; clip coordinates when the world->clip matrix ``view_clip`` is
    given.

    ``mirrored`` is ``det(diag(scale) @ R) < 0``: the caller must reverse each triangle's index
    order so that front faces stay the outside (contract D)."""
    scale = np.broadcast_to(np.asarray(obj.scale, dtype=np.float64), (3,))
    if np.any(scale == 0.0):
        raise ValueError(f"object {obj.name!r}: expected a non-zero scale on every axis, got {scale}; "
                         f"use a small non-zero value")
    rot = object_rotation(obj)
    positions = np.ascontiguousarray(obj.positions, dtype=np.float64)
    has_normals = obj.normals is not None
    normals = np.ascontiguousarray(obj.normals, dtype=np.float64) if has_normals else np.zeros((0, 3))
    similarity = bool(np.all(np.abs(scale) == abs(scale[0])))
    # inverse transpose of diag(scale) @ R is diag(1/scale) @ R; for a similarity the
    # normals only rotate (and flip with the sign of the scale), so they stay unit
    normal_matrix = rot * (np.sign(scale) if similarity else 1.0 / scale)[:, None]
    world = np.empty_like(positions)
    out_normals = np.empty_like(normals)
    clip = np.empty((len(positions), 4))
    transform_vertices(positions, normals, np.ascontiguousarray(scale[:, None] * rot),
                       np.asarray(obj.position, dtype=np.float64), np.ascontiguousarray(normal_matrix),
                       not similarity, np.eye(4) if view_clip is None else np.ascontiguousarray(view_clip),
                       world, out_normals, clip)
    mirrored = bool(np.prod(np.sign(scale)) * np.linalg.det(rot) < 0)
    return world, (out_normals if has_normals else None), (clip if view_clip is not None else None), mirrored
