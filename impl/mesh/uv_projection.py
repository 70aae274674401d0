"""Texture coordinates by projection (15.6): planar, spherical, cylindrical and cubic mapping.

15.6 leaves these to the modelling tool and only fixes the result: per-vertex (u, v) normalised
to [0, 1], origin top-left, seams by duplicated vertices. Each method here computes (u, v) per
triangle corner from the mesh's bounding box, then gives every vertex one copy per distinct
(u, v) it received, so seams and poles get their own vertices (positions and normals copied).

* ``planar_x``, ``planar_y``, ``planar_z``: project along that axis onto the box's face seen
  from the -x, +y (above) or -z side, never mirrored: along z, u = (x - x_min) / dx, v = (y_max - y) / dy (the view of the
  default camera); along y (seen from above, +z up the image) u = (x - x_min) / dx,
  v = (z_max - z) / dz; along x, u = (z_max - z) / dz, v = (y_max - y) / dy.
* ``spherical``: d = p - centre; u = atan2(d_z, d_x) / 2 pi (mod 1), v = acos(d_y / |d|) / pi,
  the convention of ``uv_sphere`` and ``icosphere`` (v = 0 at +y).
* ``cylindrical``: about the y axis through the centre: u as spherical, v = (y_max - y) / dy.
* ``cubic``: each triangle is projected along the axis its normal is closest to, onto that
  face of the box as seen from outside it (never mirrored).

Spherical and cylindrical u wrap: a triangle spanning the seam gets u past 1 (sample with repeat,
as ``icosphere``); a corner on the axis (a pole) takes the mean u of its triangle's other corners.
"""
from __future__ import annotations

import numpy as np

from .normals import face_normals
from .trimesh import TriMesh

__all__ = ["UV_PROJECTIONS", "project_uvs"]

UV_PROJECTIONS = ("planar_x", "planar_y", "planar_z", "spherical", "cylindrical", "cubic")


def _span(lo, hi, axis):
    d = hi[axis] - lo[axis]
    return d if d > 0 else 1.0


def _planar(p, lo, hi, axis, side):
    """(u, v) of points p (..., 3) on the box face of ``axis`` seen from ``side`` (-1: from the
    -axis side looking toward +axis, +1: from the +axis side), u along the viewer's right
    (cross(up, forward)) and v down the image; the viewer's up is +y, or +z looking down, -z
    looking up."""
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    ux = lambda: (x - lo[0]) / _span(lo, hi, 0)           # noqa: E731
    if axis == 2:
        u = ux() if side < 0 else (hi[0] - x) / _span(lo, hi, 0)
        v = (hi[1] - y) / _span(lo, hi, 1)
    elif axis == 1:
        u = ux()
        v = (hi[2] - z) / _span(lo, hi, 2) if side > 0 else (z - lo[2]) / _span(lo, hi, 2)
    else:
        u = (hi[2] - z) / _span(lo, hi, 2) if side < 0 else (z - lo[2]) / _span(lo, hi, 2)
        v = (hi[1] - y) / _span(lo, hi, 1)
    return np.stack([u, v], -1)


def _wrap_seam_and_poles(u, on_axis):
    """Per-triangle u (F, 3): a triangle spanning the seam runs past 1; axis corners take the
    mean u of the other corners."""
    wrap = (u.max(1) - u.min(1)) > 0.5
    u[wrap] = np.where(u[wrap] < 0.5, u[wrap] + 1, u[wrap])
    others = np.where(on_axis, np.nan, u)
    all_axis = on_axis.all(1, keepdims=True)
    mean = np.nanmean(np.where(all_axis, 0.0, others), axis=1, keepdims=True)
    return np.where(on_axis, mean, u)


def project_uvs(mesh: TriMesh, method: str) -> TriMesh:
    """A copy of ``mesh`` with uvs from ``method`` (one of ``UV_PROJECTIONS``), vertices
    duplicated where their corners got different uvs; see the module docstring."""
    if method not in UV_PROJECTIONS:
        raise ValueError(f"project_uvs: expected a method in {UV_PROJECTIONS}, got {method!r}")
    if mesh.triangle_count == 0:
        raise ValueError("project_uvs: the mesh has no triangles")
    used = np.unique(mesh.indices)
    lo, hi = mesh.positions[used].min(0), mesh.positions[used].max(0)
    centre = (lo + hi) / 2
    corners = mesh.positions[mesh.indices]                       # (F, 3, 3)
    if method.startswith("planar"):
        a = "xyz".index(method[-1])
        uv = _planar(corners, lo, hi, a, 1 if a == 1 else -1)     # the floor is seen from above
    elif method == "cubic":
        n = face_normals(mesh.positions, mesh.indices)
        axis = np.argmax(np.abs(n), axis=1)
        side = np.sign(n[np.arange(len(n)), axis])
        uv = np.empty(corners.shape[:2] + (2,))
        for a in range(3):
            for s in (-1.0, 1.0):
                pick = (axis == a) & ((side >= 0) == (s > 0))
                uv[pick] = _planar(corners[pick], lo, hi, a, s)
    else:
        d = corners - centre
        radial = np.hypot(d[..., 0], d[..., 2])
        scale = _span(lo, hi, 0) + _span(lo, hi, 1) + _span(lo, hi, 2)
        on_axis = radial <= 1e-12 * scale
        u = np.mod(np.arctan2(d[..., 2], d[..., 0]) / (2 * np.pi), 1.0)
        u = _wrap_seam_and_poles(u, on_axis)
        if method == "spherical":
            r = np.linalg.norm(d, axis=-1)
            v = np.arccos(np.clip(np.divide(d[..., 1], r, out=np.zeros_like(r), where=r > 0), -1, 1)) / np.pi
        else:
            v = (hi[1] - corners[..., 1]) / _span(lo, hi, 1)
        uv = np.stack([u, v], -1)
    keys = np.concatenate([mesh.indices.reshape(-1, 1).astype(np.float64), uv.reshape(-1, 2)], 1)
    unique, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    source = mesh.indices.reshape(-1)[first]
    return TriMesh(mesh.positions[source], inverse.reshape(-1, 3),
                   None if mesh.normals is None else mesh.normals[source], unique[:, 1:])
