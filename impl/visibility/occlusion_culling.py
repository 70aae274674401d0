"""Occlusion culling by z-buffer queries (16.1.2), front to back, conservative by construction.

The frustum-visible objects are sorted by the nearest camera z of their boxes and taken in
batches of ``batch``. The first batch is drawn without a query (the nearest objects are the
likely occluders); every later object's bounding box is rasterised against the z-buffer of
every object kept so far (:class:`impl.visibility.occlusion_query.DepthQuery`, passed in as the
``draw`` and ``count`` functions) and the object is culled only when **no** sample passes.
The objects of a batch that survive are then drawn into the z-buffer before the next batch.

Why the image cannot change (the renderer keeps, per sample, the first triangle of the smallest
camera z, strict ``z < stored``, 15.5):

* Each box is grown by ``margin(box)`` = 1e-6 of its size and distance from the origin, far more
  than the rounding of the box corners against the object's own transformed vertices. So every
  sample the object covers lies inside the box's silhouette, where a face of the (closed) box
  is drawn, and that face is nearer than the object by at least the margin along the ray.
* Zero passing samples then means the object's z is strictly greater than the occluders' z at
  every sample it covers; the final z-buffer holds that or less, so the object never wins a
  sample and never blends over one (transparent fragments are tested against the same depth).
* A box reaching the near plane (its nearest corner at camera z <= near (1 + MARGIN), the eye
  inside it included) is clipped open there, so its faces may not cover what the object covers behind the
  near plane's cut: such objects are kept without a query (``near_kept``).
* Layered objects (transparent, or blended by add / subtract / multiply: ``Material.layered``)
  write no depth: they are queried like the others but never occlude.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

__all__ = ["MARGIN", "OcclusionResult", "grown_boxes", "nearest_depths", "occlusion_cull"]

#: relative growth of the query boxes (see the module docstring)
MARGIN = 1e-6


@dataclass(frozen=True)
class OcclusionResult:
    visible: np.ndarray         # (K,) objects kept, ascending
    occluded: np.ndarray        # (M,) objects culled: zero samples passed, ascending
    queried: int                # objects whose box was rasterised against the z-buffer
    occluders: int              # objects of the first batch, drawn without a query
    near_kept: int              # kept without a query: box reaches the near plane
    samples_passed: int         # sum over the queries of the samples that passed
    depth_passes: int           # batches drawn into the z-buffer


def grown_boxes(box_min, box_max) -> tuple[np.ndarray, np.ndarray]:
    """The query boxes: each AABB grown on every side by ``MARGIN`` times its largest extent
    or coordinate magnitude (never by less than the tiniest normal float)."""
    box_min, box_max = np.asarray(box_min, float), np.asarray(box_max, float)
    scale = np.max(np.abs(np.concatenate([box_min, box_max, box_max - box_min], axis=-1)), axis=-1)
    grow = np.maximum(MARGIN * scale, np.finfo(float).tiny)[..., None]
    return box_min - grow, box_max + grow


def nearest_depths(world_to_clip, box_min, box_max) -> np.ndarray:
    """``(N,)`` the smallest camera z (clip w, 15.3.3) of each box's 8 corners."""
    box_min, box_max = np.asarray(box_min, float), np.asarray(box_max, float)
    bits = (np.arange(8)[:, None] >> np.arange(3)) & 1
    corners = np.where(bits[None] == 1, box_max[:, None], box_min[:, None])          # (N, 8, 3)
    w = corners @ np.asarray(world_to_clip, float)[:3, 3] + world_to_clip[3, 3]
    return w.min(axis=1) if len(w) else np.zeros(0)


def occlusion_cull(candidates, box_min, box_max, opaque, world_to_clip, near: float, batch: int,
                   draw: Callable, count: Callable) -> OcclusionResult:
    """Occlusion culling of ``candidates`` (object indices) front to back in batches of
    ``batch``; ``box_min``/``box_max`` are every object's world AABB, ``opaque`` (N,) which
    objects write depth, ``draw(objects)`` adds objects to the z-buffer, ``count(lo, hi)`` the
    samples where the box ``[lo, hi]`` passes the depth test (see the module docstring)."""
    if batch < 1:
        raise ValueError(f"occlusion_cull: expected batch >= 1, got {batch}. Draw at least one "
                         f"object per pass.")
    candidates = np.asarray(candidates, int)
    lo, hi = grown_boxes(np.asarray(box_min)[candidates], np.asarray(box_max)[candidates])
    depth = nearest_depths(world_to_clip, lo, hi)
    order = np.lexsort((candidates, depth))                      # nearest first, ties by index
    opaque = np.asarray(opaque, bool)
    kept, occluded, queried, near_kept, passed, passes = [], [], 0, 0, 0, 0
    for start in range(0, len(order), batch):
        chunk = order[start:start + batch]
        survivors = []
        for j in chunk:
            k = int(candidates[j])
            if start == 0:
                survivors.append(k)
            elif depth[j] <= near * (1.0 + MARGIN):
                near_kept += 1
                survivors.append(k)
            else:
                queried += 1
                n = count(lo[j], hi[j])
                passed += n
                (survivors if n > 0 else occluded).append(k)
        kept += survivors
        drawn = [k for k in survivors if opaque[k]]
        if drawn and start + batch < len(order):                 # the last batch occludes nothing
            draw(drawn)
            passes += 1
    return OcclusionResult(np.array(sorted(kept), int), np.array(sorted(occluded), int), queried,
                           int(min(batch, len(order))), near_kept, passed, passes)
