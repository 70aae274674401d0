"""Kernel interface and threading benchmark (not collected by pytest), ratios only:

    python tests/benchmarks/bench_kernels.py --against COMMIT [--rounds 2] [--frames 6]

* refactor: this checkout against COMMIT (checked out into a temporary git worktree), one
  thread, side by side in alternating subprocesses, timed in process CPU time (on a loaded
  shared machine far steadier than wall time, and equal to it for one thread): the lit sphere frames of bench_render.py
  (~100k triangles at 512^2 and ~1M at 1024^2, colour only and with the G-buffer) and the cold
  first render of ``ch15_teapot_gouraud`` with an empty numba cache (compile time);
* threads: this checkout with ``threads=1`` against ``threads=N`` (default 2), alternating, on
  the same sphere frames and on 256x192 fixtures, timed in wall time (what threads shorten).

Each figure is the minimum over rounds of the per-round median over frames; a ratio > 1 means
the second column is faster. The machine is shared: the 1-minute load average before and after
is printed with the table. Writes tests/benchmarks/results/kernels.md.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SPHERES = [(224, 512), (708, 1024)]
FIXTURES_256 = ["ch15_sphere_lit", "ch15_teapot_phong", "ch16_grid_city"]

FRAMES = textwrap.dedent("""
    import json, statistics, sys, time
    sys.path.insert(0, "tests/benchmarks")
    import bench_render as b
    from impl.render import render
    from impl.scene import load_scene
    spec = json.loads(sys.argv[1])
    extra = {} if spec["threads"] is None else {"threads": spec["threads"]}
    out = {}
    clock = time.process_time if spec["cpu"] else time.perf_counter
    def frames(fn, n):
        fn(0)
        times = []
        for k in range(n):
            t = clock(); fn(5.0 * (k + 1)); times.append(clock() - t)
        return statistics.median(times) * 1e3
    for rings, size in spec["spheres"]:
        mesh, obj = b.sphere_object(rings)
        for g in (False, True):
            out[f"sphere {len(mesh.indices):,} tris {size}^2" + (" +G" if g else "")] = frames(
                lambda az: render(b.scene_at(obj, size, az), gbuffer=g, **extra), spec["frames"])
    try:
        from impl.visibility import render_scene
    except ImportError:
        render_scene = render
    for name in spec["fixtures"]:
        sc = load_scene(f"tests/scenes/{name}.toml")
        out[f"{name} {sc.image.width}x{sc.image.height}"] = frames(lambda az: render_scene(sc, **extra),
                                                                   4 * spec["frames"])
    print(json.dumps(out))
""")

COLD = textwrap.dedent("""
    import time
    t0 = time.perf_counter()
    from impl.scene import load_scene
    from impl.render import render
    t1 = time.perf_counter()
    render(load_scene("tests/scenes/ch15_teapot_gouraud.toml"))
    print(time.perf_counter() - t1)
""")


class _Skip(Exception):
    pass


def run_frames(tree: Path, spec: dict) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, "-c", FRAMES, json.dumps(spec)], cwd=tree, env=env,
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def run_cold(tree: Path) -> float:
    with tempfile.TemporaryDirectory(prefix="numba-cold-") as cache:
        env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", COLD], cwd=tree, env=env, capture_output=True,
                             text=True, check=True).stdout
    return float(out.strip().splitlines()[-1])


def side_by_side(rounds, a, b):
    """Alternate ``a()`` and ``b()`` ``rounds`` times; per key the minimum over rounds."""
    best_a, best_b = {}, {}
    for _ in range(rounds):
        for fn, best in ((a, best_a), (b, best_b)):
            for key, value in fn().items():
                best[key] = min(value, best.get(key, float("inf")))
    return best_a, best_b


def table(title, left, right, a, b):
    lines = [f"### {title}", "", f"| case | {left} (ms) | {right} (ms) | {left}/{right} |", "|---|---|---|---|"]
    for key in a:
        lines.append(f"| {key} | {a[key]:.1f} | {b[key]:.1f} | {a[key] / b[key]:.2f} |")
    return lines + [""]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", required=True, metavar="COMMIT")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--frames", type=int, default=6)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--skip-cold", action="store_true")
    parser.add_argument("--skip-refactor", action="store_true", help="only the threads table")
    args = parser.parse_args(argv)
    load = [os.getloadavg()[0]]
    lines = ["# Kernel interfaces and threads (`tests/benchmarks/bench_kernels.py`)", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python "
             f"{platform.python_version()}. Minimum over {args.rounds} alternating rounds of the median over "
             f"{args.frames} frames (x4 for the fixtures).", ""]
    spec = {"spheres": SPHERES, "frames": args.frames, "fixtures": FIXTURES_256}
    with tempfile.TemporaryDirectory(prefix="bench-kernels-") as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), args.against],
                       check=True, capture_output=True)
        try:
            if args.skip_refactor:
                raise _Skip
            a, b = side_by_side(args.rounds, lambda: run_frames(old, dict(spec, threads=None, cpu=True)),
                                lambda: run_frames(ROOT, dict(spec, threads=1, cpu=True)))
            lines += table(f"Refactor: {args.against} against this checkout, one thread (CPU time)", "before",
                           "after", a, b)
            print("\n".join(lines), flush=True)
            if not args.skip_cold:
                ca, cb = side_by_side(args.rounds, lambda: {"cold first render (s)": 1e3 * run_cold(old)},
                                      lambda: {"cold first render (s)": 1e3 * run_cold(ROOT)})
                lines += [f"Cold first render of ch15_teapot_gouraud (empty numba cache, compile included): "
                          f"before {ca['cold first render (s)'] / 1e3:.1f} s, after {cb['cold first render (s)'] / 1e3:.1f} s, "
                          f"before/after {ca['cold first render (s)'] / cb['cold first render (s)']:.2f}.", ""]
        except _Skip:
            pass
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)],
                           check=False, capture_output=True)
    a, b = side_by_side(args.rounds, lambda: run_frames(ROOT, dict(spec, threads=1, cpu=False)),
                        lambda: run_frames(ROOT, dict(spec, threads=args.threads, cpu=False)))
    lines += table(f"Threads: threads=1 against threads={args.threads}", "1 thread", f"{args.threads} threads", a, b)
    load.append(os.getloadavg()[0])
    lines += [f"1-minute load average {load[0]:.1f} before, {load[1]:.1f} after (other jobs share the "
              f"machine; compare ratios, not times).", ""]
    out = ROOT / "tests" / "benchmarks" / "results" / "kernels.md"
    tmp_out = out.with_suffix(".md.tmp")
    tmp_out.write_text("\n".join(lines))
    os.replace(tmp_out, out)
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
