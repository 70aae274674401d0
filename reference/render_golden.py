"""Render every pass of one scene and write (or compare) its golden folder."""
from __future__ import annotations

import platform
import time
from pathlib import Path
from dataclasses import dataclass, field

import numpy as np

from . import goldens, project
from .exr import linear_to_srgb8
from .passes.book import render_book
from .passes.gbuffer import render_gbuffer
from .passes.pbr import render_pbr
from .raycast import backend
from .scene_builder import build_scene
from .variant import chosen_variant, mitsuba


@dataclass
class Rendered:
    """All passes of one scene, in memory."""
    gbuffer: dict
    book: np.ndarray
    pbr: np.ndarray | None = None
    pbr_variance: np.ndarray | None = None
    timings: dict = field(default_factory=dict)
    pbr_settings: dict | None = None


def render_scene(scene) -> Rendered:
    t0 = time.perf_counter()
    built = build_scene(scene)
    be = backend(built)
    t1 = time.perf_counter()
    gbuffer = render_gbuffer(scene, built, be)
    t2 = time.perf_counter()
    book = render_book(scene, built, be)
    t3 = time.perf_counter()
    out = Rendered(gbuffer, book, timings={"build": t1 - t0, "gbuffer": t2 - t1, "book": t3 - t2})
    if scene.pbr is not None:
        out.pbr, out.pbr_variance, out.pbr_settings = render_pbr(scene)
        out.timings["pbr"] = time.perf_counter() - t3
    return out


def preview(rendered: Rendered) -> np.ndarray:
    """book | pbr side by side (sRGB, clamped), with a 2-pixel grey gap."""
    tiles = [rendered.book] + ([rendered.pbr] if rendered.pbr is not None else [])
    h = tiles[0].shape[0]
    gap = np.full((h, 2, 3), 0.5, np.float32)
    row = tiles[0] if len(tiles) == 1 else np.concatenate([tiles[0], gap, tiles[1]], axis=1)
    return linear_to_srgb8(row)


def _repo_relative(path) -> str:
    """The fixture's path relative to its project's folder (the ini file's, see
    ``reference.project``): meta.json must not depend on where the checkout lives."""
    path = Path(path).resolve()
    try:
        return path.relative_to(project.find(path.parent).base.resolve()).as_posix()
    except ValueError:
        return path.name


def meta_for(scene, rendered: Rendered, command: str) -> dict:
    import drjit
    mi = mitsuba()
    ssaa = scene.image.ssaa
    meta = {
        "scene": scene.name,
        "scene_path": _repo_relative(scene.path),
        "scene_sha256": scene.sha256,
        "scene_content_sha256": goldens.scene_content_sha256(scene),
        "mitsuba_version": mi.__version__,
        "drjit_version": drjit.__version__,
        "variant": chosen_variant(),
        "python": platform.python_version(),
        "width": scene.image.width,
        "height": scene.image.height,
        "sampler": f"ordered {ssaa}x{ssaa} grid at ((k+0.5)/N, (l+0.5)/N) via sensor.sample_ray "
                   f"(gbuffer: pixel centres)",
        "spp": ssaa * ssaa,
        "filter": "box",
        "passes": ["gbuffer", "book"] + (["pbr"] if rendered.pbr is not None else []),
        "command": command,
        "timings_s": {k: round(v, 4) for k, v in rendered.timings.items()},
    }
    if rendered.pbr_settings is not None:
        meta["pbr"] = rendered.pbr_settings
    return meta


def write_scene_golden(scene, rendered: Rendered, root, command: str):
    meta = meta_for(scene, rendered, command)

    def write(folder):
        goldens.write_golden_folder(folder, gbuffer=rendered.gbuffer, book=rendered.book, meta=meta,
                                    preview=preview(rendered), pbr=rendered.pbr,
                                    pbr_variance=rendered.pbr_variance)
    return goldens.write_golden_atomic(scene.name, root, write)


# --check tolerances: the ray casts and the book shading are deterministic up to float32
# noise; pbr sums Monte Carlo samples with atomic adds whose order may vary between runs.
CHECK_TOLERANCE = {"gbuffer": 1e-5, "book": 1e-5, "pbr": 1e-4, "pbr_variance": 1e-3}


def compare(golden: goldens.Golden, rendered: Rendered) -> dict[str, float]:
    """Max absolute difference per pass and G-buffer key (inf where one side is missing);
    depth compares only where both hit (same 'inf' elsewhere, or inf)."""
    diffs = {}
    for key, new in rendered.gbuffer.items():
        old = None if golden.gbuffer is None else golden.gbuffer.get(key)
        if old is None or old.shape != new.shape:
            diffs[f"gbuffer.{key}"] = float("inf")
            continue
        a, b = old.astype(np.float64), new.astype(np.float64)
        same_inf = np.isinf(a) & np.isinf(b)
        with np.errstate(invalid="ignore"):           # inf - inf where both miss: masked next
            d = np.where(same_inf, 0.0, np.abs(a - b))
        diffs[f"gbuffer.{key}"] = float(np.where(np.isnan(d), np.inf, d).max()) if d.size else 0.0
    for key in ("book", "pbr", "pbr_variance"):
        new, old = getattr(rendered, key), getattr(golden, key)
        if new is None and old is None:
            continue
        if new is None or old is None or new.shape != old.shape:
            diffs[key] = float("inf")
        else:
            diffs[key] = float(np.abs(new.astype(np.float64) - old).max())
    return diffs


def tolerance(key: str) -> float:
    return CHECK_TOLERANCE[key.split(".")[0]]
