"""Level of detail (15.7.1): choose among decimated versions of an object by its projected size.

An object with ``lod = { triangles = [N0, N1, ...], min_pixels = [P1, ...] }`` has one version
per level, ``decimate(mesh, N_k)`` (14.4.5; N0 may be the full count), and draws the first level
whose projected size reaches its threshold: level 0 while the size is >= P1, level k while
P_k > size >= P_k+1, the last level below. The size is the projected diameter, in pixels, of the
bounding sphere of the object's world-space vertices, seen from the camera at its distance D:
``size = W zoom_x tan(asin(r / D))`` (the sphere subtends 2 asin(r/D); eq. 15.2's zoom_x =
1/tan(fov_x/2) maps tan of half-angles to half the image width W). An eye inside the sphere
gets level 0. The choice is made once, when the fixture is loaded, so every renderer of the
scene draws the same triangles.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from impl.math import euler, quaternion as Q
from impl.mesh.trimesh import TriMesh

from .schema import Checker

__all__ = ["LodSpec", "parse_lod", "projected_size", "choose_level", "apply_lod"]


class LodSpec:
    """Triangle counts per level (descending) and the pixel thresholds between them."""

    def __init__(self, triangles, min_pixels):
        self.triangles = [int(n) for n in triangles]
        self.min_pixels = [float(p) for p in min_pixels]
        self._levels: dict[int, TriMesh] = {}

    def level_mesh(self, k: int, mesh: TriMesh) -> TriMesh:
        """The decimated version of level k (cached: array copies share it)."""
        if k not in self._levels:
            from impl.mesh.collapse import decimate  # only scenes with [lod] pay for it
            self._levels[k] = mesh if self.triangles[k] >= mesh.triangle_count else decimate(mesh, self.triangles[k])
        return self._levels[k]


def parse_lod(ck: Checker, key: str, value) -> LodSpec:
    """``lod = { triangles = [N0, N1, ...], min_pixels = [P1, ...] }``: counts strictly
    decreasing, one threshold fewer than levels, thresholds strictly decreasing and > 0."""
    t = ck.table(key, value, {"triangles", "min_pixels"})
    counts = ck.require(t, key, "triangles", "a list of triangle counts, one per level",
                        "Add triangles = [2000, 500, 100] (finest first).")
    if not isinstance(counts, list) or len(counts) < 2:
        ck.fail(f"{key}.triangles", "a list of at least 2 triangle counts", counts,
                "Give one count per level, finest first, e.g. [2000, 500, 100].")
    counts = [ck.integer(f"{key}.triangles[{i}]", n, lo=1) for i, n in enumerate(counts)]
    if any(a <= b for a, b in zip(counts, counts[1:])):
        ck.fail(f"{key}.triangles", "strictly decreasing counts (finest level first)", counts,
                "Order the levels from the most to the fewest triangles.")
    pixels = ck.require(t, key, "min_pixels", f"a list of {len(counts) - 1} pixel sizes",
                        "Add min_pixels = [120, 40]: the projected size each finer level needs.")
    if not isinstance(pixels, list) or len(pixels) != len(counts) - 1:
        ck.fail(f"{key}.min_pixels", f"a list of {len(counts) - 1} sizes (one fewer than the levels)", pixels,
                "Give the projected size (pixels) at which each finer level starts, largest first.")
    pixels = [ck.number(f"{key}.min_pixels[{i}]", p, lo=0, lo_open=True) for i, p in enumerate(pixels)]
    if any(a <= b for a, b in zip(pixels, pixels[1:])):
        ck.fail(f"{key}.min_pixels", "strictly decreasing sizes", pixels, "Order them from the largest.")
    return LodSpec(counts, pixels)


def projected_size(center, radius, eye, fov_x_deg, width):
    """Projected diameter in pixels of a sphere (module docstring); inf with the eye inside."""
    distance = float(np.linalg.norm(np.asarray(center, float) - np.asarray(eye, float)))
    if distance <= radius:
        return math.inf
    zoom_x = 1.0 / math.tan(math.radians(fov_x_deg) / 2.0)
    return width * zoom_x * math.tan(math.asin(radius / distance))


def choose_level(size: float, min_pixels) -> int:
    """The first level whose threshold the size reaches: 0 if size >= P1, ..., the last if none."""
    for k, p in enumerate(min_pixels):
        if size >= p:
            return k
    return len(min_pixels)


def _world_bounding_sphere(obj):
    """Centre and radius of the world-space vertices (box centre, farthest vertex)."""
    p = obj.positions * obj.scale
    if obj.quaternion is not None:
        p = p @ Q.to_matrix(obj.quaternion)
    elif obj.orientation is not None:
        p = p @ euler.object_to_inertial_matrix(*np.radians(obj.orientation))
    p = p + obj.position
    centre = (p.min(0) + p.max(0)) / 2
    return centre, float(np.linalg.norm(p - centre, axis=1).max())


def apply_lod(obj, spec: LodSpec, camera, width: int):
    """``obj`` with the mesh of the level its projected size selects."""
    centre, radius = _world_bounding_sphere(obj)
    level = choose_level(projected_size(centre, radius, camera.position, camera.fov_x, width), spec.min_pixels)
    full = TriMesh(obj.positions, obj.indices, obj.normals, obj.uvs)
    mesh = spec.level_mesh(level, full)
    arrays = [None if a is None else np.ascontiguousarray(a) for a in (mesh.positions, mesh.indices, mesh.normals, mesh.uvs)]
    for a in arrays:
        if a is not None:
            a.setflags(write=False)
    return replace(obj, positions=arrays[0], indices=arrays[1], normals=arrays[2], uvs=arrays[3])
