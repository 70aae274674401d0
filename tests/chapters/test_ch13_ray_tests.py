"""Chapter 13.9, 13.12, 13.16, 13.17: ray-plane, ray-sphere, the book's ray-triangle function
(with its early-outs) and Woo's ray-AABB test, against the checklist's cases and brute force."""

import numpy as np
import pytest

from impl.geometry import (
    AABB3,
    NO_INTERSECTION,
    barycentric_3d,
    intersect_ray_plane,
    intersect_ray_sphere,
    ray_triangle_intersect,
)

RNG = np.random.default_rng(1316)
P0, P1, P2 = np.array([0.0, 0, 5]), np.array([0.0, 1, 5]), np.array([1.0, 0, 5])  # n = (0,0,-1)


# -- ray-plane (13.9) -----------------------------------------------------------------
def test_ray_plane_hit_is_on_the_plane():
    n, d = RNG.normal(size=(100, 3)), RNG.normal(size=100)
    p0, delta = RNG.normal(size=(100, 3)) * 3, RNG.normal(size=(100, 3)) * 3
    t, hit = intersect_ray_plane(p0, delta, n, d, t_max=np.inf)
    assert np.all(hit == (t < np.inf))
    points = p0[hit] + t[hit, None] * delta[hit]
    np.testing.assert_allclose(np.sum(points * n[hit], axis=-1), d[hit], atol=1e-8)
    assert np.all(t[hit] >= 0)


def test_ray_plane_range_side_and_parallel():
    n, d = np.array([0.0, 0.0, 1.0]), 1.0
    assert intersect_ray_plane([0.0, 0, 0], [0.0, 0, 2], n, d)[0] == pytest.approx(0.5)
    assert not intersect_ray_plane([0.0, 0, 0], [0.0, 0, 0.5], n, d)[1]  # t = 2 > 1
    assert intersect_ray_plane([0.0, 0, 0], [0.0, 0, 0.5], n, d, t_max=2.0)[1]
    assert not intersect_ray_plane([0.0, 0, 0], [0.0, 0, 2], n, d, front_only=True)[1]  # back side
    assert intersect_ray_plane([0.0, 0, 3], [0.0, 0, -4], n, d, front_only=True)[0] == pytest.approx(0.5)
    t, hit = intersect_ray_plane([0.0, 0, 1], [1.0, 0, 0], n, d)  # in the plane: parallel
    assert not hit and t == np.inf


# -- ray-sphere (13.12) ---------------------------------------------------------------
def test_ray_sphere_hit_is_on_the_surface_and_first():
    c, r = np.array([1.0, 2.0, 3.0]), 1.5
    p0 = c + RNG.normal(size=(200, 3)) * 4
    delta = c + RNG.normal(size=(200, 3)) - p0
    t, hit = intersect_ray_sphere(p0, delta, c, r)
    outside = np.linalg.norm(p0 - c, axis=-1) > r
    assert np.any(hit & outside)
    sel = hit & outside
    points = p0[sel] + t[sel, None] * delta[sel]
    np.testing.assert_allclose(np.linalg.norm(points - c, axis=-1), r, rtol=1e-9)
    # dense sampling: no earlier sample is inside
    samples = np.linspace(0, 1, 2001)
    for k in np.flatnonzero(sel)[:20]:
        inside = np.linalg.norm(p0[k] + samples[:, None] * delta[k] - c, axis=-1) < r
        assert samples[np.argmax(inside)] == pytest.approx(t[k], abs=1e-3)


def test_ray_sphere_tangent_inside_miss_and_beyond_length():
    c, r = np.zeros(3), 1.0
    t, hit = intersect_ray_sphere([-2.0, 1.0, 0.0], [4.0, 0.0, 0.0], c, r)  # tangent at (0,1,0)
    assert hit and t == pytest.approx(0.5)
    assert intersect_ray_sphere([0.1, 0.0, 0.0], [1.0, 0.0, 0.0], c, r) == (0.0, True)  # inside: t = 0
    assert not intersect_ray_sphere([-2.0, 1.5, 0.0], [4.0, 0.0, 0.0], c, r)[1]  # miss
    assert not intersect_ray_sphere([-5.0, 0.0, 0.0], [2.0, 0.0, 0.0], c, r)[1]  # t = 2 > 1
    assert intersect_ray_sphere([-5.0, 0.0, 0.0], [2.0, 0.0, 0.0], c, r, t_max=3.0)[0] == pytest.approx(2.0)
    assert not intersect_ray_sphere([5.0, 0.0, 0.0], [2.0, 0.0, 0.0], c, r, t_max=np.inf)[1]  # behind


