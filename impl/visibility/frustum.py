"""Bounding volumes against the view frustum (16.1.1).

* Clip-space outcodes with the bit table of fig. 16.2 (listing 16.1). A point on a plane
  (``x = -w``) is inside.
* A box is *trivially rejected* when the AND of its 8 corner outcodes is non-zero, and
  *trivially accepted* when their **OR** is zero (the printed "AND = 0" only means "not
  rejected" [OCR]); accepted boxes need no clipping.
* Boxes that no single plane rejects are decided exactly by clipping their 6 faces against the
  frustum with the renderer's Sutherland-Hodgman clipper in homogeneous clip space (15.9.2,
  :func:`impl.render.clip.clip_to_view_volume`). The box is invisible when every face is clipped
  away (a face that only touches the frustum along an edge or at a point counts as clipped away:
  it cannot cover a pixel) **and** the frustum is not inside the box ([DERIVED]: the book's rule
  alone would cull a box that encloses the camera).
* Spheres are classified against the 6 world-space frustum planes taken from the columns of the
  world->clip matrix ([DERIVED] in the checklist) with ``classifySpherePlane`` (13.15).
"""
from __future__ import annotations

import numpy as np

from impl.geometry import aabb_contains, aabb_corners, classify_sphere_plane
# Listing 16.1 / fig. 16.2: the renderer's outcodes (eq. 15.3) and their bits, one per clip plane,
# set when the point is outside that plane.
from impl.render.clip import BOTTOM, FAR, LEFT, NEAR, RIGHT, TOP, outcodes
from impl.render.clip import clip_to_view_volume as clip_polygon

from .view import View

__all__ = [
    "LEFT", "RIGHT", "BOTTOM", "TOP", "NEAR", "FAR",
    "REJECTED", "ACCEPTED", "CLIPPED", "CLIPPED_AWAY",
    "BOX_FACES", "outcodes", "to_clip", "classify_boxes", "boxes_visible", "clip_polygon",
    "frustum_planes", "spheres_visible", "frustum_corners", "holds_frustum_centre",
]

# Box classifications returned by classify_boxes.
REJECTED = 0        # AND of the outcodes != 0: wholly outside one plane
ACCEPTED = 1        # OR of the outcodes == 0: wholly inside, no clipping needed
CLIPPED = 2         # straddles: some face survives clipping (or the box encloses the frustum)
CLIPPED_AWAY = 3    # not rejected by outcodes, yet every face is clipped away (fig. 16.1 top right)

# The 6 faces of a box as loops of corner indices.
BOX_FACES = np.array([[0, 2, 6, 4], [1, 3, 7, 5], [0, 1, 5, 4],
                   [2, 3, 7, 6], [0, 1, 3, 2], [4, 5, 7, 6]])


def _clip_plane_vectors(clip_style: str) -> np.ndarray:
    """(6, 4) vectors p with ``clip . p >= 0`` inside, in the bit order of fig. 16.2."""
    near = [0, 0, 1, 0] if clip_style == "directx" else [0, 0, 1, 1]
    return np.array([[1, 0, 0, 1], [-1, 0, 0, 1], [0, 1, 0, 1],
                     [0, -1, 0, 1], near, [0, 0, -1, 1]], float)


def to_clip(points, view: View) -> np.ndarray:
    """World points ``(..., 3)`` -> clip space ``(..., 4)``."""
    return np.asarray(points, float) @ view.world_to_clip[:3] + view.world_to_clip[3]


def frustum_corners(view: View) -> np.ndarray:
    """World-space corners ``(8, 3)`` of the view frustum (corner i: x, y, z from bits 0, 1, 2;
    z bit 0 = near plane)."""
    z_near = 0.0 if view.clip_style == "directx" else -1.0
    ndc = aabb_corners(np.array([-1.0, -1.0, z_near]), np.ones(3))     # AABB3::corner order (13.20)
    homog = np.concatenate([ndc, np.ones((8, 1))], axis=1) @ np.linalg.inv(view.world_to_clip)
    return homog[:, :3] / homog[:, 3:]


