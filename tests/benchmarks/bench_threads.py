"""Both cores (issue 14 §3) benchmark, not collected by pytest; ratios only:

    python tests/benchmarks/bench_threads.py [--threads 2] [--rounds 3] [--frames 5]

For the lit sphere frames of bench_render.py (~100k triangles at 512^2, ~1M at 1024^2, colour
only and with the G-buffer) and three 256x192 fixtures, this process renders with ``threads=1``
and ``threads=N`` alternately and reports two speed-ups, 1 thread / N threads:

* **wall**: the median frame wall time of each (what a user waits for; on a shared machine it
  is only meaningful when the other cores are idle: the load average is printed with it);
* **CPU critical path**: the same frames with the N-thread code path run on a recording pool
  that executes each ``pool.map`` task one after another in the calling thread and times it in
  thread CPU time. The critical path is the frame's CPU time minus, for every parallel step,
  what N workers save on its tasks (each task handed in order to the first free worker): the
  wall time the N-thread frame would take on N otherwise idle cores, leaving out thread
  hand-off and memory-bandwidth contention. CPU time hardly moves
  with the machine's load, so this figure is comparable between runs; "work" is the N-thread
  frame's total CPU over the one-thread frame's (what splitting the work adds).

``--steps`` adds, for the sphere frames, each parallel step's thread CPU (work and critical
path, named by the function that maps it onto the pool) and the serial rest.
``--walls`` adds, for the sphere frames, each parallel step on the real pool: its wall time, the
CPU time of all its threads together and of the busiest one, and that work set against the same
tasks' CPU time one after another (``--steps``' work): above 1, the threads slow each other down
(shared caches and memory bandwidth), which the CPU critical path leaves out.

Each figure is the median over rounds of the per-round median over frames. A second CPU
critical path column takes the fastest frame of all rounds on each side (the one-thread CPU time
and the critical path, each a minimum): contention from other processes only ever adds CPU time
(cache and memory misses), so on a loaded machine the minima are the steadier estimate; the
median column is kept as before. A third takes the median, over all frames, of the ratio of
one frame's one-thread CPU time to the critical path of the same frame rendered right after it
(load drifts between the blocks of frames, hardly between two consecutive frames). The
machine's own ceiling is measured in the same run: the wall speed-up of N copies of a
compute-bound ``nogil`` loop on N threads over the same copies one after another (what perfectly
parallel code gets from these cores). Writes tests/benchmarks/results/threads.md.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import os
import platform
import statistics
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

import bench_render as b  # noqa: E402
import numba  # noqa: E402

import impl.render.frame as frame_mod  # noqa: E402
import impl.render.pipeline as pipeline  # noqa: E402
from impl.render import render  # noqa: E402
from impl.render.threads import executor  # noqa: E402
from impl.scene import load_scene  # noqa: E402
from impl.visibility import render_scene  # noqa: E402

SPHERES = [(224, 512), (708, 1024)]
FIXTURES_256 = ["ch15_sphere_lit", "ch15_teapot_phong", "ch16_grid_city"]


def _step_name(caller) -> str:
    """A parallel step, named by the frame of the ``pool.map`` call: "file.py:function, line N"."""
    return f"{Path(caller.f_code.co_filename).name}:{caller.f_code.co_name}, line {caller.f_lineno}"


class RecordingPool:
    """An executor whose ``map`` runs the tasks in order in the calling thread, recording the
    thread CPU time of each; ``saved`` sums, per map, the tasks' total time minus the time
    ``threads`` workers would take for them (each task handed in order to the first free
    worker, as ThreadPoolExecutor does)."""

    def __init__(self, threads):
        self.threads, self.saved = threads, 0.0
        self.steps = {}         # "module.py:function, line" of the caller -> [work, critical path] (s)

    def map(self, fn, items):
        times, out = [], []
        for item in items:
            start = time.thread_time()
            out.append(fn(item))
            times.append(time.thread_time() - start)
        workers = [0.0] * self.threads
        for t in times:
            workers[workers.index(min(workers))] += t
        self.saved += sum(times) - max(workers)
        step = self.steps.setdefault(_step_name(sys._getframe(1)), [0.0, 0.0])
        step[0] += sum(times)
        step[1] += max(workers)
        return out


class TimingPool:
    """The real pool, timed: ``map`` runs the tasks on ``pool``'s threads and records, per step
    (caller), the wall time of the map and each worker thread's CPU time for its tasks; set
    against :class:`RecordingPool`'s one-after-another CPU time of the same step, it shows how
    much each task slows down while the other threads run (shared caches, memory bandwidth)."""

    def __init__(self, pool):
        self.pool = pool
        self.steps = {}         # caller -> [wall, work (CPU of all threads), busiest thread's CPU] (s)

    def map(self, fn, items):
        per_thread = {}

        def task(item):
            start = time.thread_time()
            result = fn(item)
            spent = time.thread_time() - start
            key = threading.get_ident()
            per_thread[key] = per_thread.get(key, 0.0) + spent     # one thread writes its own key
            return result

        start = time.perf_counter()
        out = list(self.pool.map(task, items))
        wall = time.perf_counter() - start
        step = self.steps.setdefault(_step_name(sys._getframe(1)), [0.0, 0.0, 0.0])
        step[0] += wall
        step[1] += sum(per_thread.values())
        step[2] += max(per_thread.values(), default=0.0)
        return out


def cases():
    """(name, function(threads, k) rendering frame k) of every benchmarked frame."""
    out = []
    for rings, size in SPHERES:
        mesh, obj = b.sphere_object(rings)
        for g in (False, True):
            out.append((f"sphere {len(mesh.indices):,} tris {size}^2" + (" +G" if g else ""),
                        lambda th, k, obj=obj, size=size, g=g: render(b.scene_at(obj, size, 5.0 * k), gbuffer=g,
                                                                      threads=th)))
    for name in FIXTURES_256:
        sc = load_scene(ROOT / "tests" / "scenes" / f"{name}.toml")
        out.append((f"{name} {sc.image.width}x{sc.image.height}", lambda th, k, sc=sc: render_scene(sc, threads=th)))
    return out


def wall(fn, threads, frames):
    times = []
    for k in range(frames):
        start = time.perf_counter()
        fn(threads, k + 1)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


@contextlib.contextmanager
def pool_installed(pool):
    """The renderer's steps hand their work to ``pool`` instead of the shared executor."""
    real = pipeline.executor, frame_mod.executor
    pipeline.executor = frame_mod.executor = lambda n: pool
    try:
        yield pool
    finally:
        pipeline.executor, frame_mod.executor = real


