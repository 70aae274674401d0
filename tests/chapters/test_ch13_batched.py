"""Batched ray-triangle and ray-AABB kernels (for the renderer and visibility code): they agree
with the scalar book functions and with brute force, broadcast, and cull as documented."""

import numpy as np
import pytest

from impl.geometry import (
    AABB3,
    barycentric_2d,
    intersect_rays_aabbs,
    intersect_rays_triangles,
    nearest_triangle_hits,
    ray_triangle_intersect,
)

RNG = np.random.default_rng(1316)


def _random_rays_and_triangles(n):
    v = RNG.normal(size=(3, n, 3)) * 2 + [0.0, 0.0, 5.0]
    org = RNG.normal(size=(n, 3))
    target = v.mean(axis=0) + RNG.normal(size=(n, 3)) * 1.5
    return org, (target - org) * RNG.uniform(0.5, 2.0, size=(n, 1)), v


@pytest.mark.parametrize("cull", ["back", "front", "none"])
def test_batched_equals_scalar_book_function(cull):
    org, delta, (v0, v1, v2) = _random_rays_and_triangles(400)
    hits = intersect_rays_triangles(org, delta, v0, v1, v2, cull=cull)
    scalar = [ray_triangle_intersect(o, d, a, b, c, cull=cull, barycentric=True) for o, d, a, b, c in zip(org, delta, v0, v1, v2)]
    np.testing.assert_array_equal(hits.t, [s[0] for s in scalar])
    np.testing.assert_array_equal(hits.b1, [s[1][1] for s in scalar])
    assert np.all(hits.hit == np.isfinite(hits.t))
    assert 20 < hits.hit.sum() < 380


def test_cull_modes_partition_the_two_sided_hits():
    org, delta, (v0, v1, v2) = _random_rays_and_triangles(1000)
    back = intersect_rays_triangles(org, delta, v0, v1, v2, cull="back").hit
    front = intersect_rays_triangles(org, delta, v0, v1, v2, cull="front").hit
    both = intersect_rays_triangles(org, delta, v0, v1, v2, cull="none").hit
    assert not np.any(back & front)
    np.testing.assert_array_equal(back | front, both)
    with pytest.raises(ValueError, match="cull"):
        intersect_rays_triangles(org, delta, v0, v1, v2, cull="both")


def test_hit_point_and_barycentrics_are_consistent():
    org, delta, (v0, v1, v2) = _random_rays_and_triangles(500)
    h = intersect_rays_triangles(org, delta, v0, v1, v2, cull="none")
    k = h.hit
    point = org[k] + h.t[k, None] * delta[k]
    b0 = 1 - h.b1[k] - h.b2[k]
    rebuilt = b0[:, None] * v0[k] + h.b1[k, None] * v1[k] + h.b2[k, None] * v2[k]
    np.testing.assert_allclose(point, rebuilt, atol=1e-9)
    assert np.all((h.b1[k] >= 0) & (h.b2[k] >= 0) & (b0 >= -1e-12))
    assert np.all(h.b1[~k] == 0) and np.all(np.isinf(h.t[~k]))


def test_dense_point_in_triangle_sampling():
    # a grid of rays along +z through a 2D triangle at z = 3 (clockwise seen from -z)
    tri2 = np.array([[0.1, 0.2], [0.3, 0.9], [0.8, 0.1]])
    xs = np.linspace(0, 1, 201)
    grid = np.stack(np.meshgrid(xs, xs, indexing="ij"), -1).reshape(-1, 2)
    org = np.concatenate([grid, np.zeros((len(grid), 1))], axis=-1)
    v = [np.array([*p, 3.0]) for p in tri2]
    hits = intersect_rays_triangles(org, [0.0, 0.0, 6.0], *v)
    b, _ = barycentric_2d(grid, *tri2)
    inside = np.all(b >= 0, axis=-1)
    margin = np.min(np.abs(b), axis=-1) > 1e-12  # points exactly on an edge may go either way
    np.testing.assert_array_equal(hits.hit[margin], inside[margin])
    np.testing.assert_allclose(hits.t[hits.hit], 0.5)


