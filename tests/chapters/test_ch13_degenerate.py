"""Property tests (hypothesis) for degenerate inputs of chapters 12-13: zero-area triangles,
zero-length directions, rays lying in the plane, coincident points.  Each must not crash, must
not produce NaN, and must give the documented answer."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from impl.geometry import (
    AABB3,
    LineRelation,
    area,
    area_heron,
    barycentric_2d,
    barycentric_3d,
    barycentric_3d_projected,
    closest_point_on_ray,
    closest_point_on_sphere,
    inradius,
    intersect_moving_aabbs,
    intersect_moving_spheres,
    intersect_ray_plane,
    intersect_ray_sphere,
    intersect_rays_3d,
    intersect_rays_aabbs,
    intersect_rays_triangles,
    plane_from_points,
    ray_triangle_intersect,
)

SETTINGS = settings(max_examples=60, deadline=None)
coordinate = st.floats(-50, 50, allow_nan=False, allow_infinity=False)
vec3 = st.tuples(coordinate, coordinate, coordinate).map(lambda v: np.array(v, dtype=np.float64))
nonzero_vec3 = vec3.filter(lambda v: np.linalg.norm(v) > 1e-3)
# integer-valued vectors: sums, crosses and dots of them are exact, so "collinear" and "in the
# plane" hold exactly rather than up to round-off
integer = st.integers(-20, 20).map(float)
int_vec3 = st.tuples(integer, integer, integer).map(lambda v: np.array(v))


@st.composite
def collinear_triangles(draw):
    """Zero-area triangles: three points exactly on one line (or coincident)."""
    a, direction = draw(int_vec3), draw(int_vec3)
    s, u = draw(st.integers(-3, 3)), draw(st.integers(-3, 3))
    return a, a + s * direction, a + u * direction


@SETTINGS
@given(collinear_triangles(), vec3, vec3)
def test_zero_area_triangle_is_never_hit(triangle, org, delta):
    assert ray_triangle_intersect(org, delta, *triangle, min_t=np.inf, cull="none") == np.inf
    hits = intersect_rays_triangles(org, delta, *triangle, t_max=np.inf, cull="none")
    assert not hits.hit and hits.t == np.inf and hits.b1 == 0 and hits.b2 == 0


@SETTINGS
@given(collinear_triangles(), vec3)
def test_zero_area_triangle_has_zero_area_and_no_barycentrics(triangle, p):
    assert area(*triangle) == pytest.approx(0.0, abs=1e-9 * max(1.0, np.abs(triangle).max() ** 2))
    assert np.isfinite(area_heron(*triangle)) and np.isfinite(area(*triangle))
    for method in (barycentric_3d, barycentric_3d_projected):
        b, ok = method(p, *triangle)
        assert np.all(np.isfinite(b))
        if not ok:
            assert np.all(b == 0)
    b2, _ = barycentric_2d(p[:2], *(v[:2] for v in triangle))
    assert np.all(np.isfinite(b2))
    if np.linalg.norm(triangle[1] - triangle[0]) + np.linalg.norm(triangle[2] - triangle[0]) > 0:
        assert inradius(*triangle) == pytest.approx(0.0, abs=1e-6)


@SETTINGS
@given(vec3, nonzero_vec3, coordinate, collinear_triangles())
def test_zero_length_direction(org, n, d, triangle):
    zero = np.zeros(3)
    t, hit = intersect_ray_plane(org, zero, n, d, t_max=np.inf)
    assert not hit and t == np.inf
    point, t = closest_point_on_ray(org + n, org, zero)
    assert t == 0 and np.array_equal(point, org)
    center, radius = org + n, float(abs(d)) + 0.1
    t, hit = intersect_ray_sphere(org, zero, center, radius, t_max=np.inf)
    assert hit == (np.linalg.norm(n) < radius) and (t == 0.0 if hit else t == np.inf)
    box = AABB3(np.minimum(center, center + n), np.maximum(center, center + n))
    t = box.ray_intersect(org, zero)
    assert t == (0.0 if box.contains(org) else np.inf)
    assert intersect_rays_aabbs(org, zero, box.min, box.max).t == t
    assert ray_triangle_intersect(org, zero, center, center + [1.0, 0, 0], center + [0, 1.0, 0], cull="none") == np.inf
    result = intersect_rays_3d(org, zero, center, n)
    assert all(np.all(np.isfinite(x)) for x in result[:5])
    assert result.relation in (LineRelation.PARALLEL, LineRelation.COINCIDENT)


@SETTINGS
@given(vec3, vec3, st.floats(0.1, 5), st.floats(0.1, 5))
def test_no_relative_motion(c1, c2, r1, r2):
    d = np.array([1.0, 2.0, 3.0])
    t, hit = intersect_moving_spheres(c1, r1, d, c2, r2, d)
    assert hit == (np.linalg.norm(c2 - c1) <= r1 + r2)
    assert t == (0.0 if hit else np.inf)
    lo1, lo2 = np.minimum(c1, c2), np.maximum(c1, c2)
    t, hit = intersect_moving_aabbs(lo1, lo1 + r1, lo2, lo2 + r2, np.zeros(3))
    strictly_overlapping = np.all((lo1 < lo2 + r2) & (lo1 + r1 > lo2))
    assert hit == strictly_overlapping and (t == 0.0 if hit else t == np.inf)


@SETTINGS
@given(int_vec3, int_vec3, int_vec3, st.integers(-3, 3), st.integers(1, 3))
def test_ray_lying_in_the_plane(p, u, w, k, m):
    n = np.cross(u, w)
    if not np.any(n):
        return
    # a triangle in the plane through p spanned by u and w, and a ray inside that plane
    tri = (p, p + u, p + w)
    org, delta = p - u, k * u + m * w
    n_exact = np.cross(tri[1] - tri[0], tri[2] - tri[1])
    assert n_exact @ delta == 0
    t, hit = intersect_ray_plane(org, delta, n_exact, n_exact @ p, t_max=np.inf)
    assert not hit and t == np.inf
    assert ray_triangle_intersect(org, delta, *tri, min_t=np.inf, cull="none") == np.inf


@SETTINGS
@given(vec3)
def test_coincident_points(p):
    with pytest.raises(ValueError, match="collinear or coincident"):
        plane_from_points(p, p, p)
    np.testing.assert_allclose(closest_point_on_sphere(p, p, 2.0), p + [2.0, 0.0, 0.0])
    result = intersect_rays_3d(p, [1.0, 0.0, 0.0], p, [2.0, 0.0, 0.0])
    assert result.relation == LineRelation.COINCIDENT and result.gap == 0.0
    assert ray_triangle_intersect(p - [0, 0, 1.0], [0, 0, 2.0], p, p, p, cull="none") == np.inf