def critical_path(fn, threads, frames, first=1):
    """(median CPU time of the N-thread frames, median critical path, fastest critical path), on
    a RecordingPool; frames first, first + 1, ..."""
    cpu, path = [], []
    with pool_installed(RecordingPool(threads)) as pool:
        for k in range(frames):
            pool.saved = 0.0
            start = time.thread_time()
            fn(threads, first + k)
            cpu.append(time.thread_time() - start)
            path.append(cpu[-1] - pool.saved)
    return statistics.median(cpu), statistics.median(path), min(path)


def one_thread_cpu(fn, frames, first=1):
    """(median, fastest) CPU time of the one-thread frames first, first + 1, ..."""
    times = []
    for k in range(frames):
        start = time.thread_time()
        fn(1, first + k)
        times.append(time.thread_time() - start)
    return statistics.median(times), min(times)


def steps(fn, threads, frames, first=1):
    """{step: (work, critical path)} and (work, critical path) of the rest (serial), in seconds, of
    the N-thread frames first, first + 1, ... on a RecordingPool, each the minimum over the frames."""
    per_step, serial = {}, []
    with pool_installed(RecordingPool(threads)) as pool:
        for k in range(frames):
            pool.steps = {}
            start = time.thread_time()
            fn(threads, first + k)
            serial.append(time.thread_time() - start - sum(w for w, _ in pool.steps.values()))
            for name, (work, path) in pool.steps.items():
                per_step.setdefault(name, []).append((work, path))
    out = {name: (min(w for w, _ in v), min(p for _, p in v)) for name, v in per_step.items()}
    out["serial (outside the pool)"] = (min(serial), min(serial))
    return out


def walls(fn, threads, frames, first=1):
    """{step: (wall, work, busiest thread's CPU)} of the N-thread frames first, first + 1, ... on
    the real pool, each the median over the frames, and the frames' median wall time, in seconds."""
    per_step, frame_walls = {}, []
    with pool_installed(TimingPool(executor(threads))) as pool:
        for k in range(frames):
            pool.steps = {}
            start = time.perf_counter()
            fn(threads, first + k)
            frame_walls.append(time.perf_counter() - start)
            for name, row in pool.steps.items():
                per_step.setdefault(name, []).append(row)
    med = statistics.median
    return {name: tuple(med(r[i] for r in v) for i in range(3)) for name, v in per_step.items()}, med(frame_walls)


def paired_ratios(fn, threads, frames):
    """One-thread CPU time over the critical path of the same frame, rendered one right after
    the other (``frames`` pairs): the machine's load drifts between the blocks of frames the
    other columns time, hardly between two consecutive frames."""
    ratios = []
    for k in range(frames):
        one = one_thread_cpu(fn, 1, first=k + 1)[0]
        ratios.append(one / critical_path(fn, threads, 1, first=k + 1)[1])
    return ratios


@numba.njit(nogil=True)
def _spin(n):
    s = 0.0
    for i in range(n):
        s += math.sqrt(i * 0.5)
    return s


