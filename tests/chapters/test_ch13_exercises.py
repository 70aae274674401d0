"""Chapter 13.21 exercises with the checklist's computed answers (4-digit inputs used as given,
not renormalised; answers to 4 decimals, so abs 1e-4)."""

import numpy as np
import pytest

from impl.geometry import (
    AABB3,
    aabb_plane_extent,
    barycentric_3d,
    classify_aabb_plane,
    closest_point_on_line,
    closest_point_on_plane,
    closest_point_on_sphere,
    closest_point_on_aabb,
    closest_point_on_unit_ray,
    intersect_lines_2d,
    intersect_moving_aabbs,
    intersect_moving_sphere_plane,
    intersect_moving_spheres,
    intersect_ray_plane,
    intersect_ray_sphere,
    intersect_rays_3d,
    intersect_three_planes,
    aabbs_intersect,
    plane_from_points,
    ray_triangle_intersect,
    raw_best_fit_normal,
    signed_distance,
    LineRelation,
)

TOL = 1e-4


def test_1_closest_point_on_a_2d_line():
    n = np.array([0.3511, 0.9363])
    np.testing.assert_allclose(closest_point_on_line([10.0, 20.0], n, 6.0), [4.2992, 4.7973], atol=TOL)
    assert signed_distance([10.0, 20.0], n, 6.0) == pytest.approx(16.2370, abs=TOL)
    np.testing.assert_allclose(closest_point_on_line([4.0, 3.0], n, 6.0), [4.6273, 4.6729], atol=TOL)
    assert signed_distance([4.0, 3.0], n, 6.0) == pytest.approx(-1.7867, abs=TOL)


def test_2_closest_point_on_a_unit_ray():
    p0, u = np.array([3.0, 4.0, 5.0]), np.array([0.2673, 0.8018, 0.5345])
    point, t = closest_point_on_unit_ray([18.0, 7.0, 32.0], p0, u, 50.0)
    assert t == pytest.approx(20.8464, abs=TOL)
    np.testing.assert_allclose(point, [8.5722, 20.7146, 16.1424], atol=TOL)
    point, t = closest_point_on_unit_ray([13.0, 52.0, 26.0], p0, u, 50.0)
    assert t == 50.0
    np.testing.assert_allclose(point, [16.3650, 44.0900, 31.7250], atol=TOL)
    _, unclamped = closest_point_on_unit_ray([13.0, 52.0, 26.0], p0, u, np.inf)
    assert unclamped == pytest.approx(52.3839, abs=TOL)


def test_3_closest_point_on_a_plane():
    n = np.array([0.4838, 0.8602, -0.1613])
    np.testing.assert_allclose(closest_point_on_plane([3.0, 6.0, 9.0], n, 42.0), [20.8228, 37.6890, 3.0579], atol=TOL)
    np.testing.assert_allclose(closest_point_on_plane([7.0, 9.0, 42.0], n, 42.0), [25.2132, 41.3833, 35.9277], atol=TOL)
    assert signed_distance([3.0, 6.0, 9.0], n, 42.0) == pytest.approx(-36.8391, abs=TOL)


def test_4_closest_point_on_a_sphere():
    np.testing.assert_allclose(closest_point_on_sphere([3.0, -17.0, 6.0], [2.0, 6.0, 9.0], 1.0), [2.0431, 5.0093, 8.8708], atol=TOL)


def test_5_closest_point_on_an_aabb():
    np.testing.assert_allclose(closest_point_on_aabb([23.0, -9.0, 12.0], [2.0, 4.0, 6.0], [8.0, 14.0, 26.0]), [8.0, 4.0, 12.0])


def test_6_two_2d_lines():
    point, relation = intersect_lines_2d([-0.7863, 0.6178], 8.0, [0.2688, 0.9632], 2.0)
    assert relation == LineRelation.INTERSECTING
    np.testing.assert_allclose(point, [-7.0065, 4.0317], atol=TOL)


def test_7_two_3d_rays_are_skew():
    r = intersect_rays_3d([2.0, 8.0, 3.0], [0.3429, -0.9077, 0.2420], [1.0, 6.0, 13.0], [-0.7079, -0.6926, 0.1385])
    assert r.t1 == pytest.approx(2.9530, abs=TOL) and r.t2 == pytest.approx(-2.2395, abs=TOL)
    np.testing.assert_allclose(r.point1, [3.0126, 5.3196, 3.7146], atol=TOL)
    np.testing.assert_allclose(r.point2, [2.5853, 7.5511, 12.6898], atol=TOL)
    assert r.gap == pytest.approx(9.2583, abs=TOL) and r.relation == LineRelation.SKEW


def test_8_ray_hits_the_back_of_a_plane():
    d, n = np.array([0.4417, 0.5822, 0.6826]), np.array([0.6125, 0.4261, 0.6658])
    assert d @ n == pytest.approx(0.9731, abs=TOL)
    t, hit = intersect_ray_plane([0.0, 0.0, 0.0], d, n, 11.0, t_max=np.inf)
    assert hit and t == pytest.approx(11.3042, abs=TOL)
    np.testing.assert_allclose(t * d, [4.9931, 6.5813, 7.7162], atol=TOL)
    assert not intersect_ray_plane([0.0, 0.0, 0.0], d, n, 11.0, t_max=np.inf, front_only=True)[1]