# -- ray-triangle (13.16) -------------------------------------------------------------
def test_book_canonical_hit_and_back_face():
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 10.0], P0, P1, P2) == pytest.approx(0.5)
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 10.0], P0, P2, P1) == NO_INTERSECTION
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 10.0], P0, P2, P1, cull="none") == pytest.approx(0.5)
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 10.0], P0, P2, P1, cull="front") == pytest.approx(0.5)
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 10.0], P0, P1, P2, cull="front") == NO_INTERSECTION


def test_edges_and_vertices_count_as_hits():
    for target in (P0, P1, P2, (P0 + P1) / 2, (P1 + P2) / 2, (P2 + P0) / 2):
        org = target - [0.0, 0.0, 5.0]
        assert ray_triangle_intersect(org, [0.0, 0.0, 10.0], P0, P1, P2) == pytest.approx(0.5)


def test_early_outs():
    delta = np.array([0.0, 0.0, 10.0])
    # origin behind the plane (step 3)
    assert ray_triangle_intersect([0.25, 0.25, 6.0], delta, P0, P1, P2) == NO_INTERSECTION
    # plane not reached within the ray (step 4)
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, 0.0, 4.0], P0, P1, P2) == NO_INTERSECTION
    # min_t pruning: a farther triangle is rejected once min_t has shrunk
    assert ray_triangle_intersect([0.25, 0.25, 0.0], delta, P0, P1, P2, min_t=0.4) == NO_INTERSECTION
    assert ray_triangle_intersect([0.25, 0.25, 0.0], delta, P0, P1, P2, min_t=0.5) == pytest.approx(0.5)
    # NaN in rayDelta, degenerate triangle, zero-length ray, parallel ray (step 2)
    assert ray_triangle_intersect([0.25, 0.25, 0.0], [0.0, np.nan, 10.0], P0, P1, P2) == NO_INTERSECTION
    assert ray_triangle_intersect([0.25, 0.25, 0.0], delta, P0, P1, P0 + 2 * (P1 - P0)) == NO_INTERSECTION
    assert ray_triangle_intersect([0.25, 0.25, 0.0], np.zeros(3), P0, P1, P2) == NO_INTERSECTION
    assert ray_triangle_intersect([0.25, 0.25, 5.0], [1.0, 0.0, 0.0], P0, P1, P2, cull="none") == NO_INTERSECTION
    # outside each edge (alpha, beta, gamma checks)
    for org in ([-0.1, 0.5, 0.0], [0.5, -0.1, 0.0], [0.6, 0.6, 0.0]):
        assert ray_triangle_intersect(org, delta, P0, P1, P2) == NO_INTERSECTION


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_each_projection_branch_agrees_with_eq_12_24(axis):
    # a triangle facing -axis, hit from the front; perturbed so n is dominated by that axis
    u, w = [(1, 2), (2, 0), (0, 1)][axis]
    p0, p1, p2 = np.zeros(3), np.zeros(3), np.zeros(3)
    p1[w], p2[u] = 1.0, 1.0
    p0[axis] = p1[axis] = p2[axis] = 5.0
    p2[axis] += 0.2
    n = np.cross(p1 - p0, p2 - p1)
    if n[axis] > 0:
        p1, p2 = p2, p1
        n = -n
    assert np.argmax(np.abs(n)) == axis
    for _ in range(20):
        target = p0 + RNG.dirichlet([1, 1, 1]) @ np.stack([np.zeros(3), p1 - p0, p2 - p0])
        org = target + n / np.linalg.norm(n) * 3
        t, (g, a, b) = ray_triangle_intersect(org, (target - org) * 2, p0, p1, p2, barycentric=True)
        assert t == pytest.approx(0.5)
        expected, _ = barycentric_3d(target, p0, p1, p2)
        np.testing.assert_allclose([g, a, b], expected, atol=1e-9)