def ceiling(n, repeats=5, iterations=30_000_000):
    """Median wall speed-up of ``n`` copies of :func:`_spin` on ``n`` threads over the same
    copies run one after another: the machine's bound for any ``n``-thread frame."""
    _spin(10)
    ratios = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            _spin(iterations)
        serial = time.perf_counter() - start
        with ThreadPoolExecutor(n) as pool:
            start = time.perf_counter()
            list(pool.map(_spin, [iterations] * n))
            ratios.append(serial / (time.perf_counter() - start))
    return statistics.median(ratios)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--steps", action="store_true",
                        help="also: each parallel step's thread CPU (work, critical path) for the sphere frames")
    parser.add_argument("--walls", action="store_true",
                        help="also: each parallel step's wall time and threads' CPU on the real pool, next to "
                             "its CPU one task after another, for the sphere frames")
    args = parser.parse_args(argv)
    n = args.threads
    load = [os.getloadavg()[0]]
    rows = {}
    todo = cases()
    for name, fn in todo:            # warm-up: compile / load kernels, first-touch memory
        fn(1, 0), fn(n, 0)
        critical_path(fn, n, 1)
    for _ in range(args.rounds):
        for name, fn in todo:
            frames = args.frames if name.startswith("sphere") else 4 * args.frames
            r = rows.setdefault(name, {"w1": [], "wn": [], "c1": [], "c1_min": [], "cn": [], "path": [],
                                       "path_min": [], "pairs": []})
            r["w1"].append(wall(fn, 1, frames))
            r["wn"].append(wall(fn, n, frames))
            c1, c1_min = one_thread_cpu(fn, frames)
            r["c1"].append(c1)
            r["c1_min"].append(c1_min)
            cpu, path, path_min = critical_path(fn, n, frames)
            r["cn"].append(cpu)
            r["path"].append(path)
            r["path_min"].append(path_min)
            r["pairs"] += paired_ratios(fn, n, frames)
    bound = ceiling(n)
    load.append(os.getloadavg()[0])
    med = statistics.median
    lines = ["# Both cores (`tests/benchmarks/bench_threads.py`)", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python "
             f"{platform.python_version()}; median over {args.rounds} rounds of the median over {args.frames} "
             f"frames (x4 for the fixtures); 1-minute load average {load[0]:.1f} before, {load[1]:.1f} after.", "",
             f"| frame | 1 thread (ms) | {n} threads (ms) | wall speed-up | CPU critical path speed-up | "
             f"same, fastest frames | same, paired frames | 1 thread CPU (ms) | critical path (ms) | "
             f"work {n} threads / 1 |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, r in rows.items():
        lines.append(f"| {name} | {1e3 * med(r['w1']):.1f} | {1e3 * med(r['wn']):.1f} | "
                     f"{med(a / c for a, c in zip(r['w1'], r['wn'])):.2f} | "
                     f"{med(a / c for a, c in zip(r['c1'], r['path'])):.2f} | "
                     f"{min(r['c1_min']) / min(r['path_min']):.2f} | {med(r['pairs']):.2f} | "
                     f"{1e3 * med(r['c1']):.1f} | "
                     f"{1e3 * med(r['path']):.1f} | {med(c / a for a, c in zip(r['c1'], r['cn'])):.2f} |")
    lines += ["", f"Machine ceiling: {n} copies of a compute-bound nogil loop on {n} threads run "
              f"{bound:.2f}x faster (wall) than one after another.", ""]
    if args.steps:
        for name, fn in todo:
            if not name.startswith("sphere"):
                continue
            lines += [f"{name}, {n} threads, thread CPU per step (ms; minimum over {4 * args.frames} frames; "
                      f"critical path = the busiest of {n} workers):", "",
                      "| step (pool.map caller) | work | critical path |", "|---|---:|---:|"]
            lines += [f"| {step} | {1e3 * w:.1f} | {1e3 * p:.1f} |"
                      for step, (w, p) in steps(fn, n, 4 * args.frames).items()]
            lines.append("")
    if args.walls:
        for name, fn in todo:
            if not name.startswith("sphere"):
                continue
            pairs, frame_walls = {}, []     # the same frame one after another, then on the pool
            for k in range(4 * args.frames):
                alone = steps(fn, n, 1, first=k + 1)
                timed, frame_wall = walls(fn, n, 1, first=k + 1)
                frame_walls.append(frame_wall)
                for step, row in timed.items():
                    if step in alone:
                        pairs.setdefault(step, []).append((*row, alone[step][0]))
            med = statistics.median
            rows_ = {step: [med(r[i] for r in v) for i in range(4)] + [med(r[1] / r[3] for r in v)]
                     for step, v in pairs.items()}
            lines += [f"{name}, {n} threads on the real pool (ms; medians over {4 * args.frames} frames, each "
                      f"rendered one task after another and then on the pool; frame wall {1e3 * med(frame_walls):.1f}, "
                      f"of which {1e3 * sum(r[0] for r in rows_.values()):.1f} inside the pool's maps):", "",
                      "| step (pool.map caller) | wall | work, threads together | busiest thread | "
                      "work, tasks one after another | together / one after another |",
                      "|---|---:|---:|---:|---:|---:|"]
            lines += [f"| {step} | {1e3 * w:.1f} | {1e3 * c:.1f} | {1e3 * b:.1f} | {1e3 * one:.1f} | {ratio:.2f} |"
                      for step, (w, c, b, one, ratio) in rows_.items()]
            lines.append("")
    text = "\n".join(lines)
    out = ROOT / "tests" / "benchmarks" / "results" / "threads.md"
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text(text + "\n")
    os.replace(tmp, out)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
