"""The chapter 15 pipeline (listing 15.1) for a loaded scene: model -> world -> camera -> clip
(15.3, 15.8.1; packed by :mod:`impl.render.frame`), per-object culling, clipping and
rasterisation (15.9-15.10), vertex / centroid lighting of what was drawn, deferred shading of
the opaque samples, then the layered objects (transparent, or with a blend mode: add, subtract,
multiply; ``impl.scene.model.Material``) forward-shaded and blended in fixture order,
NxN supersampling resolved with a box filter, and the G-buffer at pixel centres (the channels of
:data:`impl.scene.results.GBUFFER_CHANNELS`).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from impl.mesh.normals import face_normals
from impl.render.camera import world_to_clip
from impl.render.fragment import shade_fragments, shade_samples_threaded
from impl.render.frame import pack_frame_geometry
from impl.render.layout import (FLAT, GOURAUD, O_SHADING, O_SHININESS, Fragments, GBufferTargets, Lit,
                                SampleBuffers, ShadeTarget, Viewport)
from impl.render.raster import rasterize
from impl.render.row_bands import rasterize_threaded
from impl.render.shading import pack_frame, pack_lights, shade_points
from impl.render.threads import executor, resolve_threads, runs, worth_threads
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


def _sample_buffers(height, width, threads=1) -> SampleBuffers:
    """Depth / triangle / barycentric buffers of one sample grid, cleared (big grids by
    ``threads`` threads, a run of rows each)."""
    if not worth_threads(threads, samples=height * width):
        return SampleBuffers(np.full((height, width), np.inf), np.full((height, width), -1, np.int32),
                             np.zeros((height, width)), np.zeros((height, width)))
    depth, tri = np.empty((height, width)), np.empty((height, width), np.int32)

    def clear(rows):
        depth[rows[0]:rows[1]], tri[rows[0]:rows[1]] = np.inf, -1

    list(executor(threads).map(clear, runs(height, threads)))
    # the barycentrics are read only where a triangle was drawn (and written there with it)
    return SampleBuffers(depth, tri, np.empty((height, width)), np.empty((height, width)))


def _fragments(capacity) -> Fragments:
    return Fragments(np.zeros(capacity, np.int64), np.zeros(capacity, np.int32), np.zeros(capacity),
                     np.zeros(capacity))


_NO_FRAGMENTS = _fragments(0)


def _raster(frame, tri_list, buf, viewport, emit=False, capacity=0, threads=1):
    """Rasterise ``tri_list`` into ``buf`` (or emit its fragments); opaque passes of big frames
    on ``threads`` threads (same result)."""
    frags = _fragments(capacity) if emit else _NO_FRAGMENTS
    if not emit and worth_threads(threads, triangles=len(tri_list), samples=buf.depth.size):
        every = tri_list is frame.opaque and not len(frame.transparent)     # every triangle, in order
        drawn, nfrag = rasterize_threaded(frame.geometry, frame.materials, tri_list, viewport, buf, frame.marks,
                                          executor(threads), threads, every)
    else:
        drawn, nfrag = rasterize(frame.geometry, frame.materials, tri_list, viewport, buf, emit, frags,
                                 frame.marks)
    return drawn, nfrag, frags


def _gbuffer_targets(frame, n) -> GBufferTargets:
    """Flat per-sample arrays of the G-buffer channels (:data:`impl.scene.results.GBUFFER_CHANNELS`)
    for the fragment kernel; every sample is written by a dense pass of the kernel."""
    arrays = [np.empty((n,) + ch.shape(1, 1)[2:], ch.dtype) for ch in GBUFFER_CHANNELS.values()]
    return GBufferTargets(*arrays, (frame.fixture_index + 1).astype(np.int32),
                          frame.tri_offset.astype(np.int32))


def _gbuffer_dict(targets, height, width) -> dict:
    return {name: getattr(targets, name).reshape(ch.shape(height, width))
            for name, ch in GBUFFER_CHANNELS.items()}


def _shade(frame, lit, frags, color, blend, gbuf=None):
    """Run the fragment kernel on ``frags`` (Fragments, blended over ``color`` when ``blend``)."""
    targets = gbuf if gbuf is not None else _gbuffer_targets(frame, 0)
    shade_fragments(frags, ShadeTarget(color, False, blend, False, np.zeros(0), targets), frame.geometry,
                    frame.materials, lit)


def _shade_samples(frame, lit, buf, color, gbuf=None, threads=1):
    """Run the fragment kernel on every sample of ``buf`` (SampleBuffers); ``gbuf``: the
    GBufferTargets to fill as well; big frames on ``threads`` threads (same result)."""
    dense = Fragments(np.zeros(0, np.int64), buf.tri.reshape(-1), buf.b1.reshape(-1), buf.b2.reshape(-1))
    targets = gbuf if gbuf is not None else _gbuffer_targets(frame, 0)
    depth = buf.depth.reshape(-1) if gbuf is not None else np.zeros(0)
    target = ShadeTarget(color, True, False, gbuf is not None, depth, targets)
    if worth_threads(threads, samples=buf.depth.size):
        shade_samples_threaded(dense, target, frame.geometry, frame.materials, lit, executor(threads), threads)
    else:
        shade_fragments(dense, target, frame.geometry, frame.materials, lit)


def _vertex_and_face_lighting(frame, lights, consts, threads=1):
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
                     out=tuple(vert), threads=threads, pool=executor(threads) if threads > 1 else None)
    if np.any(mode == FLAT):
        flat = np.flatnonzero((mode[frame.tri_obj] == FLAT) & (frame.tri_used != 0))
        nf = len(frame.tris)
        face = [np.empty((nf, 3)), np.empty((nf, 3))]
        tris = frame.tris[flat]
        diff, spec, _ = shade_points(frame.positions[tris].mean(axis=1), face_normals(frame.positions, tris),
                                     gls[frame.tri_obj[flat]], lights, consts, threads=threads,
                                     pool=executor(threads) if threads > 1 else None)
        face[0][flat], face[1][flat] = diff, spec
    return face[0], face[1], vert[0], vert[1], vert[2]


def render(scene, *, ssaa: int | None = None, objects=None, gbuffer: bool = True,
           threads: int | None = None) -> RenderResult:
    """Render a loaded ``impl.scene`` Scene into a :class:`RenderResult`. ``ssaa`` overrides
    ``scene.image.ssaa`` (N for NxN samples per pixel); ``objects`` = fixture indices to submit
    (default: all of them; a pure function of what it is given: the fixture's ``[visibility]``
    table is honoured one layer up, by :func:`impl.visibility.driver.render_scene`);
    ``gbuffer=False`` skips the G-buffer (``result.gbuffer`` is then empty) for colour-only use;
    ``threads`` = how many threads rasterise and shade (default ``$IMPL_THREADS``, else 1; the
    result is bit-identical whatever the count, see :mod:`impl.render.threads`)."""
    return _render(scene, ssaa, objects, gbuffer, resolve_threads(threads))


def _render(scene, ssaa, objects, gbuffer, threads) -> RenderResult:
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
        frame = pack_frame_geometry(scene, order, view_clip, threads)
    t1 = time.perf_counter()

    wn, hn = width * n_ss, height * n_ss
    viewport = Viewport(directx, n_ss, np.array([0, 0, width, height], np.int64))
    buf = _sample_buffers(hn, wn, threads)
    drawn, _, _ = _raster(frame, frame.opaque, buf, viewport, threads=threads)
    frags = None
    if len(frame.transparent):
        capacity = hn * wn
        while True:
            t_drawn, nfrag, frags = _raster(frame, frame.transparent, buf, viewport, emit=True,
                                            capacity=capacity)
            if nfrag <= capacity:
                break
            capacity = nfrag
        drawn += t_drawn
        frags = Fragments(*(a[:nfrag] for a in frags))
    t2 = time.perf_counter()
    lights, consts = pack_lights(scene.lights), pack_frame(scene, eye, basis[2])
    lit = Lit(*_vertex_and_face_lighting(frame, lights, consts, threads), lights, consts)
    color = np.empty((hn * wn, 3), np.float32)   # every sample: written by the dense pass
    g = _gbuffer_targets(frame, height * width) if gbuffer else None
    _shade_samples(frame, lit, buf, color, g if n_ss == 1 else None, threads)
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
        centres = Viewport(directx, 1, viewport.scissor)
        buf = _sample_buffers(height, width, threads)
        _raster(frame, frame.opaque, buf, centres, threads=threads)
        _shade_samples(frame, lit, buf, np.empty((height * width, 3), np.float32), g, threads)
    g_dict = _gbuffer_dict(g, height, width) if gbuffer else {}
    t5 = time.perf_counter()
    stats.update(objects_submitted=len(order), triangles_submitted=int(len(frame.tris)),
                 triangles_drawn=int(drawn), ssaa=int(n_ss),
                 timings_ms={"prepare": 1e3 * (t1 - t0), "raster": 1e3 * (t2 - t1),
                             "light_and_shade": 1e3 * (t3 - t2), "resolve": 1e3 * (t4 - t3),
                             "gbuffer_at_centres": 1e3 * (t5 - t4), "total": 1e3 * (t5 - t0)})
    return RenderResult(resolved, g_dict, stats)
