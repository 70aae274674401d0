"""The ``book`` pass: the book's lighting (15.4), fog and shading modes evaluated by
:mod:`reference.book_shading` on Mitsuba's hits, per sample of the fixture's NxN grid
(samples at pixel + ((k + 0.5)/N, (l + 0.5)/N)), then box-averaged (15.10).

Transparent objects (opacity < 1) are composited in fixture order over the opaque surface
behind them, ``c = α·src + (1 - α)·dst`` (the blending row of the impl/__init__.py
conventions); background samples get the background colour, unfogged.
"""
from __future__ import annotations

import numpy as np

from ..book_shading import shade_object
from ..raycast import film_positions, trace
from ..texture_lookup import material_albedo_alpha
from ..surfaces import classifier


def shade_hits(scene, built, hits):
    """Colour and alpha (opacity · texture alpha) of every valid hit, grouped per object."""
    color = np.zeros((len(hits.obj), 3))
    alpha = np.ones(len(hits.obj))
    for k in np.unique(hits.obj[hits.valid]):
        sel = np.flatnonzero(hits.obj == k)
        obj = scene.objects[k]
        m_diff, a = material_albedo_alpha(obj.material, hits.uv[sel], hits.p[sel])
        color[sel] = shade_object(scene, built.meshes[k], obj, hits.p[sel], hits.sh_n[sel],
                                  hits.prim[sel], m_diff)
        alpha[sel] = a
    return color, alpha


def render_book(scene, built, be=None) -> np.ndarray:
    w, h, n = built.width, built.height, scene.image.ssaa
    film = film_positions(w, h, n, built.camera.pixel_aspect).reshape(-1, 2)
    tr = trace(built, film, classifier(scene, transparent="keep"), be)
    color, _ = shade_hits(scene, built, tr.final)
    color[~tr.final.valid] = np.asarray(scene.image.background, np.float64)
    if tr.kept:
        rays = np.concatenate([r for r, _ in tr.kept])
        objs = np.concatenate([hh.obj for _, hh in tr.kept])
        prims = np.concatenate([hh.prim for _, hh in tr.kept])
        shaded = [shade_hits(scene, built, hh) for _, hh in tr.kept]
        src = np.concatenate([c for c, _ in shaded])
        a = np.concatenate([al for _, al in shaded])
        order = np.lexsort((prims, objs, rays))                 # per ray: fixture order, then triangle
        rays, src, a = rays[order], src[order], a[order]
        first = np.r_[0, np.flatnonzero(np.diff(rays)) + 1]
        rank = np.arange(len(rays)) - np.repeat(first, np.diff(np.r_[first, len(rays)]))
        for r in range(rank.max() + 1):
            m = rank == r
            dst = color[rays[m]]
            color[rays[m]] = a[m, None] * src[m] + (1.0 - a[m, None]) * dst
    return color.reshape(h, w, n * n, 3).mean(axis=2).astype(np.float32)
