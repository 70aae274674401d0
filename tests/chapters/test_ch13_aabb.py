"""Chapter 13.10, 13.18, 13.20: AABB-plane, AABB-AABB (static and moving) and the AABB3 class
method by method, including the printed add(box) bug."""

import numpy as np
import pytest

from impl.geometry import (
    AABB3,
    NO_INTERSECTION,
    aabb_corners,
    aabbs_intersect,
    classify_aabb_plane,
    intersect_aabbs,
    intersect_moving_aabb,
    intersect_moving_aabb_plane,
    intersect_moving_aabbs,
)

RNG = np.random.default_rng(1318)


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_classify_plane_equals_eight_corner_brute_force():
    lo = RNG.normal(size=(300, 3))
    hi = lo + RNG.uniform(0, 2, size=(300, 3))
    n, d = _unit(RNG.normal(size=(300, 3))), RNG.normal(size=300)
    dots = np.einsum("kij,kj->ki", aabb_corners(lo, hi), n)
    expected = np.where(dots.min(-1) >= d, 1, np.where(dots.max(-1) <= d, -1, 0))
    np.testing.assert_array_equal(classify_aabb_plane(lo, hi, n, d), expected)
    box = AABB3(lo[0], hi[0])
    assert box.classify_plane(n[0], d[0]) == expected[0]


def test_moving_box_touches_the_plane_at_the_returned_distance():
    n, d = _unit(np.array([0.3, 1.0, -0.2])), 1.0
    for _ in range(100):
        lo = RNG.normal(size=3) * 3
        hi = lo + RNG.uniform(0.1, 2, size=3)
        direction = _unit(RNG.normal(size=3))
        t, hit = intersect_moving_aabb_plane(lo, hi, n, d, direction)
        dots = aabb_corners(lo, hi) @ n
        if hit and t > 0:
            moved = aabb_corners(lo, hi) + t * direction
            assert (moved @ n).min() == pytest.approx(d, abs=1e-9)  # the leading corner touches
            assert dots.min() > d  # it started in front
        elif hit:
            assert dots.min() <= d < dots.max() or dots.min() == d  # already penetrating


def test_moving_box_plane_cases():
    box = AABB3([0.0, 2.0, 0.0], [1.0, 3.0, 1.0])
    n, d = np.array([0.0, 1.0, 0.0]), 0.0
    assert box.intersect_plane(n, d, [0.0, -1.0, 0.0]) == pytest.approx(2.0)
    assert box.intersect_plane(n, d, [0.0, 1.0, 0.0]) == NO_INTERSECTION  # moving away
    assert box.intersect_plane(n, 5.0, [0.0, -1.0, 0.0]) == NO_INTERSECTION  # already wholly behind
    assert box.intersect_plane(n, 2.5, [0.0, -1.0, 0.0]) == 0.0  # already straddling
    with pytest.raises(ValueError, match="unit `direction`"):
        box.intersect_plane(n, d, [0.0, -2.0, 0.0])


def test_static_aabbs_touching_counts_and_the_overlap_box():
    a, b = AABB3([0.0, 0, 0], [1.0, 1, 1]), AABB3([1.0, 0.5, -1], [2.0, 2, 0.5])
    hit, overlap = intersect_aabbs(a, b, return_intersection=True)
    assert hit
    np.testing.assert_array_equal(overlap.min, [1.0, 0.5, 0.0])
    np.testing.assert_array_equal(overlap.max, [1.0, 1.0, 0.5])
    # disjoint on exactly one axis (the 13.18 erratum: "any" axis, not "all")
    assert not intersect_aabbs(a, AABB3([0.0, 0, 1.5], [1.0, 1, 2]))
    hit, lo, hi = aabbs_intersect([0.0, 0, 0], [1.0, 1, 1], [0.5, 0.5, 2.0], [2.0, 2, 3])
    assert not hit and np.any(lo > hi)


def test_static_aabbs_match_sampling():
    for _ in range(200):
        lo1, lo2 = RNG.normal(size=(2, 3)) * 2
        hi1, hi2 = lo1 + RNG.uniform(0.1, 2, 3), lo2 + RNG.uniform(0.1, 2, 3)
        overlap_per_axis = (np.maximum(lo1, lo2) <= np.minimum(hi1, hi2))
        assert bool(aabbs_intersect(lo1, hi1, lo2, hi2)[0]) == bool(overlap_per_axis.all())


