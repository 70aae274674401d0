"""Chapter 12.6: triangle areas, barycentric coordinates (eq. 12.22, listing 12.3, eq. 12.24)
and the special points, with the inradius erratum."""

import numpy as np
import pytest

from impl.geometry import (
    area,
    area_base_height,
    area_heron,
    base_and_height,
    barycentric_2d,
    barycentric_3d,
    barycentric_3d_projected,
    centroid,
    circumcenter,
    circumradius,
    from_barycentric,
    incenter,
    inradius,
    perimeter,
    signed_area_2d,
    triangle_edges,
)

RNG = np.random.default_rng(126)


def _random_triangles(n, dim=3):
    return tuple(RNG.normal(size=(n, dim)) * 5 for _ in range(3))


def test_heron_cross_product_and_eq_12_20_agree():
    v = _random_triangles(200, 2)
    signed = signed_area_2d(*v)
    np.testing.assert_allclose(area(*v), np.abs(signed), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(area_heron(*v), np.abs(signed), rtol=1e-6, atol=1e-9)
    v3 = _random_triangles(200)
    np.testing.assert_allclose(area_heron(*v3), area(*v3), rtol=1e-6, atol=1e-9)


def test_eq_12_18_base_times_height_over_two():
    """A = b h / 2 with the base e1 and the height from v1, against |e1 x e2| / 2 (12.6.2) for
    random 2D and 3D triangles (rtol 1e-9: float64, a few operations), and a 3-4-5 example."""
    assert area_base_height(4.0, 3.0) == 6.0
    b, h = base_and_height([0.0, 3.0], [0.0, 0.0], [4.0, 0.0])      # base v2v3 along x, v1 above
    assert (float(b), float(h)) == (4.0, 3.0)
    for dim in (2, 3):
        v = _random_triangles(200, dim)
        b, h = base_and_height(*v)
        np.testing.assert_allclose(area_base_height(b, h), area(*v), rtol=1e-9)
        np.testing.assert_allclose(b, np.linalg.norm(v[2] - v[1], axis=-1), rtol=1e-15)


def test_eq_12_20_is_positive_for_clockwise_in_y_up():
    cw = (np.array([0.0, 0.0]), np.array([0.0, 1.0]), np.array([1.0, 0.0]))
    assert signed_area_2d(*cw) == pytest.approx(0.5)
    assert signed_area_2d(cw[0], cw[2], cw[1]) == pytest.approx(-0.5)


def test_laws_of_sines_and_cosines():
    v1, v2, v3 = _random_triangles(50)
    e1, e2, e3 = triangle_edges(v1, v2, v3)
    l1, l2, l3 = (np.linalg.norm(e, axis=-1) for e in (e1, e2, e3))
    # the interior angle at v1 is between v2 - v1 = e3 and v3 - v1 = -e2; at v2 between -e3 and e1
    cos1 = np.sum(e3 * -e2, axis=-1) / (l3 * l2)
    np.testing.assert_allclose(l1**2, l2**2 + l3**2 - 2 * l2 * l3 * cos1, rtol=1e-9)
    cos2 = np.sum(-e1 * e3, axis=-1) / (l1 * l3)
    sin1, sin2 = np.sqrt(1 - cos1**2), np.sqrt(1 - cos2**2)
    np.testing.assert_allclose(sin1 / l1, sin2 / l2, rtol=1e-6)
    np.testing.assert_allclose(perimeter(v1, v2, v3), l1 + l2 + l3)


def test_barycentric_vertices_sum_and_round_trip_2d():
    v = _random_triangles(100, 2)
    for i in range(3):
        b, ok = barycentric_2d(v[i], *v)
        assert np.all(ok)
        np.testing.assert_allclose(b, np.broadcast_to(np.eye(3)[i], b.shape), atol=1e-9)
    p = RNG.normal(size=(100, 2)) * 5
    b, _ = barycentric_2d(p, *v)
    np.testing.assert_allclose(b.sum(axis=-1), 1.0, atol=1e-9)
    np.testing.assert_allclose(from_barycentric(b, *v), p, atol=1e-8)


def test_barycentric_is_ratio_of_signed_areas():
    v = _random_triangles(100, 2)
    p = RNG.normal(size=(100, 2)) * 5
    b, _ = barycentric_2d(p, *v)
    whole = signed_area_2d(*v)
    np.testing.assert_allclose(b[:, 0], signed_area_2d(p, v[1], v[2]) / whole, atol=1e-9)
    np.testing.assert_allclose(b[:, 1], signed_area_2d(v[0], p, v[2]) / whole, atol=1e-9)


def test_sign_pattern_inside_and_outside():
    v = (np.array([0.0, 0.0]), np.array([0.0, 1.0]), np.array([1.0, 0.0]))
    b_in, _ = barycentric_2d([0.25, 0.25], *v)
    b_out, _ = barycentric_2d([1.0, 1.0], *v)
    assert np.all(b_in > 0)
    np.testing.assert_allclose(b_out, [-1.0, 1.0, 1.0])


def test_3d_methods_agree_in_plane_and_differ_off_plane():
    v = _random_triangles(200)
    weights = RNG.dirichlet([1, 1, 1], size=200) * 2 - 0.3  # inside and outside
    weights /= weights.sum(axis=-1, keepdims=True)
    p = from_barycentric(weights, *v)
    b_orth, ok1 = barycentric_3d(p, *v)
    b_proj, ok2 = barycentric_3d_projected(p, *v)
    assert np.all(ok1) and np.all(ok2)
    np.testing.assert_allclose(b_orth, weights, atol=1e-7)
    np.testing.assert_allclose(b_proj, weights, atol=1e-7)
    # off the plane the two projections differ (orthogonal vs along the dropped axis)
    n = np.cross(v[1] - v[0], v[2] - v[1])
    off = p + n / np.linalg.norm(n, axis=-1, keepdims=True)
    np.testing.assert_allclose(barycentric_3d(off, *v)[0], weights, atol=1e-7)
    assert not np.allclose(barycentric_3d_projected(off, *v)[0], weights, atol=1e-3)


def test_listing_12_3_drops_each_axis():
    # normals dominated by x, by y and by z: each branch of listing 12.3
    for normal_axis in range(3):
        u, w = [(1, 2), (2, 0), (0, 1)][normal_axis]
        v1, v2, v3 = np.zeros(3), np.zeros(3), np.zeros(3)
        v2[u], v3[w] = 1.0, 1.0
        v1[normal_axis] = v2[normal_axis] = v3[normal_axis] = 2.0
        p = 0.2 * v1 + 0.3 * v2 + 0.5 * v3
        b, ok = barycentric_3d_projected(p, v1, v2, v3)
        assert ok
        np.testing.assert_allclose(b, [0.2, 0.3, 0.5], atol=1e-12)


def test_degenerate_triangle_has_no_barycentrics():
    line = (np.array([0.0, 0, 0]), np.array([1.0, 1, 1]), np.array([2.0, 2, 2]))
    for method in (barycentric_3d, barycentric_3d_projected):
        b, ok = method([0.5, 0.5, 0.5], *line)
        assert not ok and np.all(b == 0)
    b, ok = barycentric_2d([0.0, 0.0], [0.0, 0.0], [1.0, 1.0], [2.0, 2.0])
    assert not ok and np.all(np.isfinite(b))


def test_centroid_and_special_points_of_an_equilateral_triangle():
    angles = np.array([90.0, -30.0, 210.0]) * np.pi / 180  # clockwise
    v = tuple(np.array([np.cos(a), np.sin(a), 0.0]) for a in angles)
    for point in (centroid(*v), incenter(*v), circumcenter(*v)):
        np.testing.assert_allclose(point, 0.0, atol=1e-12)
    assert circumradius(*v) == pytest.approx(1.0)
    assert inradius(*v) == pytest.approx(0.5)


def _distance_to_line(p, a, b):
    d = b - a
    return np.linalg.norm(np.cross(p - a, d), axis=-1) / np.linalg.norm(d, axis=-1)


def test_incentre_is_equidistant_from_the_edges_by_the_corrected_inradius():
    v1, v2, v3 = _random_triangles(100)
    c, r = incenter(v1, v2, v3), inradius(v1, v2, v3)
    for a, b in ((v2, v3), (v3, v1), (v1, v2)):
        np.testing.assert_allclose(_distance_to_line(c, a, b), r, rtol=1e-8)
    # the printed A/p is half of it: it fails the same check
    printed = area(v1, v2, v3) / perimeter(v1, v2, v3)
    assert not np.allclose(_distance_to_line(c, v2, v3), printed, rtol=1e-3)
    np.testing.assert_allclose(printed * 2, r)


def test_circumcentre_is_equidistant_from_the_vertices():
    v1, v2, v3 = _random_triangles(100)
    c, r = circumcenter(v1, v2, v3), circumradius(v1, v2, v3)
    for v in (v1, v2, v3):
        np.testing.assert_allclose(np.linalg.norm(v - c, axis=-1), r, rtol=1e-7)


def test_right_triangle_circumcentre_is_the_hypotenuse_midpoint():
    v1, v2, v3 = np.array([0.0, 0.0, 0.0]), np.array([0.0, 3.0, 0.0]), np.array([4.0, 0.0, 0.0])
    np.testing.assert_allclose(circumcenter(v1, v2, v3), (v2 + v3) / 2)
    assert circumradius(v1, v2, v3) == pytest.approx(2.5)
    np.testing.assert_allclose(centroid([0.0, 0.0], [0.0, 3.0], [3.0, 0.0]), [1.0, 1.0])


def test_degenerate_special_points():
    line = (np.array([0.0, 0, 0]), np.array([1.0, 0, 0]), np.array([3.0, 0, 0]))
    assert inradius(*line) == 0.0
    # l1 = 2, l2 = 3, l3 = 1: (2·0 + 3·1 + 1·3)/6 = 1, finite
    np.testing.assert_allclose(incenter(*line), [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="no circumcentre"):
        circumcenter(*line)
    with pytest.raises(ValueError, match="coincident"):
        incenter(np.ones(3), np.ones(3), np.ones(3))
