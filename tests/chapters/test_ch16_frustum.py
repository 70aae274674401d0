"""Chapter 16.1: outcodes (fig. 16.2), trivial reject / accept, box-face clipping, world planes."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from impl.scene.model import Camera
from impl.visibility.frustum import (ACCEPTED, BOTTOM, CLIPPED, CLIPPED_AWAY, FAR, LEFT, NEAR,
                                     REJECTED, RIGHT, TOP, classify_boxes, clip_polygon,
                                     frustum_corners, frustum_planes, outcodes, spheres_visible)
from impl.visibility.view import view_from_camera


def make_view(clip_style="opengl", fov=90.0, width=200, height=200, near=1.0, far=100.0):
    cam = Camera(position=np.zeros(3), target=np.array([0.0, 0.0, 1.0]), up=np.array([0.0, 1.0, 0.0]),
                 orientation=None, fov_x=fov, near=near, far=far, clip_style=clip_style)
    return view_from_camera(cam, width, height)


def clip_of(view, points):
    points = np.atleast_2d(points)
    return np.c_[points, np.ones(len(points))] @ view.world_to_clip


@pytest.mark.parametrize("clip_style", ["opengl", "directx"])
def test_outcode_bit_table_of_fig_16_2(clip_style):
    view = make_view(clip_style)
    # 90 degrees, square window: inside iff |x| <= z, |y| <= z, 1 <= z <= 100.
    points = {0: (0, 0, 5), LEFT: (-6, 0, 5), RIGHT: (6, 0, 5), BOTTOM: (0, -6, 5), TOP: (0, 6, 5),
              NEAR: (0, 0, 0.5), FAR: (0, 0, 200), LEFT | TOP: (-6, 6, 5)}
    codes = outcodes(clip_of(view, list(points.values())), clip_style)
    assert [int(c) for c in codes] == list(points)
    assert (LEFT, RIGHT, BOTTOM, TOP, NEAR, FAR) == (0x01, 0x02, 0x04, 0x08, 0x10, 0x20)
    assert LEFT | TOP == 0x09


def test_boundary_point_counts_as_inside():
    # x = -w exactly (clip coordinates written directly, no rounding).
    assert outcodes(np.array([[-2.0, 0.0, 0.0, 2.0], [2.0, 2.0, 2.0, 2.0]]))[0] == 0
    assert outcodes(np.array([[0.0, 0.0, -2.0, 2.0]]), "opengl")[0] == 0
    assert outcodes(np.array([[0.0, 0.0, -2.0, 2.0]]), "directx")[0] == NEAR


def test_trivial_accept_reject_and_straddle():
    view = make_view()
    lo = np.array([[-1, -1, 4], [-30, -1, 4], [3, -1, 4]], float)
    hi = np.array([[1, 1, 6], [-20, 1, 6], [8, 1, 6]], float)
    cls = classify_boxes(view, lo, hi)
    assert list(cls) == [ACCEPTED, REJECTED, CLIPPED]


def test_fig_16_1_false_positive_is_rejected_only_by_face_clipping():
    # Beyond the right/far corner (x <= z and z <= 100 meet at (100, *, 100)): every corner is
    # outside the right or the far plane, but no single plane has all 8.
    view = make_view()
    lo, hi = np.array([[102.0, -1, 90]]), np.array([[120.0, 1, 110]])
    corners = np.array([[x, y, z] for z in (90, 110) for y in (-1, 1) for x in (102, 120)], float)
    codes = outcodes(clip_of(view, corners))
    assert np.bitwise_and.reduce(codes) == 0 and np.all(codes != 0)
    assert classify_boxes(view, lo, hi, exact=False)[0] == CLIPPED     # outcodes alone keep it
    assert classify_boxes(view, lo, hi, exact=True)[0] == CLIPPED_AWAY


def test_box_enclosing_the_camera_is_not_clipped_away():
    # Every face lies outside the frustum, but the frustum is inside the box (camera in a room).
    view = make_view(far=10.0)
    cls = classify_boxes(view, np.array([[-500.0, -500, -500]]), np.array([[500.0, 500, 500]]))
    assert cls[0] == CLIPPED


def test_empty_and_nan_boxes_are_rejected():
    view = make_view()
    cls = classify_boxes(view, np.array([[np.inf] * 3, [np.nan, 0, 0]]),
                         np.array([[-np.inf] * 3, [1.0, 1, 1]]))
    assert list(cls) == [REJECTED, REJECTED]


def test_clip_polygon_against_the_frustum():
    view = make_view()
    quad = clip_of(view, [[-50, -50, 5], [50, -50, 5], [50, 50, 5], [-50, 50, 5]])
    clipped = clip_polygon(quad)
    assert len(clipped) == 4
    ndc = clipped[:, :2] / clipped[:, 3:]
    np.testing.assert_allclose(np.sort(np.abs(ndc).ravel()), 1.0, atol=1e-12)   # the window
    behind = clip_of(view, [[-1, -1, -5], [1, -1, -5], [1, 1, -5]])
    assert len(clip_polygon(behind)) == 0


@pytest.mark.parametrize("clip_style", ["opengl", "directx"])
def test_world_planes_reproduce_the_outcodes(clip_style):
    view = make_view(clip_style, fov=70, width=256, height=192)
    normals, d = frustum_planes(view)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
    rng = np.random.default_rng(3)
    points = rng.uniform([-80, -60, -5], [80, 60, 120], (2000, 3))
    codes = outcodes(clip_of(view, points), clip_style)
    outside = points @ normals.T - d < 0                          # (N, 6) in bit order
    bits = (outside * (1 << np.arange(6))).sum(1)
    np.testing.assert_array_equal(bits, codes)


def test_frustum_corners_map_to_the_clip_cube():
    view = make_view(fov=60, width=256, height=192, near=0.5, far=40)
    corners = frustum_corners(view)
    clip = clip_of(view, corners)
    ndc = clip[:, :3] / clip[:, 3:]
    np.testing.assert_allclose(np.abs(ndc), 1.0, atol=1e-9)
    np.testing.assert_allclose(sorted(set(np.round(corners[:, 2], 9))), [0.5, 40.0])


@settings(max_examples=40, deadline=None)
@given(st.floats(-60, 60), st.floats(-60, 60), st.floats(-20, 120), st.floats(0.1, 15))
def test_sphere_test_agrees_with_brute_force_sampling(x, y, z, r):
    """A sphere the plane test rejects has no sampled point inside; one that has a sampled point
    inside is never rejected."""
    view = make_view(fov=70, width=256, height=192)
    visible = spheres_visible(view, [[x, y, z]], [r])[0]
    rng = np.random.default_rng(0)
    dirs = rng.normal(size=(3000, 3))
    samples = np.array([x, y, z]) + dirs / np.linalg.norm(dirs, axis=1)[:, None] * r \
        * rng.uniform(0, 1, (3000, 1)) ** (1 / 3)
    any_inside = np.any(outcodes(clip_of(view, samples)) == 0)
    assert visible or not any_inside


def test_sphere_wholly_behind_one_plane_is_rejected():
    view = make_view()
    assert list(spheres_visible(view, [[0, 0, 5], [-20, 0, 5], [0, 0, -3]], [1, 1, 1])) == \
        [True, False, False]


@settings(max_examples=60, deadline=None)
@given(st.tuples(st.floats(-80, 80), st.floats(-60, 60), st.floats(-20, 120)),
       st.tuples(st.floats(0.1, 40), st.floats(0.1, 40), st.floats(0.1, 40)))
def test_box_classification_agrees_with_sampling(corner, size):
    """REJECTED / CLIPPED_AWAY boxes contain no sampled point inside the frustum; ACCEPTED boxes
    have every sampled point inside; CLIPPED boxes are not wholly inside."""
    view = make_view(fov=70, width=256, height=192)
    lo = np.array(corner)
    hi = lo + np.array(size)
    cls = classify_boxes(view, lo[None], hi[None])[0]
    rng = np.random.default_rng(1)
    samples = lo + rng.uniform(0, 1, (4000, 3)) * (hi - lo)
    inside = outcodes(clip_of(view, samples)) == 0
    if cls in (REJECTED, CLIPPED_AWAY):
        assert not inside.any()
    elif cls == ACCEPTED:
        assert inside.all()
    else:
        corners = np.array([[hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2]]
                            for i in range(8)])
        assert np.any(outcodes(clip_of(view, corners)) != 0)
