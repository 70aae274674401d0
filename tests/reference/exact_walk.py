"""Test oracle: the exact (float64) walk of given rays through a built scene's triangles.

Every triangle is intersected with every ray (Moller-Trumbore: the ray-plane distance of
13.9, eq. 13.6, within the triangle's barycentric bounds as in 13.16, no epsilon), the hits are sorted by t and walked with
the rules of impl.scene.results -- culled faces (geometric normal against the ray), alpha-tested texels
(alpha at the exact hit's uv < cutoff) and transparent objects are passed, the first other hit
stops the ray. The rays are taken as exact lines (Mitsuba's float32 origin and direction).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference.texture_lookup import material_albedo_alpha

PAIRS_PER_CHUNK = 1 << 21


@dataclass
class ExactHits:
    t: np.ndarray          # (N,) distance along the ray of the stopping hit, inf on a miss
    obj: np.ndarray        # (N,) 0-based object index, -1 on a miss
    prim: np.ndarray       # (N,) triangle index in its object, -1 on a miss
    kept: list             # per ray: the t of every transparent layer before the stop (transparent="keep")
    bary: np.ndarray       # (N, 3) barycentric coordinates of the stopping hit in its triangle


def _triangles(built):
    p, obj, prim, uv = [], [], [], []
    for k, m in enumerate(built.meshes):
        p.append(m.positions[m.indices])
        obj.append(np.full(len(m.indices), k))
        prim.append(np.arange(len(m.indices)))
        uv.append(m.uvs[m.indices] if m.uvs is not None else np.full((len(m.indices), 3, 2), np.nan))
    return np.concatenate(p), np.concatenate(obj), np.concatenate(prim), np.concatenate(uv)


def exact_walk(built, objects, o, d, maxt, transparent: str = "skip") -> ExactHits:
    tri, tri_obj, tri_prim, tri_uv = _triangles(built)
    v0, e1, e2 = tri[:, 0], tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    normal = np.cross(e1, e2)
    culls = np.array([ob.cull for ob in objects])[tri_obj]
    n = len(o)
    out = ExactHits(np.full(n, np.inf), np.full(n, -1), np.full(n, -1), [[] for _ in range(n)],
                    np.zeros((n, 3)))
    step = max(1, PAIRS_PER_CHUNK // max(len(tri), 1))
    for lo in range(0, n, step):
        oo, dd, mt = o[lo:lo + step], d[lo:lo + step], maxt[lo:lo + step]
        pvec = np.cross(dd[:, None, :], e2[None])
        det = np.einsum("rfi,fi->rf", pvec, e1)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            tvec = oo[:, None, :] - v0[None]
            u = np.einsum("rfi,rfi->rf", tvec, pvec) * inv
            qvec = np.cross(tvec, e1[None])
            v = np.einsum("ri,rfi->rf", dd, qvec) * inv
            t = np.einsum("fi,rfi->rf", e2, qvec) * inv
        hit = (det != 0) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0) & (t < mt[:, None])
        front = np.einsum("ri,fi->rf", dd, normal) < 0
        culled = ((culls == "back")[None] & ~front) | ((culls == "front")[None] & front)
        for r in np.flatnonzero((hit & ~culled).any(axis=1)):
            idx = np.flatnonzero(hit[r] & ~culled[r])
            idx = idx[np.argsort(t[r, idx], kind="stable")]
            seen = set()
            for f in idx:
                k = int(tri_obj[f])
                mat = objects[k].material
                if mat.alpha_cutoff > 0.0:
                    b = np.array([1.0 - u[r, f] - v[r, f], u[r, f], v[r, f]])
                    uv = b @ tri_uv[f] if not np.isnan(tri_uv[f]).any() else b[1:]
                    _, alpha = material_albedo_alpha(mat, uv[None], (oo[r] + t[r, f] * dd[r])[None])
                    if alpha[0] < mat.alpha_cutoff:
                        continue
                if mat.opacity < 1.0:
                    key = (k, round(float(t[r, f]), 9))          # triangles meeting on an edge
                    if transparent == "keep" and key not in seen:
                        out.kept[lo + r].append(float(t[r, f]))
                    seen.add(key)
                    continue
                out.t[lo + r], out.obj[lo + r], out.prim[lo + r] = t[r, f], k, tri_prim[f]
                out.bary[lo + r] = 1.0 - u[r, f] - v[r, f], u[r, f], v[r, f]
                break
    return out
