"""Which surfaces a ray stops at (impl/__init__.py conventions, impl.scene.results): culling
by the object's cull mode judged from the geometric normal against the ray, the alpha test,
and transparent objects."""
from __future__ import annotations

import numpy as np

from .raycast import KEEP, SKIP, STOP
from .texture_lookup import material_albedo_alpha


def front_facing(n: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The outward geometric normal faces the eye (clockwise on screen = front, 15.9.1)."""
    return np.einsum("ij,ij->i", n, d) < 0.0


def classifier(scene, *, transparent: str):
    """classify(hits, directions) for :func:`reference.raycast.trace`.

    Culled faces and alpha-tested fragments (alpha < alpha_cutoff) are skipped; layered objects
    (``Material.layered``: opacity < 1 or a blend mode other than alpha) are skipped
    (``transparent="skip"``, the G-buffer) or recorded (``"keep"``, blended by the book pass);
    every other hit stops the ray.
    """
    if transparent not in ("skip", "keep"):
        raise ValueError(f"transparent: expected 'skip' or 'keep', got {transparent!r}")
    objects = scene.objects

    def classify(h, d):
        action = np.full(len(h.obj), STOP)
        front = front_facing(h.n, d)
        for k in np.unique(h.obj):
            o = objects[k]
            sel = h.obj == k
            culled = {"back": ~front, "front": front, "none": np.zeros_like(front)}[o.cull] & sel
            mat = o.material
            act = np.full(sel.sum(), STOP)
            if mat.layered:
                act[:] = KEEP if transparent == "keep" else SKIP
            if mat.alpha_cutoff > 0.0:
                _, alpha = material_albedo_alpha(mat, h.uv[sel], h.p[sel])
                act[alpha < mat.alpha_cutoff] = SKIP
            action[sel] = act
            action[culled] = SKIP
        return action
    return classify
