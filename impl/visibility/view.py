"""The viewer of a visibility query: camera basis, world->clip matrix and screen mapping.

The matrices are the renderer's own (:mod:`impl.render.camera`, :mod:`impl.render.clip`), so culling
sees exactly the frustum the rasteriser clips against: the camera basis of the impl/__init__.py
conventions, the book's row-vector perspective matrix (15.3.3, eq. 15.4 / 15.5) with zoom_x =
1/tan(fov_x/2) and zoom_y = zoom_x * (W/H) * pixel_aspect (corrected 15.2.4), and the corrected eq.
15.6 screen mapping (y down, origin top-left).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from impl.render.camera import world_to_clip
from impl.render.screen import clip_to_screen as _clip_to_screen

__all__ = ["View", "view_from_camera", "clip_to_screen"]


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


def view_from_camera(camera, width: int, height: int) -> View:
    """Build the :class:`View` of ``camera`` (an :class:`impl.scene.model.Camera`) for a
    ``width`` x ``height`` window (15.3)."""
    eye, basis, matrix = world_to_clip(camera, width, height)
    return View(eye=eye, basis=basis, world_to_clip=matrix,
                clip_style=camera.clip_style, width=int(width), height=int(height))


def clip_to_screen(clip: np.ndarray, width: int, height: int) -> np.ndarray:
    """Corrected eq. 15.6 screen ``(x, y)`` of clip-space points ``(..., 4)`` with ``w > 0``
    (clip against the near plane first)."""
    return _clip_to_screen(clip, width, height)[..., :2]
