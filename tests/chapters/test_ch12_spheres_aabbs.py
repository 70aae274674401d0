"""Chapter 12.3-12.4: sphere measures and containment, AABBs (building, bounding spheres,
transforming a box by a matrix), including the printed add() bug."""

import numpy as np
import pytest

from impl.geometry import (
    AABB3,
    aabb_bounding_sphere,
    aabb_center,
    aabb_contains,
    aabb_corners,
    aabb_from_points,
    aabb_is_empty,
    aabb_radius,
    aabb_size,
    bounding_sphere,
    circle_area,
    circle_point,
    circle_point_at_length,
    circumference,
    diameter,
    sphere_contains,
    sphere_surface_area,
    sphere_volume,
    transform_aabb,
)

RNG = np.random.default_rng(1204)


def test_parametric_circle_12_1():
    """x = cos 2 pi t, y = sin 2 pi t for t in [0, 1] (12.1): starts on +x, a quarter turn
    counter-clockwise reaches +y, every point at distance r; the arc-length form steps equal
    distances. Tolerance 1e-12 (float64 trig of angles up to 2 pi)."""
    np.testing.assert_allclose(circle_point([0.0, 0.25, 0.5, 0.75, 1.0]),
                               [[1, 0], [0, 1], [-1, 0], [0, -1], [1, 0]], atol=1e-12)
    t = np.linspace(0, 1, 101)
    p = circle_point(t, center=(2.0, -1.0), radius=3.0)
    np.testing.assert_allclose(np.linalg.norm(p - [2.0, -1.0], axis=-1), 3.0, rtol=1e-12)
    np.testing.assert_allclose(sphere_contains([2.0, -1.0], 3.0 + 1e-9, p), True)
    s = np.linspace(0, circumference(3.0), 61)
    q = circle_point_at_length(s, (2.0, -1.0), 3.0)
    chords = np.linalg.norm(np.diff(q, axis=0), axis=-1)
    np.testing.assert_allclose(chords, 2 * 3.0 * np.sin(np.pi / 60), rtol=1e-12)   # equal arcs
    np.testing.assert_allclose(q[[0, -1]], p[[0, -1]], atol=1e-12)
    with pytest.raises(ValueError, match="radius"):
        circle_point_at_length(1.0, radius=0.0)


def test_sphere_measures_and_their_derivatives():
    r = np.linspace(0.5, 5.0, 10)
    h = 1e-6
    assert diameter(2.0) == 4.0
    np.testing.assert_allclose(circumference(r), np.pi * diameter(r))
    # dA/dr = C and dV/dr = S (12.3), central differences, relative error ~h²
    np.testing.assert_allclose((circle_area(r + h) - circle_area(r - h)) / (2 * h), circumference(r), rtol=1e-8)
    np.testing.assert_allclose((sphere_volume(r + h) - sphere_volume(r - h)) / (2 * h), sphere_surface_area(r), rtol=1e-8)
    assert sphere_volume(1.0) == pytest.approx(4.18879, abs=1e-5)


def test_sphere_contains_on_inside_outside():
    c = np.array([1.0, 2.0, 3.0])
    points = [c + [2.0, 0, 0], c + [1.0, 0.5, 0], c + [2.0 + 1e-9, 0, 0]]
    np.testing.assert_array_equal(sphere_contains(c, 2.0, points), [True, True, False])
    assert sphere_contains([0.0, 0.0], 1.0, [0.6, 0.8])  # a circle in 2D: on the boundary


def test_bounding_sphere_contains_all_points():
    points = RNG.normal(size=(200, 3))
    c, r = bounding_sphere(points)
    assert np.all(np.linalg.norm(points - c, axis=-1) <= r + 1e-12)


def test_aabb_from_points_is_componentwise_min_max():
    points = RNG.normal(size=(4, 30, 3))
    lo, hi = aabb_from_points(points)
    np.testing.assert_array_equal(lo, points.min(axis=1))
    np.testing.assert_array_equal(hi, points.max(axis=1))
    box, grown = AABB3.from_points(points[0]), AABB3()
    for p in points[0]:
        grown.add(p)
    np.testing.assert_array_equal(box.min, lo[0])
    np.testing.assert_array_equal(box.max, hi[0])
    np.testing.assert_array_equal(grown.min, box.min)
    np.testing.assert_array_equal(grown.max, box.max)
    assert AABB3.from_points(np.zeros((0, 3))).is_empty()


def _printed_add(box, p):
    """Listing 12.1's add() as printed: y and z compared with min.x / max.x."""
    if p[0] < box.min[0]: box.min[0] = p[0]  # noqa: E701
    if p[0] > box.max[0]: box.max[0] = p[0]  # noqa: E701
    if p[1] < box.min[0]: box.min[1] = p[1]  # noqa: E701
    if p[1] > box.max[0]: box.max[1] = p[1]  # noqa: E701
    if p[2] < box.min[0]: box.min[2] = p[2]  # noqa: E701
    if p[2] > box.max[0]: box.max[2] = p[2]  # noqa: E701


def test_add_point_erratum_points_differing_only_in_y_or_z():
    points = np.array([[0.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, -3.0], [0.0, 2.0, 1.0]])
    fixed, printed = AABB3(), AABB3()
    for p in points:
        fixed.add(p)
        _printed_add(printed, p)
    np.testing.assert_array_equal(fixed.min, [0.0, 0.0, -3.0])
    np.testing.assert_array_equal(fixed.max, [0.0, 5.0, 1.0])
    # the printed form never sets min.y (0 < min.x = 0 is false) and shrinks max.y from 5 to 2
    assert printed.min[1] == 1e37 and printed.max[1] == 2.0


