"""Benchmark: batched ray-triangle (and ray-AABB) throughput of impl.geometry.

Run: ``python tests/benchmarks/bench_geometry.py [--pairs N] [--repeats R]``; writes
``tests/benchmarks/results/geometry.md``.  Figures are ratios against anchors measured in the
same run (a plain numpy implementation of the same algorithm, and Mitsuba's ``ray_intersect`` on
the same single-triangle batch), never absolute targets.
"""

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np

from _timing import best_of
from impl.geometry import intersect_rays_aabbs, intersect_rays_triangles, nearest_triangle_hits

RESULTS = Path(__file__).parent / "results" / "geometry.md"


def numpy_ray_triangle(org, delta, v0, v1, v2, t_max=1.0):
    """Plain numpy broadcast of the same test (13.16 plane hit + eq. 12.24 barycentric signs),
    two-sided: the anchor a user would write without compiled loops."""
    e1, e2 = v1 - v0, v2 - v1
    n = np.cross(e1, e2)
    approach = np.einsum("...i,...i->...", n, delta)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.einsum("...i,...i->...", n, v0 - org) / approach
    p = org + t[..., None] * delta
    nn = np.einsum("...i,...i->...", n, n)
    b1 = np.einsum("...i,...i->...", np.cross(v2 - v0, p - v0) * -1, n) / nn
    b2 = np.einsum("...i,...i->...", np.cross(v1 - v0, p - v0), n) / nn
    hit = (approach != 0) & (t >= 0) & (t <= t_max) & (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1)
    return np.where(hit, t, np.inf)


