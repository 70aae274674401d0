"""Model->world placement of a scene object (15.3.1, contract D):
``p_world = (p_model * scale) @ R + position`` with R the object->world rotation from
heading-pitch-bank (eq. 10.22) or from a quaternion (eq. 10.23); normals by the inverse
transpose ``diag(1/scale) @ R``; a mirroring placement (det < 0) flips the triangle winding.
"""
from __future__ import annotations

import numpy as np

from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix


def euler_object_to_inertial(heading: float, pitch: float, bank: float) -> np.ndarray:
    """Eq. 10.22 (radians): M with ``v_inertial = v_object @ M``."""
    return np.asarray(object_to_inertial_matrix(heading, pitch, bank), dtype=np.float64)


def quaternion_matrix(q) -> np.ndarray:
    """Eq. 10.23: ``v @ M`` rotates v by the unit quaternion q = [w, x, y, z] (normalised here)."""
    q = np.asarray(q, dtype=np.float64)
    norm = np.linalg.norm(q)
    if not norm > 0.0:
        raise ValueError(f"quaternion: expected a non-zero [w, x, y, z], got {q}")
    return np.asarray(to_matrix(q / norm), dtype=np.float64)


def object_rotation(obj) -> np.ndarray:
    """The 3x3 object->world rotation of a scene object (identity when it has no orientation)."""
    if obj.quaternion is not None:
        return quaternion_matrix(obj.quaternion)
    if obj.orientation is not None:
        h, p, b = np.radians(np.asarray(obj.orientation, dtype=np.float64))
        return euler_object_to_inertial(h, p, b)
    return np.eye(3)


def model_to_world(obj) -> tuple[np.ndarray, np.ndarray | None, bool]:
    """(world positions (V,3), world unit normals (V,3) or None, mirrored) of a scene object.

    ``mirrored`` is ``det(diag(scale) @ R) < 0``: the caller must reverse each triangle's index
    order so that front faces stay the outside (contract D)."""
    scale = np.broadcast_to(np.asarray(obj.scale, dtype=np.float64), (3,))
    if np.any(scale == 0.0):
        raise ValueError(f"object {obj.name!r}: expected a non-zero scale on every axis, got {scale}")
    rot = object_rotation(obj)
    positions = (np.asarray(obj.positions, dtype=np.float64) * scale) @ rot + np.asarray(obj.position)
    normals = None
    if obj.normals is not None:
        normals = np.asarray(obj.normals, dtype=np.float64)
        if np.all(np.abs(scale) == abs(scale[0])):   # similarity: normals rotate, stay unit
            normals = normals @ (rot * np.sign(scale)[:, None])
        else:
            normals = (normals / scale) @ rot
            length = np.linalg.norm(normals, axis=1, keepdims=True)
            normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
    mirrored = bool(np.prod(np.sign(scale)) * np.linalg.det(rot) < 0)
    return positions, normals, mirrored
