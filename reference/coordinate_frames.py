"""Camera basis and model->world transforms, written from the book (independent of impl.math).

Row vectors, left-handed frame (book 7.1.8, 8.2.2). Angles arrive in degrees, as in fixtures.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def euler_object_to_world(heading_pitch_bank_deg) -> np.ndarray:
    """Eq. 10.22: M_object->inertial = Rz(b) Rx(p) Ry(h) for heading, pitch, bank (degrees);
    ``v_world = v_object @ M`` and row i is the image of basis vector i."""
    h, p, b = np.radians(np.asarray(heading_pitch_bank_deg, np.float64))
    ch, sh, cp, sp, cb, sb = np.cos(h), np.sin(h), np.cos(p), np.sin(p), np.cos(b), np.sin(b)
    return np.array([
        [ch * cb + sh * sp * sb, sb * cp, -sh * cb + ch * sp * sb],
        [-ch * sb + sh * sp * cb, cb * cp, sb * sh + ch * sp * cb],
        [sh * cp, -sp, ch * cp],
    ])


def quaternion_matrix(q) -> np.ndarray:
    """Eq. 10.23: the matrix with ``v @ M`` = v rotated by the unit quaternion q = [w, x, y, z]
    (normalised here, since fixtures round their numbers)."""
    q = np.asarray(q, np.float64)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or norm == 0.0:
        raise ValueError(f"quaternion: expected a non-zero [w, x, y, z], got {q.tolist()}")
    w, x, y, z = q / norm
    return np.array([
        [1 - 2 * y * y - 2 * z * z, 2 * x * y + 2 * w * z, 2 * x * z - 2 * w * y],
        [2 * x * y - 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z + 2 * w * x],
        [2 * x * z + 2 * w * y, 2 * y * z - 2 * w * x, 1 - 2 * x * x - 2 * y * y],
    ])


@dataclass(frozen=True)
class ObjectPlacement:
    """model->world of one object: ``p_world = p_model @ linear + translation``."""
    linear: np.ndarray        # (3, 3) = diag(scale) @ R
    translation: np.ndarray   # (3,)

    @property
    def mirrors(self) -> bool:
        """det < 0: the world-space winding is reversed (impl/__init__.py conventions)."""
        return bool(np.linalg.det(self.linear) < 0.0)

    def points(self, p: np.ndarray) -> np.ndarray:
        return np.asarray(p, np.float64) @ self.linear + self.translation

    def normals(self, n: np.ndarray) -> np.ndarray:
        """Normals by the inverse transpose of the linear part, renormalised."""
        m = np.asarray(n, np.float64) @ np.linalg.inv(self.linear).T
        return m / np.linalg.norm(m, axis=-1, keepdims=True)


def object_placement(obj) -> ObjectPlacement:
    """Scale, then rotate (Euler object->world or quaternion), then translate (impl/__init__.py
    conventions)."""
    if obj.quaternion is not None:
        rot = quaternion_matrix(obj.quaternion)
    elif obj.orientation is not None:
        rot = euler_object_to_world(obj.orientation)
    else:
        rot = np.eye(3)
    scale = np.broadcast_to(np.asarray(obj.scale, np.float64), (3,))
    if np.any(scale == 0.0):
        raise ValueError(f"object {obj.name!r}: expected a non-zero scale, got {scale.tolist()}")
    return ObjectPlacement(np.diag(scale) @ rot, np.asarray(obj.position, np.float64))


@dataclass(frozen=True)
class CameraFrame:
    """The book's camera: eye, unit right / up / forward (left-handed), zooms (eq. 15.2)."""
    eye: np.ndarray
    right: np.ndarray
    up: np.ndarray
    forward: np.ndarray
    fov_x: float              # degrees
    near: float
    far: float
    pixel_aspect: float

    def zooms(self, width: int, height: int) -> tuple[float, float]:
        zoom_x = 1.0 / np.tan(np.radians(self.fov_x) / 2.0)
        return zoom_x, zoom_x * (width / height) * self.pixel_aspect

    def camera_z(self, p: np.ndarray) -> np.ndarray:
        """Camera-space z = (p - eye) . forward (depth from the eye, not the ray length)."""
        return (np.asarray(p, np.float64) - self.eye) @ self.forward


def _normalize(v: np.ndarray, what: str) -> np.ndarray:
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n < 1e-12:
        raise ValueError(f"camera: expected a non-degenerate {what}, got {np.asarray(v).tolist()}")
    return v / n


def camera_frame(camera) -> CameraFrame:
    """Look-at (forward = target - position, right = up x forward, up' = forward x right) or
    heading-pitch-bank (rows of the object->world matrix are right, up, forward)."""
    eye = np.asarray(camera.position, np.float64)
    if camera.orientation is not None:
        m = euler_object_to_world(camera.orientation)
        right, up, forward = m[0], m[1], m[2]
    else:
        forward = _normalize(np.asarray(camera.target, np.float64) - eye, "view direction (target - position)")
        up0 = np.asarray(camera.up if camera.up is not None else (0.0, 1.0, 0.0), np.float64)
        right = _normalize(np.cross(up0, forward), "up vector (parallel to the view direction)")
        up = np.cross(forward, right)
    return CameraFrame(eye, right, up, forward, float(camera.fov_x), float(camera.near),
                       float(camera.far), float(camera.pixel_aspect))
