"""Potentially visible sets by ID-buffer sampling (16.6.1).

For each cell (a room: the objects' ``group``) and each sample viewpoint in it, render object IDs
instead of colours with the object-id renderer it is given (``render_ids(scene)`` -> the
``object_id`` G-buffer of every object, see :func:`impl.visibility.select.render_object_ids`)
in the 6 directions of a cube (90 degree
views, so every direction from the viewpoint is covered) and collect the IDs found in the
``object_id`` G-buffer. The cell's own objects are implicit (always in its set).

Imperfect by nature (16.6.1): a viewpoint not sampled, or an object thinner than a sample pixel, can
be missed. Layered objects (transparent or blended, ``Material.layered``) never enter the ID
buffer (:data:`impl.scene.results.GBUFFER_CHANNELS`), so they are always kept.
"""
from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["CUBE_DIRECTIONS", "sample_ids", "compute_pvs"]

# View direction and up vector of each cube face.
CUBE_DIRECTIONS = (((1, 0, 0), (0, 1, 0)), ((-1, 0, 0), (0, 1, 0)), ((0, 0, 1), (0, 1, 0)),
                   ((0, 0, -1), (0, 1, 0)), ((0, 1, 0), (0, 0, 1)), ((0, -1, 0), (0, 0, 1)))


def sample_ids(scene, viewpoint, render_ids, resolution: int = 64) -> set[int]:
    """Object indices (0-based) seen from ``viewpoint`` in any direction (cube of ID renders
    made by ``render_ids(scene)``, which returns the 1-based object ids, 0 = background)."""
    found: set[int] = set()
    eye = np.asarray(viewpoint, float)
    image = dataclasses.replace(scene.image, width=int(resolution), height=int(resolution), ssaa=1)
    for direction, up in CUBE_DIRECTIONS:
        camera = dataclasses.replace(scene.camera, position=eye, target=eye + np.asarray(direction, float),
                                     up=np.asarray(up, float), orientation=None, fov_x=90.0,
                                     pixel_aspect=1.0)
        probe = dataclasses.replace(scene, camera=camera, image=image, visibility={})
        ids = render_ids(probe)
        found.update(int(i) - 1 for i in np.unique(ids) if i > 0)
    return found


def compute_pvs(scene, viewpoints: dict, render_ids, resolution: int = 64) -> dict[str, np.ndarray]:
    """PVS of each cell: ``{room: sorted object indices}`` = the room's own objects, every object
    seen from the room's sample ``viewpoints[room]`` (lists of points) in the ID renders of
    ``render_ids`` (see :func:`sample_ids`), and the transparent objects."""
    groups = [obj.group for obj in scene.objects]
    transparent = {k for k, obj in enumerate(scene.objects) if obj.material.layered}
    pvs = {}
    for room, points in viewpoints.items():
        if room not in groups:
            raise ValueError(f"pvs: expected a viewpoint room among the object groups "
                             f"{sorted(set(groups) - {''})}, got {room!r}")
        points = np.asarray(points, float).reshape(-1, 3)
        seen = {k for k, g in enumerate(groups) if g == room} | transparent
        for point in points:
            seen |= sample_ids(scene, point, render_ids, resolution)
        pvs[room] = np.array(sorted(seen), int)
    return pvs
