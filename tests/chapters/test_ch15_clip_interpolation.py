"""15.6 and 15.9.2: depth on clipped polygons. Clipping a triangle whose edge crosses a frustum
corner (two clip planes at one point) leaves two vertices a few ulps apart, and the fan over the
polygon then has a piece of rounding-noise area. Depth and barycentrics must come from a
well-conditioned triangle of the polygon, not from that piece's edge functions (which are noise).
Oracle: the float64 ray-plane intersection at each covered pixel centre (camera at the origin
looking down +z, fov 90: the pixel-centre ray of pixel (i, j) in a W x H image is
(u / zoom_x, v / zoom_y, 1) with u = 2 (i + 0.5) / W - 1 and v = 1 - 2 (j + 0.5) / H; its camera
z on the plane n . p = d is d / (n . ray))."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings, strategies as st

from impl.render.clip import clip_matrix
from impl.render.pipeline import render
from impl.scene import load_scene
from builders import raster_direct

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "ch15_clip_corridor.toml"

# Float64 depth from the rasteriser: perspective-correct interpolation of 1/w over a polygon
# whose vertices carry a few ulps of clipping error; at depths <= 50 that is ~1e-13 relative.
# 1e-9 leaves four orders of margin and is still 8 orders below the sliver's 40 % error.
RASTER_RTOL = 1e-9
# The G-buffer stores depth as float32: half an ulp is 2**-24 relative; 2e-7 covers it and the
# float64 error above.
GBUFFER_RTOL = 2e-7


def ray_depth(normal, offset, width, height):
    """Camera z of the plane ``normal . p = offset`` along every pixel-centre ray (H, W)."""
    u = (np.arange(width) + 0.5) * 2.0 / width - 1.0
    v = 1.0 - (np.arange(height) + 0.5) * 2.0 / height
    uu, vv = np.meshgrid(u, v)
    with np.errstate(divide="ignore"):
        return offset / (normal[0] * uu + normal[1] * vv + normal[2])


def to_clip(points, near=0.1, far=50.0):
    p = np.asarray(points, dtype=np.float64)
    return np.c_[p, np.ones(len(p))] @ clip_matrix(1.0, 1.0, near, far)


def corridor_planes():
    """Object id -> (normal, offset) of ch15_clip_corridor's five planes (n . p = d)."""
    return {1: ((1.0, 0.0, -0.25), 0.825), 2: ((-1.0, 0.0, -0.25), 0.825), 3: ((0.0, -1.0, 0.0), 0.825),
            4: ((0.0, 1.0, 0.0), 0.825), 5: ((0.0, 0.0, 1.0), 8.8)}


def test_clipped_corridor_depth_along_a_corner_edge():
    # pixels (i, i) on the top-left corner edge, which starts at the image corner (0, 0), where
    # the old fan piece of rounding-noise area gave e.g. 5.168 for 3.985 at (69, 69). The ceiling
    # y = 0.825 seen along v = y/z = 0.75 (1 - (j + 0.5) / 96) is at z = 0.825 / v; the left
    # wall is equally near there (a tie), so either may be reported, at that depth.
    result = render(load_scene(SCENE))
    depth, oid = result.gbuffer["depth"], result.gbuffer["object_id"]
    assert result.gbuffer["depth"].shape == (192, 256)
    for i in (0, 1, 59, 60, 61, 69, 70, 72, 74):
        exact = 0.825 / (0.75 * (1.0 - (i + 0.5) / 96.0))       # 3.9849... at (69, 69)
        assert oid[i, i] in (2, 4), (i, oid[i, i])
        assert abs(depth[i, i] - exact) <= GBUFFER_RTOL * exact, (i, depth[i, i], exact)