def test_moving_aabb_touches_at_t_enter_and_overlaps_just_after():
    hits = 0
    for _ in range(300):
        s_lo = RNG.normal(size=3)
        s_hi = s_lo + RNG.uniform(0.2, 1.5, 3)
        m_lo = RNG.normal(size=3) * 4
        m_hi = m_lo + RNG.uniform(0.2, 1.5, 3)
        if aabbs_intersect(s_lo, s_hi, m_lo, m_hi)[0]:
            continue
        d = (s_lo - m_lo) * RNG.uniform(0.5, 2.0) + RNG.normal(size=3) * 0.5
        t, hit = intersect_moving_aabbs(s_lo, s_hi, m_lo, m_hi, d)
        samples = np.linspace(0, 1, 4001)[:, None]
        overlapping = np.all((np.maximum(s_lo, m_lo + samples * d) < np.minimum(s_hi, m_hi + samples * d)), axis=-1)
        if hit:
            hits += 1
            gap = np.maximum(s_lo, m_lo + t * d) - np.minimum(s_hi, m_hi + t * d)
            assert np.max(gap) == pytest.approx(0.0, abs=1e-9)  # at t_enter they just touch
            if overlapping.any():
                assert samples[np.argmax(overlapping), 0] == pytest.approx(t, abs=1e-3)
        else:
            assert not overlapping.any()
    assert hits > 30


def test_moving_aabb_special_cases():
    s = AABB3([0.0, 0, 0], [1.0, 1, 1])
    # zero velocity on an axis where the faces only touch: no intersection, as the code says
    assert intersect_moving_aabb(s, AABB3([1.0, 3, 0], [2.0, 4, 1]), [0.0, -5.0, 0.0]) == NO_INTERSECTION
    # zero velocity, overlapping on that axis
    assert intersect_moving_aabb(s, AABB3([0.5, 3, 0], [2.0, 4, 1]), [0.0, -5.0, 0.0]) == pytest.approx(0.4)
    # approaching from the + side (the enter/leave swap)
    assert intersect_moving_aabb(s, AABB3([3.0, 0, 0], [4.0, 1, 1]), [-4.0, 0, 0]) == pytest.approx(0.5)
    # too short
    assert intersect_moving_aabb(s, AABB3([3.0, 0, 0], [4.0, 1, 1]), [-1.0, 0, 0]) == NO_INTERSECTION
    # overlapping from the start
    assert intersect_moving_aabb(s, AABB3([0.5, 0.5, 0.5], [2.0, 2, 2]), [1.0, 0, 0]) == 0.0


def _printed_add_box(self, box):
    """13.20 add(const AABB3&) as printed: box.min compared with min.x and max.x."""
    for i in range(3):
        if box.min[i] < self.min[0]:
            self.min[i] = box.min[i]
        if box.min[i] > self.max[0]:
            self.max[i] = box.min[i]


def test_add_box_erratum():
    a, b = AABB3([0.0, 0, 0], [1.0, 1, 1]), AABB3([2.0, -1, 0.5], [3.0, 4, 6])
    a.add(b)
    np.testing.assert_array_equal(a.min, [0.0, -1.0, 0.0])
    np.testing.assert_array_equal(a.max, [3.0, 4.0, 6.0])
    printed = AABB3([0.0, 0, 0], [1.0, 1, 1])
    _printed_add_box(printed, b)
    assert not np.array_equal(printed.max, a.max)  # the printed code never grows to box.max


def test_aabb3_members():
    box = AABB3([1.0, 2.0, 3.0], [2.0, 5.0, 9.0])
    np.testing.assert_array_equal(box.size(), [1.0, 3.0, 6.0])
    assert (box.x_size(), box.y_size(), box.z_size()) == (1.0, 3.0, 6.0)
    np.testing.assert_array_equal(box.center(), [1.5, 3.5, 6.0])
    assert box.contains([1.0, 5.0, 6.0]) and not box.contains([0.99, 3.0, 6.0])
    np.testing.assert_array_equal(box.closest_point_to([0.0, 3.0, 20.0]), [1.0, 3.0, 9.0])
    assert not box.intersects_sphere([0.0, 3.0, 6.0], 1.0)  # tangent: False
    assert box.intersects_sphere([0.0, 3.0, 6.0], 1.0001)
    assert "AABB3(min=[1.0, 2.0, 3.0]" in repr(box)
    with pytest.raises(ValueError, match="both `min` and `max`"):
        AABB3([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="one 3-vector"):
        box.contains(np.zeros((2, 3)))
