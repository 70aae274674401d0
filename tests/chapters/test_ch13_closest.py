"""Chapter 13.1-13.5: closest points on lines, rays, planes, spheres and AABBs, checked by
their defining properties and against brute-force minimisation."""

import numpy as np
import pytest

from impl.geometry import (
    closest_point_on_aabb,
    closest_point_on_line,
    closest_point_on_plane,
    closest_point_on_ray,
    closest_point_on_sphere,
    closest_point_on_unit_ray,
    signed_distance,
)

RNG = np.random.default_rng(131)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_line_and_plane_closest_points_are_idempotent_and_orthogonal():
    for dim in (2, 3):
        n, d = _unit(RNG.normal(size=(50, dim))), RNG.normal(size=50) * 3
        q = RNG.normal(size=(50, dim)) * 10
        closest = closest_point_on_line(q, n, d) if dim == 2 else closest_point_on_plane(q, n, d)
        np.testing.assert_allclose(np.sum(closest * n, axis=-1), d, atol=1e-12)  # on the primitive
        np.testing.assert_allclose(closest_point_on_line(closest, n, d), closest, atol=1e-12)
        offset = closest - q  # parallel to n, its length the eq. 12.14 distance
        np.testing.assert_allclose(np.linalg.norm(np.cross(_pad(offset), _pad(n)), axis=-1), 0.0, atol=1e-10)
        np.testing.assert_allclose(np.linalg.norm(offset, axis=-1), np.abs(signed_distance(q, n, d)), atol=1e-12)


def _pad(v):
    return v if v.shape[-1] == 3 else np.concatenate([v, np.zeros(v.shape[:-1] + (1,))], axis=-1)


def test_non_unit_ray_matches_brute_force_and_catches_the_norm_erratum():
    p_org, delta = np.array([1.0, 2.0, 3.0]), np.array([4.0, -2.0, 6.0])  # |delta| = 7.48
    samples = p_org + np.linspace(0, 1, 100001)[:, None] * delta
    for q in RNG.normal(size=(20, 3)) * 6:
        point, t = closest_point_on_ray(q, p_org, delta)
        best = samples[np.argmin(np.linalg.norm(samples - q, axis=-1))]
        np.testing.assert_allclose(point, best, atol=1e-4 * np.linalg.norm(delta))
    # the printed t = d·(q - p)/|d| overshoots by |d| for a non-unit d
    q = p_org + 0.3 * delta
    printed_t = delta @ (q - p_org) / np.linalg.norm(delta)
    assert closest_point_on_ray(q, p_org, delta)[1] == pytest.approx(0.3)
    assert printed_t == pytest.approx(0.3 * np.linalg.norm(delta))


def test_ray_clamps_to_its_ends():
    p_org, delta = np.zeros(3), np.array([1.0, 0.0, 0.0])
    points, t = closest_point_on_ray([[-5.0, 1.0, 0.0], [5.0, 1.0, 0.0], [0.5, 3.0, 0.0]], p_org, delta)
    np.testing.assert_allclose(t, [0.0, 1.0, 0.5])
    np.testing.assert_allclose(points, [[0, 0, 0], [1, 0, 0], [0.5, 0, 0]])
    point, t = closest_point_on_unit_ray([20.0, 1.0, 0.0], p_org, delta, 7.0)
    assert t == 7.0 and point[0] == 7.0


def test_zero_length_ray_returns_its_origin():
    point, t = closest_point_on_ray([5.0, 5.0, 5.0], [1.0, 2.0, 3.0], [0.0, 0.0, 0.0])
    assert t == 0.0
    np.testing.assert_array_equal(point, [1.0, 2.0, 3.0])


def test_sphere_closest_point_is_on_the_sphere_and_on_the_centre_line():
    c, r = np.array([1.0, -2.0, 0.5]), 2.5
    q = RNG.normal(size=(100, 3)) * 6
    closest = closest_point_on_sphere(q, c, r)
    np.testing.assert_allclose(np.linalg.norm(closest - c, axis=-1), r, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(np.cross(closest - c, q - c), axis=-1), 0.0, atol=1e-9)
    assert np.all(np.sum((closest - c) * (q - c), axis=-1) > 0)  # same side as q
    np.testing.assert_allclose(closest_point_on_sphere(closest, c, r), closest, atol=1e-12)


def test_sphere_centre_has_a_documented_answer_and_2d_circles_work():
    np.testing.assert_allclose(closest_point_on_sphere([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], 2.0), [3.0, 2.0, 3.0])
    np.testing.assert_allclose(closest_point_on_sphere([3.0, 0.0], [0.0, 0.0], 1.0), [1.0, 0.0])


def test_aabb_closest_point_matches_a_grid_search():
    lo, hi = np.array([-1.0, 0.0, 2.0]), np.array([1.0, 3.0, 2.5])
    axes = [np.linspace(a, b, 41) for a, b in zip(lo, hi)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    for q in RNG.normal(size=(30, 3)) * 4:
        best = grid[np.argmin(np.linalg.norm(grid - q, axis=-1))]
        closest = closest_point_on_aabb(q, lo, hi)
        spacing = (hi - lo) / 40
        assert np.all(np.abs(closest - best) <= spacing / 2 + 1e-12)
    inside = np.array([0.2, 1.0, 2.2])
    np.testing.assert_array_equal(closest_point_on_aabb(inside, lo, hi), inside)
