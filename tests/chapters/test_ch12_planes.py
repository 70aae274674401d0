"""Chapter 12.5: planes from three points, best-fit planes (eq. 12.13), signed distance."""

import numpy as np
import pytest

from impl.geometry import (
    area,
    best_fit_normal,
    best_fit_plane,
    plane_from_points,
    raw_best_fit_normal,
    signed_distance,
)

RNG = np.random.default_rng(125)


def test_plane_through_its_three_points_and_reversal_flips_it():
    p = RNG.normal(size=(3, 40, 3))
    n, d = plane_from_points(*p)
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0)
    for point in p:
        np.testing.assert_allclose(np.sum(n * point, axis=-1), d, atol=1e-12)
    n_rev, d_rev = plane_from_points(p[2], p[1], p[0])
    np.testing.assert_allclose(n_rev, -n, atol=1e-12)
    np.testing.assert_allclose(d_rev, -d, atol=1e-12)


def test_clockwise_seen_from_the_front_faces_the_viewer():
    # seen from z = -inf looking along +z (left-handed), (0,0)->(0,1)->(1,0) turns clockwise
    n, d = plane_from_points([0.0, 0.0, 5.0], [0.0, 1.0, 5.0], [1.0, 0.0, 5.0])
    np.testing.assert_allclose(n, [0.0, 0.0, -1.0])
    assert d == pytest.approx(-5.0)
    assert signed_distance([0.0, 0.0, 0.0], n, d) > 0  # the viewer is in front


def test_collinear_points_raise():
    with pytest.raises(ValueError, match="collinear"):
        plane_from_points([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0])
    with pytest.raises(ValueError, match=r"index \(1,\)"):
        plane_from_points([[0.0, 0, 0], [0, 0, 0]], [[1.0, 0, 0], [1, 0, 0]], [[0.0, 1, 0], [1, 0, 0]])


def test_best_fit_normal_of_a_triangle_is_e3_cross_e1():
    p = RNG.normal(size=(3, 20, 3))
    raw = raw_best_fit_normal(np.stack(p, axis=-2))
    e3, e1 = p[1] - p[0], p[2] - p[1]
    np.testing.assert_allclose(raw, np.cross(e3, e1), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(raw, axis=-1), 2 * area(*p), atol=1e-12)


def test_clockwise_square_in_z0_gives_minus_z():
    square = np.array([[0.0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]])  # clockwise, y up
    np.testing.assert_allclose(raw_best_fit_normal(square), [0.0, 0.0, -2.0])
    np.testing.assert_allclose(best_fit_normal(square), [0.0, 0.0, -1.0])


def test_raw_length_is_twice_the_area_of_a_planar_polygon():
    angles = -np.linspace(0, 2 * np.pi, 12, endpoint=False)  # clockwise seen from -z
    polygon = np.stack([np.cos(angles), np.sin(angles), np.zeros(12)], axis=-1) * 3
    rotation, _ = np.linalg.qr(RNG.normal(size=(3, 3)))
    moved = polygon @ rotation + [1.0, 2.0, 3.0]
    expected = 0.5 * 12 * 9 * np.sin(2 * np.pi / 12)  # regular 12-gon of circumradius 3
    assert np.linalg.norm(raw_best_fit_normal(moved)) == pytest.approx(2 * expected)
    n, d = best_fit_plane(moved)
    np.testing.assert_allclose(moved @ n, d, atol=1e-12)


def test_best_fit_is_robust_to_a_nearly_collinear_triple_and_concavity():
    # an L-shaped (concave) polygon, clockwise seen from -z; its first three points are
    # collinear and the notch vertex would flip a naive three-point normal
    polygon = np.array([[0.0, 0, 0], [0, 1, 0], [0, 2, 0], [1, 2, 0], [1, 1, 0], [2, 1, 0], [2, 0, 0]])
    polygon[1, 0] += 1e-9
    np.testing.assert_allclose(best_fit_normal(polygon), [0.0, 0.0, -1.0], atol=1e-9)
    notch_normal, _ = plane_from_points(polygon[3], polygon[4], polygon[5])
    assert notch_normal[2] > 0  # three points at the notch give the wrong side


def test_best_fit_plane_of_noisy_points_is_close():
    # walk a clockwise ring of the grid's border
    ring = np.array([[0, 0], [0, 4], [4, 4], [4, 0]], float)
    points = np.concatenate([ring, np.zeros((4, 1))], axis=-1) + RNG.normal(scale=1e-3, size=(4, 3))
    n, d = best_fit_plane(points)
    assert n[2] == pytest.approx(-1.0, abs=1e-3) and abs(d) < 1e-2


def test_degenerate_polygon_raises():
    with pytest.raises(ValueError, match="collinear or coincident"):
        best_fit_normal(np.array([[0.0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]]))


def test_signed_distance_sign_and_value():
    n, d = np.array([0.0, 1.0, 0.0]), 2.0
    np.testing.assert_allclose(signed_distance([[0, 5, 0], [0, 2, 7], [3, -1, 0]], n, d), [3.0, 0.0, -3.0])
