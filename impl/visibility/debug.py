"""Top-down debug images of the ground-plane structures (figs. 16.3-16.6).

Images are ``(H, W, 3)`` float32, linear RGB, row 0 = north (largest z), x to the right, like a
map. Write them with :func:`impl.render.write_image` or OpenImageIO.
"""
from __future__ import annotations

import numpy as np

from .octree import SpatialTree

__all__ = ["tree_map"]


def tree_map(tree: SpatialTree, size: int = 256, highlight=None) -> np.ndarray:
    """The node rectangles of a quadtree (fig. 16.4: thicker lines = higher levels) over the
    objects' footprints (grey, objects wider than half the root lighter and underneath);
    ``highlight`` = object indices drawn in orange (e.g. a frustum selection). Uses the first
    and last tree axes (x, z for a quadtree or an octree)."""
    ax, az = int(tree.axes[0]), int(tree.axes[-1])
    lo = np.array([tree.node_min[0, ax], tree.node_min[0, az]])
    span = max(float(tree.node_max[0, ax] - lo[0]), float(tree.node_max[0, az] - lo[1]), 1e-12)
    image = np.ones((size, size, 3), np.float32)

    def pixels(x0, z0, x1, z1):
        c0 = int(np.clip(np.floor((x0 - lo[0]) / span * size), 0, size - 1))
        c1 = int(np.clip(np.ceil((x1 - lo[0]) / span * size), c0 + 1, size))
        r0 = int(np.clip(np.floor((1 - (z1 - lo[1]) / span) * size), 0, size - 1))
        r1 = int(np.clip(np.ceil((1 - (z0 - lo[1]) / span) * size), r0 + 1, size))
        return r0, r1, c0, c1

    marked = set() if highlight is None else {int(k) for k in highlight}
    valid = np.flatnonzero(np.all(tree.box_min <= tree.box_max, axis=1))
    extent = tree.box_max[valid] - tree.box_min[valid]
    area = extent[:, ax] * extent[:, az]
    for k, a in sorted(zip(valid, area), key=lambda item: -item[1]):   # large ones underneath
        r0, r1, c0, c1 = pixels(tree.box_min[k, ax], tree.box_min[k, az], tree.box_max[k, ax], tree.box_max[k, az])
        grey = 0.88 if a > 0.25 * span * span else 0.6
        image[r0:r1, c0:c1] = (1.0, 0.55, 0.1) if k in marked else (grey, grey, grey)
    max_depth = int(tree.depth.max()) if tree.node_count else 0
    for node in np.argsort(-tree.depth, kind="stable"):       # deep (thin) first, roots on top
        width = 1 + (max_depth - int(tree.depth[node]))
        r0, r1, c0, c1 = pixels(tree.node_min[node, ax], tree.node_min[node, az],
                                tree.node_max[node, ax], tree.node_max[node, az])
        shade = 0.4 * tree.depth[node] / max(max_depth, 1)
        for rows, cols in ((slice(r0, r0 + width), slice(c0, c1)), (slice(max(r1 - width, r0), r1), slice(c0, c1)),
                           (slice(r0, r1), slice(c0, c0 + width)), (slice(r0, r1), slice(max(c1 - width, c0), c1))):
            image[rows, cols] = shade
    return image
