"""Top-down debug images of the ground-plane structures (figs. 16.3-16.6, 16.9).

Images are ``(H, W, 3)`` float32, linear RGB, row 0 = north (largest z), x to the right, like a
map. Write them with :func:`impl.render.write_image` or OpenImageIO.
"""
from __future__ import annotations

import numpy as np

from .object_bsp import ObjectBSP
from .octree import SpatialTree

__all__ = ["bsp_region_map", "tree_map"]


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


def bsp_region_map(bsp: ObjectBSP, size: int = 256, highlight_node: int | None = None,
                   height: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Fig. 16.9: the regions of an object BSP on the horizontal slice y = ``height`` (default:
    the middle of the objects' height range) over the objects' bounding square, seen from above.

    Returns ``(image, leaf)``: each pixel's leaf (point location at the pixel centre) in a pale
    colour of its own, the objects' cross-sections in grey (the points inside every slab between
an object's critical values, 16.5.2: for a box whose own axes are candidates, the box), and the region of ``highlight_node``
    (the pixels whose path visits it) tinted orange; ``leaf`` (size, size) holds the leaf
    indices."""
    lo, hi = np.min(bsp.box_min, axis=0), np.max(bsp.box_max, axis=0)
    span = max(float(hi[0] - lo[0]), float(hi[2] - lo[2]), 1e-12)
    y = 0.5 * (lo[1] + hi[1]) if height is None else float(height)
    centres = (np.arange(size) + 0.5) / size * span
    x, z = np.meshgrid(lo[0] + centres, lo[2] + span - centres)        # row 0 = north
    points = np.stack([x, np.full_like(x, y), z], axis=-1).reshape(-1, 3)
    leaf, visited = bsp.descend(points)
    palette = 0.75 + 0.25 * np.random.default_rng(16).random((max(bsp.node_count, 1), 3))
    image = palette[leaf].reshape(size, size, 3).astype(np.float32)
    along = points @ bsp.normals.T                                   # (N, normals)
    covered = np.zeros(len(points), bool)
    for k in range(len(bsp.vertices)):   # inside every slab of the candidate normals (16.5.2)
        covered |= np.all((along >= bsp.d_min[:, k]) & (along <= bsp.d_max[:, k]), axis=1)
    image.reshape(-1, 3)[covered] = 0.45
    if highlight_node is not None:
        if not 0 <= highlight_node < bsp.node_count:
            raise ValueError(f"bsp_region_map: expected highlight_node in [0, {bsp.node_count}), got "
                             f"{highlight_node}")
        inside = visited[:, highlight_node]
        image.reshape(-1, 3)[inside] = 0.5 * image.reshape(-1, 3)[inside] + 0.5 * np.array([1.0, 0.55, 0.1])
    return image, leaf.reshape(size, size)
