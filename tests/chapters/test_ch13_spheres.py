"""Chapter 13.13-13.15: sphere-sphere (static and moving), sphere-AABB (Arvo), sphere-plane
(static and moving), checked against dense time sampling."""

import numpy as np
import pytest

from impl.geometry import (
    classify_sphere_plane,
    intersect_moving_sphere_plane,
    intersect_moving_spheres,
    sphere_intersects_aabb,
    spheres_intersect,
)

RNG = np.random.default_rng(1313)


def test_static_spheres_touching_does_not_count():
    assert spheres_intersect([0.0, 0, 0], 1.0, [1.5, 0, 0], 1.0)
    assert not spheres_intersect([0.0, 0, 0], 1.0, [2.0, 0, 0], 1.0)


def _first_contact_by_sampling(c1, r1, d1, c2, r2, d2, samples=20001):
    t = np.linspace(0.0, 1.0, samples)
    gap = np.linalg.norm((c2 + t[:, None] * d2) - (c1 + t[:, None] * d1), axis=-1) - (r1 + r2)
    touching = gap <= 0
    return t[np.argmax(touching)] if touching.any() else np.inf


def test_moving_spheres_contact_distance_and_dense_sampling():
    hits = 0
    for _ in range(200):
        c1, c2 = RNG.normal(size=3) * 4, RNG.normal(size=3) * 4
        r1, r2 = RNG.uniform(0.2, 1.0, size=2)
        d1 = RNG.normal(size=3)
        d2 = d1 + (c1 - c2) * RNG.uniform(0.3, 1.5) + RNG.normal(size=3)  # mostly approaching
        if np.linalg.norm(c2 - c1) <= r1 + r2:
            continue
        t, hit = intersect_moving_spheres(c1, r1, d1, c2, r2, d2)
        sampled = _first_contact_by_sampling(c1, r1, d1, c2, r2, d2)
        if hit:
            hits += 1
            gap = np.linalg.norm((c2 + t * d2) - (c1 + t * d1))
            assert gap == pytest.approx(r1 + r2, rel=1e-9)
            assert sampled == pytest.approx(t, abs=1e-4)
            before = max(t - 1e-3, 0.0)
            assert np.linalg.norm((c2 + before * d2) - (c1 + before * d1)) > r1 + r2
        else:
            assert t == np.inf and sampled == np.inf
    assert hits > 50


def test_moving_spheres_special_cases():
    # already touching at t = 0
    assert intersect_moving_spheres([0.0, 0, 0], 1.0, [0.0, 0, 0], [2.0, 0, 0], 1.0, [5.0, 0, 0]) == (0.0, True)
    # would touch only after t = 1 (distance 4 to cover, displacement 3)
    t, hit = intersect_moving_spheres([0.0, 0, 0], 1.0, [0.0, 0, 0], [6.0, 0, 0], 1.0, [-3.0, 0, 0])
    assert not hit and t == np.inf
    t, hit = intersect_moving_spheres([0.0, 0, 0], 1.0, [0.0, 0, 0], [6.0, 0, 0], 1.0, [-3.0, 0, 0], t_max=2.0)
    assert hit and t == pytest.approx(4.0 / 3.0)
    # no relative motion, apart
    assert not intersect_moving_spheres([0.0, 0, 0], 1.0, [1.0, 1, 1], [6.0, 0, 0], 1.0, [1.0, 1, 1])[1]
    # moving apart
    assert not intersect_moving_spheres([0.0, 0, 0], 1.0, [0.0, 0, 0], [3.0, 0, 0], 1.0, [3.0, 0, 0])[1]


def test_moving_spheres_bound_erratum():
    # with the normalised direction the contact distance is 2 (of a 4-long motion): t = 0.5
    # the book's "t > 1 -> no contact" on the distance would wrongly reject it
    t, hit = intersect_moving_spheres([0.0, 0, 0], 1.0, [0.0, 0, 0], [4.0, 0, 0], 1.0, [-4.0, 0, 0])
    assert hit and t == pytest.approx(0.5)


