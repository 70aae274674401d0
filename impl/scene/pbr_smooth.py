"""The [pbr] rule for smooth (interpolated-normal) shading on curved meshes: how much of the
image Mitsuba must render differently from the book's model, predicted from the geometry.

Mitsuba shades with the interpolated vertex normal n_s, like impl's Phong shading, but its
visibility follows the facets: a point on a facet with normal n_f sees a light or the sky only
above the facet's plane (below it, the convex body is in the way), and its one-sided diffuse
BSDF is zero where the eye is below the shading plane. Where n_s and n_f differ (a coarse mesh
of a curved surface), three things happen that the book's model (no shadows, 15.4) does not have:

- *terminator band*: n_f·l <= 0 < n_s·l: the light is below the facet, Mitsuba is black there,
  the book lights it with max(n_s·l, 0);
- *silhouette band*: n_f·v > 0 >= n_s·v: the facet faces the eye, the shading normal does not,
  Mitsuba is black, the book is lit;
- *ambient sliver*: Mitsuba's constant emitter reaches a point through the hemisphere around n_s
  less the lune below the facet plane, whose cosine-weighted share is (1 - n_f·n_s)/2, so the
  ambient term is g_amb·m_diff·(1 + n_f·n_s)/2 instead of g_amb·m_diff.

:func:`predict` integrates these over the visible facets (a barycentric grid of samples per
triangle, each weighted by its projected area in pixels, d A_px = f_x f_y |n_f·(p - e)| dA / z^3)
and gives the fraction of image pixels in a band and the relative bias they and the sliver add
to the pbr pass's ``bias_relative``. Measured against Mitsuba (tests/benchmarks/RESULTS.md,
"[pbr] smooth shading"): the ambient sliver to 3e-5, the band pixels to about 10 %.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from impl.math.euler import object_to_inertial_matrix
from impl.math.quaternion import to_matrix

MAX_BAND_FRACTION = 5e-3    # of the image's pixels: half the 1 % that z_pass_fraction allows
MAX_BIAS = 2.5e-3           # half the 5e-3 bias gate (the other halves: noise, other causes)
VISIBLE_DIFFERENCE = 1e-3   # a band sample counts when the book is brighter by this (any channel)
GRID = 8                    # GRID^2 samples per visible triangle (3^2 above FINE_LIMIT of them)
FINE_LIMIT = 20000
CHUNK = 4096                # triangles per batch (bounds the memory to ~100 MB)


@dataclass(frozen=True)
class Prediction:
    band_fraction: float    # image pixels in a terminator or silhouette band / all pixels
    bias: float             # |mean(book - Mitsuba)| / mean(Mitsuba) over the image
    ambient_loss: float     # projected-area mean of (1 - n_f·n_s)/2 over the visible facets
    max_angle_deg: float    # largest angle between a visible facet's normal and a vertex normal


def _rotation(obj) -> np.ndarray:
    if obj.quaternion is not None:
        q = np.asarray(obj.quaternion, np.float64)
        return to_matrix(q / np.linalg.norm(q))
    if obj.orientation is not None:
        return object_to_inertial_matrix(*np.radians(np.asarray(obj.orientation, np.float64)))
    return np.eye(3)


def _camera(camera):
    """(eye, rows right/up/forward): the camera row of the impl/__init__.py conventions."""
    eye = np.asarray(camera.position, np.float64)
    if camera.orientation is not None:
        return eye, object_to_inertial_matrix(*np.radians(np.asarray(camera.orientation, np.float64)))
    up = np.array([0.0, 1.0, 0.0]) if camera.up is None else np.asarray(camera.up, np.float64)
    f = np.asarray(camera.target, np.float64) - eye
    f /= np.linalg.norm(f)
    r = np.cross(up, f)
    r /= np.linalg.norm(r)
    return eye, np.stack([r, np.cross(f, r), f])


def _grid(k: int) -> np.ndarray:
    """Barycentric (b1, b2) centroids of the k^2 equal sub-triangles of a triangle."""
    up = [((i + 1 / 3) / k, (j + 1 / 3) / k) for i in range(k) for j in range(k - i)]
    down = [((i + 2 / 3) / k, (j + 2 / 3) / k) for i in range(k) for j in range(k - 1 - i)]
    return np.array(up + down)


def _lights(scene):
    """(colour, kind, position or travel direction, hotspot, falloff in radians) per light."""
    if not scene.lighting.diffuse_term:
        return []
    return [(np.asarray(li.color, np.float64), li.type,
             np.asarray(li.position if li.type != "directional" else li.direction, np.float64),
             np.radians(li.hotspot), np.radians(li.falloff),
             None if li.direction is None else np.asarray(li.direction, np.float64)) for li in scene.lights]


def _irradiance(p, n_f, n_s, lights):
    """Per light: (book's colour factor, Mitsuba's) at the samples (S, 3), n_s unit."""
    for color, kind, where, hot, fall, direction in lights:
        if kind == "directional":
            to_light = np.broadcast_to(-where / np.linalg.norm(where), p.shape)
            falloff = np.ones(len(p))
        else:
            d = where - p
            dist2 = np.einsum("ij,ij->i", d, d)
            to_light = d / np.sqrt(dist2)[:, None]
            falloff = 1.0 / dist2
            if kind == "spot":
                axis = direction / np.linalg.norm(direction)
                theta = np.arccos(np.clip(-to_light @ axis, -1.0, 1.0))
                cone = np.where(theta <= hot, 1.0, np.clip((fall - theta) / max(fall - hot, 1e-300), 0.0, 1.0))
                falloff = falloff * cone
        cos_s = np.maximum(np.einsum("ij,ij->i", n_s, to_light), 0.0) * falloff
        above = np.einsum("ij,ij->i", n_f, to_light) > 0.0
        book = cos_s[:, None] * color
        yield book, np.where(above[:, None], book, 0.0), ~above & (cos_s > 0)


def predict(scene, obj=None) -> Prediction | None:
    """The prediction for the scene's object (its first by default), or None when Mitsuba gets
    no vertex normals for it (flat shading, ``normals = "none"``) or nothing lights it."""
    obj = scene.objects[0] if obj is None else obj
    if obj.normals is None or obj.shading == "flat":
        return None
    lights = _lights(scene)
    ambient = np.asarray(scene.ambient, np.float64) if scene.lighting.ambient_term else np.zeros(3)
    if not lights and not np.any(ambient > 0):
        return None
    rot, scale = _rotation(obj), np.asarray(obj.scale, np.float64)
    pos = (np.asarray(obj.positions, np.float64) * scale) @ rot + np.asarray(obj.position, np.float64)
    nrm = (np.asarray(obj.normals, np.float64) / scale) @ rot
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-300)
    idx = np.asarray(obj.indices)
    if np.prod(np.sign(scale)) < 0:
        idx = idx[:, ::-1]
    p0, p1, p2 = pos[idx[:, 0]], pos[idx[:, 1]], pos[idx[:, 2]]
    cross = np.cross(p1 - p0, p2 - p0)
    area2 = np.linalg.norm(cross, axis=1)
    eye, basis = _camera(scene.camera)
    keep = (area2 > 0) & (np.einsum("ij,ij->i", cross, eye - p0) > 0)       # front faces
    n_f = cross[keep] / area2[keep, None]
    corner = nrm[idx[keep]]                                                    # (T, 3, 3)
    cos_v = np.einsum("ij,ikj->ik", n_f, corner)
    max_angle = float(np.degrees(np.arccos(np.clip(cos_v.min(), -1, 1)))) if len(cos_v) else 0.0
    w, h = scene.image.width, scene.image.height
    zoom_x = 1.0 / np.tan(np.radians(scene.camera.fov_x) / 2)
    zoom_y = zoom_x * (w / h) * scene.camera.pixel_aspect
    fxfy = (w / 2 * zoom_x) * (h / 2 * zoom_y)
    albedo = np.asarray(obj.material.diffuse, np.float64)
    if obj.material.texture is not None:
        albedo = albedo * np.asarray(obj.material.texture.texels, np.float64)[..., :3].mean(axis=(0, 1))
    tri = [p0[keep], p1[keep], p2[keep]]
    grid = _grid(GRID if len(n_f) <= FINE_LIMIT else 3)
    b = np.column_stack([1 - grid.sum(1), grid])                               # (K, 3)
    covered = book_sum = mi_sum = band = lune = 0.0
    for s in range(0, len(n_f), CHUNK):
        sl = slice(s, s + CHUNK)
        p = np.einsum("kc,ctj->tkj", b, np.stack([x[sl] for x in tri])).reshape(-1, 3)
        ns = np.einsum("kc,tcj->tkj", b, corner[sl]).reshape(-1, 3)
        ns /= np.maximum(np.linalg.norm(ns, axis=1, keepdims=True), 1e-300)
        nf = np.repeat(n_f[sl], len(b), axis=0)
        rel = p - eye
        x, y, z = rel @ basis[0], rel @ basis[1], rel @ basis[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            inside = ((z > scene.camera.near) & (np.abs(zoom_x * x) <= z) & (np.abs(zoom_y * y) <= z))
            a_px = np.where(inside, fxfy * np.abs(np.einsum("ij,ij->i", nf, rel)) / z ** 3, 0.0)
        a_px *= np.repeat(area2[keep][sl] / 2, len(b)) / len(b)
        cos_fs = np.einsum("ij,ij->i", nf, ns)
        sees = np.einsum("ij,ij->i", ns, -rel) > 0                                # eye above n_s
        book = np.broadcast_to(ambient, (len(p), 3)).copy()
        mi = ambient * ((1 + cos_fs) / 2)[:, None]
        shadowed = np.zeros(len(p), bool)
        for book_l, mi_l, below in _irradiance(p, nf, ns, lights):
            book += book_l
            mi += mi_l
            shadowed |= below
        mi = np.where(sees[:, None], mi, 0.0)
        book, mi = book * albedo, mi * albedo
        in_band = (~sees | shadowed) & ((book - mi).max(axis=1) > VISIBLE_DIFFERENCE)
        covered += a_px.sum()
        book_sum += (a_px[:, None] * book).sum()
        mi_sum += (a_px[:, None] * mi).sum()
        band += a_px[in_band].sum()
        lune += (a_px * (1 - cos_fs) / 2).sum()
    background = float(np.sum(scene.image.background)) * max(w * h - covered, 0.0)
    golden = mi_sum + background
    bias = abs(book_sum - mi_sum) / golden if golden > 0 else 0.0
    return Prediction(band / (w * h), bias, lune / covered if covered > 0 else 0.0, max_angle)


def check_smooth_normals(ck, scene) -> None:
    """Refuse a smooth-shaded object whose facets and vertex normals disagree enough that the
    pbr pass's gates cannot hold (module docstring; bounds MAX_BAND_FRACTION, MAX_BIAS)."""
    pred = predict(scene)
    if pred is None or (pred.band_fraction <= MAX_BAND_FRACTION and pred.bias <= MAX_BIAS):
        return
    obj = scene.objects[0]
    what = (f"{pred.band_fraction:.2g} of the image in terminator/silhouette bands (at most "
            f"{MAX_BAND_FRACTION:g}) and a predicted bias of {pred.bias:.2g} (at most {MAX_BIAS:g})")
    ck.fail("objects[0].shading",
            f"a [pbr] object whose vertex normals stay close to its facet normals "
            f"(at most {MAX_BAND_FRACTION:g} of the image in bands, bias <= {MAX_BIAS:g})",
            f'{obj.shading!r} shading of "{obj.name}" ({obj.mesh_kind or "mesh"}, vertex normals up to '
            f"{pred.max_angle_deg:.3g} degrees off their facet): {what}",
            f'Tessellate "{obj.name}" finer (more rings/segments/subdivisions) or set normals = "none" '
            "(facet normals, which Mitsuba then uses too): Mitsuba shadows by the facets and shades "
            "by the interpolated normal, so it is black where a light or the eye lies between the "
            "two planes, and its ambient misses the sliver of sky below each facet.",
            described=True)
