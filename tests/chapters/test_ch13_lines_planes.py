"""Chapter 13.7, 13.8, 13.11: two 2D lines, two 3D rays, three planes (with the eq. 13.7
sign erratum), including parallel and coincident cases."""

import numpy as np
import pytest

from impl.geometry import LineRelation, intersect_lines_2d, intersect_rays_3d, intersect_three_planes

RNG = np.random.default_rng(137)


def test_2d_lines_result_satisfies_both_equations():
    n1, n2 = RNG.normal(size=(100, 2)), RNG.normal(size=(100, 2))
    d1, d2 = RNG.normal(size=100), RNG.normal(size=100)
    point, relation = intersect_lines_2d(n1, d1, n2, d2)
    assert np.all(relation == LineRelation.INTERSECTING)
    np.testing.assert_allclose(np.sum(point * n1, axis=-1), d1, atol=1e-8)
    np.testing.assert_allclose(np.sum(point * n2, axis=-1), d2, atol=1e-8)


def test_2d_parallel_and_coincident_lines():
    point, relation = intersect_lines_2d([1.0, 2.0], 3.0, [2.0, 4.0], 7.0)
    assert relation == LineRelation.PARALLEL and np.all(np.isfinite(point))
    point, relation = intersect_lines_2d([1.0, 2.0], 3.0, [-2.0, -4.0], -6.0)
    assert relation == LineRelation.COINCIDENT
    assert point @ [1.0, 2.0] == pytest.approx(3.0)  # a point on both lines


def test_3d_rays_connecting_segment_is_perpendicular_to_both():
    p1, d1, p2, d2 = (RNG.normal(size=(100, 3)) for _ in range(4))
    result = intersect_rays_3d(p1, d1 * 3, p2, d2 * 0.5)
    gap = result.point2 - result.point1
    np.testing.assert_allclose(np.sum(gap * d1, axis=-1), 0.0, atol=1e-9)
    np.testing.assert_allclose(np.sum(gap * d2, axis=-1), 0.0, atol=1e-9)
    assert np.all(result.relation == LineRelation.SKEW)


def test_3d_coplanar_rays_meet_with_zero_gap():
    result = intersect_rays_3d([0.0, 0, 0], [2.0, 0, 0], [1.0, -1, 0], [0.0, 4, 0])
    assert result.relation == LineRelation.INTERSECTING
    assert result.t1 == pytest.approx(0.5) and result.t2 == pytest.approx(0.25)
    assert result.gap == pytest.approx(0.0)


def test_3d_parallel_and_coincident_rays_are_flagged():
    parallel = intersect_rays_3d([0.0, 0, 0], [1.0, 0, 0], [0.0, 2, 0], [-3.0, 0, 0])
    assert parallel.relation == LineRelation.PARALLEL
    assert parallel.gap == pytest.approx(2.0)
    coincident = intersect_rays_3d([0.0, 0, 0], [1.0, 0, 0], [5.0, 0, 0], [2.0, 0, 0])
    assert coincident.relation == LineRelation.COINCIDENT
    assert coincident.t2 == pytest.approx(-2.5)


def _printed_three_planes(n1, d1, n2, d2, n3, d3):
    """Eq. 13.7 as printed: d1(n3 x n2) in the first term."""
    return (d1 * np.cross(n3, n2) + d2 * np.cross(n3, n1) + d3 * np.cross(n1, n2)) / (np.cross(n1, n2) @ n3)


def test_three_planes_satisfy_all_three_and_printed_form_fails():
    for _ in range(50):
        n = RNG.normal(size=(3, 3))
        d = RNG.normal(size=3)
        point, ok = intersect_three_planes(n[0], d[0], n[1], d[1], n[2], d[2])
        assert ok
        np.testing.assert_allclose(n @ point, d, atol=1e-8 * max(1, np.abs(point).max()))
    n = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1]])
    printed = _printed_three_planes(n[0], 1.0, n[1], 2.0, n[2], 3.0)
    assert not np.allclose(n @ printed, [1.0, 2.0, 3.0])


def test_three_planes_degenerate():
    point, ok = intersect_three_planes([1.0, 0, 0], 1.0, [2.0, 0, 0], 5.0, [0.0, 0, 1], 0.0)
    assert not ok and np.all(point == 0)
    # three planes through one line: no unique point
    _, ok = intersect_three_planes([1.0, 0, 0], 0.0, [0.0, 1, 0], 0.0, [1.0, 1, 0], 0.0)
    assert not ok
