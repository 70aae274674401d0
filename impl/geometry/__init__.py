"""Geometric primitives and tests, chapters 12-13 of the book (batched numpy + numba kernels).

Conventions (see :mod:`impl`): left-handed, row vectors, triangles and polygons clockwise seen
from the front.  A ray is the book's directed segment ``p(t) = p0 + t·delta`` with ``t`` in
[0, 1] unless a function says otherwise (``t_max``; "unit" variants take a unit direction and
a length).  A plane or 2D line is ``(n, d)`` with ``p·n = d``.  A box is ``(box_min, box_max)``.
A miss is ``t = inf`` with a boolean ``hit`` mask; malformed input raises ``ValueError``.

Modules: :mod:`.ray`, :mod:`.line` (12.2), :mod:`.sphere` (12.3), :mod:`.aabb` (12.4),
:mod:`.plane` (12.5), :mod:`.triangle` (12.6), :mod:`.polygon` (12.7), :mod:`.closest`
(13.1-13.5), :mod:`.intersect_lines` (13.7, 13.8, 13.11), :mod:`.intersect_ray` (13.9, 13.12,
13.16), :mod:`.intersect_sphere` (13.13-13.15), :mod:`.intersect_aabb` (13.10, 13.18),
:mod:`.aabb3` (the AABB3 class, 13.20), :mod:`.batched` (many rays x triangles / boxes).
"""

from .aabb import (
    aabb_bounding_sphere,
    aabb_center,
    aabb_contains,
    aabb_corners,
    aabb_from_points,
    aabb_is_empty,
    aabb_radius,
    aabb_size,
    split_affine,
    transform_aabb,
)
from .aabb3 import AABB3, intersect_aabbs, intersect_moving_aabb
from .batched import (
    BoxHits,
    NearestTriangleHits,
    TriangleHits,
    intersect_rays_aabbs,
    intersect_rays_triangles,
    nearest_triangle_hits,
)
from .closest import (
    closest_point_on_aabb,
    closest_point_on_line,
    closest_point_on_plane,
    closest_point_on_ray,
    closest_point_on_sphere,
    closest_point_on_unit_ray,
)
from .intersect_aabb import (
    aabb_plane_extent,
    aabbs_intersect,
    classify_aabb_plane,
    intersect_moving_aabb_plane,
    intersect_moving_aabbs,
)
from .intersect_lines import LineRelation, RayPair, intersect_lines_2d, intersect_rays_3d, intersect_three_planes
from .intersect_ray import NO_INTERSECTION, intersect_ray_plane, intersect_ray_sphere, ray_triangle_intersect
from .intersect_sphere import (
    classify_sphere_plane,
    intersect_moving_sphere_plane,
    intersect_moving_spheres,
    sphere_intersects_aabb,
    spheres_intersect,
)
from .line import (
    implicit_to_slope_intercept,
    line_from_normal_point,
    normalize_line,
    perpendicular_bisector,
    ray_to_implicit,
    slope_intercept_to_implicit,
)
from .plane import best_fit_normal, best_fit_plane, plane_from_points, raw_best_fit_normal, signed_distance
from .polygon import angle_sum, concave_vertices, fan_indices, fan_triangles, is_convex, polygon_signed_area_2d
from .ray import ray_from_points, ray_from_unit, ray_point, ray_to_points, ray_to_unit
from .sphere import (
    bounding_sphere,
    circle_area,
    circumference,
    diameter,
    sphere_contains,
    sphere_surface_area,
    sphere_volume,
)
from .triangle import (
    area,
    area_heron,
    barycentric_2d,
    barycentric_3d,
    barycentric_3d_projected,
    centroid,
    circumcenter,
    circumradius,
    from_barycentric,
    incenter,
    inradius,
    perimeter,
    signed_area_2d,
    triangle_edges,
)

__all__ = [
    "AABB3",
    "BoxHits",
    "LineRelation",
    "NO_INTERSECTION",
    "NearestTriangleHits",
    "RayPair",
    "TriangleHits",
    "aabb_bounding_sphere",
    "aabb_center",
    "aabb_contains",
    "aabb_corners",
    "aabb_from_points",
    "aabb_is_empty",
    "aabb_plane_extent",
    "aabb_radius",
    "aabb_size",
    "aabbs_intersect",
    "angle_sum",
    "area",
    "area_heron",
    "barycentric_2d",
    "barycentric_3d",
    "barycentric_3d_projected",
    "best_fit_normal",
    "best_fit_plane",
    "bounding_sphere",
    "centroid",
    "circle_area",
    "circumcenter",
    "circumference",
    "circumradius",
    "classify_aabb_plane",
    "classify_sphere_plane",
    "closest_point_on_aabb",
    "closest_point_on_line",
    "closest_point_on_plane",
    "closest_point_on_ray",
    "closest_point_on_sphere",
    "closest_point_on_unit_ray",
    "concave_vertices",
    "diameter",
    "fan_indices",
    "fan_triangles",
    "from_barycentric",
    "implicit_to_slope_intercept",
    "incenter",
    "inradius",
    "intersect_aabbs",
    "intersect_lines_2d",
    "intersect_moving_aabb",
    "intersect_moving_aabb_plane",
    "intersect_moving_aabbs",
    "intersect_moving_sphere_plane",
    "intersect_moving_spheres",
    "intersect_ray_plane",
    "intersect_ray_sphere",
    "intersect_rays_3d",
    "intersect_rays_aabbs",
    "intersect_rays_triangles",
    "intersect_three_planes",
    "is_convex",
    "line_from_normal_point",
    "nearest_triangle_hits",
    "normalize_line",
    "perimeter",
    "perpendicular_bisector",
    "plane_from_points",
    "polygon_signed_area_2d",
    "raw_best_fit_normal",
    "ray_from_points",
    "ray_from_unit",
    "ray_point",
    "ray_to_implicit",
    "ray_to_points",
    "ray_to_unit",
    "ray_triangle_intersect",
    "signed_area_2d",
    "signed_distance",
    "slope_intercept_to_implicit",
    "sphere_contains",
    "sphere_intersects_aabb",
    "sphere_surface_area",
    "sphere_volume",
    "spheres_intersect",
    "split_affine",
    "transform_aabb",
    "triangle_edges",
]
