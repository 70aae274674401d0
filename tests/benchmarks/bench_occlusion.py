"""Occlusion culling (16.1.2) and static splitting (16.3, 16.4, 16.5.2): what they cost and save.

    python tests/benchmarks/bench_occlusion.py

Writes ``tests/benchmarks/results/occlusion.md``. The machine is shared, so every frame time is
also given as a ratio against the anchor measured in the same run: the frame with every object
submitted (no ``[visibility]`` table). The culled images are checked identical to the anchor's.

1. ``tests/scenes/ch16_occlusion.toml`` as it is (boxes behind the wall: 1,022 triangles) and
   with the twelve crates behind the wall made 36,864-triangle spheres (438,638 triangles):
   frame time with no culling, frustum culling and occlusion culling, and the query time.
2. ``split_static = true`` on the grid / tree / BSP fixtures: structure build time, pieces,
   objects split, objects selected and tested, against the same method without splitting.
"""
from __future__ import annotations

import dataclasses
import platform
import tempfile
from pathlib import Path

import numpy as np
from _timing import best_of

from impl.atomic import write_text
from impl.render import render
from impl.scene import load_scene
from impl.visibility import render_scene, select_objects

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "tests" / "scenes"
RESULTS = ROOT / "tests" / "benchmarks" / "results" / "occlusion.md"
HEAVY = ('name = "crate behind the wall"\nmesh = "box"\nparams = { size = [0.8, 1.0, 0.8] }',
         'name = "crate behind the wall"\nmesh = "sphere"\nparams = { radius = 0.45, rings = 96, segments = 192 }')


def same_image(a, b) -> bool:
    return np.array_equal(a.color, b.color) and all(np.array_equal(a.gbuffer[k], b.gbuffer[k]) for k in a.gbuffer)


def occlusion_rows(folder: Path) -> list[str]:
    text = (SCENES / "ch16_occlusion.toml").read_text()
    heavy = folder / "ch16_occlusion_heavy.toml"
    heavy.write_text(text.replace(*HEAVY))
    rows = ["| scene | triangles submitted / total | no culling ms | frustum ms (ratio) | occlusion ms (ratio) "
            "| queries ms | objects occluded | identical |", "|---|---|---|---|---|---|---|---|"]
    for label, path in (("ch16_occlusion", SCENES / "ch16_occlusion.toml"), ("crates as spheres", heavy)):
        sc = load_scene(path)
        frustum = dataclasses.replace(sc, visibility={"method": "frustum"})
        anchor = best_of(lambda: render(sc), 7)
        t_frustum = best_of(lambda: render_scene(frustum), 7)
        t_occlusion = best_of(lambda: render_scene(sc), 7)
        t_query = best_of(lambda: select_objects(sc), 7)
        stats = select_objects(sc).stats
        rows.append(f"| {label} | {stats['triangles_selected']:,} / {stats['triangles_total']:,} | {anchor * 1e3:.1f} "
                    f"| {t_frustum * 1e3:.1f} ({t_frustum / anchor:.2f}) | {t_occlusion * 1e3:.1f} "
                    f"({t_occlusion / anchor:.2f}) | {t_query * 1e3:.1f} | {stats['objects_occluded']} of "
                    f"{stats['objects_total']} | {same_image(render_scene(sc), render(sc))} |")
    return rows


def split_rows() -> list[str]:
    rows = ["| fixture | method | build s: whole / split | pieces | objects split | selected: whole / split "
            "| tested: whole / split |", "|---|---|---|---|---|---|---|"]
    for name in ("ch16_grid_city", "ch16_quadtree_uniform", "ch16_quadtree_adaptive", "ch16_octree_loose",
                 "ch16_bsp_map"):
        sc = load_scene(SCENES / f"{name}.toml")
        whole = select_objects(dataclasses.replace(sc, objects=tuple(sc.objects))).stats   # a fresh build
        split = select_objects(dataclasses.replace(sc, objects=tuple(sc.objects)), split_static=True).stats
        rows.append(f"| {name} | {sc.visibility['method']} | {whole['build_s']:.3f} / {split['build_s']:.3f} "
                    f"| {split['pieces_total']} | {split['objects_split']} | {whole['objects_selected']} / "
                    f"{split['objects_selected']} | {whole.get('objects_tested', '-')} / "
                    f"{split.get('objects_tested', '-')} |")
    return rows


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        occlusion = occlusion_rows(Path(tmp))
    lines = ["# Occlusion culling and static splitting", "",
             f"{platform.processor() or platform.machine()}, Python {platform.python_version()}; "
             "`python tests/benchmarks/bench_occlusion.py`. Minimum of 7 frames after a warm-up; ratios "
             "against the frame with every object submitted, measured in the same run.", "",
             "## Occlusion culling (16.1.2)", "", *occlusion, "",
             "## split_static (16.3, 16.4, 16.5.2)", "",
             "Build times are one-off (structures are memoised per objects tuple); objects are drawn whole, "
             "so the image is the unsplit one.", "", *split_rows(), ""]
    write_text(RESULTS, "\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
