"""Chapter 16 benchmark: culling a city of 10k-160k objects, and building a BSP of ~100k triangles.

    python tests/benchmarks/bench_visibility.py [--quick]

Writes ``tests/benchmarks/results/visibility.md``. Timings are noisy on a shared machine, so
every figure is also given as a ratio against an anchor measured in the same run:

1. Frame time of ``impl.render.render`` on the city with grid culling (structure built once,
   as for a static city) against the same frame with every object submitted; the two images
   are checked identical.
2. Visibility-determination time (query only, structures prebuilt) as the city doubles with the
   camera fixed: grid, adaptive quadtree, adaptive octree, against the brute-force frustum test
   of every box (the linear anchor). 16.2 asks for logarithmic growth or better.
3. Build time and size of the classic triangle BSP (16.5.1) for a 100k-triangle box city and
   for a curved mesh (the teapot), and of the object BSP (16.5.2) for the 100k-object city.
"""
from __future__ import annotations

import argparse
import dataclasses
import platform
import time
from pathlib import Path

import numpy as np

from impl.mesh.generators import box, teapot
from impl.render import render
from impl.scene import load_scene
from impl.visibility import ObjectBSP, Octree, Quadtree, build_triangle_bsp, render_scene, select_objects
from impl.visibility.frustum import boxes_visible, frustum_corners
from impl.visibility.grid import Grid
from impl.visibility.view import view_from_camera

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "tests" / "benchmarks" / "results" / "visibility.md"


def best_of(fn, repeat=3):
    """Minimum wall time of ``repeat`` calls (the least disturbed by other processes)."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def city_scene(base, n):
    """The grid-city fixture's ground and camera with ~n one-block buildings around the camera."""
    side = int(round(np.sqrt(n)))
    i, j = np.meshgrid(np.arange(side), np.arange(side), indexing="ij")
    pos = np.stack([i.ravel() - side / 2 + 0.5, np.full(side * side, 0.45), j.ravel() - side / 2 + 0.5], 1)
    building = base.objects[1]
    ground = dataclasses.replace(base.objects[0], scale=np.array([side / 34 + 0.1, 1.0, side / 34 + 0.1]))
    objects = (ground,) + tuple(dataclasses.replace(building, position=p, name=f"building{k}")
                                for k, p in enumerate(pos))
    return dataclasses.replace(base, objects=objects, visibility={"method": "grid", "cell_size": 1.0})


def city_boxes(n, seed=0):
    """n unit-block buildings (random heights) as AABB arrays, centred on the origin."""
    side = int(round(np.sqrt(n)))
    i, j = np.meshgrid(np.arange(side), np.arange(side), indexing="ij")
    c = np.stack([i.ravel() - side / 2 + 0.5, np.zeros(side * side), j.ravel() - side / 2 + 0.5], 1)
    h = np.random.default_rng(seed).uniform(0.3, 2.5, len(c))
    return c - [0.3, 0, 0.3], c + np.stack([np.full(len(c), 0.3), h, np.full(len(c), 0.3)], 1)


def box_city_triangles(n_boxes, seed=1):
    mesh = box(1.0)
    lo, hi = city_boxes(n_boxes, seed)
    size, centre = hi - lo, (hi + lo) / 2
    verts = mesh.positions[None] * size[:, None] + centre[:, None]
    return verts[:, mesh.indices].reshape(-1, 3, 3)


def section_frames(base, sizes_full, sizes_culled):
    rows = []
    for n in sorted(set(sizes_full) | set(sizes_culled)):
        scene = city_scene(base, n)
        select_objects(scene)                                    # build the grid once (static city)
        culled = render_scene(scene)
        t_culled = best_of(lambda: render_scene(scene), 3)
        row = {"n": len(scene.objects), "culled": t_culled, "submitted": culled.stats["objects_submitted"],
               "query": culled.stats["visibility"]["query_s"],
               # a copy of the objects tuple is a new city for the memo: the grid is rebuilt
               "build": select_objects(dataclasses.replace(scene, objects=tuple(list(scene.objects))))
               .stats["build_s"]}
        if n in sizes_full:
            t = time.perf_counter()
            full = render(scene, objects=range(len(scene.objects)))
            row["full"] = time.perf_counter() - t
            row["identical"] = bool(np.array_equal(full.color, culled.color))
        rows.append(row)
        print("frame", row, flush=True)
    return rows