def test_sphere_aabb_arvo_tangent_is_false():
    lo, hi = np.zeros(3), np.ones(3)
    assert sphere_intersects_aabb([2.0, 0.5, 0.5], 1.01, lo, hi)
    assert not sphere_intersects_aabb([2.0, 0.5, 0.5], 1.0, lo, hi)
    assert sphere_intersects_aabb([0.5, 0.5, 0.5], 0.01, lo, hi)  # inside
    corner_distance = np.sqrt(3.0)
    assert not sphere_intersects_aabb([2.0, 2.0, 2.0], corner_distance - 1e-9, lo, hi)
    assert sphere_intersects_aabb([2.0, 2.0, 2.0], corner_distance + 1e-9, lo, hi)


def test_sphere_aabb_matches_sampling():
    lo, hi = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 1.0, 3.0])
    grid = np.stack(np.meshgrid(*[np.linspace(a, b, 31) for a, b in zip(lo, hi)], indexing="ij"), -1).reshape(-1, 3)
    for _ in range(50):
        c, r = RNG.normal(size=3) * 3, RNG.uniform(0.2, 3)
        min_distance = np.min(np.linalg.norm(grid - c, axis=-1))
        if abs(min_distance - r) < 0.1:  # too close to call on this grid
            continue
        assert sphere_intersects_aabb(c, r, lo, hi) == (min_distance < r)


def test_classify_sphere_plane_at_the_boundaries():
    n, d = np.array([0.0, 1.0, 0.0]), 1.0
    centers = [[0, 3, 0], [0, 2, 0], [0, 1.5, 0], [0, 0, 0], [0, -1, 0]]
    np.testing.assert_array_equal(classify_sphere_plane(n, d, centers, 1.0), [1, 1, 0, -1, -1])


def test_moving_sphere_plane_touches_at_t():
    n = np.array([0.0, 0.6, 0.8])
    d, r = 2.0, 0.5
    for _ in range(100):
        c = RNG.normal(size=3) * 5
        delta = RNG.normal(size=3) * 10
        t, hit = intersect_moving_sphere_plane(c, r, delta, n, d, both_sides=True)
        dist0 = c @ n - d
        samples = np.linspace(0.0, 1.0, 20001)
        touching = np.abs((c + samples[:, None] * delta) @ n - d) <= r
        if hit and abs(dist0) >= r:
            assert abs((c + t * delta) @ n - d) == pytest.approx(r, abs=1e-9)
            assert samples[np.argmax(touching)] == pytest.approx(t, abs=1e-4)
        elif not hit:
            assert not touching.any()


def test_moving_sphere_plane_cases():
    n, d = np.array([0.0, 1.0, 0.0]), 0.0
    assert intersect_moving_sphere_plane([0.0, 3.0, 0.0], 1.0, [0.0, -4.0, 0.0], n, d)[0] == pytest.approx(0.5)
    assert intersect_moving_sphere_plane([0.0, 0.5, 0.0], 1.0, [0.0, 4.0, 0.0], n, d) == (0.0, True)  # straddling
    assert not intersect_moving_sphere_plane([0.0, 3.0, 0.0], 1.0, [0.0, 4.0, 0.0], n, d)[1]  # moving away
    assert not intersect_moving_sphere_plane([0.0, 3.0, 0.0], 1.0, [4.0, 0.0, 0.0], n, d)[1]  # parallel
    # from behind: only with both_sides (contact point c + r·n)
    assert not intersect_moving_sphere_plane([0.0, -3.0, 0.0], 1.0, [0.0, 4.0, 0.0], n, d)[1]
    t, hit = intersect_moving_sphere_plane([0.0, -3.0, 0.0], 1.0, [0.0, 4.0, 0.0], n, d, both_sides=True)
    assert hit and t == pytest.approx(0.5)