def test_clipped_corridor_every_covered_pixel_on_its_plane():
    result = render(load_scene(SCENE))
    depth, oid = result.gbuffer["depth"].astype(np.float64), result.gbuffer["object_id"]
    h, w = depth.shape
    for obj, (n, d) in corridor_planes().items():
        mask = oid == obj
        assert mask.sum() >= 2000, obj
        normal = np.array(n) * np.array([1.0, 0.75, 1.0])    # zoom_y = 4/3: y/z = 0.75 v
        exact = ray_depth(normal, d, w, h)[mask]
        assert np.all(np.abs(depth[mask] - exact) <= GBUFFER_RTOL * exact), obj


def check_depths(points, width, height, normal, offset):
    """Rasterise the convex quad ``points`` (camera space) and compare every covered sample's
    depth with the ray-plane oracle; returns the number of covered samples."""
    depth, tri, _, _, _ = raster_direct(to_clip(points), [[0, 1, 2], [0, 2, 3]], width, height)
    covered = tri >= 0
    exact = ray_depth(normal, offset, width, height)
    with np.errstate(invalid="ignore"):    # inf - inf on uncovered samples
        bad = covered & ~(np.abs(depth - exact) <= RASTER_RTOL * np.abs(exact))
    assert not bad.any(), [(i, j, depth[j, i], exact[j, i]) for j, i in zip(*np.nonzero(bad))][:6]
    return int(covered.sum())


@settings(max_examples=300, deadline=None)
@given(a=st.floats(0.25, 4.0), z0=st.floats(0.05, 0.95), z1=st.floats(1.5, 20.0),
       b=st.floats(0.1, 4.0), side=st.integers(0, 7), roll=st.integers(0, 3),
       size=st.sampled_from([16, 33, 48, 64, 97]))
def test_wall_edge_through_a_frustum_corner(a, z0, z1, b, side, roll, size):
    # a wall in the plane x = a whose top edge y = a runs from z = a * z0 (in front of the image
    # plane) to a * z1 and so crosses the frustum corner line x = y = z at z = a; bottom edge
    # y = -a * b. ``side`` mirrors it onto the eight wall/corner combinations (x <-> y swap,
    # signs), so every pair of side planes is crossed at one point; ``roll`` picks which vertex
    # starts the quad (and so the triangulation and the clipper's vertex order).
    pts = np.array([[a, a, a * z0], [a, a, a * z1], [a, -a * b, a * z1], [a, -a * b, a * z0]])
    pts = np.roll(pts, roll, axis=0)
    normal, offset = np.array([1.0, 0.0, 0.0]), a
    if side & 1:
        pts[:, [0, 1]] = pts[:, [1, 0]]
        normal = normal[[1, 0, 2]]
    if side & 2:
        pts[:, 0] *= -1.0
        normal[0] *= -1.0
    if side & 4:
        pts[:, 1] *= -1.0
        normal[1] *= -1.0
    assert check_depths(pts, size, size, normal, offset) > 0


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0)), min_size=2, max_size=2),
       st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.3, 5.0), st.floats(0.05, 3.0),
       st.sampled_from([(16, 16), (40, 24), (64, 64)]))
def test_random_clipped_quads_depth_matches_ray_cast(corners, slope_x, slope_y, z_mid, half, size):
    # a random plane z = z_mid + slope_x x + slope_y y (facing the eye), a quad on it spanning
    # an x-y rectangle well beyond the frustum near the eye, so that it is clipped by the side
    # planes at random places
    (x0, y0), (x1, y1) = corners
    xs, ys = sorted((x0, x0 + 2 * half + abs(x1))), sorted((y0, y0 + 2 * half + abs(y1)))
    quad = [(xs[0], ys[0]), (xs[1], ys[0]), (xs[1], ys[1]), (xs[0], ys[1])]
    pts = np.array([[x, y, z_mid + slope_x * x + slope_y * y] for x, y in quad])
    normal, offset = np.array([-slope_x, -slope_y, 1.0]), z_mid
    w, h = size
    check_depths(pts, w, h, normal, offset)
