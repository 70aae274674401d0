"""World-space bounding volumes of scene objects (12.4, 16.1).

An object's world vertices are ``p_world = (p_model * scale) @ R + position`` (the placement row of
the impl/__init__.py conventions), so its AABB is the box of its transformed vertices (exact, unlike
re-boxing a model-space box, 12.4.4), and its bounding sphere is centred on the box centre.
"""
from __future__ import annotations

import numpy as np

from impl.render.placement import object_rotation, object_rotations

__all__ = ["world_vertices", "object_boxes"]


def world_vertices(obj, rotation=None) -> np.ndarray:
    """``(V, 3)`` world-space vertex positions of a scene object (``rotation``: precomputed)."""
    rotation = object_rotation(obj) if rotation is None else rotation
    positions = np.asarray(obj.positions, float) * np.asarray(obj.scale, float)
    return positions @ rotation + np.asarray(obj.position, float)


def object_boxes(objects) -> tuple[np.ndarray, np.ndarray]:
    """World-space AABBs ``(N, 3), (N, 3)`` of a sequence of scene objects. An object without
    vertices gets an empty box (min = +inf > max = -inf, AABB3::empty), which every culling test
    rejects."""
    box_min, box_max = np.full((len(objects), 3), np.inf), np.full((len(objects), 3), -np.inf)
    rotations = object_rotations(objects)
    for k, obj in enumerate(objects):
        if len(obj.positions):
            verts = world_vertices(obj, rotations[k])
            box_min[k], box_max[k] = verts.min(axis=0), verts.max(axis=0)
    return box_min, box_max