def classify_boxes(view: View, box_min: np.ndarray, box_max: np.ndarray,
                   exact: bool = True) -> np.ndarray:
    """Classify world-space AABBs ``(N, 3)`` against the frustum: ``(N,)`` int8 of REJECTED,
    ACCEPTED, CLIPPED or CLIPPED_AWAY (see the module docstring). Empty boxes (min > max on
    some axis) are REJECTED. ``exact=False`` skips the face clipping (straddlers stay CLIPPED:
    "it is often cheaper to just render", 16.1.1)."""
    box_min = np.atleast_2d(np.asarray(box_min, float))
    box_max = np.atleast_2d(np.asarray(box_max, float))
    if box_min.shape != box_max.shape or box_min.shape[-1] != 3:
        raise ValueError(f"expected box_min and box_max of equal shape (N, 3), got "
                         f"{box_min.shape} and {box_max.shape}")
    empty = np.any(~(box_min <= box_max), axis=1)        # empty (min > max) or NaN boxes
    safe_min = np.where(empty[:, None], 0.0, box_min)
    clip = to_clip(aabb_corners(safe_min, np.where(empty[:, None], 0.0, box_max)), view)  # (N, 8, 4)
    codes = outcodes(clip, view.clip_style)
    code_and = np.bitwise_and.reduce(codes, axis=1)
    code_or = np.bitwise_or.reduce(codes, axis=1)
    result = np.full(len(box_min), CLIPPED, np.int8)
    result[code_and != 0] = REJECTED
    result[code_or == 0] = ACCEPTED
    result[empty] = REJECTED
    undecided = np.flatnonzero(result == CLIPPED)
    if exact and len(undecided):
        enclosing = holds_frustum_centre(view, box_min[undecided], box_max[undecided])
        for k in undecided[~enclosing]:
            if not any(len(clip_polygon(clip[k, face], view.clip_style)) for face in BOX_FACES):
                result[k] = CLIPPED_AWAY
    return result


def holds_frustum_centre(view: View, box_min, box_max) -> np.ndarray:
    """``(...)`` bool: the box holds the mean of the frustum's corners (a point strictly inside
    it). A box none of whose faces survives clipping but that holds it encloses the frustum."""
    return aabb_contains(box_min, box_max, frustum_corners(view).mean(axis=0))


def boxes_visible(view: View, box_min: np.ndarray, box_max: np.ndarray,
                  exact: bool = True) -> np.ndarray:
    """``(N,)`` bool: the box is potentially visible (accepted or clipped)."""
    cls = classify_boxes(view, box_min, box_max, exact)
    return (cls == ACCEPTED) | (cls == CLIPPED)


def frustum_planes(view: View) -> tuple[np.ndarray, np.ndarray]:
    """World-space frustum planes ``p . n = d`` with unit inward normals: ``(6, 3), (6,)`` in the
    bit order of fig. 16.2. For the row-vector matrix M with columns C1..C4 the inside of the
    left plane is ``v . (C4 + C1) >= 0``, and so on ([DERIVED])."""
    planes = view.world_to_clip @ _clip_plane_vectors(view.clip_style).T    # (4, 6): columns
    normals, e = planes[:3].T, planes[3]
    length = np.linalg.norm(normals, axis=1)
    return normals / length[:, None], -e / length


def spheres_visible(view: View, centers: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """``(N,)`` bool: no inward frustum plane has the sphere wholly behind it
    (``classifySpherePlane`` = -1, 13.15; 16.1.1)."""
    normals, d = frustum_planes(view)
    centers = np.atleast_2d(np.asarray(centers, float))
    radii = np.asarray(radii, float).reshape(-1)
    cls = classify_sphere_plane(normals[None], d[None], centers[:, None], radii[:, None])
    return ~np.any(cls == -1, axis=1)
