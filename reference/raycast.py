"""Casting rays through film positions with Mitsuba and continuing past rejected surfaces.

Two backends give the same numpy results: the JIT one (``llvm_ad_rgb``) casts all rays in
one call, the scalar one loops in Python (``scalar_rgb`` fallback). The first segment of
every ray comes from ``sensor.sample_ray`` (Mitsuba's pinhole camera and its near/far clips);
a ray that hits a surface the caller rejects (culled face, transparent object, alpha-tested
fragment) continues *on the same line*: the next segment starts at ``o + s·d`` of the original
camera ray (see :func:`trace`), so every hit, however many layers were passed, is a hit of the
pixel-centre ray itself, up to the far-clip end point of that ray.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .variant import is_jit, mitsuba

# A continued segment starts PASS_EPSILON * (1 + max|p|) beyond the rejected hit p, measured
# along the ray: 64 float32 ulps (see step_past()).
PASS_EPSILON = 2.0 ** -24 * 64
SKIP, KEEP, STOP = 0, 1, 2     # classify(): drop and continue / record and continue / record and stop
MAX_LAYERS = 256


@dataclass
class Hits:
    """Surface hits of N rays as numpy arrays (object = 0-based fixture index, -1 on a miss)."""
    valid: np.ndarray       # (N,) bool
    t: np.ndarray           # (N,) ray distance of this segment
    p: np.ndarray           # (N, 3) world hit point
    n: np.ndarray           # (N, 3) geometric normal
    sh_n: np.ndarray        # (N, 3) shading normal
    uv: np.ndarray          # (N, 2)
    prim: np.ndarray        # (N,) triangle index, -1 on a miss
    obj: np.ndarray         # (N,) object index, -1 on a miss

    @classmethod
    def empty(cls, n: int) -> "Hits":
        return cls(np.zeros(n, bool), np.full(n, np.inf), np.zeros((n, 3)), np.zeros((n, 3)),
                   np.zeros((n, 3)), np.zeros((n, 2)), np.full(n, -1, np.int64), np.full(n, -1, np.int64))

    def take(self, idx) -> "Hits":
        return Hits(**{f.name: getattr(self, f.name)[idx] for f in fields(self)})

    def put(self, idx, other: "Hits") -> None:
        for f in fields(self):
            getattr(self, f.name)[idx] = getattr(other, f.name)


class _JitBackend:
    def __init__(self, built):
        self.mi = mitsuba()
        import drjit as dr
        self.dr = dr
        self.scene = built.mi_scene
        self.sensor = self.scene.sensors()[0]
        by_name = {name: k for k, name in enumerate(built.shape_names)}
        reg = {int(dr.reinterpret_array(self.mi.UInt32, self.mi.ShapePtr(s))[0]): by_name[s.id()]
               for s in self.scene.shapes()}
        self.lut = np.full(max(reg, default=0) + 1, -1, np.int64)   # registry id -> fixture index
        for r, k in reg.items():
            self.lut[r] = k

    def camera_rays(self, film):
        mi, dr = self.mi, self.dr
        pos = mi.Point2f(mi.Float(film[:, 0].astype(np.float32)), mi.Float(film[:, 1].astype(np.float32)))
        ray, _ = self.sensor.sample_ray(0.0, 0.0, pos, mi.Point2f(0.5))
        dr.eval(ray.o, ray.d, ray.maxt)
        return (np.array(ray.o, np.float64).T, np.array(ray.d, np.float64).T, np.array(ray.maxt, np.float64))

    def intersect(self, o, d, maxt):
        mi, dr = self.mi, self.dr
        ray = mi.Ray3f(mi.Point3f(*(mi.Float(c) for c in o.T.astype(np.float32))),
                       mi.Vector3f(*(mi.Float(c) for c in d.T.astype(np.float32))))
        ray.maxt = mi.Float(maxt.astype(np.float32))
        si = self.scene.ray_intersect(ray)
        reg = dr.reinterpret_array(mi.UInt32, si.shape)
        dr.eval(si.t, si.p, si.n, si.sh_frame.n, si.uv, si.prim_index, reg)
        t = np.array(si.t, np.float64)
        valid = np.isfinite(t)
        obj = np.where(valid, self.lut[np.minimum(np.array(reg, np.int64), len(self.lut) - 1)], -1)
        valid &= obj >= 0
        return Hits(valid, np.where(valid, t, np.inf), np.array(si.p, np.float64).T, np.array(si.n, np.float64).T,
                    np.array(si.sh_frame.n, np.float64).T, np.array(si.uv, np.float64).T,
                    np.where(valid, np.array(si.prim_index, np.int64), -1), obj)


class _ScalarBackend:
    def __init__(self, built):
        self.mi = mitsuba()
        self.scene = built.mi_scene
        self.sensor = self.scene.sensors()[0]
        self.by_name = {name: k for k, name in enumerate(built.shape_names)}

    def camera_rays(self, film):
        mi = self.mi
        n = len(film)
        o, d, maxt = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n)
        for k, (u, v) in enumerate(film):
            ray, _ = self.sensor.sample_ray(0.0, 0.0, mi.Point2f(float(u), float(v)), mi.Point2f(0.5))
            o[k], d[k], maxt[k] = list(ray.o), list(ray.d), ray.maxt
        return o, d, maxt

    def intersect(self, o, d, maxt):
        mi = self.mi
        h = Hits.empty(len(o))
        for k in range(len(o)):
            ray = mi.Ray3f(mi.Point3f(*o[k]), mi.Vector3f(*d[k]))
            ray.maxt = float(maxt[k])
            si = self.scene.ray_intersect(ray)
            if not si.is_valid():
                continue
            h.valid[k], h.t[k], h.prim[k], h.obj[k] = True, si.t, si.prim_index, self.by_name[si.shape.id()]
            h.p[k], h.n[k], h.sh_n[k], h.uv[k] = list(si.p), list(si.n), list(si.sh_frame.n), list(si.uv)
        return h


def backend(built):
    return _JitBackend(built) if is_jit() else _ScalarBackend(built)


def film_positions(width: int, height: int, n: int, pixel_aspect: float = 1.0) -> np.ndarray:
    """Film coordinates in [0, 1]^2 of the NxN sub-pixel grid, shape (H, W, n*n, 2).

    Sample (k, l) of pixel (i, j) sits at (i + (k + 0.5)/n, j + (l + 0.5)/n) pixels. Mitsuba's
    camera assumes square pixels, so pixel_aspect (eq. 15.1) rescales the vertical film
    coordinate about the centre: camera y/z = (1 - 2v)·tan(fov_x/2)·(H/W)/pixel_aspect.
    """
    offs = (np.arange(n) + 0.5) / n
    sx, sy = np.meshgrid(offs, offs, indexing="xy")
    j, i = np.meshgrid(np.arange(height), np.arange(width), indexing="ij")
    x = (i[..., None] + sx.ravel()) / width
    y = (j[..., None] + sy.ravel()) / height
    y = 0.5 - (0.5 - y) / pixel_aspect
    return np.stack([x, y], -1)


@dataclass
class Trace:
    """Per ray: the final (STOP) hit, and the KEEP hits met before it, in ray order."""
    final: Hits
    directions: np.ndarray                 # (N, 3) unit ray directions
    kept: list[tuple[np.ndarray, Hits]]    # (ray indices, hits) per layer


def step_past(p: np.ndarray) -> np.ndarray:
    """Ray distance eps_t by which a continued segment starts beyond a rejected hit at ``p``.

    eps_t = PASS_EPSILON·(1 + max|p|) = 64 float32 ulps of the hit's largest coordinate, along
    the unit ray direction (so the new origin stays on the ray's line). Why this size:

    - not too small: the rejected triangle's plane is cleared by eps_t·|cos theta|, i.e. by
      >= 8 ulps for |cos theta| >= 1/8 (rays up to 83 degrees from the normal), well above the
      float32 error of the hit and of the once-rounded origin (1-2 ulps each), so that surface
      is not hit again. Nearer grazing a re-hit of the same triangle is possible; :func:`trace`'s
      repeat check passes it (and moves on by another eps_t).
    - not too large: a genuine surface less than eps_t behind the rejected one is passed over.
      Entry and exit faces converge at silhouette edges, so this can happen for pixel centres
      within about eps_t of such an edge, where the two depths differ by less than eps_t/z =
      3.8e-6·(1 + max|p|)/z (5e-6 for a hit at z = 4 near the origin), 20x below the harness's
      depth tolerance (1e-4 relative): a tie, not an error. Mitsuba's own spawn offset
      (RayEpsilon, 1500 ulps) is too large for this: it passed over a real exit face 2e-4
      behind the culled entry face in ch15_backface_cull_back.
    """
    return PASS_EPSILON * (1.0 + np.abs(p).max(axis=1))


def trace(built, film: np.ndarray, classify, be=None) -> Trace:
    """Cast one ray per film position and walk along it: ``classify(hits, directions)`` returns
    SKIP, KEEP or STOP per (valid) hit; a ray ends at its first STOP hit or on a miss.

    Every segment of camera ray (o, d, maxt) is ``o + s·d`` with s in [s_k, maxt], where s_0 = 0
    and s_{k+1} = s_k + t_k + :func:`step_past` (t_k: the rejected hit's distance within
    segment k). The origin is always recomputed from the original o and d in float64 and
    rounded to float32 once, so its distance from the line is at most half a float32 ulp per
    coordinate after any number of layers (no drift), and d is the camera ray's own float32
    direction, unchanged.
    """
    be = be or backend(built)
    o, d, maxt = be.camera_rays(np.asarray(film, np.float64).reshape(-1, 2))
    n = len(o)
    final, kept = Hits.empty(n), []
    active = np.arange(n)
    prev = np.full((n, 2), -1, np.int64)
    start = np.zeros(n)                     # s_k: where the current segment starts on the ray
    for layer in range(MAX_LAYERS + 1):
        if len(active) == 0:
            break
        if layer == MAX_LAYERS:
            raise RuntimeError(f"ray walk: more than {MAX_LAYERS} rejected surfaces along one ray")
        da = d[active]
        h = be.intersect(o[active] + start[active, None] * da, da, maxt[active] - start[active])
        action = np.full(len(active), STOP)
        if h.valid.any():
            action[h.valid] = np.asarray(classify(h.take(h.valid), da[h.valid]))
        repeat = h.valid & (h.obj == prev[active, 0]) & (h.prim == prev[active, 1])
        action[repeat] = SKIP
        stop = (action == STOP) | ~h.valid
        final.put(active[stop & h.valid], h.take(stop & h.valid))
        keep = (action == KEEP) & ~stop
        if keep.any():
            kept.append((active[keep], h.take(keep)))
        go = ~stop
        idx = active[go]
        start[idx] = start[idx] + h.t[go] + step_past(h.p[go])
        prev[idx] = np.stack([h.obj[go], h.prim[go]], -1)
        active = idx[start[idx] < maxt[idx]]
    return Trace(final, d, kept)
