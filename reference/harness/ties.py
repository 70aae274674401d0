"""Ties: pixels where impl and Mitsuba may both be right although their G-buffers disagree.

Both renderers sample one point per pixel, the pixel centre. When that point lies exactly on
the boundary between two surfaces, which one a renderer reports is decided by its tie rule
(impl: the top-left fill rule, 15.10; Mitsuba: Embree's watertight test on float32 rays) and by
float rounding, so the two may legitimately disagree there. A *tie* is a pixel whose
G-buffers disagree only in a way that such a boundary explains; every other disagreement is
an error. The definitions (all at the pixel centre, each needing an actual disagreement):

``surface``  object or triangle ids differ, both renderers hit something at depths that agree
             within ``depth_tolerance`` (relative), and the pixel centre lies within
             ``tie_edge_px`` pixels of the boundary of *both* reported triangles: the ray meets
             two surfaces where they meet, e.g. two walls in a corner, two triangles sharing
             an edge.
``edge``     object or triangle ids differ, the depths do not agree, the pixel centre lies
             within ``tie_edge_px`` of the boundary of the *nearer* reported triangle, and the
             farther side is the background or a triangle that covers the centre (to within
             ``tie_edge_px``): on that edge the ray may hit the nearer triangle or pass it and
             meet what lies behind (a floor's edge against the background or a farther wall).
``subsample`` (colour passes with NxN supersampling, N > 1, only): one of the pixel's
             sub-samples (i + (k + 0.5)/N, j + (l + 0.5)/N) lies within ``tie_edge_px`` of an
             edge of a triangle that either G-buffer shows at this pixel's centre or at one of
             its 8 neighbours' centres (where those differ: pixels next to an edge); the book
             colour is then an average in which one sample may fall on either side.
``texel``    the same object, a nearest-filtered texture, albedos that differ by more than
             ``albedo_tolerance``, and both renderers' texel coordinates (u W or v H) within
             ``tie_texel`` texels of one texel edge: floor() may land on either texel.
             Needs the scene's textures (``scene``).

Equal depths alone do not make a tie: a mirrored or re-tessellated mesh reports other
triangles at the same depths everywhere, and its shading may be wrong. Nor is a tie, however
small: a depth-order error (the centre is inside the nearer triangle, not on its edge), a
shifted silhouette (likewise), a wrong texel lookup (the uvs are not at a texel edge). The
tolerances are set by float32 precision (reference/harness/options.py), so a tie is a
measure-zero event of real geometry and stays a handful of pixels per scene. Telling one needs
the scene (its camera, triangles and textures): without it nothing is a tie. Sub-sample ties
are looked for only on triangles visible at the pixel or its neighbours' centres, and no tie on
near-plane clip edges.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference.coordinate_frames import camera_frame, object_placement

TIE_KINDS = ("surface", "edge", "texel", "subsample")


@dataclass(frozen=True)
class Ties:
    """Boolean (H, W) masks of the tie kinds (a pixel may be in several)."""
    surface: np.ndarray
    edge: np.ndarray
    texel: np.ndarray
    subsample: np.ndarray

    @property
    def mask(self) -> np.ndarray:
        return self.surface | self.edge | self.texel | self.subsample

    def counts(self) -> dict[str, int]:
        """``tie_pixels`` and ``tie_<kind>_pixels`` for the metrics."""
        out = {"tie_pixels": int(self.mask.sum())}
        out.update({f"tie_{k}_pixels": int(getattr(self, k).sum()) for k in TIE_KINDS})
        return out

    @classmethod
    def none(cls, shape) -> "Ties":
        return cls(*(np.zeros(shape, bool) for _ in TIE_KINDS))


def has_geometry(scene) -> bool:
    """Whether ``scene`` carries what telling ties reads (an ``impl.scene.Scene`` does; the
    stand-in scenes of a custom ``harness_scene_loader`` may not, and then nothing is a tie)."""
    try:
        return (scene is not None and scene.camera.fov_x > 0 and scene.image.width > 0
                and all(hasattr(o, a) for o in scene.objects for a in ("positions", "indices", "material")))
    except AttributeError:
        return False


def find_ties(test_gb: dict, ref_gb: dict, params: dict, scene=None) -> Ties:
    """The ties between two G-buffers (channels of impl.scene.results.GBUFFER_CHANNELS) under the G-buffer ``params``
    (``depth_tolerance``, ``albedo_tolerance``, ``tie_edge_px``, ``tie_texel``) for the
    loaded ``scene`` whose impl render is ``test_gb``; without a scene's geometry
    (:func:`has_geometry`) it finds none."""
    obj_t = np.asarray(test_gb["object_id"])
    if not has_geometry(scene):
        return Ties.none(obj_t.shape)
    obj_r = np.asarray(ref_gb["object_id"])
    tri_t, tri_r = np.asarray(test_gb["triangle_id"]), np.asarray(ref_gb["triangle_id"])
    z_t = np.where(obj_t > 0, np.asarray(test_gb["depth"], np.float64), np.inf)
    z_r = np.where(obj_r > 0, np.asarray(ref_gb["depth"], np.float64), np.inf)
    ids_differ = (obj_t != obj_r) | (tri_t != tri_r)
    tol = params["depth_tolerance"]
    with np.errstate(invalid="ignore"):
        same_depth = np.isfinite(z_t) & np.isfinite(z_r) & (np.abs(z_t - z_r) <= tol * np.abs(z_r))
    eps = params["tie_edge_px"]
    d_t = _boundary_distance(ids_differ, obj_t, tri_t, scene)     # NaN: no triangle there
    d_r = _boundary_distance(ids_differ, obj_r, tri_r, scene)
    with np.errstate(invalid="ignore"):
        on_t, on_r = np.abs(d_t) <= eps, np.abs(d_r) <= eps
        covers_t, covers_r = ~(d_t < -eps), ~(d_r < -eps)         # inside, on the edge or no triangle
    told = ids_differ if eps > 0 else np.zeros_like(ids_differ)
    surface = told & same_depth & on_t & on_r
    edge = told & ~same_depth & (((z_t < z_r) & on_t & covers_r) | ((z_r < z_t) & on_r & covers_t))
    return Ties(surface, edge, _texel_ties(test_gb, ref_gb, params, scene), np.zeros_like(surface))


def subsample_ties(test_gb: dict, ref_gb: dict, params: dict, scene, n: int) -> np.ndarray:
    """The ``subsample`` ties of an NxN-supersampled colour pass (module docstring): pixels one
    of whose n*n sub-samples lies within ``tie_edge_px`` of an edge of a triangle shown at the
    centre of the pixel or of a neighbour by either G-buffer (``n`` <= 1 or no scene: none)."""
    obj0 = np.asarray(test_gb["object_id"])
    out = np.zeros(obj0.shape, bool)
    eps = params["tie_edge_px"]
    if n <= 1 or eps <= 0 or not has_geometry(scene):
        return out
    h, w = obj0.shape
    slots = []                                  # (obj, tri) of every neighbour, both G-buffers
    for gb in (test_gb, ref_gb):
        o = np.pad(np.asarray(gb["object_id"]), 1, mode="edge")
        t = np.pad(np.asarray(gb["triangle_id"]), 1, mode="edge")
        slots += [(o[dy:dy + h, dx:dx + w], t[dy:dy + h, dx:dx + w]) for dy in range(3) for dx in range(3)]
    near_edge = np.zeros_like(out)
    for o, t in slots[1:]:
        near_edge |= (o != slots[0][0]) | (t != slots[0][1])
    offs = (np.arange(n) + 0.5) / n
    sx, sy = (a.ravel() for a in np.meshgrid(offs, offs))
    for o, t in slots:
        pick = near_edge & ~out & (o > 0) & (o <= len(scene.objects)) & (t >= 0)
        rows, cols = np.nonzero(pick)
        objects, triangles = o[rows, cols] - 1, t[rows, cols]
        valid = np.array([triangles[k] < len(scene.objects[ob].indices) for k, ob in enumerate(objects)],
                         bool)
        rows, cols, objects, triangles = rows[valid], cols[valid], objects[valid], triangles[valid]
        if rows.size == 0:
            continue
        points = np.stack([(cols[:, None] + sx).ravel(), (rows[:, None] + sy).ravel()], 1)
        d = edge_distances_px(scene, points, np.repeat(objects, n * n), np.repeat(triangles, n * n))
        # on an edge line and inside (to eps) the other two: on the triangle's boundary
        on = (np.abs(d) <= eps) & np.all(d >= -eps, axis=1, keepdims=True)
        hit = on.any(axis=1).reshape(-1, n * n).any(axis=1)
        out[rows[hit], cols[hit]] = True
    return out


def edge_distances_px(scene, points: np.ndarray, objects: np.ndarray,
                      triangles: np.ndarray) -> np.ndarray:
    """Signed distances in pixels (positive inside) from the image points ``points`` (N, 2)
    = (x, y) in pixels (pixel (i, j) spans [i, i + 1) x [j, j + 1), its centre is
    (i + 0.5, j + 0.5)) to the three edges of triangle ``triangles[k]`` of object
    ``objects[k]`` (0-based fixture order), shape (N, 3).

    Edge a->b bounds the cone of rays from the eye through the triangle by the plane through
    the eye, a and b (normal n = (a - eye) x (b - eye), oriented toward the third vertex). Along
    the image, n . d(x, y) is linear in the pixel coordinates, d = forward + right x_ndc/zoom_x +
    up y_ndc/zoom_y (eq. 15.2; x_ndc = 2x/W - 1, y_ndc = 1 - 2y/H), so n . d / |grad| is the
    distance to the projected edge in pixels; exact also for triangles reaching behind the eye."""
    cam = camera_frame(scene.camera)
    w, h = scene.image.width, scene.image.height
    zx, zy = cam.zooms(w, h)
    x, y = points[:, 0], points[:, 1]
    d = (cam.forward + np.outer((2 * x / w - 1) / zx, cam.right)
         + np.outer((1 - 2 * y / h) / zy, cam.up))
    verts = np.empty((len(points), 3, 3))
    for k in np.unique(objects):
        sel = objects == k
        obj = scene.objects[k]
        tri = np.asarray(obj.indices)[triangles[sel]]
        verts[sel] = object_placement(obj).points(np.asarray(obj.positions)[tri]) - cam.eye
    out = np.empty((len(points), 3))
    for e in range(3):
        a, b, c = verts[:, e], verts[:, (e + 1) % 3], verts[:, (e + 2) % 3]
        n = np.cross(a, b)
        n *= np.where(np.sum(n * c, axis=1) < 0, -1.0, 1.0)[:, None]
        grad = np.hypot(2 * (n @ cam.right) / (w * zx), 2 * (n @ cam.up) / (h * zy))
        with np.errstate(divide="ignore", invalid="ignore"):
            out[:, e] = np.where(grad > 0, np.sum(n * d, axis=1) / grad, np.inf)
    return out


def _boundary_distance(candidates, obj, tri, scene) -> np.ndarray:
    """Per candidate pixel, the smallest signed distance in pixels from its centre to an edge
    of the triangle ``tri`` of object ``obj`` (1-based id) that this side reports there: about
    0 on the boundary, > 0 inside, < 0 outside; NaN where there is no such triangle."""
    out = np.full(candidates.shape, np.nan)
    rows, cols = np.nonzero(candidates & (obj > 0) & (obj <= len(scene.objects)) & (tri >= 0))
    if rows.size == 0:
        return out
    objects, triangles = obj[rows, cols] - 1, tri[rows, cols]
    valid = np.array([triangles[k] < len(scene.objects[o].indices) for k, o in enumerate(objects)])
    rows, cols, objects, triangles = rows[valid], cols[valid], objects[valid], triangles[valid]
    if rows.size:
        centres = np.stack([cols + 0.5, rows + 0.5], 1)
        out[rows, cols] = edge_distances_px(scene, centres, objects, triangles).min(axis=1)
    return out


def _texel_ties(test_gb, ref_gb, params, scene) -> np.ndarray:
    obj_t, obj_r = np.asarray(test_gb["object_id"]), np.asarray(ref_gb["object_id"])
    albedo_diff = np.max(np.abs(np.asarray(test_gb["albedo"], np.float64)
                                - np.asarray(ref_gb["albedo"], np.float64)), axis=-1)
    out = np.zeros(obj_r.shape, bool)
    eps = params["tie_texel"]
    if eps <= 0:
        return out
    for k, obj in enumerate(scene.objects):
        tex = obj.material.texture
        if tex is None or tex.filter != "nearest":
            continue
        sel = (obj_t == k + 1) & (obj_r == k + 1) & (albedo_diff > params["albedo_tolerance"])
        if not sel.any():
            continue
        th, tw = np.asarray(tex.texels).shape[:2]
        res = np.array([tw, th], np.float64)
        x_t = np.asarray(test_gb["uv"], np.float64)[sel] * res
        x_r = np.asarray(ref_gb["uv"], np.float64)[sel] * res
        edge = np.round(x_r)
        near = (np.abs(x_r - edge) <= eps) & (np.abs(x_t - edge) <= eps)
        out[sel] = near.any(axis=1)
    return out
