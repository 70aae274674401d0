"""Chapter 12.7: convexity tests (listing 12.4 and the vertex-normal test) and fanning."""

import numpy as np
import pytest

from impl.geometry import (
    angle_sum,
    area,
    concave_vertices,
    fan_indices,
    fan_triangles,
    is_convex,
    polygon_signed_area_2d,
    signed_area_2d,
    triangulate_max_min_angle,
)


def _regular(n, radius=1.0):
    angles = -np.linspace(0, 2 * np.pi, n, endpoint=False)  # clockwise, y up
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)


SQUARE = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])
L_SHAPE = np.array([[0.0, 0], [0, 2], [1, 2], [1, 1], [2, 1], [2, 0]])
STAR = np.array(
    [(np.cos(a) * r, np.sin(a) * r) for a, r in zip(-np.linspace(0, 2 * np.pi, 10, endpoint=False), [2, 1] * 5)]
)


@pytest.mark.parametrize("n", [3, 4, 5, 8, 17])
def test_regular_polygons_are_convex(n):
    polygon = _regular(n)
    assert is_convex(polygon)
    assert angle_sum(polygon) == pytest.approx((n - 2) * np.pi)
    assert not np.any(concave_vertices(polygon))


def test_square_l_shape_and_star():
    assert is_convex(SQUARE)
    assert not is_convex(L_SHAPE)
    assert not is_convex(STAR)
    np.testing.assert_array_equal(concave_vertices(L_SHAPE), [False, False, False, True, False, False])
    np.testing.assert_array_equal(concave_vertices(STAR), [False, True] * 5)


def test_angle_sum_and_vertex_normal_tests_agree_in_3d():
    rng = np.random.default_rng(127)
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for polygon in (SQUARE, L_SHAPE, STAR, _regular(7)):
        moved = np.concatenate([polygon, np.zeros((len(polygon), 1))], axis=-1) @ rotation + 4.0
        assert is_convex(moved) == (not np.any(concave_vertices(moved))) == is_convex(polygon)


def test_repeated_vertex_is_a_documented_degenerate_case():
    doubled = np.array([[0.0, 0.0], [0.0, 1.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]])
    # both ends of the zero-length edge count π/2 (its unit vector is 0), the three real
    # corners π/2 each: 5π/2 < (5 - 2)π, so listing 12.4 calls it concave ("convex if the test
    # says so", 12.7.3), with no NaN from normalising the zero edge
    assert angle_sum(doubled) == pytest.approx(2.5 * np.pi)
    assert not is_convex(doubled)


@pytest.mark.parametrize("polygon", [SQUARE, _regular(9), STAR[::2]])
def test_fan_has_n_minus_2_triangles_covering_the_area(polygon):
    n = len(polygon)
    indices = fan_indices(n)
    assert indices.shape == (n - 2, 3) and indices.dtype == np.int32
    np.testing.assert_array_equal(indices[0], [0, 1, 2])
    triangles = fan_triangles(polygon)
    areas = signed_area_2d(triangles[:, 0], triangles[:, 1], triangles[:, 2])
    assert np.all(areas > 0)  # the fan keeps the clockwise winding
    assert areas.sum() == pytest.approx(polygon_signed_area_2d(polygon))
    assert area(triangles[:, 0], triangles[:, 1], triangles[:, 2]).sum() == pytest.approx(abs(polygon_signed_area_2d(polygon)))


def test_trapezoid_area_is_positive_for_clockwise():
    assert polygon_signed_area_2d(SQUARE) == pytest.approx(1.0)
    assert polygon_signed_area_2d(SQUARE[::-1]) == pytest.approx(-1.0)
    assert polygon_signed_area_2d(L_SHAPE) == pytest.approx(3.0)


def test_fan_rejects_fewer_than_three_vertices():
    with pytest.raises(ValueError, match="n >= 3"):
        fan_indices(2)


def _min_angle(polygon, triangles):
    worst = np.pi
    for tri in polygon[triangles]:
        for k in range(3):
            a, b = tri[k - 1] - tri[k], tri[(k + 1) % 3] - tri[k]
            worst = min(worst, np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)))
    return worst


@pytest.mark.parametrize(
    "polygon",
    [SQUARE, _regular(10), _regular(7) * [6.0, 1.0], np.array([[0.0, 0], [0, 1], [0.1, 1.3], [3, 1.2], [3.2, 0.4], [2, -0.1]])],
)
def test_max_min_angle_triangulation_covers_the_polygon_without_slivers(polygon):
    n = len(polygon)
    triangles = triangulate_max_min_angle(polygon)
    assert triangles.shape == (n - 2, 3) and triangles.dtype == np.int32
    areas = signed_area_2d(*(polygon[triangles[:, k]] for k in range(3)))
    assert np.all(areas > 0)  # winding kept
    assert areas.sum() == pytest.approx(polygon_signed_area_2d(polygon))
    edges = {tuple(sorted(e)) for t in triangles for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))}
    assert len(edges) == n + (n - 3)  # every boundary edge plus n - 3 distinct diagonals
    assert _min_angle(polygon, triangles) >= _min_angle(polygon, fan_indices(n)) - 1e-12


@pytest.mark.parametrize("n", [6, 8, 9])
def test_max_min_angle_avoids_the_fans_slivers_on_a_stretched_polygon(n):
    # a regular n-gon stretched 3:1 with v1 at a long end: the fan from v1 makes slivers
    # (min angle 0.12-0.19 rad), the diagonal split keeps it above 0.36 rad
    polygon = _regular(n) * [3.0, 1.0]
    assert _min_angle(polygon, triangulate_max_min_angle(polygon)) > 2.5 * _min_angle(polygon, fan_indices(n))
