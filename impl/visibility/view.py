"""The viewer of a visibility query: camera basis, world->clip matrix and screen mapping.

The camera follows contract D (look-at or heading-pitch-bank, 15.3.2), the clip matrix is the
book's row-vector perspective matrix (15.3.3, eq. 15.3-15.5) with zoom_x = 1/tan(fov_x/2) and
zoom_y = zoom_x * (W/H) * pixel_aspect (corrected 15.2.4), and the screen mapping is the corrected
eq. 15.6 (y down, origin top-left).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from impl.math.euler import object_to_inertial_matrix

__all__ = ["View", "view_from_camera", "camera_basis", "clip_to_screen"]


@dataclass(frozen=True)
class View:
    """Everything a culling query needs to know about the viewer.

    ``world_to_clip`` is a 4x4 row-vector matrix: ``[x y z 1] @ world_to_clip = [xc yc zc w]``.
    """
    eye: np.ndarray                 # (3,)
    basis: np.ndarray               # (3, 3) rows: right, up, forward (camera->world rotation)
    world_to_clip: np.ndarray       # (4, 4)
    clip_style: str                 # "opengl" (near at z = -w) or "directx" (near at z = 0)
    width: int
    height: int
    near: float
    far: float


def camera_basis(camera) -> np.ndarray:
    """Rows right, up, forward of a :class:`impl.scene.model.Camera` (contract D)."""
    if camera.target is not None:
        forward = np.asarray(camera.target, float) - np.asarray(camera.position, float)
        forward = forward / np.linalg.norm(forward)
        up = np.asarray(camera.up if camera.up is not None else (0.0, 1.0, 0.0), float)
        right = np.cross(up, forward)
        right = right / np.linalg.norm(right)
        return np.stack([right, np.cross(forward, right), forward])
    heading, pitch, bank = np.radians(np.asarray(camera.orientation, float))
    return np.asarray(object_to_inertial_matrix(heading, pitch, bank), float)


def view_from_camera(camera, width: int, height: int) -> View:
    """Build the :class:`View` of ``camera`` for a ``width`` x ``height`` window (15.3)."""
    eye = np.asarray(camera.position, float)
    basis = camera_basis(camera)
    world_to_camera = np.eye(4)
    world_to_camera[:3, :3] = basis.T                # v_cam = (p - eye) @ basis.T
    world_to_camera[3, :3] = -eye @ basis.T
    zoom_x = 1.0 / np.tan(np.radians(camera.fov_x) / 2.0)
    zoom_y = zoom_x * (width / height) * camera.pixel_aspect
    n, f = float(camera.near), float(camera.far)
    camera_to_clip = np.zeros((4, 4))
    camera_to_clip[0, 0] = zoom_x
    camera_to_clip[1, 1] = zoom_y
    camera_to_clip[2, 3] = 1.0                       # w = camera z
    if camera.clip_style == "directx":               # eq. 15.5: near -> 0, far -> w
        camera_to_clip[2, 2] = f / (f - n)
        camera_to_clip[3, 2] = -n * f / (f - n)
    else:                                            # eq. 15.4: near -> -w, far -> w
        camera_to_clip[2, 2] = (f + n) / (f - n)
        camera_to_clip[3, 2] = -2.0 * n * f / (f - n)
    return View(eye=eye, basis=basis, world_to_clip=world_to_camera @ camera_to_clip,
                clip_style=camera.clip_style, width=int(width), height=int(height),
                near=n, far=f)


def clip_to_screen(clip: np.ndarray, width: int, height: int) -> np.ndarray:
    """Corrected eq. 15.6: ``x_s = (x/w + 1) W/2``, ``y_s = (1 - y/w) H/2`` (y down).

    ``clip`` is ``(..., 4)`` with ``w > 0`` (clip against the near plane first)."""
    clip = np.asarray(clip, float)
    w = clip[..., 3]
    return np.stack([(clip[..., 0] / w + 1.0) * (width / 2.0),
                     (1.0 - clip[..., 1] / w) * (height / 2.0)], axis=-1)
