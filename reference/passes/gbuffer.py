"""The ``gbuffer`` pass: one Mitsuba ray through each pixel centre, giving the channels of
:data:`impl.scene.results.GBUFFER_CHANNELS` (their dtypes and background values).

Culled faces, alpha-tested fragments and transparent objects are passed through; depth is
camera z ``(p - eye)·forward`` (not Mitsuba's ``si.t``, which starts at the near plane).
"""
from __future__ import annotations

import numpy as np

from impl.scene.results import GBUFFER_CHANNELS

from ..raycast import film_positions, trace
from ..surfaces import classifier
from ..texture_lookup import material_albedo_alpha


def render_gbuffer(scene, built, be=None) -> dict[str, np.ndarray]:
    w, h = built.width, built.height
    film = film_positions(w, h, 1, built.camera.pixel_aspect)
    hits = trace(built, film, classifier(scene, transparent="skip"), be).final
    valid = hits.valid
    albedo = np.zeros((len(valid), 3))
    for k in np.unique(hits.obj[valid]):
        sel = hits.obj == k
        albedo[sel], _ = material_albedo_alpha(scene.objects[k].material, hits.uv[sel],
                                               hits.p[sel])
    surface = {"depth": built.camera.camera_z(hits.p), "normal": hits.sh_n, "geo_normal": hits.n,
               "uv": hits.uv, "object_id": hits.obj + 1, "triangle_id": hits.prim, "albedo": albedo}
    return {name: np.where(valid[:, None] if ch.components else valid, surface[name], ch.background)
            .astype(ch.dtype).reshape(ch.shape(h, w)) for name, ch in GBUFFER_CHANNELS.items()}