def test_broadcasting_all_rays_against_all_triangles():
    org, delta, (v0, v1, v2) = _random_rays_and_triangles(30)
    grid = intersect_rays_triangles(org[:, None], delta[:, None], v0[None], v1[None], v2[None], t_max=np.inf)
    assert grid.t.shape == (30, 30)
    for i in (0, 7, 29):
        for j in (0, 13):
            assert grid.t[i, j] == ray_triangle_intersect(org[i], delta[i], v0[j], v1[j], v2[j], min_t=np.inf)


def test_nearest_hit_matches_the_minimum_over_pairs():
    org, delta, _ = _random_rays_and_triangles(200)
    _, _, (v0, v1, v2) = _random_rays_and_triangles(60)
    pairs = intersect_rays_triangles(org[:, None], delta[:, None], v0[None], v1[None], v2[None], cull="none")
    nearest = nearest_triangle_hits(org, delta, v0, v1, v2, cull="none")
    np.testing.assert_array_equal(nearest.t, pairs.t.min(axis=1))
    hit = nearest.hit
    assert hit.sum() > 10
    np.testing.assert_array_equal(pairs.t[np.flatnonzero(hit), nearest.index[hit]], nearest.t[hit])
    assert np.all(nearest.index[~hit] == -1)
    np.testing.assert_array_equal(nearest.b1[hit], pairs.b1[np.flatnonzero(hit), nearest.index[hit]])


def test_nearest_hit_shape_errors():
    with pytest.raises(ValueError, match=r"\(T, 3\)"):
        nearest_triangle_hits(np.zeros(3), np.ones(3), np.zeros((2, 3)), np.zeros((3, 3)), np.zeros((2, 3)))


def test_batched_woo_equals_aabb3_and_broadcasts():
    lo = RNG.normal(size=(300, 3))
    hi = lo + RNG.uniform(0.1, 2, size=(300, 3))
    org = RNG.normal(size=(300, 3)) * 3
    aim = (lo + hi) / 2 + RNG.normal(size=(300, 3))
    delta = ((aim - org) * RNG.uniform(0.5, 2.0, size=(300, 1))).round(1)  # some zero components
    delta[::10, 1] = 0.0
    hits = intersect_rays_aabbs(org, delta, lo, hi)
    for k in range(300):
        t, normal = AABB3(lo[k], hi[k]).ray_intersect(org[k], delta[k], return_normal=True)
        assert hits.t[k] == t
        np.testing.assert_allclose(hits.normal[k], normal)
    assert 30 < hits.hit.sum() < 290
    many = intersect_rays_aabbs(org[:50, None], delta[:50, None], lo[None, :20], hi[None, :20])
    assert many.t.shape == (50, 20) and many.normal.shape == (50, 20, 3)
    assert many.t[3, 4] == AABB3(lo[4], hi[4]).ray_intersect(org[3], delta[3])


def test_readonly_float32_and_broadcast_inputs_give_the_same_hits():
    org, delta, (v0, v1, v2) = _random_rays_and_triangles(100)
    expected = intersect_rays_triangles(org, delta, v0, v1, v2, cull="none").t
    readonly = [np.broadcast_to(a, a.shape) for a in (org, delta, v0, v1, v2)]
    assert not readonly[0].flags.writeable
    np.testing.assert_array_equal(intersect_rays_triangles(*readonly, cull="none").t, expected)
    as32 = [a.astype(np.float32) for a in (org, delta, v0, v1, v2)]
    t32 = intersect_rays_triangles(*as32, cull="none").t
    assert t32.dtype == np.float64
    np.testing.assert_allclose(t32[np.isfinite(expected) & np.isfinite(t32)], expected[np.isfinite(expected) & np.isfinite(t32)], rtol=1e-5)
    per_ray_limit = intersect_rays_triangles(org, delta, v0, v1, v2, t_max=np.full(100, 0.5), cull="none")
    np.testing.assert_array_equal(per_ray_limit.t, np.where(expected <= 0.5, expected, np.inf))