def section_queries(sizes):
    cam_scene = load_scene(ROOT / "tests" / "scenes" / "ch16_grid_city.toml")
    view = view_from_camera(cam_scene.camera, 256, 192)
    corners = frustum_corners(view)
    rows = []
    for n in sizes:
        lo, hi = city_boxes(n)
        grid = Grid(lo, hi, 1.0)
        quad = Quadtree(lo, hi, max_depth=12, max_objects=8)
        octree = Octree(lo, hi, max_depth=12, max_objects=8)
        loose = Octree(lo, hi, max_depth=12, max_objects=8, looseness=2.0)

        def grid_query():
            q = grid.query(corners.min(0), corners.max(0))
            return q.objects[boxes_visible(view, lo[q.objects], hi[q.objects], exact=False)]

        brute = np.flatnonzero(boxes_visible(view, lo, hi, exact=False))
        assert np.array_equal(grid_query(), brute)
        assert np.array_equal(quad.frustum_query(view).objects, brute)
        assert np.array_equal(octree.frustum_query(view).objects, brute)
        assert np.array_equal(loose.frustum_query(view).objects, brute)
        row = {"n": n, "visible": len(brute),
               "brute": best_of(lambda: boxes_visible(view, lo, hi, exact=False)),
               "grid": best_of(grid_query), "quadtree": best_of(lambda: quad.frustum_query(view)),
               "octree": best_of(lambda: octree.frustum_query(view)),
               "loose": best_of(lambda: loose.frustum_query(view)),
               "octree_tested": octree.frustum_query(view).objects_tested,
               "loose_tested": loose.frustum_query(view).objects_tested,
               "quad_nodes": quad.frustum_query(view).nodes_visited, "quad_total": quad.node_count,
               "cells": grid.query(corners.min(0), corners.max(0)).cells_visited}
        rows.append(row)
        print("query", row, flush=True)
    return rows


def section_bsp(n_triangles, teapot_subdivisions, n_objects):
    rows = []
    tris = box_city_triangles(n_triangles // 12)
    for name, t in (("box city", tris), (f"teapot ({teapot_subdivisions} subdivisions)", None)):
        if t is None:
            mesh = teapot(subdivisions=teapot_subdivisions)
            t = mesh.positions[mesh.indices]
        start = time.perf_counter()
        bsp = build_triangle_bsp(t, candidates=8, seed=0)
        rows.append({"mesh": name, "triangles": len(t), "build": time.perf_counter() - start,
                     "nodes": bsp.node_count, "fragments": len(bsp.fragments), "splits": bsp.splits,
                     "depth": bsp.depth(), "anchor": best_of(lambda: np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]))})
        print("bsp", rows[-1], flush=True)
    lo, hi = city_boxes(n_objects)
    verts = [np.stack([a, b]) for a, b in zip(lo, hi)]
    start = time.perf_counter()
    obsp = ObjectBSP(verts, max_objects=4)
    rows.append({"mesh": f"object BSP, {n_objects} city boxes", "triangles": n_objects,
                 "build": time.perf_counter() - start, "nodes": obsp.node_count, "fragments": 0,
                 "splits": 0, "depth": 0, "anchor": 0.0})
    print("object bsp", rows[-1], flush=True)
    return rows


