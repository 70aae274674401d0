"""Benchmark of impl.mesh (chapter 14): welding (and its linear expected time, 14.4.2), vertex
normals, vertex-cache quality.

Run: python tests/benchmarks/bench_mesh.py  (figures are ratios against anchors measured
in the same run; the machine is shared, so absolute times are noisy).
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from _timing import best_of  # noqa: E402
from impl.mesh.generators import plane, teapot, uv_sphere  # noqa: E402
from impl.mesh.normals import vertex_normals  # noqa: E402
from impl.mesh.vertex_cache import optimize_triangle_order, simulate_fifo_cache  # noqa: E402
from impl.mesh.weld import detach, weld, weld_map  # noqa: E402


def weld_scaling(sizes=((68, 72), (96, 104), (136, 146), (192, 208), (272, 290))):
    """Welding's expected time (14.4.2): time per corner at each size (29k to 470k corners, all
    beyond the CPU caches) relative to the smallest. Linear stays at 1, n log n grows by the log
    ratio (shown), all-pairs by the size ratio. The neighbour search is a spatial hash (expected
    linear); building it sorts the cell keys (np.unique, n log n). Returns table lines."""
    rows, base = [], None
    for rings, segments in sizes:
        soup = detach(uv_sphere(rings=rings, segments=segments))
        n = len(soup.positions)
        t = best_of(lambda: weld_map(soup.positions, 1e-9), 5)
        per = t / n
        base = base or (per, n)
        rows.append(f"| {n} | {t * 1e3:.2f} | {per / base[0]:.2f} | {n / base[1]:.1f} | "
                    f"{np.log(n) / np.log(base[1]):.2f} |")
    return (["", "Welding's expected time (14.4.2): weld_map on detached uv spheres, time per corner relative "
             "to the smallest size (1 = linear).", "",
             "| corners | time (ms) | time per corner / smallest's | size / smallest | log(size) / log(smallest) |",
             "|---|---|---|---|---|"] + rows)


def main():
    mesh = uv_sphere(rings=224, segments=226)                 # ~100k triangles
    soup = detach(mesh)                                        # ~300k corners to weld
    t_exact = best_of(lambda: np.unique(soup.positions, axis=0, return_inverse=True))
    t_weld = best_of(lambda: weld_map(soup.positions, 1e-9))
    t_weld_mesh = best_of(lambda: weld(soup, 1e-9), 3)
    from scipy.spatial import cKDTree

    t_kd = best_of(lambda: cKDTree(soup.positions).query_pairs(1e-9, output_type="ndarray"), 3)
    t_avg = best_of(lambda: vertex_normals(mesh.positions, mesh.indices, "average"))
    t_angle = best_of(lambda: vertex_normals(mesh.positions, mesh.indices, "angle"))
    import pyvista

    data = pyvista.PolyData(mesh.positions, np.hstack([np.full((mesh.triangle_count, 1), 3), mesh.indices]).ravel())
    t_vtk = best_of(lambda: data.compute_normals(cell_normals=False, split_vertices=False, consistent_normals=False,
                                                 auto_orient_normals=False), 3)
    t_teapot = best_of(lambda: teapot(32), 3)
    grid = plane(segments=(64, 64))
    shuffled = grid.indices[np.random.default_rng(0).permutation(grid.triangle_count)]
    t_forsyth = best_of(lambda: optimize_triangle_order(shuffled, 16), 3)
    ordered = optimize_triangle_order(shuffled, 16)
    pot = teapot(16)
    rows = [
        ("weld_map, 302k corners -> 50k vertices (tol 1e-9)", t_weld, t_exact, "np.unique(axis=0) exact-duplicate grouping"),
        ("weld (map + remap + cleanup), same input", t_weld_mesh, t_exact, "np.unique(axis=0)"),
        ("scipy cKDTree build + query_pairs, same input (oracle)", t_kd, t_weld, "impl weld_map"),
        ("vertex_normals average, 100k triangles", t_avg, t_vtk, "VTK compute_normals (pyvista)"),
        ("vertex_normals angle, 100k triangles", t_angle, t_vtk, "VTK compute_normals (pyvista)"),
        ("teapot(32): 65k triangles, welded, smooth normals", t_teapot, t_avg, "vertex_normals average 100k"),
        ("optimize_triangle_order (Forsyth, numba), 8192 triangles", t_forsyth, t_avg, "vertex_normals average 100k"),
    ]
    lines = ["# impl.mesh benchmarks (tests/benchmarks/bench_mesh.py)", "",
             "Ratios against an anchor timed in the same run (best of several; shared 2-core machine).", "",
             "| operation | time (ms) | anchor | ratio (op / anchor) |", "|---|---|---|---|"]
    for name, t, anchor, anchor_name in rows:
        lines.append(f"| {name} | {t * 1e3:.1f} | {anchor_name} ({anchor * 1e3:.1f} ms) | {t / anchor:.2f} |")
    lines += ["", "Vertex cache (FIFO, 16 entries): ACMR = vertices sent per triangle.", "",
              "| mesh | ACMR as generated | shuffled | after optimize_triangle_order |", "|---|---|---|---|",
              f"| plane 64x64 (8192 triangles) | {simulate_fifo_cache(grid.indices).acmr:.3f} | "
              f"{simulate_fifo_cache(shuffled).acmr:.3f} | {simulate_fifo_cache(ordered).acmr:.3f} |",
              f"| teapot(16) ({pot.triangle_count} triangles) | {simulate_fifo_cache(pot.indices).acmr:.3f} | - | "
              f"{simulate_fifo_cache(optimize_triangle_order(pot.indices, 16)).acmr:.3f} |"]
    lines += weld_scaling()
    text = "\n".join(lines) + "\n"
    print(text)
    out = Path(__file__).parent / "results" / "mesh.md"
    out.write_text(text)


if __name__ == "__main__":
    main()
