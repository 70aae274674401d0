"""The [pbr] rules that depend on how the object is shaded and seen (called by the loader's
``check_pbr`` once it has checked the material, the lights and convexity).

Mitsuba's stock integrators light every visible point with the interpolated (or, without
vertex normals, the face) normal and never cull; the book's flat shading lights a triangle once
at its centroid and Gouraud lights the vertices and interpolates colours (15.4.10), and impl
culls (15.9.1). The two images agree only where these give the same value at every pixel:

- flat: only directional lights (no position dependence; a face's n·l is constant);
- Gouraud: only directional lights and each triangle's three vertex normals equal (the
  per-vertex colours are then equal, so interpolating them is lighting the point);
- either of them with no light at all (the ambient term g_amb·m_diff is the same everywhere);
- no face in view that impl culls or lights unlike Mitsuba: cull = "front" removes exactly
  the faces Mitsuba shows; a back face in view (the eye inside a closed mesh or behind a face
  of an open one, or the near plane cutting a closed one) is black in Mitsuba (its diffuse
  BSDF is one-sided), so impl must cull it (cull = "back") to a black background.
"""
from __future__ import annotations

import numpy as np

from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix
from impl.mesh.topology import boundary_edges, repeats_a_vertex
from impl.mesh.weld import weld_map

NORMAL_TOLERANCE = 1e-6     # |n_i - n_j| per component: lighting then differs by <= ~1e-6 relative
WELD_TOLERANCE = 1e-9       # relative to the mesh extent: closes seams of coincident vertices


def _placed(obj) -> tuple[np.ndarray, np.ndarray]:
    """World positions and clockwise-outward indices (scale, rotate, translate; a mirroring
    scale reverses the winding), as the placement row of the impl/__init__.py conventions places objects."""
    if obj.quaternion is not None:
        q = np.asarray(obj.quaternion, np.float64)
        rotation = to_matrix(q / np.linalg.norm(q))
    elif obj.orientation is not None:
        h, p, b = np.radians(np.asarray(obj.orientation, np.float64))
        rotation = object_to_inertial_matrix(h, p, b)
    else:
        rotation = np.eye(3)
    positions = (np.asarray(obj.positions, np.float64) * obj.scale) @ rotation + obj.position
    indices = np.asarray(obj.indices)
    return positions, indices[:, ::-1] if np.prod(np.sign(obj.scale)) < 0 else indices


def _eye_and_forward(camera) -> tuple[np.ndarray, np.ndarray]:
    eye = np.asarray(camera.position, np.float64)
    if camera.orientation is not None:
        h, p, b = np.radians(np.asarray(camera.orientation, np.float64))
        return eye, object_to_inertial_matrix(h, p, b)[2]
    forward = np.asarray(camera.target, np.float64) - eye
    return eye, forward / np.linalg.norm(forward)


def is_closed(positions: np.ndarray, indices: np.ndarray) -> bool:
    """Every edge is shared by two triangles once coincident vertices are welded (14.3)."""
    extent = float(np.ptp(positions, axis=0).max()) if len(positions) else 0.0
    rep = weld_map(positions, WELD_TOLERANCE * max(extent, 1e-300))
    welded = rep[np.asarray(indices)]
    welded = welded[~repeats_a_vertex(welded)]
    return len(welded) > 0 and len(boundary_edges(welded)) == 0


def check_lit_per_point(ck, scene) -> None:
    """flat / gouraud only where they equal per-point lighting (module docstring)."""
    obj = scene.objects[0]
    lights = scene.lights if scene.lighting.diffuse_term else ()
    if obj.shading == "phong" or not lights:
        return
    positional = [k for k, light in enumerate(lights) if light.type != "directional"]
    per = {"flat": "once per triangle, at its centroid", "gouraud": "at the vertices and interpolates the colours"}
    if positional:
        k = positional[0]
        ck.fail("objects[0].shading", f'shading = "phong" in a [pbr] scene with a {lights[k].type} light',
                obj.shading, f'Set shading = "phong": impl lights a {obj.shading}-shaded object '
                f'{per[obj.shading]}, Mitsuba lights every point, and the distance and direction to '
                f'lights[{k}] change across a triangle ({obj.shading} matches only under directional '
                'lights).')
    if obj.shading == "gouraud" and obj.normals is not None:
        n = np.asarray(obj.normals, np.float64)[np.asarray(obj.indices)]
        spread = np.abs(n - n[:, :1]).max(axis=(1, 2))
        f = int(np.argmax(spread))
        if spread[f] > NORMAL_TOLERANCE:
            ck.fail("objects[0].shading", 'shading = "phong" (or "gouraud" with equal vertex normals per '
                    'triangle) in a lit [pbr] scene', obj.shading,
                    f'Set shading = "phong" (or normals = "none"): triangle {f} has vertex normals that '
                    f'differ by {spread[f]:.3g}, and interpolating per-vertex colours (impl) is not '
                    'lighting the interpolated normal (Mitsuba).')


def back_face_in_view(scene) -> str | None:
    """Why the camera may see a back face of the (convex) object, or None when it cannot."""
    positions, indices = _placed(scene.objects[0])
    p0, p1, p2 = (positions[indices[:, i]] for i in range(3))
    eye, forward = _eye_and_forward(scene.camera)
    side = np.einsum("ij,ij->i", eye - p0, np.cross(p1 - p0, p2 - p0))     # > 0: eye in front
    if is_closed(positions, indices):
        z = (positions - eye) @ forward
        if not (side > 0).any():
            return "the eye is inside the closed mesh"
        if z.min() < scene.camera.near < z.max():
            return (f"the near plane (near = {scene.camera.near:g}) cuts the closed mesh open "
                    f"(its camera z spans {z.min():.3g} to {z.max():.3g})")
        return None
    behind = np.flatnonzero(side < 0)
    return f"the eye is behind triangle {behind[0]} of the open mesh" if len(behind) else None


def check_nothing_culled_in_view(ck, scene) -> None:
    """Nothing in view that impl culls or draws differently from Mitsuba (module docstring)."""
    obj = scene.objects[0]
    if obj.cull == "front":
        ck.fail("objects[0].cull", 'cull = "back" or "none" in a [pbr] scene', "front",
                'Set cull = "back": Mitsuba does not cull, so it renders the front faces that '
                'cull = "front" removes.')
    why = back_face_in_view(scene)
    if why is None:
        return
    black = "Mitsuba shows a back face black (its diffuse BSDF is one-sided)"
    if obj.cull == "none":
        ck.fail("objects[0].cull", 'cull = "back" in a [pbr] scene whose camera sees back faces', "none",
                f'Set cull = "back" and keep the background black, or move the camera so that it sees '
                f'front faces only ({why}): {black}, impl lights it with cull = "none".')
    background = np.asarray(scene.image.background, np.float64)
    if np.any(background != 0):
        ck.fail("image.background", "[0, 0, 0] in a [pbr] scene whose camera sees back faces",
                background.tolist(), f"Set background = [0, 0, 0], or move the camera so that it sees "
                f"front faces only ({why}): {black}, impl culls it to the background.")