def numpy_slab(org, delta, lo, hi):
    """Plain numpy slab test for ray-AABB pairs, t in [0, 1]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - org) / delta, (hi - org) / delta
    near = np.nanmax(np.minimum(t1, t2), axis=-1)
    far = np.nanmin(np.maximum(t1, t2), axis=-1)
    hit = (near <= far) & (far >= 0) & (near <= 1)
    return np.where(hit, np.maximum(near, 0.0), np.inf)


def single_triangle_batch(n, rng):
    """n rays from z = 0 toward a triangle at z = 5 (clockwise seen from -z); about a quarter hit."""
    v0, v1, v2 = np.array([0.0, 0.0, 5.0]), np.array([0.0, 1.0, 5.0]), np.array([1.0, 0.0, 5.0])
    org = np.concatenate([rng.uniform(-0.5, 1.5, (n, 2)), np.zeros((n, 1))], axis=1)
    target = np.concatenate([rng.uniform(-0.2, 1.2, (n, 2)), np.full((n, 1), 5.0)], axis=1)
    return org, (target - org) * 1.5, (v0, v1, v2)


def mitsuba_single_triangle(org, delta, tri, repeats):
    """Mitsuba's scene.ray_intersect on the same batch: (seconds, first-call seconds, variant, t)."""
    os.environ.setdefault("DRJIT_LIBLLVM_PATH", "/usr/lib/x86_64-linux-gnu/libLLVM-19.so")
    import drjit as dr
    import mitsuba as mi

    try:
        mi.set_variant("llvm_ad_rgb")
        variant = "llvm_ad_rgb"
    except Exception:  # noqa: BLE001  (no usable LLVM: fall back, and say so)
        mi.set_variant("scalar_rgb")
        variant = "scalar_rgb"
    if variant == "scalar_rgb":
        return None, None, variant, None
    mesh = mi.Mesh("tri", 3, 1, has_vertex_normals=False, has_vertex_texcoords=False)
    params = mi.traverse(mesh)
    params["vertex_positions"] = mi.Float(np.asarray(tri, np.float32).ravel())
    params["faces"] = mi.UInt32(np.array([0, 1, 2], np.uint32))
    params.update()
    scene = mi.load_dict({"type": "scene", "tri": mesh})
    length = np.linalg.norm(delta, axis=1)
    unit = delta / length[:, None]
    ray = mi.Ray3f(
        mi.Point3f(*(mi.Float(c.astype(np.float32)) for c in org.T)),
        mi.Vector3f(*(mi.Float(c.astype(np.float32)) for c in unit.T)),
    )
    ray.maxt = mi.Float(length.astype(np.float32))
    dr.eval(ray)

    def run():
        si = scene.ray_intersect(ray)
        dr.eval(si.t)
        return np.array(si.t)

    start = time.perf_counter()
    t_first = run()
    first = time.perf_counter() - start
    seconds = best_of(run, repeats)
    return seconds, first, variant, np.where(np.isfinite(t_first), t_first / length, np.inf)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    n, repeats = args.pairs, args.repeats
    rng = np.random.default_rng(2024)
    rows = []

    # 1. one triangle, n rays (the single-triangle batch shared with Mitsuba)
    org, delta, tri = single_triangle_batch(n, rng)
    v = [t[None, :] for t in tri]
    ours_pairs = best_of(lambda: intersect_rays_triangles(org, delta, *tri, cull="none"), repeats)
    ours_nearest = best_of(lambda: nearest_triangle_hits(org, delta, *v, cull="none"), repeats)
    numpy_s = best_of(lambda: numpy_ray_triangle(org, delta, *tri), repeats)
    ours_t = intersect_rays_triangles(org, delta, *tri, cull="none").t
    np_t = numpy_ray_triangle(org, delta, *tri)
    agree_numpy = np.mean(np.isfinite(ours_t) == np.isfinite(np_t))
    mi_s, mi_first, variant, mi_t = mitsuba_single_triangle(org, delta, tri, repeats)
    agree_mi = np.mean(np.isfinite(ours_t) == np.isfinite(mi_t)) if mi_t is not None else float("nan")
    hit_rate = np.isfinite(ours_t).mean()

    def row(name, seconds):
        mpairs = n / seconds / 1e6
        vs_mi = f"{mi_s / seconds:.2f}" if mi_s else "n/a"
        rows.append(f"| {name} | {seconds * 1e3:.1f} | {mpairs:.1f} | {numpy_s / seconds:.2f} | {vs_mi} |")

    row("impl `intersect_rays_triangles` (pairs, triangle broadcast)", ours_pairs)
    row("impl `nearest_triangle_hits` (T = 1)", ours_nearest)
    row("plain numpy (same test, broadcast)", numpy_s)
    if mi_s:
        row(f"Mitsuba `scene.ray_intersect` ({variant}, Embree BVH, float32)", mi_s)

    # 2. n distinct ray/triangle pairs (each ray its own triangle)
    tris = rng.normal(size=(3, n, 3)) + [0.0, 0.0, 5.0]
    org2 = rng.normal(size=(n, 3))
    delta2 = (tris.mean(axis=0) + rng.normal(size=(n, 3)) - org2) * 1.5
    distinct_ours = best_of(lambda: intersect_rays_triangles(org2, delta2, *tris, cull="none"), repeats)
    distinct_np = best_of(lambda: numpy_ray_triangle(org2, delta2, *tris), repeats)

    # 3. rays x triangles, nearest hit (1000 x 1000 = 1e6 pairs)
    k = int(round(np.sqrt(n)))
    grid_tris = rng.normal(size=(3, k, 3)) + [0.0, 0.0, 5.0]
    grid_org = rng.normal(size=(k, 3))
    grid_delta = (grid_tris.mean(axis=(0, 1)) + rng.normal(size=(k, 3)) * 2 - grid_org) * 1.5
    grid_ours = best_of(lambda: nearest_triangle_hits(grid_org, grid_delta, *grid_tris, cull="none"), repeats)
    grid_np = best_of(
        lambda: numpy_ray_triangle(grid_org[:, None], grid_delta[:, None], *(t[None] for t in grid_tris)).min(axis=1),
        repeats,
    )

    # 4. ray-AABB pairs (Woo) against a numpy slab test
    lo = rng.normal(size=(n, 3))
    hi = lo + rng.uniform(0.1, 2.0, size=(n, 3))
    org4 = rng.normal(size=(n, 3)) * 3
    delta4 = ((lo + hi) / 2 - org4) * 1.5 + rng.normal(size=(n, 3))
    box_ours = best_of(lambda: intersect_rays_aabbs(org4, delta4, lo, hi), repeats)
    box_np = best_of(lambda: numpy_slab(org4, delta4, lo, hi), repeats)
    box_agree = np.mean(np.isfinite(intersect_rays_aabbs(org4, delta4, lo, hi).t) == np.isfinite(numpy_slab(org4, delta4, lo, hi)))

    def mp(seconds, count=n):
        return f"{count / seconds / 1e6:.1f}"

    text = f"""# Geometry benchmark (impl.geometry, chapters 12-13)

Command: `python tests/benchmarks/bench_geometry.py --pairs {n} --repeats {repeats}` (best of {repeats}
after a warm-up call). Machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()},
numpy {np.__version__}, load average at the end {os.getloadavg()[0]:.1f}. impl kernels are numba,
single-threaded, float64. Other jobs may share the machine: read the ratios, not the absolute times.

## Single-triangle batch: {n:,} rays x 1 triangle (about {hit_rate:.0%} hit), two-sided

Mitsuba variant used: **{variant}**{" (first call incl. JIT: %.0f ms)" % (mi_first * 1e3) if mi_first else ""}.
Hit/miss agreement with numpy: {agree_numpy:.6f}; with Mitsuba: {agree_mi:.6f} (float32 on edges).
Mitsuba's figure includes its full `SurfaceInteraction3f` and runs on every core (Dr.Jit LLVM
thread pool) in float32; impl runs one thread in float64 and returns t and barycentrics.

| implementation | ms / call | M pairs/s | x numpy | x Mitsuba |
|---|---|---|---|---|
""" + "\n".join(rows) + f"""

## Other batches ({n:,} pairs each)

| batch | impl ms | numpy ms | impl M pairs/s | x numpy |
|---|---|---|---|---|
| distinct ray/triangle pairs (`intersect_rays_triangles`) | {distinct_ours * 1e3:.1f} | {distinct_np * 1e3:.1f} | {mp(distinct_ours)} | {distinct_np / distinct_ours:.2f} |
| {k} rays x {k} triangles, nearest hit (`nearest_triangle_hits`) | {grid_ours * 1e3:.1f} | {grid_np * 1e3:.1f} | {mp(grid_ours, k * k)} | {grid_np / grid_ours:.2f} |
| ray/AABB pairs, Woo (`intersect_rays_aabbs`) vs numpy slabs (agreement {box_agree:.6f}) | {box_ours * 1e3:.1f} | {box_np * 1e3:.1f} | {mp(box_ours)} | {box_np / box_ours:.2f} |
"""
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
