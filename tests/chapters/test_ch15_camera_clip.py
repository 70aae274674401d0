"""15.2-15.3 and 15.9: pixel aspect, zoom <-> fov (corrected ratio), camera basis and view
matrix, clip matrices (eq. 15.4 / 15.5), outcodes, screen mapping (eq. 15.6), Sutherland-Hodgman
and culling predicates. Tolerances: 1e-4 on the book's 4-decimal tables, 1e-12 otherwise."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from impl.render.camera import (camera_basis, fov_from_zoom, pixel_aspect, view_matrix, world_to_clip,
                                zoom_from_fov, zoom_xy)
from impl.render.clip import (FAR, LEFT, NEAR, RIGHT, TOP, BOTTOM, clip_matrix, clip_polygon,
                              clip_triangle, outcode, outcodes)
from impl.render.cull import is_backfacing_3d, keep_screen, screen_signed_area
from impl.render.screen import clip_to_screen
from impl.scene.model import Camera


@pytest.mark.parametrize("phys, res, expect", [((4, 3), (640, 480), 1.0), ((4, 3), (1600, 1200), 1.0),
                                               ((4, 3), (1280, 1024), 1.0667), ((16, 9), (720, 480), 1.1852),
                                               ((4, 3), (720, 480), 0.8889)])
def test_pixel_aspect_table_eq_15_1(phys, res, expect):
    assert pixel_aspect(phys, res) == pytest.approx(expect, abs=1e-4)


@pytest.mark.parametrize("fov_deg, zoom", [(90, 1.0), (60, 1.7321), (120, 0.5774), (53.1301, 2.0)])
def test_zoom_fov_table_eq_15_2(fov_deg, zoom):
    assert zoom_from_fov(math.radians(fov_deg)) == pytest.approx(zoom, abs=1e-4)
    assert math.degrees(fov_from_zoom(zoom)) == pytest.approx(fov_deg, abs=5e-3)  # zoom has 4 decimals


def test_zoom_ratio_is_the_corrected_one():
    zx, zy = zoom_xy(90.0, 640, 480)
    assert zx == pytest.approx(1.0) and zy == pytest.approx(4 / 3)   # book's printed form: 3/4
    assert math.degrees(fov_from_zoom(zy)) == pytest.approx(73.7398, abs=1e-4)
    assert zoom_xy(90.0, 640, 480, 0.5)[1] == pytest.approx(2 / 3)


def test_bad_camera_values_raise():
    with pytest.raises(ValueError, match="fov"):
        zoom_from_fov(0.0)
    with pytest.raises(ValueError, match="near"):
        clip_matrix(1, 1, 2.0, 1.0)
    with pytest.raises(ValueError, match="style"):
        clip_matrix(1, 1, 1.0, 2.0, "vulkan")
    cam = Camera(np.zeros(3), np.array([0.0, 5.0, 0.0]), np.array([0.0, 1.0, 0.0]), None, 60, 0.1, 10)
    with pytest.raises(ValueError, match="up"):
        camera_basis(cam)


def test_look_at_basis_is_left_handed_and_view_matrix_inverts_it():
    cam = Camera(np.array([1.0, 2.0, -3.0]), np.array([4.0, 0.0, 5.0]), np.array([0.0, 1.0, 0.0]), None,
                 60, 0.1, 10)
    eye, r = camera_basis(cam)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-12)
    assert np.allclose(np.cross(r[0], r[1]), r[2], atol=1e-12)     # right x up = forward
    assert r[1, 1] > 0 and np.allclose(r[2], (cam.target - eye) / np.linalg.norm(cam.target - eye))
    v = view_matrix(eye, r)
    target_cam = np.append(cam.target, 1) @ v
    assert np.allclose(target_cam[:2], 0, atol=1e-12) and target_cam[2] == pytest.approx(
        np.linalg.norm(cam.target - eye))
    # looking north (+z), east (+x) is to the right
    north = Camera(np.zeros(3), np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), None, 60, 0.1, 10)
    assert np.allclose(camera_basis(north)[1], np.eye(3))


def test_euler_camera_uses_eq_10_22_rows():
    cam = Camera(np.zeros(3), None, None, np.array([90.0, 0.0, 0.0]), 60, 0.1, 10)
    _, r = camera_basis(cam)
    assert np.allclose(r[2], [1, 0, 0], atol=1e-12)   # heading 90: forward = east (10.3.1)
    cam = Camera(np.zeros(3), None, None, np.array([0.0, 90.0, 0.0]), 60, 0.1, 10)
    assert np.allclose(camera_basis(cam)[1][2], [0, -1, 0], atol=1e-12)  # pitch 90: looks down


@pytest.mark.parametrize("style, z_near", [("opengl", -1.0), ("directx", 0.0)])
def test_clip_matrices_map_near_and_far(style, z_near):
    m = clip_matrix(1.5, 2.0, 1.0, 101.0, style)
    for z, expect in [(1.0, z_near), (101.0, 1.0)]:
        c = np.array([0.3, -0.2, z, 1.0]) @ m
        assert c[3] == pytest.approx(z) and c[2] / c[3] == pytest.approx(expect, abs=1e-12)
    c = np.array([0.0, 0.0, 51.0, 1.0]) @ m
    assert c[2] / c[3] == pytest.approx(0.980392 if style == "opengl" else 0.990196, abs=1e-6)
    # a point on the right frustum plane x = z / zoom_x has x/w = 1
    c = np.array([7.0 / 1.5, 7.0 / 2.0, 7.0, 1.0]) @ m
    assert c[0] / c[3] == pytest.approx(1.0) and c[1] / c[3] == pytest.approx(1.0)


def test_world_to_clip_composes_view_and_clip_matrices():
    cam = Camera(np.array([1.0, 2.0, -3.0]), np.array([4.0, 0.0, 5.0]), np.array([0.0, 1.0, 0.0]), None,
                 60, 0.5, 40, pixel_aspect=1.25, clip_style="directx")
    eye, r, m = world_to_clip(cam, 320, 200)
    zx, zy = zoom_xy(60, 320, 200, 1.25)
    assert np.array_equal(m, view_matrix(eye, r) @ clip_matrix(zx, zy, 0.5, 40.0, "directx"))
    c = np.append(cam.target, 1.0) @ m                  # the target is at the window centre
    assert np.allclose(c[:2], 0, atol=1e-12) and c[3] == pytest.approx(np.linalg.norm(cam.target - eye))


def test_minimal_clip_matrix_gives_projection():
    """15.3.3: the minimal matrix (eq. 9.13 with d = 1) maps [x y z 1] to (x/z, y/z, 1); the clip
    matrices keep its job (a), w = z, and scale x, y by the zoom (job (b))."""
    from impl.math import homogeneous as H
    minimal = H.perspective_projection(1.0)
    np.testing.assert_array_equal(minimal, [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 0]])
    p = np.array([2.0, 3.0, 4.0])
    np.testing.assert_allclose(H.project_points(p, 1.0), [0.5, 0.75, 1.0], atol=1e-15)
    for style in ("opengl", "directx"):
        c = np.append(p, 1.0) @ clip_matrix(1.5, 2.0, 1.0, 101.0, style)
        assert c[3] == p[2]                                              # w = camera z
        np.testing.assert_allclose(c[:2] / c[3], [1.5 * 0.5, 2.0 * 0.75], atol=1e-15)


@pytest.mark.parametrize("style", ["opengl", "directx"])
def test_camera_z_depth_orders_like_the_books_z_over_w(style):
    """The depth buffer stores camera z cleared to +inf where 15.5 stores z/w cleared to 1.0 (a
    documented departure): z/w is strictly increasing in camera z over [n, f], so both buffers
    keep the same nearest surface. z/w squeezes depth: at n = 1, f = 101 the far half of the range
    (z 51..101) gets under 2 % of the z/w interval, where camera z keeps it linear."""
    n, f = 1.0, 101.0
    z = np.linspace(n, f, 10001)
    c = np.stack([np.zeros_like(z), np.zeros_like(z), z, np.ones_like(z)], -1) @ clip_matrix(1, 1, n, f, style)
    zw = c[:, 2] / c[:, 3]
    assert np.all(np.diff(zw) > 0)
    lo = -1.0 if style == "opengl" else 0.0
    assert zw[0] == pytest.approx(lo, abs=1e-12) and zw[-1] == pytest.approx(1.0, abs=1e-12)
    half = np.searchsorted(z, 51.0)
    assert (zw[-1] - zw[half]) / (zw[-1] - zw[0]) < 0.02


def test_outcodes():
    m = clip_matrix(1.0, 1.0, 1.0, 10.0)
    cam = np.array([[0, 0, 5, 1], [-9, 0, 5, 1], [9, 0, 5, 1], [0, -9, 5, 1], [0, 9, 5, 1],
                    [0, 0, 0.5, 1], [0, 0, 20, 1], [0, 0, -5, 1]], float)
    codes = outcodes(cam @ m)
    assert list(codes[:7]) == [0, LEFT, RIGHT, BOTTOM, TOP, NEAR, FAR]
    assert codes[7] & NEAR
    assert outcodes(np.array([np.nan, 0, 0, 1.0])) == 63
    assert list(outcodes(cam @ clip_matrix(1.0, 1.0, 1.0, 10.0, "directx"), "directx")[:7]) == \
        [0, LEFT, RIGHT, BOTTOM, TOP, NEAR, FAR]
    # the compiled per-point outcode of the rasteriser agrees with the batched one
    pts = np.random.default_rng(2).normal(0, 2, (200, 4))
    pts[::17, 1] = np.nan
    for style in ("opengl", "directx"):
        assert [outcode(*p, style == "directx") for p in pts] == list(outcodes(pts, style))


def test_screen_mapping_eq_15_6():
    assert np.allclose(clip_to_screen([0.5, 0.5, 0.0, 1.0], 640, 480)[:2], [480, 120])
    corners = clip_to_screen([[-1, 1, 0, 1], [1, -1, 0, 1], [2, 2, 0, 2]], 640, 480)
    assert np.allclose(corners[:, :2], [[0, 0], [640, 480], [640, 0]])  # (-1, +1) is the top-left
    assert np.allclose(clip_to_screen([0, 0, 0, 1], 100, 50, win_pos=(10, 20))[:2], [60, 45])


def test_sutherland_hodgman_book_examples():
    # x <= 1  <=>  -x + 1 >= 0
    square = clip_polygon([[0, 0], [0, 1], [2, 1], [2, 0]], [-1, 0], 1.0)
    assert np.allclose(square, [[1, 0], [0, 0], [0, 1], [1, 1]])
    tri = clip_polygon([[0, 0], [0, 2], [3, 0]], [-1, 0], 1.0)
    assert np.allclose(tri, [[1, 0], [0, 0], [0, 2], [1, 4 / 3]])
    assert clip_polygon([[2, 0], [3, 0], [3, 1]], [-1, 0], 1.0).shape == (0, 2)
    inside = [[0, 0], [0.5, 1], [0.2, 0.1]]
    assert np.allclose(clip_polygon(inside, [-1, 0], 1.0), inside)
    # attributes interpolate with the same t: the cuts of edges (0,0)-(3,0) and (3,0)-(0,3) at x = 1
    attr = clip_polygon([[0, 0, 10], [3, 0, 40], [0, 3, 40]], [-1, 0, 0], 1.0)
    assert np.allclose(attr, [[0, 0, 10], [1, 0, 20], [1, 2, 40], [0, 3, 40]])


def test_clip_triangle_homogeneous_outputs_are_inside_with_barycentrics():
    m = clip_matrix(1.0, 1.0, 0.5, 10.0)
    cam = np.array([[-50.0, -40.0, -5.0, 1.0], [60.0, -30.0, 30.0, 1.0], [0.0, 80.0, 4.0, 1.0]])
    poly, bary = clip_triangle(cam @ m)
    assert 3 <= len(poly) <= 9
    x, y, z, w = poly.T
    eps = 1e-9 * np.abs(w)
    assert np.all((x >= -w - eps) & (x <= w + eps) & (y >= -w - eps) & (y <= w + eps))
    assert np.all((z >= -w - eps) & (z <= w + eps)) and np.all(w >= 0.5 - 1e-9)
    assert np.allclose(bary.sum(axis=1), 1) and np.allclose(bary @ (cam @ m), poly)
    assert clip_triangle(np.array([[0, 0, -5, 1.0], [1, 0, -6, 1], [0, 1, -7, 1]]) @ m)[0].shape == (0, 4)


def test_screen_winding_and_3d_backface_test_agree_on_a_closed_mesh():
    from impl.mesh.generators import icosphere
    m = icosphere(1.0, 2)
    rng = np.random.default_rng(1)
    zoom = 1.2
    for _ in range(5):
        eye = rng.normal(size=3)
        eye *= rng.uniform(2.5, 6) / np.linalg.norm(eye)
        cam = Camera(eye, np.zeros(3), np.array([0.0, 1.0, 0.0]), None, 60, 0.1, 100)
        e, r = camera_basis(cam)
        clip = np.c_[m.positions, np.ones(len(m.positions))] @ view_matrix(e, r) @ clip_matrix(zoom, zoom, 0.1, 100)
        screen = clip_to_screen(clip, 200, 200)[m.indices]
        tris = m.positions[m.indices]
        area = screen_signed_area(screen)
        ok = np.abs(area) > 1e-9
        assert np.array_equal(keep_screen(screen, "back")[ok], ~is_backfacing_3d(tris, e)[ok])
        assert np.array_equal(keep_screen(screen, "front")[ok], is_backfacing_3d(tris, e)[ok])


def test_fig_15_24_off_axis_triangle_faces_the_eye_despite_positive_normal_z():
    # camera at the origin looking along +z; a triangle far to the right whose plane normal
    # (-1, 0, 0.3) has a positive camera-space z yet points toward the eye
    c, a, b = np.array([10.0, 0.0, 5.0]), np.array([0.0, 1.0, 0.0]), np.array([0.3, 0.0, 1.0])
    tri = np.array([c, c + b, c + a])
    n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
    assert np.allclose(n, [-1, 0, 0.3])                  # the "n_z > 0" test would cull it
    assert not is_backfacing_3d(tri, np.zeros(3))        # but it faces the eye
    m = clip_matrix(0.2, 0.2, 0.1, 100)
    screen = clip_to_screen(np.c_[tri, np.ones(3)] @ m, 100, 100)
    assert keep_screen(screen, "back")


def test_keep_screen_rejects_bad_mode():
    with pytest.raises(ValueError, match="cull mode"):
        keep_screen(np.zeros((3, 2)), "both")


def _shoelace(p):
    return 0.5 * abs(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(p[:, 1], np.roll(p[:, 0], -1)))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=3),
       st.floats(0, 2 * np.pi), st.floats(-5, 5))
def test_clipping_a_triangle_by_a_half_plane_keeps_exactly_the_inside_part(tri, angle, offset):
    tri = np.array(tri)
    normal = np.array([np.cos(angle), np.sin(angle)])
    out = clip_polygon(tri, normal, offset)
    assert len(out) == 0 or len(out) >= 3
    if len(out):
        assert np.all(out @ normal + offset >= -1e-9)
    # area of the kept part + area of the part clipped by the opposite half-plane = whole
    other = clip_polygon(tri, -normal, -offset)
    kept = _shoelace(out) if len(out) else 0.0
    rest = _shoelace(other) if len(other) else 0.0
    assert kept + rest == pytest.approx(_shoelace(tri), abs=1e-7 * (1 + _shoelace(tri)))
