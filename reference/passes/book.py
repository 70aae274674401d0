"""The ``book`` pass: the book's lighting (15.4), fog and shading modes evaluated by
:mod:`reference.book_shading` on Mitsuba's hits, per sample of the fixture's NxN grid
(samples at pixel + ((k + 0.5)/N, (l + 0.5)/N)), then box-averaged (15.10).

Layered objects (opacity < 1, or a material ``blend`` other than alpha) are composited in
fixture order, then triangle order, over the opaque surface behind them (the blending row of
the impl/__init__.py conventions, 15.10): see :func:`write_layer`; background samples get the
background colour, unfogged.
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


def write_layer(mode: str, src: np.ndarray, alpha: np.ndarray, dst: np.ndarray, clamp: bool) -> np.ndarray:
    """One layer's colour ``src`` (N, 3) written over ``dst`` (N, 3): ``alpha`` α·src + (1 - α)·dst,
    ``add`` dst + src, ``subtract`` dst - src, ``multiply`` src·dst per component; clamped to
    [0, 1] when ``clamp`` ([lighting] clamp: a saturating frame buffer)."""
    if mode == "alpha":
        out = alpha[:, None] * src + (1.0 - alpha[:, None]) * dst
    elif mode == "add":
        out = dst + src
    elif mode == "subtract":
        out = dst - src
    elif mode == "multiply":
        out = src * dst
    else:
        raise ValueError(f"blend: expected alpha, add, subtract or multiply, got {mode!r}")
    return np.clip(out, 0.0, 1.0) if clamp else out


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
        rays, src, a, objs = rays[order], src[order], a[order], objs[order]
        modes = np.array([o.material.blend for o in scene.objects])[objs]
        first = np.r_[0, np.flatnonzero(np.diff(rays)) + 1]
        rank = np.arange(len(rays)) - np.repeat(first, np.diff(np.r_[first, len(rays)]))
        for r in range(rank.max() + 1):                         # the r-th layer of every ray
            for mode in np.unique(modes[rank == r]):
                m = (rank == r) & (modes == mode)
                color[rays[m]] = write_layer(str(mode), src[m], a[m], color[rays[m]], scene.lighting.clamp)
    return color.reshape(h, w, n * n, 3).mean(axis=2).astype(np.float32)
