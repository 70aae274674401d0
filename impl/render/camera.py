"""The camera (15.2): window, pixel aspect (eq. 15.1), zoom <-> field of view (eq. 15.2, with the
corrected zoom ratio of 15.2.4), the camera basis, the world->camera (view) matrix (15.3.2) and
the world->clip matrix (15.3.3).

Matrices are 4x4 homogeneous row-vector matrices: ``[x y z 1] @ M``.
"""
from __future__ import annotations

import math

import numpy as np

from impl.math.euler import object_to_inertial_matrix
from impl.render.clip import clip_matrix


def pixel_aspect(dev_phys: tuple[float, float], dev_res: tuple[float, float]) -> float:
    """Eq. 15.1: pixPhys_x / pixPhys_y = (devPhys_x / devPhys_y) * (devRes_y / devRes_x)."""
    (phys_x, phys_y), (res_x, res_y) = dev_phys, dev_res
    if min(phys_x, phys_y, res_x, res_y) <= 0:
        raise ValueError(f"pixel_aspect: expected positive device sizes and resolutions, got "
                         f"{dev_phys}, {dev_res}")
    return (phys_x / phys_y) * (res_y / res_x)


def zoom_from_fov(fov: float) -> float:
    """Eq. 15.2: zoom = 1 / tan(fov / 2) (fov in radians, 0 < fov < pi)."""
    if not 0.0 < fov < math.pi:
        raise ValueError(f"zoom_from_fov: expected 0 < fov < pi radians, got {fov}")
    return 1.0 / math.tan(fov / 2.0)


def fov_from_zoom(zoom: float) -> float:
    """Eq. 15.2 inverted: fov = 2 atan(1 / zoom) (radians)."""
    if not zoom > 0.0:
        raise ValueError(f"fov_from_zoom: expected zoom > 0, got {zoom}")
    return 2.0 * math.atan(1.0 / zoom)


def zoom_xy(fov_x_deg: float, width: int, height: int, pix_aspect: float = 1.0) -> tuple[float, float]:
    """(zoom_x, zoom_y) for a horizontal field of view in degrees.

    Corrected 15.2.4: zoom_x / zoom_y = winPhys_y / winPhys_x, so
    zoom_y = zoom_x * (winRes_x / winRes_y) * (pixPhys_x / pixPhys_y). (The book prints the
    inverse ratio, which squashes a sphere into an ellipse in a non-square window.)
    """
    zx = zoom_from_fov(math.radians(fov_x_deg))
    return zx, zx * (width / height) * pix_aspect


def camera_basis(camera) -> tuple[np.ndarray, np.ndarray]:
    """(eye, R): the camera position and the 3x3 camera object->world rotation whose rows are
    right, up, forward (the camera row of the impl/__init__.py conventions). Look-at:
    forward = normalize(target - eye), right = normalize(up x forward), up' = forward x right.
    Euler: eq. 10.22 from the fixture's heading/pitch/bank in degrees."""
    eye = np.asarray(camera.position, dtype=np.float64)
    if camera.orientation is not None:
        h, p, b = np.radians(np.asarray(camera.orientation, dtype=np.float64))
        return eye, object_to_inertial_matrix(h, p, b)
    up = np.array([0.0, 1.0, 0.0]) if camera.up is None else np.asarray(camera.up, dtype=np.float64)
    forward = np.asarray(camera.target, dtype=np.float64) - eye
    norm_f = np.linalg.norm(forward)
    right = np.cross(up, forward)
    norm_r = np.linalg.norm(right)
    if norm_f == 0.0 or norm_r == 0.0:
        raise ValueError(f"camera: expected a target distinct from the position and an up vector not "
                         f"parallel to the view direction, got position {eye}, target {camera.target}, "
                         f"up {up}; move the target or change up")
    forward = forward / norm_f
    right = right / norm_r
    return eye, np.stack([right, np.cross(forward, right), forward])


def view_matrix(eye: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """World->camera 4x4 (15.3.2): the inverse of [R 0; eye 1], i.e. [R^T 0; -eye R^T 1]."""
    m = np.eye(4)
    m[:3, :3] = basis.T
    m[3, :3] = -np.asarray(eye, dtype=np.float64) @ basis.T
    return m


def world_to_clip(camera, width: int, height: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(eye, R, M): the camera basis above and the 4x4 world->clip matrix ``M = view_matrix @
    clip_matrix`` (15.3.2-15.3.3, eq. 15.4 / 15.5) for a ``width`` x ``height`` window: the one
    frustum the rasteriser clips against and the visibility queries cull with."""
    eye, basis = camera_basis(camera)
    zoom_x, zoom_y = zoom_xy(camera.fov_x, width, height, camera.pixel_aspect)
    camera_to_clip = clip_matrix(zoom_x, zoom_y, float(camera.near), float(camera.far), camera.clip_style)
    return eye, basis, view_matrix(eye, basis) @ camera_to_clip
