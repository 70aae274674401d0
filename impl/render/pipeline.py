"""The chapter 15 pipeline (listing 15.1) for a loaded scene: model -> world -> camera -> clip
(15.3, 15.8.1), per-object culling, clipping and rasterisation (15.9-15.10), deferred shading of
the opaque samples, then the transparent objects forward-shaded and blended in fixture order,
NxN supersampling resolved with a box filter, and the G-buffer at pixel centres (contract E).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from impl.render.camera import camera_basis, view_matrix, zoom_xy
from impl.render.clip import clip_matrix
from impl.render.cull import CULL_MODES
from impl.render.fragment import SHADING_MODES, shade_fragments
from impl.render.raster import (O_CULL, O_CUTOFF, O_DIFFUSE, O_HAS_UV, O_MIRRORED, O_OPACITY,
                                O_SHADING, O_SHININESS, O_SPECULAR, O_TEX, OBJ_FLOAT_COLUMNS,
                                OBJ_INT_COLUMNS, rasterize)
from impl.render.shading import pack_frame, pack_lights, shade_points
from impl.render.texture import pack_textures
from impl.render.transform import model_to_world

MAX_SSAA = 8


@dataclass
class RenderResult:
    """``color`` (H, W, 3) float32 linear; ``gbuffer`` (contract E keys); ``stats``."""
    color: np.ndarray
    gbuffer: dict[str, np.ndarray]
    stats: dict = field(default_factory=dict)


@dataclass
class Frame:
    """The submitted objects of one frame, packed into flat arrays for the compiled kernels."""
    fixture_index: np.ndarray      # (O,) index of each packed object in scene.objects
    tri_offset: np.ndarray         # (O,) first packed triangle of each object
    positions: np.ndarray          # (V, 3) world
    normals: np.ndarray            # (V, 3) world unit shading normals (face normals if none)
    uvs: np.ndarray                # (V, 2)
    clip: np.ndarray               # (V, 4)
    tris: np.ndarray               # (F, 3) int32, winding reversed for mirrored objects
    tri_obj: np.ndarray            # (F,) int32 packed object of each triangle
    face_normals: np.ndarray       # (F, 3) world geometric normals (outward)
    obj_int: np.ndarray            # (O, OBJ_INT_COLUMNS) int64
    obj_f: np.ndarray              # (O, OBJ_FLOAT_COLUMNS) float64
    texels: np.ndarray
    tex_info: np.ndarray
    opaque: np.ndarray             # (F_opaque,) int64 triangle list in fixture order
    transparent: np.ndarray        # (F_transparent,) int64 in fixture order


def _face_normals(positions, tris):
    p0, p1, p2 = positions[tris[:, 0]], positions[tris[:, 1]], positions[tris[:, 2]]
    n = np.cross(p1 - p0, p2 - p0)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.divide(n, length, out=np.zeros_like(n), where=length > 0)


def _check_indices(obj):
    idx = np.asarray(obj.indices)
    nv = len(obj.positions)
    if idx.ndim != 2 or idx.shape[1] != 3 or (idx.size and (idx.min() < 0 or idx.max() >= nv)):
        raise ValueError(f"object {obj.name!r}: expected (F, 3) indices in [0, {nv}), got shape "
                         f"{idx.shape}" + (f" with range [{idx.min()}, {idx.max()}]" if idx.size else "")
                         + "; fix the mesh's index list")
    return idx.astype(np.int64)


def pack_frame_geometry(scene, order, view_clip) -> Frame:
    """Transform and pack the objects ``order`` (fixture indices) of ``scene``."""
    parts = {k: [] for k in ("pos", "nrm", "uv", "clip", "tris", "tri_obj", "fn")}
    obj_int = np.zeros((len(order), OBJ_INT_COLUMNS), np.int64)
    obj_f = np.zeros((len(order), OBJ_FLOAT_COLUMNS))
    tri_offset = np.zeros(len(order), np.int64)
    textures, tex_index = [], {}
    nv = nf = 0
    for o, k in enumerate(order):
        obj = scene.objects[k]
        idx = _check_indices(obj)
        pos, nrm, mirrored = model_to_world(obj)
        if mirrored:
            idx = idx[:, [0, 2, 1]]
        clip = np.concatenate([pos, np.ones((len(pos), 1))], axis=1) @ view_clip
        uv = np.zeros((len(pos), 2)) if obj.uvs is None else np.asarray(obj.uvs, np.float64)
        fn = _face_normals(pos, idx)
        if nrm is None:  # detach: every corner its own vertex with the face normal (contract D)
            flat = idx.reshape(-1)
            pos, clip, uv = pos[flat], clip[flat], uv[flat]
            nrm = np.repeat(fn, 3, axis=0)
            idx = np.arange(len(flat), dtype=np.int64).reshape(-1, 3)
        parts["pos"].append(pos)
        parts["nrm"].append(nrm)
        parts["uv"].append(uv)
        parts["clip"].append(clip)
        parts["tris"].append(idx + nv)
        parts["tri_obj"].append(np.full(len(idx), o, np.int32))
        parts["fn"].append(fn)
        tri_offset[o] = nf
        nv += len(pos)
        nf += len(idx)
        mat = obj.material
        tex = -1
        if mat.texture is not None:
            tex = tex_index.setdefault(id(mat.texture), len(textures))
            if tex == len(textures):
                textures.append(mat.texture)
        obj_int[o, O_CULL] = CULL_MODES[obj.cull]
        obj_int[o, O_TEX] = tex
        obj_int[o, O_HAS_UV] = obj.uvs is not None
        obj_int[o, O_SHADING] = SHADING_MODES[obj.shading]
        obj_int[o, O_MIRRORED] = mirrored
        obj_f[o, O_DIFFUSE:O_DIFFUSE + 3] = mat.diffuse
        obj_f[o, O_SPECULAR:O_SPECULAR + 3] = mat.specular
        obj_f[o, O_SHININESS] = mat.shininess
        obj_f[o, O_OPACITY] = mat.opacity
        obj_f[o, O_CUTOFF] = mat.alpha_cutoff

    def cat(key, width, dtype=np.float64):
        return (np.ascontiguousarray(np.concatenate(parts[key]), dtype=dtype) if parts[key]
                else np.zeros((0, width) if width else 0, dtype))

    tri_obj = cat("tri_obj", 0, np.int32)
    transparent_obj = obj_f[:, O_OPACITY] < 1.0
    is_transparent = transparent_obj[tri_obj] if len(order) else np.zeros(0, bool)
    texels, tex_info = pack_textures(textures)
    return Frame(np.asarray(order, np.int64), tri_offset, cat("pos", 3), cat("nrm", 3), cat("uv", 2),
                 cat("clip", 4), cat("tris", 3, np.int32), tri_obj, cat("fn", 3), obj_int, obj_f,
                 texels, tex_info, np.flatnonzero(~is_transparent).astype(np.int64),
                 np.flatnonzero(is_transparent).astype(np.int64))


def _select(scene, objects, stats):
    if objects is None and scene.visibility.get("method"):
        try:
            from impl.visibility import select_objects
        except ImportError:  # the visibility package is optional: render everything
            select_objects = None
        if select_objects is not None:
            selection = select_objects(scene)
            stats["visibility"] = selection.stats
            objects = selection.indices
    if objects is None:
        return list(range(len(scene.objects)))
    order = sorted(int(i) for i in objects)
    bad = [i for i in order if not 0 <= i < len(scene.objects)]
    if bad:
        raise ValueError(f"render: expected object indices in [0, {len(scene.objects)}), got {bad}")
    return order


class _Buffers:
    """Depth / triangle / barycentric buffers of one sample grid."""

    def __init__(self, height, width):
        self.depth = np.full((height, width), np.inf)
        self.tri = np.full((height, width), -1, np.int32)
        self.b1 = np.zeros((height, width))
        self.b2 = np.zeros((height, width))


_NO_FRAGMENTS = (np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))


def _raster(frame, tri_list, buf, n_ss, width, height, directx, emit=False, capacity=0):
    frags = _NO_FRAGMENTS if not emit else (np.zeros(capacity, np.int64), np.zeros(capacity, np.int32),
                                            np.zeros(capacity), np.zeros(capacity))
    scissor = np.array([0, 0, width, height], np.int64)
    drawn, nfrag = rasterize(frame.clip, frame.tris, tri_list, frame.tri_obj, frame.obj_int, frame.obj_f,
                             frame.uvs, frame.texels, frame.tex_info, directx, n_ss, scissor,
                             buf.depth, buf.tri, buf.b1, buf.b2, emit, *frags)
    return drawn, nfrag, frags


def _shade(frame, lit, frags, color, blend, want_g):
    """Run the fragment kernel; ``lit`` = (face_diff, face_spec, vert_diff, vert_spec, vert_fog,
    lights, frame constants). Returns the G-buffer attributes per fragment when ``want_g``."""
    sample, tri, b1, b2 = frags
    n = len(tri) if want_g else 0
    g = (np.zeros((n, 3)), np.zeros((n, 2)), np.zeros((n, 3)))
    shade_fragments(sample, tri, b1, b2, blend, color, frame.tris, frame.tri_obj, frame.positions,
                    frame.normals, frame.uvs, *lit[:5], frame.obj_int, frame.obj_f, frame.texels,
                    frame.tex_info, lit[5], lit[6], want_g, *g)
    return g


def _vertex_and_face_lighting(frame, lights, consts):
    """Gouraud: v_diff, v_spec, fog at the vertices of Gouraud objects; flat: the same at the
    centroids of the triangles of flat objects (with the face normal). Others stay 0."""
    shading = frame.obj_int[:, O_SHADING]
    gls = frame.obj_f[:, O_SHININESS]
    vert_obj = np.zeros(len(frame.positions), np.int64)
    vert_obj[frame.tris.reshape(-1)] = np.repeat(frame.tri_obj, 3)
    vert = [np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1)]
    face = [np.zeros((1, 3)), np.zeros((1, 3))]
    gouraud = np.flatnonzero(shading[vert_obj] == SHADING_MODES["gouraud"]) if len(vert_obj) else []
    if len(gouraud):
        vert = [np.zeros((len(frame.positions), 3)), np.zeros((len(frame.positions), 3)),
                np.zeros(len(frame.positions))]
        d, s, f = shade_points(frame.positions[gouraud], frame.normals[gouraud],
                               gls[vert_obj[gouraud]], lights, consts)
        vert[0][gouraud], vert[1][gouraud], vert[2][gouraud] = d, s, f
    flat = np.flatnonzero(shading[frame.tri_obj] == SHADING_MODES["flat"]) if len(frame.tri_obj) else []
    if len(flat):
        face = [np.zeros((len(frame.tris), 3)), np.zeros((len(frame.tris), 3))]
        centroids = frame.positions[frame.tris[flat]].mean(axis=1)
        d, s, _ = shade_points(centroids, frame.face_normals[flat], gls[frame.tri_obj[flat]],
                               lights, consts)
        face[0][flat], face[1][flat] = d, s
    return (np.ascontiguousarray(face[0]), np.ascontiguousarray(face[1]), vert[0], vert[1], vert[2])


def _gbuffer(frame, buf, g, width, height):
    covered = buf.tri.reshape(-1) >= 0
    tri = buf.tri.reshape(-1)[covered]
    obj = frame.tri_obj[tri]

    def scatter(values, channels, fill, dtype):
        out = np.full((height * width,) + ((channels,) if channels else ()), fill, dtype)
        out[covered] = values
        return out.reshape((height, width) + ((channels,) if channels else ()))

    return {
        "depth": scatter(buf.depth.reshape(-1)[covered], 0, np.inf, np.float32),
        "normal": scatter(g[0], 3, 0, np.float32),
        "geo_normal": scatter(frame.face_normals[tri], 3, 0, np.float32),
        "uv": scatter(g[1], 2, 0, np.float32),
        "object_id": scatter(frame.fixture_index[obj] + 1, 0, 0, np.int32),
        "triangle_id": scatter(tri - frame.tri_offset[obj], 0, -1, np.int32),
        "albedo": scatter(g[2], 3, 0, np.float32),
    }


def _fragments_of(buf):
    sample = np.flatnonzero(buf.tri.reshape(-1) >= 0)
    return (sample, buf.tri.reshape(-1)[sample], buf.b1.reshape(-1)[sample], buf.b2.reshape(-1)[sample])


def render(scene, *, ssaa: int | None = None, objects=None) -> RenderResult:
    """Render a loaded ``impl.scene`` Scene (contract E). ``ssaa`` overrides ``scene.image.ssaa``
    (N for NxN samples per pixel); ``objects`` = fixture indices to submit (default: all, or the
    ``[visibility]`` selection of ``impl.visibility.select_objects`` when the scene asks for one)."""
    t0 = time.perf_counter()
    stats: dict = {}
    n_ss = scene.image.ssaa if ssaa is None else ssaa
    if not (isinstance(n_ss, (int, np.integer)) and 1 <= n_ss <= MAX_SSAA):
        raise ValueError(f"render: expected ssaa an integer in 1..{MAX_SSAA}, got {n_ss!r}")
    width, height = scene.image.width, scene.image.height
    order = _select(scene, objects, stats)

    eye, basis = camera_basis(scene.camera)
    cam = scene.camera
    zx, zy = zoom_xy(cam.fov_x, width, height, cam.pixel_aspect)
    view_clip = view_matrix(eye, basis) @ clip_matrix(zx, zy, cam.near, cam.far, cam.clip_style)
    directx = cam.clip_style == "directx"
    with np.errstate(all="ignore"):  # non-finite vertices are dropped by the rasteriser
        frame = pack_frame_geometry(scene, order, view_clip)
    lights, consts = pack_lights(scene.lights), pack_frame(scene, eye, basis[2])
    lit = _vertex_and_face_lighting(frame, lights, consts) + (lights, consts)
    t1 = time.perf_counter()

    wn, hn = width * n_ss, height * n_ss
    buf = _Buffers(hn, wn)
    drawn, _, _ = _raster(frame, frame.opaque, buf, n_ss, width, height, directx)
    t2 = time.perf_counter()
    color = np.empty((hn * wn, 3))
    color[:] = scene.image.background
    g = _shade(frame, lit, _fragments_of(buf), color, False, n_ss == 1)
    t3 = time.perf_counter()
    if len(frame.transparent):
        capacity = hn * wn
        while True:
            t_drawn, nfrag, frags = _raster(frame, frame.transparent, buf, n_ss, width, height, directx,
                                            emit=True, capacity=capacity)
            if nfrag <= capacity:
                break
            capacity = nfrag
        drawn += t_drawn
        _shade(frame, lit, tuple(a[:nfrag] for a in frags), color, True, False)
    resolved = color.reshape(height, n_ss, width, n_ss, 3).mean(axis=(1, 3)).astype(np.float32)
    t4 = time.perf_counter()
    if n_ss != 1:
        buf = _Buffers(height, width)
        _raster(frame, frame.opaque, buf, 1, width, height, directx)
        g = _shade(frame, lit, _fragments_of(buf), np.zeros((height * width, 3)), False, True)
    gbuffer = _gbuffer(frame, buf, g, width, height)
    t5 = time.perf_counter()
    stats.update(objects_submitted=len(order), triangles_submitted=int(len(frame.tris)),
                 triangles_drawn=int(drawn), ssaa=int(n_ss),
                 timings_ms={"prepare": 1e3 * (t1 - t0), "raster": 1e3 * (t2 - t1),
                             "shade": 1e3 * (t3 - t2), "transparent_and_resolve": 1e3 * (t4 - t3),
                             "gbuffer": 1e3 * (t5 - t4), "total": 1e3 * (t5 - t0)})
    return RenderResult(resolved, gbuffer, stats)