def test_ray_triangle_matches_dense_point_in_triangle_sampling():
    # rays on a dense grid through z = 5: hit iff the grid point is inside (eq. 12.22 signs)
    xs = np.linspace(-0.2, 1.2, 57)
    for x in xs:
        for y in xs[::4]:
            t = ray_triangle_intersect([x, y, 0.0], [0.0, 0.0, 10.0], P0, P1, P2)
            inside = x >= 0 and y >= 0 and x + y <= 1
            assert (t < np.inf) == inside, (x, y)


def test_single_vector_api_rejects_batches():
    with pytest.raises(ValueError, match="intersect_rays_triangles"):
        ray_triangle_intersect(np.zeros((2, 3)), np.ones((2, 3)), P0, P1, P2)
    with pytest.raises(ValueError, match="cull"):
        ray_triangle_intersect(np.zeros(3), np.ones(3), P0, P1, P2, cull="both")


# -- ray-AABB (13.17, Woo) ------------------------------------------------------------
def _slab(org, delta, lo, hi):
    """Reference slab method: entry t in [0, 1] or inf."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - org) / delta, (hi - org) / delta
    inside = (org >= lo) & (org <= hi)     # a zero delta component: that slab is all or nothing
    t1 = np.where(delta == 0, np.where(inside, -np.inf, np.inf), t1)
    t2 = np.where(delta == 0, np.inf, t2)
    near, far = np.max(np.minimum(t1, t2)), np.min(np.maximum(t1, t2))
    if near > far or far < 0 or near > 1:
        return np.inf
    return max(near, 0.0)


def test_woo_canonical_cases():
    box = AABB3([0.0, 0, 0], [1.0, 1, 1])
    t, normal = box.ray_intersect([-1.0, 0.5, 0.5], [4.0, 0, 0], return_normal=True)
    assert t == pytest.approx(0.25)
    np.testing.assert_array_equal(normal, [-1.0, 0, 0])
    assert box.ray_intersect([-1.0, 0.5, 0.5], [0.5, 0, 0]) == NO_INTERSECTION  # too short
    t, normal = box.ray_intersect([0.5, 0.5, 0.5], [0.0, 3.0, 4.0], return_normal=True)  # inside
    assert t == 0.0
    np.testing.assert_allclose(normal, [0.0, -0.6, -0.8])
    t, normal = box.ray_intersect([0.5, 2.0, 0.5], [0.0, -2.0, 0.0], return_normal=True)  # zero x, z delta
    assert t == pytest.approx(0.5)
    np.testing.assert_array_equal(normal, [0.0, 1.0, 0.0])
    assert box.ray_intersect([2.0, 2.0, 0.5], [-2.0, -2.0, 0.0]) == pytest.approx(0.5)  # edge hit
    assert box.ray_intersect([2.0, 2.0, 2.0], [-1.0, -1.0, -1.0]) == pytest.approx(1.0)  # corner hit
    assert box.ray_intersect([-1.0, 2.0, 0.5], [0.0, -3.0, 0.0]) == NO_INTERSECTION  # outside on x, delta.x = 0


def test_woo_matches_a_slab_reference():
    box = AABB3([-1.0, 0.0, 2.0], [1.0, 2.0, 3.0])
    rng = np.random.default_rng(1317)      # its own stream: the cases do not depend on test order
    hits = parallel_misses = 0
    for _ in range(5000):
        org = rng.normal(size=3) * 3
        delta = (rng.normal(size=3) * 3).round(1)  # some zero components
        t = box.ray_intersect(org, delta)
        assert t == pytest.approx(_slab(org, delta, box.min, box.max), abs=1e-12)
        hits += np.isfinite(t)
        outside = (org < box.min) | (org > box.max)
        parallel_misses += bool(np.any((delta == 0) & outside))
    assert hits > 100 and parallel_misses > 50      # both branches were exercised
