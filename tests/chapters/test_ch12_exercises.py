"""Chapter 12.8 exercises, with the answers computed in the checklist (4 decimals: abs 1e-4)."""

import numpy as np
import pytest

from impl.geometry import (
    area,
    barycentric_3d,
    barycentric_3d_projected,
    centroid,
    circumcenter,
    circumradius,
    from_barycentric,
    implicit_to_slope_intercept,
    incenter,
    inradius,
    perimeter,
    plane_from_points,
    raw_best_fit_normal,
    signed_distance,
)

TOL = 1e-4  # the checklist rounds to 4 decimals
V1, V2, V3 = np.array([6.0, 10.0, -2.0]), np.array([3.0, -1.0, 17.0]), np.array([-9.0, 8.0, 0.0])


def test_exercise_1_slope_and_intercept():
    m, b = implicit_to_slope_intercept([4.0, 7.0], 42.0)
    assert m == pytest.approx(-0.5714, abs=TOL) and b == pytest.approx(6.0, abs=TOL)


def test_exercise_2a_plane():
    np.testing.assert_allclose(raw_best_fit_normal(np.stack([V1, V2, V3])), [16.0, -279.0, -159.0])
    n, d = plane_from_points(V1, V2, V3)
    np.testing.assert_allclose(n, [0.0498, -0.8677, -0.4945], atol=TOL)
    assert d == pytest.approx(-7.3898, abs=TOL)
    assert d * 321.5245 == pytest.approx(-2376.0, abs=1e-2)


def test_exercise_2bc_point_in_front_and_distance():
    n, d = plane_from_points(V1, V2, V3)
    assert signed_distance([3.0, 4.0, 5.0], n, d) == pytest.approx(1.5955, abs=TOL)


def test_exercise_2d_barycentric_by_both_methods():
    p = np.array([-3.3, 12.4, 33.2])
    n, d = plane_from_points(V1, V2, V3)
    assert signed_distance(p, n, d) == pytest.approx(-19.9524, abs=TOL)  # not on the plane
    b_orth, _ = barycentric_3d(p, V1, V2, V3)  # eq. 12.24: orthogonal projection
    np.testing.assert_allclose(b_orth, [-0.5958, 1.3024, 0.2933], atol=TOL)
    np.testing.assert_allclose(from_barycentric(b_orth, V1, V2, V3), [-2.3071, -4.9136, 23.3331], atol=1e-3)
    b_proj, _ = barycentric_3d_projected(p, V1, V2, V3)  # listing 12.3: drops y
    np.testing.assert_allclose(b_proj, [-1.0806, 1.8258, 0.2548], atol=TOL)


def test_exercise_2e_special_points():
    np.testing.assert_allclose(centroid(V1, V2, V3), [0.0, 5.6667, 5.0], atol=TOL)
    assert perimeter(V1, V2, V3) == pytest.approx(60.0944, abs=TOL)
    np.testing.assert_allclose(incenter(V1, V2, V3), [-0.2929, 6.4685, 3.5636], atol=TOL)
    assert area(V1, V2, V3) == pytest.approx(160.7622, abs=TOL)
    assert inradius(V1, V2, V3) == pytest.approx(5.3503, abs=TOL)
    # erratum: the printed A/p gives 2.6752
    assert area(V1, V2, V3) / perimeter(V1, V2, V3) == pytest.approx(2.6752, abs=TOL)
    np.testing.assert_allclose(circumcenter(V1, V2, V3), [0.1354, 4.6071, 6.8729], atol=TOL)
    assert circumradius(V1, V2, V3) == pytest.approx(11.9249, abs=TOL)
