"""The chapter 15 pipeline (listing 15.1) for a loaded scene: model -> world -> camera -> clip
(15.3, 15.8.1; packed by :mod:`impl.render.frame`), per-object culling, clipping and
rasterisation (15.9-15.10), vertex / centroid lighting of what was drawn, deferred shading of
the opaque samples, then the transparent objects forward-shaded and blended in fixture order,
NxN supersampling resolved with a box filter, and the G-buffer at pixel centres (the channels of
:data:`impl.scene.results.GBUFFER_CHANNELS`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from impl.mesh.normals import face_normals
from impl.render.camera import world_to_clip
from impl.render.fragment import FLAT, GOURAUD, shade_fragments
from impl.render.frame import pack_frame_geometry
from impl.render.pattern import BARYCENTRIC_COLOURS
from impl.render.raster import O_SHADING, O_SHININESS, rasterize
from impl.render.shading import pack_frame, pack_lights, shade_points
from impl.scene.limits import MAX_SAMPLES, MAX_SSAA
from impl.scene.results import GBUFFER_CHANNELS


@dataclass
class RenderResult:
    """``color`` (H, W, 3) float32 linear; ``gbuffer`` {channel: array} and ``stats`` as defined
    in :mod:`impl.scene.results`."""
    color: np.ndarray
    gbuffer: dict[str, np.ndarray]
    stats: dict = field(default_factory=dict)


def _submitted(scene, objects):
    """The fixture indices to submit, sorted: every object when ``objects`` is None."""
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
                             buf.depth, buf.tri, buf.b1, buf.b2, emit, *frags, frame.tri_used,
                             frame.vert_used)
    return drawn, nfrag, frags


def _shade(frame, lit, frags, color, blend, gbuf=None, dense_buf=None):
    """Run the fragment kernel on fragment arrays ``frags`` = (sample, tri, b1, b2), or on every
    sample of ``dense_buf`` (a _Buffers); ``lit`` = (face_diff, face_spec, vert_diff, vert_spec,
    vert_fog, lights, frame constants); ``gbuf``: a _GBuffer to fill (dense only)."""
    if dense_buf is not None:
        frags = (np.zeros(0, np.int64), dense_buf.tri.reshape(-1), dense_buf.b1.reshape(-1),
                 dense_buf.b2.reshape(-1))
    g = gbuf if gbuf is not None else _GBuffer(0)
    depth = dense_buf.depth.reshape(-1) if gbuf is not None else np.zeros(0)
    shade_fragments(dense_buf is not None, *frags, blend, color, frame.tris, frame.tri_obj,
                    frame.positions, frame.normals, frame.uvs, *lit[:5], frame.obj_int, frame.obj_f,
                    frame.texels, frame.tex_info, frame.patterns, BARYCENTRIC_COLOURS, lit[5], lit[6],
                    gbuf is not None, depth,
                    (frame.fixture_index + 1).astype(np.int32), frame.tri_offset.astype(np.int32),
                    g.depth, g.object_id, g.triangle_id, g.normal, g.geo_normal, g.uv, g.albedo)


class _GBuffer:
    """Flat per-sample arrays of the G-buffer channels (:data:`impl.scene.results.GBUFFER_CHANNELS`)
    written by the fragment kernel; every sample is written by a dense pass of the kernel."""

    def __init__(self, n):
        for name, ch in GBUFFER_CHANNELS.items():
            setattr(self, name, np.empty((n,) + ch.shape(1, 1)[2:], ch.dtype))

    def as_dict(self, height, width):
        return {name: getattr(self, name).reshape(ch.shape(height, width))
                for name, ch in GBUFFER_CHANNELS.items()}


def _vertex_and_face_lighting(frame, lights, consts):
    """Gouraud: v_diff, v_spec, fog at the vertices of Gouraud objects; flat: the same at the
    centroids of the triangles of flat objects (with the face normal). One compiled call each,
    with every point's own m_gls; only vertices and triangles the rasteriser drew are lit,
    everything else is left unset (never read)."""
    mode, gls = frame.obj_int[:, O_SHADING], frame.obj_f[:, O_SHININESS]
    vert = [np.zeros((1, 3)), np.zeros((1, 3)), np.zeros(1)]
    face = [np.zeros((1, 3)), np.zeros((1, 3))]

    def per_element(values, counts):     # one value when all objects share it (no big arrays)
        return values[:1] if np.all(values == values[0]) else np.repeat(values, counts)

    gouraud = mode == GOURAUD
    if gouraud.any():
        nv = len(frame.positions)
        counts = frame.vert_range[:, 1] - frame.vert_range[:, 0]
        vert = [np.empty((nv, 3)), np.empty((nv, 3)), np.empty(nv)]
        mask = frame.vert_used if gouraud.all() else frame.vert_used * np.repeat(gouraud, counts)
        shade_points(frame.positions, frame.normals, per_element(gls, counts), lights, consts, mask,
                     out=tuple(vert))
    if np.any(mode == FLAT):
        flat = np.flatnonzero((mode[frame.tri_obj] == FLAT) & (frame.tri_used != 0))
        nf = len(frame.tris)
        face = [np.empty((nf, 3)), np.empty((nf, 3))]
        tris = frame.tris[flat]
        diff, spec, _ = shade_points(frame.positions[tris].mean(axis=1), face_normals(frame.positions, tris),
                                     gls[frame.tri_obj[flat]], lights, consts)
        face[0][flat], face[1][flat] = diff, spec
    return face[0], face[1], vert[0], vert[1], vert[2]


def render(scene, *, ssaa: int | None = None, objects=None, gbuffer: bool = True) -> RenderResult:
    """Render a loaded ``impl.scene`` Scene into a :class:`RenderResult`. ``ssaa`` overrides ``scene.image.ssaa``
    (N for NxN samples per pixel); ``objects`` = fixture indices to submit (default: all of them;
    a pure function of what it is given: the fixture's ``[visibility]`` table is honoured one
    layer up, by :func:`impl.visibility.driver.render_scene`); ``gbuffer=False`` skips the G-buffer (``result.gbuffer`` is then empty) for colour-only use."""
    t0 = time.perf_counter()
    stats: dict = {}
    n_ss = scene.image.ssaa if ssaa is None else ssaa
    if not (isinstance(n_ss, (int, np.integer)) and 1 <= n_ss <= MAX_SSAA):
        raise ValueError(f"render: expected ssaa an integer in 1..{MAX_SSAA}, got {n_ss!r}")
    width, height = scene.image.width, scene.image.height
    if width * height * n_ss * n_ss > MAX_SAMPLES:
        raise ValueError(f"render: expected at most {MAX_SAMPLES} samples (width x height x ssaa^2), got "
                         f"{width} x {height} x {n_ss}^2 = {width * height * n_ss * n_ss}; lower ssaa or the "
                         f"resolution")
    order = _submitted(scene, objects)

    eye, basis, view_clip = world_to_clip(scene.camera, width, height)
    directx = scene.camera.clip_style == "directx"
    with np.errstate(all="ignore"):  # non-finite vertices are dropped by the rasteriser
        frame = pack_frame_geometry(scene, order, view_clip)
    t1 = time.perf_counter()

    wn, hn = width * n_ss, height * n_ss
    buf = _Buffers(hn, wn)
    drawn, _, _ = _raster(frame, frame.opaque, buf, n_ss, width, height, directx)
    frags = None
    if len(frame.transparent):
        capacity = hn * wn
        while True:
            t_drawn, nfrag, frags = _raster(frame, frame.transparent, buf, n_ss, width, height, directx,
                                            emit=True, capacity=capacity)
            if nfrag <= capacity:
                break
            capacity = nfrag
        drawn += t_drawn
        frags = tuple(a[:nfrag] for a in frags)
    t2 = time.perf_counter()
    lights, consts = pack_lights(scene.lights), pack_frame(scene, eye, basis[2])
    lit = _vertex_and_face_lighting(frame, lights, consts) + (lights, consts)
    color = np.empty((hn * wn, 3), np.float32)   # every sample: written by the dense pass
    g = _GBuffer(height * width) if gbuffer else None
    _shade(frame, lit, None, color, False, g if n_ss == 1 else None, dense_buf=buf)
    if frags is not None:
        _shade(frame, lit, frags, color, True)
    t3 = time.perf_counter()
    if n_ss == 1:
        resolved = color.reshape(height, width, 3)
    else:
        samples = color.reshape(height, n_ss, width, n_ss, 3)
        resolved = samples.mean(axis=(1, 3), dtype=np.float64).astype(np.float32)   # box filter
    t4 = time.perf_counter()
    if n_ss != 1 and gbuffer:  # the G-buffer at pixel centres (its colour is discarded)
        buf = _Buffers(height, width)
        _raster(frame, frame.opaque, buf, 1, width, height, directx)
        _shade(frame, lit, None, np.empty((height * width, 3), np.float32), False, g, dense_buf=buf)
    g_dict = g.as_dict(height, width) if gbuffer else {}
    t5 = time.perf_counter()
    stats.update(objects_submitted=len(order), triangles_submitted=int(len(frame.tris)),
                 triangles_drawn=int(drawn), ssaa=int(n_ss),
                 timings_ms={"prepare": 1e3 * (t1 - t0), "raster": 1e3 * (t2 - t1),
                             "light_and_shade": 1e3 * (t3 - t2), "resolve": 1e3 * (t4 - t3),
                             "gbuffer_at_centres": 1e3 * (t5 - t4), "total": 1e3 * (t5 - t0)})
    return RenderResult(resolved, g_dict, stats)