def write(frames, queries, bsps, quick):
    q0 = queries[0]
    lines = [
        "# Visibility (chapter 16) benchmark", "",
        f"`python tests/benchmarks/bench_visibility.py{' --quick' if quick else ''}` on "
        f"{platform.machine()}, {platform.python_implementation()} {platform.python_version()}, "
        "a shared 2-core machine (absolute times are noisy; ratios are measured in the same run).", "",
        "## Frame time with and without culling (impl.render, 256x192, grid city)", "",
        "Grid culling (cell = one block) with the grid built once; the culled and full images are "
        "compared pixel by pixel.", "",
        "| objects | submitted (culled) | culled frame s | full frame s | full / culled | identical | grid build s | VSD query ms |",
        "|---:|---:|---:|---:|---:|:--:|---:|---:|"]
    for r in frames:
        full = f"{r['full']:.2f}" if "full" in r else "-"
        ratio = f"{r['full'] / r['culled']:.0f}x" if "full" in r else "-"
        ident = ("yes" if r["identical"] else "NO") if "full" in r else "-"
        lines.append(f"| {r['n']} | {r['submitted']} | {r['culled']:.3f} | {full} | {ratio} | {ident} | "
                     f"{r['build']:.2f} | {1e3 * r['query']:.1f} |")
    lines += ["", "## Visibility-determination time as the city doubles (camera fixed)", "",
              "Query only (structures prebuilt). Each time is also given relative to the same "
              "method at the smallest city; `brute` tests every box (linear anchor).", "",
              "| objects | visible | brute ms (x) | grid ms (x) | quadtree ms (x) | octree ms (x) | loose octree ms (x) | grid cells | quadtree nodes visited / total | objects tested: octree / loose |",
              "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in queries:
        cell = lambda k: f"{1e3 * r[k]:.2f} ({r[k] / q0[k]:.2f})"
        lines.append(f"| {r['n']} | {r['visible']} | {cell('brute')} | {cell('grid')} | {cell('quadtree')} | "
                     f"{cell('octree')} | {cell('loose')} | {r['cells']} | {r['quad_nodes']} / {r['quad_total']} | "
                     f"{r['octree_tested']} / {r['loose_tested']} |")
    lines += ["", "## BSP construction (16.5.1 triangle BSP, 8 scored random candidates per node; 16.5.2 object BSP)", "",
              "| input | triangles / objects | build s | build / normals anchor | nodes | fragments | splits | depth |",
              "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in bsps:
        ratio = f"{r['build'] / r['anchor']:.0f}x" if r["anchor"] else "-"
        lines.append(f"| {r['mesh']} | {r['triangles']} | {r['build']:.1f} | {ratio} | {r['nodes']} | "
                     f"{r['fragments'] or '-'} | {r['splits'] or '-'} | {r['depth'] or '-'} |")
    lines += ["", "The normals anchor is one vectorised face-normal pass over the same triangles.", ""]
    full = [r for r in frames if "full" in r]
    culled = [r["culled"] for r in frames]
    ql = queries[-1]
    growth = ", ".join(f"{k} {ql[k] / q0[k]:.2f}x" for k in ("brute", "grid", "quadtree", "octree", "loose"))
    lines += ["## Reading", "",
              f"- Culling: the culled frame is {min(r['full'] / r['culled'] for r in full):.0f}x-"
              f"{max(r['full'] / r['culled'] for r in full):.0f}x faster than submitting everything, with "
              "identical images; from the smallest to the largest city the culled frame time stays within "
              f"{max(culled) / min(culled):.2f}x (the submitted set is constant).",
              f"- Query time for a {ql['n'] / q0['n']:.0f}x larger city: {growth}. The grid visits a constant "
              "number of cells (16.3); the trees visit about log(N) nodes.",
              "- Tight quadtrees/octrees keep objects that straddle a high-level centre line at that node "
              "(16.4), so the objects they test grow with the city's side when rows of buildings fall on "
              "node boundaries; the loose octree (k = 2) lets them sink and tests a constant number.",
              f"- Triangle BSP: the box city (axis-aligned, coplanar faces) needs {bsps[0]['splits']} splits "
              f"and reaches depth {bsps[0]['depth']}; the curved teapot splits "
              f"{bsps[1]['splits'] / bsps[1]['triangles']:.2f} times per input triangle and reaches depth "
              f"{bsps[1]['depth']}, since nearly every plane of a convex patch has all the others on one side.", ""]
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text("\n".join(lines))
    print(f"wrote {RESULTS}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke run)")
    args = parser.parse_args()
    base = load_scene(ROOT / "tests" / "scenes" / "ch16_grid_city.toml")
    if args.quick:
        frames = section_frames(base, [2_500], [2_500])
        queries = section_queries([2_500, 5_000, 10_000])
        bsps = section_bsp(12_000, 4, 2_500)
    else:
        sizes = [10_000, 20_000, 40_000, 80_000, 160_000]
        frames = section_frames(base, sizes, sizes)
        queries = section_queries([12_500, 25_000, 50_000, 100_000, 200_000, 400_000])
        bsps = section_bsp(100_000, 12, 100_000)
    write(frames, queries, bsps, args.quick)


if __name__ == "__main__":
    main()