def test_9_aabb_entirely_behind_a_plane():
    lo, hi, n = [7.0, -4.0, 16.0], [18.0, 4.0, 26.0], [-0.4472, 0.0, -0.8944]
    min_d, max_d = aabb_plane_extent(lo, hi, n)
    assert min_d == pytest.approx(-31.3040, abs=TOL) and max_d == pytest.approx(-17.4408, abs=TOL)
    assert classify_aabb_plane(lo, hi, n, 13.0) == -1
    assert AABB3(lo, hi).classify_plane(n, 13.0) == -1


def test_10_three_planes():
    point, ok = intersect_three_planes(
        [-0.5973, 0.6652, -0.4480], 2.0, [0.7613, 0.2900, -0.5800], 3.0, [0.3128, 0.8096, 0.4968], 5.0
    )
    assert ok
    np.testing.assert_allclose(point, [2.1880, 5.1592, 0.2791], atol=TOL)


def test_11_ray_sphere_entry():
    p0, d = np.array([-10.1275, -9.6922, -9.7103]), np.array([0.5179, 0.6330, 0.5754])
    t, hit = intersect_ray_sphere(p0, d, [0.0, 0.0, 0.0], 10.0, t_max=np.inf)
    # |d| = 0.999997: t is in units of d (the book's formula with d as given differs by 1.4e-5)
    assert hit and t == pytest.approx(7.1135, abs=TOL)
    np.testing.assert_allclose(p0 + t * d, [-6.4434, -5.1893, -5.6172], atol=TOL)


def test_12_moving_spheres_collide():
    t, hit = intersect_moving_spheres([42.0, 9.0, 90.0], 7.0, [27.0, 38.0, -37.0], [41.0, 80.0, 41.0], 5.0, [24.0, -38.0, 10.0])
    assert hit and t == pytest.approx(0.8454, abs=TOL)
    c1 = np.array([42.0, 9.0, 90.0]) + t * np.array([27.0, 38.0, -37.0])
    c2 = np.array([41.0, 80.0, 41.0]) + t * np.array([24.0, -38.0, 10.0])
    np.testing.assert_allclose(c1, [64.8247, 41.1237, 58.7217], atol=1e-3)
    np.testing.assert_allclose(c2, [61.2886, 47.8763, 49.4536], atol=1e-3)
    assert np.linalg.norm(c1 - c2) == pytest.approx(12.0, abs=TOL)


def test_13_sphere_behind_a_plane():
    c, n = np.array([78.0, 43.0, 43.0]), np.array([0.5358, -0.7778, -0.3284])
    assert signed_distance(c, n, 900.0) == pytest.approx(-905.7742, abs=TOL)
    assert not intersect_moving_sphere_plane(c, 3.0, [9.0, 2.0, 1.0], n, 900.0, t_max=np.inf)[1]  # front-only
    t, hit = intersect_moving_sphere_plane(c, 3.0, [9.0, 2.0, 1.0], n, 900.0, t_max=np.inf, both_sides=True)
    assert hit and t == pytest.approx(307.2542, abs=TOL)
    assert t * np.linalg.norm([9.0, 2.0, 1.0]) == pytest.approx(2849.3579, abs=1e-3)
    assert not intersect_moving_sphere_plane(c, 3.0, [-9.0, -2.0, -1.0], n, 900.0, t_max=np.inf, both_sides=True)[1]


def test_14_no_ray_hits_the_triangle():
    v = [np.array(p) for p in ([78.0, 59.0, 29.0], [21.0, 172.0, 65.0], [7.0, 6.0, 0.0])]
    np.testing.assert_allclose(raw_best_fit_normal(np.stack(v)), [-1369.0, -4209.0, 11044.0])
    n, d = plane_from_points(*v)
    np.testing.assert_allclose(n, [-0.1151, -0.3538, 0.9282], atol=TOL)
    assert d == pytest.approx(-2.9280, abs=TOL)
    cases = [
        ([0.6956, 0.6068, 0.3848], -46.8596, [-0.5515, -0.0314, 1.5829]),
        ([0.3839, 0.3839, 0.8398], -4.8837, [-0.1234, -0.0080, 1.1314]),
        ([0.7208, 0.1941, 0.6654], -6.2827, [-0.1641, 0.0089, 1.1552]),
    ]
    for direction, t_line, b_line in cases:
        direction = np.array(direction)
        assert ray_triangle_intersect([0.0, 0.0, 0.0], direction, *v, min_t=np.inf) == np.inf
        assert ray_triangle_intersect([0.0, 0.0, 0.0], direction, *v, min_t=np.inf, cull="none") == np.inf
        assert not intersect_ray_plane([0.0, 0.0, 0.0], direction, n, d, t_max=np.inf)[1]  # t < 0
        t = d / (direction @ n)  # as an infinite line
        assert t == pytest.approx(t_line, abs=1e-3)
        b, _ = barycentric_3d(t * direction, *v)
        np.testing.assert_allclose(b, b_line, atol=TOL)


def test_15_moving_aabbs_of_the_exercise_12_spheres():
    s_lo, s_hi, m_lo, m_hi = [35.0, 2.0, 83.0], [49.0, 16.0, 97.0], [36.0, 75.0, 36.0], [46.0, 85.0, 46.0]
    assert not aabbs_intersect(s_lo, s_hi, m_lo, m_hi)[0]
    t, hit = intersect_moving_aabbs(s_lo, s_hi, m_lo, m_hi, [-3.0, -76.0, 47.0])
    assert hit and t == pytest.approx(37.0 / 47.0) and t == pytest.approx(0.7872, abs=TOL)
    assert t < 0.8454  # the boxes touch before the spheres, as they must
