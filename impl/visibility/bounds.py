"""World-space bounding volumes of scene objects (12.4, 16.1).

An object's world vertices are ``p_world = (p_model * scale) @ R + position`` (contract D),
so its AABB is the box of its transformed vertices (exact, unlike re-boxing a model-space box,
12.4.4), and its bounding sphere is centred on the box centre.
"""
from __future__ import annotations

import numpy as np

from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix

__all__ = ["object_rotation", "world_vertices", "object_boxes", "empty_boxes"]


def object_rotation(obj) -> np.ndarray:
    """The 3x3 object->world rotation of a scene object (heading-pitch-bank or quaternion)."""
    if obj.quaternion is not None:
        q = np.asarray(obj.quaternion, float)
        return np.asarray(to_matrix(q / np.linalg.norm(q)), float)
    if obj.orientation is not None:
        heading, pitch, bank = np.radians(np.asarray(obj.orientation, float))
        return np.asarray(object_to_inertial_matrix(heading, pitch, bank), float)
    return np.eye(3)


def world_vertices(obj) -> np.ndarray:
    """``(V, 3)`` world-space vertex positions of a scene object."""
    positions = np.asarray(obj.positions, float) * np.asarray(obj.scale, float)
    return positions @ object_rotation(obj) + np.asarray(obj.position, float)


def empty_boxes(count: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``count`` empty boxes (min = +inf, max = -inf: AABB3::empty with infinities)."""
    return np.full((count, 3), np.inf), np.full((count, 3), -np.inf)


def object_boxes(objects) -> tuple[np.ndarray, np.ndarray]:
    """World-space AABBs ``(N, 3), (N, 3)`` of a sequence of scene objects. An object without
    vertices gets an empty box (min > max), which every culling test rejects."""
    box_min, box_max = empty_boxes(len(objects))
    for k, obj in enumerate(objects):
        if len(obj.positions):
            verts = world_vertices(obj)
            box_min[k], box_max[k] = verts.min(axis=0), verts.max(axis=0)
    return box_min, box_max