def test_empty_then_is_empty_and_empty_box_add():
    box = AABB3()
    assert box.is_empty()
    box.add([1.0, 2.0, 3.0])
    assert not box.is_empty()
    np.testing.assert_array_equal(box.min, box.max)
    box.empty()
    assert box.is_empty()
    assert aabb_is_empty([1.0, 0.0, 0.0], [0.0, 1.0, 1.0])


def test_center_size_radius_identities():
    lo, hi = RNG.normal(size=(10, 3)) - 2, RNG.normal(size=(10, 3)) + 2
    c, s, r = aabb_center(lo, hi), aabb_size(lo, hi), aabb_radius(lo, hi)
    np.testing.assert_allclose(hi - c, r)
    np.testing.assert_allclose(s, 2 * r)
    np.testing.assert_allclose(lo + s, hi)


def test_corner_bit_mapping_and_batched_corners():
    box = AABB3([0.0, 10.0, 20.0], [1.0, 11.0, 21.0])
    np.testing.assert_array_equal(box.corner(0), box.min)
    np.testing.assert_array_equal(box.corner(7), box.max)
    np.testing.assert_array_equal(box.corner(1), [1.0, 10.0, 20.0])
    np.testing.assert_array_equal(box.corner(2), [0.0, 11.0, 20.0])
    np.testing.assert_array_equal(box.corner(4), [0.0, 10.0, 21.0])
    corners = aabb_corners(box.min, box.max)
    np.testing.assert_array_equal(corners, [box.corner(i) for i in range(8)])
    with pytest.raises(ValueError, match="0..7"):
        box.corner(8)


def test_contains_is_inclusive():
    lo, hi = np.zeros(3), np.ones(3)
    np.testing.assert_array_equal(
        aabb_contains(lo, hi, [[0, 0, 0], [1, 1, 1], [0.5, 1.0, 0.0], [1.0 + 1e-12, 0.5, 0.5]]),
        [True, True, True, False],
    )


def test_bounding_sphere_of_aabb_touches_the_corners():
    lo, hi = np.array([-1.0, -2.0, -3.0]), np.array([1.0, 2.0, 3.0])
    c, r = aabb_bounding_sphere(lo, hi)
    np.testing.assert_allclose(np.linalg.norm(aabb_corners(lo, hi) - c, axis=-1), r)


def _random_affine(rng):
    m = np.zeros((4, 4))
    m[:3, :3] = rng.normal(size=(3, 3))  # includes shear and, half the time, a mirror
    m[3, :3] = rng.normal(size=3) * 5
    m[3, 3] = 1.0
    return m


def test_transformed_box_equals_box_of_transformed_corners():
    for _ in range(50):
        m = _random_affine(RNG)
        lo = RNG.normal(size=3)
        hi = lo + RNG.uniform(0, 3, size=3)
        corners = aabb_corners(lo, hi) @ m[:3, :3] + m[3, :3]
        new_lo, new_hi = transform_aabb(lo, hi, m)
        np.testing.assert_allclose(new_lo, corners.min(axis=0), atol=1e-12)
        np.testing.assert_allclose(new_hi, corners.max(axis=0), atol=1e-12)
        # the box of a transformed object inside the box is inside the transformed box
        inner = RNG.uniform(lo, hi, size=(100, 3)) @ m[:3, :3] + m[3, :3]
        assert np.all(aabb_contains(new_lo - 1e-12, new_hi + 1e-12, inner))


def test_transformed_box_book_example_and_matrix_forms():
    # 12.4.4: [-1,1]x[-1,1]x[0,0] rotated 45° about z, translated by (10,0,0)
    c, s = np.cos(np.pi / 4), np.sin(np.pi / 4)
    m43 = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1], [10, 0, 0]])
    lo, hi = transform_aabb([-1.0, -1.0, 0.0], [1.0, 1.0, 0.0], m43)
    np.testing.assert_allclose(lo, [8.5858, -1.4142, 0.0], atol=1e-4)
    np.testing.assert_allclose(hi, [11.4142, 1.4142, 0.0], atol=1e-4)
    m44 = np.eye(4)
    m44[:3, :3], m44[3, :3] = m43[:3], m43[3]
    np.testing.assert_allclose(transform_aabb([-1.0, -1.0, 0.0], [1.0, 1.0, 0.0], m44), (lo, hi))
    box = AABB3()
    box.set_to_transformed_box(AABB3([-1.0, -1.0, 0.0], [1.0, 1.0, 0.0]), m43)
    np.testing.assert_allclose(box.min, lo)


def test_transform_identity_translation_and_empty():
    lo, hi = np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0])
    np.testing.assert_array_equal(transform_aabb(lo, hi, np.eye(3)), (lo, hi))
    shift = np.eye(4)
    shift[3, :3] = [1.0, -2.0, 0.5]
    np.testing.assert_array_equal(transform_aabb(lo, hi, shift), (lo + shift[3, :3], hi + shift[3, :3]))
    empty = AABB3()
    result = AABB3([0.0, 0.0, 0.0], [1.0, 1.0, 1.0])
    result.set_to_transformed_box(empty, shift)
    assert result.is_empty()
    lo_e, hi_e = transform_aabb([np.inf] * 3, [-np.inf] * 3, shift)
    assert aabb_is_empty(lo_e, hi_e)


def test_transform_rejects_projective_matrix():
    m = np.eye(4)
    m[2, 3] = 1.0
    with pytest.raises(ValueError, match="last column"):
        transform_aabb(np.zeros(3), np.ones(3), m)
    with pytest.raises(ValueError, match=r"\(\.\.\., 3, 3\)"):
        transform_aabb(np.zeros(3), np.ones(3), np.eye(2))
