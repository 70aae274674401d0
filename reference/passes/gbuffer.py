"""The ``gbuffer`` pass: one Mitsuba ray through each pixel centre (contract E).

Culled faces, alpha-tested fragments and transparent objects are passed through; depth is
camera z ``(p - eye)·forward`` (not Mitsuba's ``si.t``, which starts at the near plane).
"""
from __future__ import annotations

import numpy as np

from ..raycast import film_positions, trace
from ..surfaces import classifier
from ..texture import material_albedo_alpha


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
    z = np.where(valid, built.camera.camera_z(hits.p), np.inf)
    zero = ~valid[:, None]
    out = {
        "depth": z.astype(np.float32),
        "normal": np.where(zero, 0.0, hits.sh_n).astype(np.float32),
        "geo_normal": np.where(zero, 0.0, hits.n).astype(np.float32),
        "uv": np.where(zero, 0.0, hits.uv).astype(np.float32),
        "object_id": np.where(valid, hits.obj + 1, 0).astype(np.int32),
        "triangle_id": np.where(valid, hits.prim, -1).astype(np.int32),
        "albedo": np.where(zero, 0.0, albedo).astype(np.float32),
    }
    return {k: v.reshape((h, w) + v.shape[1:]) for k, v in out.items()}
