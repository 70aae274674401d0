"""Chapter 12.7: complex polygons made simple by seams (12.7.1), self-intersection (12.7.2),
convexity tests (listing 12.4 and the vertex-normal test) and fanning."""

import numpy as np
import pytest

from impl.geometry import simple_polygon as topo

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


# ---- 12.7.1 complex polygons made simple by seams, 12.7.2 self-intersection --------------------
def _ring(x0, y0, x1, y1, clockwise=True):
    r = np.array([[x0, y0], [x0, y1], [x1, y1], [x1, y0]], float)   # clockwise, y up
    return r if clockwise else r[::-1]


U_SHAPE = np.array([[0.0, 0], [0, 10], [3, 10], [3, 3], [7, 3], [7, 10], [10, 10], [10, 0]])   # clockwise


@pytest.mark.parametrize("outer, holes", [
    (_ring(0, 0, 10, 10), [_ring(2, 2, 4, 4, clockwise=False)]),
    (_ring(0, 0, 10, 10), [_ring(2, 2, 4, 4), _ring(6, 6, 8, 8), _ring(6, 1, 8, 3, clockwise=False)]),
    (U_SHAPE, [_ring(1, 4, 2, 8), _ring(8, 4, 9, 8), _ring(2, 1, 8, 2)]),
    (_regular(12, 5.0), [_regular(5, 1.0)[::-1] + [1.5, 0.5], _ring(-3, -1, -2, 1)]),
])
def test_holes_become_a_simple_polygon_with_seam_edges(outer, holes):
    """Fig. 12.27: per hole one pair of coincident opposite seam edges; the result is one
    boundary, not self-intersecting, with area outer - holes and the interior outer minus holes
    (even-odd at 2000 random points). Tolerances: 1e-9 on areas of size ~100 (float64 sums)."""
    res = topo.bridge_holes(outer, holes)
    v, n = res.vertices, len(res.vertices)
    assert n == len(outer) + sum(len(h) + 2 for h in holes) and len(res.seams) == len(holes)
    for a, b in res.seams:
        assert np.array_equal(v[a], v[(b + 1) % n]) and np.array_equal(v[(a + 1) % n], v[b])
    hole_area = sum(abs(polygon_signed_area_2d(h)) for h in holes)
    assert polygon_signed_area_2d(v) == pytest.approx(polygon_signed_area_2d(outer) - hole_area, abs=1e-9)
    assert not topo.is_self_intersecting(v)
    pts = np.random.default_rng(3).uniform(v.min(0) - 1, v.max(0) + 1, (2000, 2))
    expect = topo.point_in_polygon(outer, pts)
    for h in holes:
        expect &= ~topo.point_in_polygon(h, pts)
    assert np.array_equal(topo.point_in_polygon(v, pts), expect)


def test_bridge_holes_bad_input():
    with pytest.raises(ValueError, match="clockwise"):
        topo.bridge_holes(_ring(0, 0, 10, 10, clockwise=False))
    with pytest.raises(ValueError, match=r"holes\[0\] is not inside"):
        topo.bridge_holes(_ring(0, 0, 10, 10), [_ring(12, 2, 14, 4)])
    with pytest.raises(ValueError, match=r"holes\[1\]"):
        topo.bridge_holes(_ring(0, 0, 10, 10), [_ring(2, 2, 4, 4), [[2.5, 2.5], [2.5, 3.5], [3.5, 3.0]]])


@pytest.mark.parametrize("name, poly, crossing", [
    ("square", SQUARE, False),
    ("concave L", L_SHAPE, False),
    ("U", U_SHAPE, False),
    ("bow tie", [[0, 0], [1, 1], [1, 0], [0, 1]], True),
    ("pentagram", _regular(5)[[0, 2, 4, 1, 3]], True),
    ("vertex on an edge (T)", [[0, 0], [0, 4], [4, 4], [4, 0], [2, 0], [2, 4], [1, 1]], True),
    ("collinear overlap", [[0, 0], [0, 2], [3, 2], [3, 0], [1, 0], [1, 1], [2, 1], [2, 0]], True),
    ("seam pair only", [[0, 0], [0, 4], [4, 4], [4, 0], [1, 0], [1, 1], [2, 1], [2, 2], [1, 2], [1, 1], [1, 0]], False),
])
def test_self_intersection_12_7_2(name, poly, crossing):
    assert topo.is_self_intersecting(np.asarray(poly, float)) == crossing, name


def test_self_intersections_names_the_crossing_edges():
    assert topo.self_intersections([[0, 0], [1, 1], [1, 0], [0, 1]]) == [(0, 2)]
    assert len(topo.self_intersections(_regular(5)[[0, 2, 4, 1, 3]])) == 5
