"""Cold-compile benchmark (not collected by pytest): ``python tests/benchmarks/bench_cold_compile.py``.

Issue 14 §1: what a fresh checkout or CI machine pays before the first image, numba compiling
the kernels. Every run is a fresh process with an empty ``NUMBA_CACHE_DIR``, timed in wall time
and in process CPU time (user + system of the subprocess; a shared machine inflates wall times
far more than CPU time). Two workloads:

* **teapot**: ``python -m impl render tests/scenes/ch15_teapot_phong.toml -o x.png`` (target 1's
  canonical fixture, colour only);
* **all fixtures**: every ``tests/scenes/*.toml`` rendered in one process (the ``[visibility]``
  driver, colour and G-buffer, as the test suite renders them), then the teapot again with writeable
  (computed) mesh arrays: the compile share of a cold test suite (§4), the union of every scene's kernels.

With ``--old COMMIT`` the same runs for that commit (checked out into a temporary git worktree),
interleaved with this tree's (this, old, this, old, ...), and the ratios this / old of the
medians. ``--profile`` prints, for this tree's cold teapot, the compile CPU time of each compiled
function (exclusive of the functions it compiled in turn, and inclusive) from numba's
``numba:compile`` events. Writes tests/benchmarks/results/cold_compile.md.
"""
from __future__ import annotations

import argparse
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TEAPOT = "tests/scenes/ch15_teapot_phong.toml"

ALL_FIXTURES = """
import sys
from pathlib import Path
import numpy as np
from impl.scene import load_scene
try:
    from impl.visibility.driver import render_scene
except ImportError:
    from impl.render import render as render_scene
import dataclasses
for path in sorted(Path("tests/scenes").glob("*.toml")):
    render_scene(load_scene(path))
scene = load_scene("tests/scenes/ch15_teapot_phong.toml")      # writeable (computed) mesh arrays
obj = scene.objects[0]
copies = {name: np.array(getattr(obj, name)) for name in ("positions", "normals", "indices")
          if getattr(obj, name) is not None}
render_scene(dataclasses.replace(scene, objects=(dataclasses.replace(obj, **copies),)))
"""

PROFILE = """
import sys, time
from numba.core import event
from compile_profile import CompileTimes

times = CompileTimes()
event.register("numba:compile", times)
start = time.process_time()
from impl.__main__ import main
sys.argv = ["impl", "render", sys.argv[1], "-o", sys.argv[2]]
try:
    main()
except SystemExit:
    pass
print(f"process CPU from the import of impl: {time.process_time() - start:.2f} s; "
      f"compiling: {sum(times.exclusive.values()):.2f} s in {len(times.exclusive)} functions")
print("exclusive  inclusive  function")
for name, spent in times.exclusive.most_common():
    print(f"{spent:9.2f}  {times.inclusive[name]:9.2f}  {name}")
"""


def _run(args, env, cwd) -> tuple[float, float]:
    """(wall, CPU) seconds of one subprocess run; CPU = its user + system time."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(args, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


class Tree:
    """A checkout of the project whose ``impl`` a subprocess imports (PYTHONPATH)."""

    def __init__(self, name: str, path: Path, work: Path):
        self.name, self.path, self.work = name, path, work

    def env(self, cache_dir: Path) -> dict:
        return dict(os.environ, PYTHONPATH=str(self.path), NUMBA_CACHE_DIR=str(cache_dir))

    def cold(self, workload: str, run: int) -> tuple[float, float]:
        cache = self.work / f"cache-{self.name}-{workload}-{run}"
        cache.mkdir()
        try:
            if workload == "teapot":
                args = [sys.executable, "-m", "impl", "render", TEAPOT, "-o", str(self.work / f"{self.name}.png")]
            else:
                args = [sys.executable, "-c", ALL_FIXTURES]
            return _run(args, self.env(cache), self.path)
        finally:
            shutil.rmtree(cache, ignore_errors=True)


def measure(trees, workloads, runs: int) -> dict:
    for tree in trees:   # untimed: the .pyc files of a fresh checkout
        subprocess.run([sys.executable, "-m", "compileall", "-q", "impl"], cwd=tree.path, check=True,
                       stdout=subprocess.DEVNULL)
    out = {(t.name, w): [] for t in trees for w in workloads}
    for run in range(runs):
        for workload in workloads:
            for tree in trees:
                out[tree.name, workload].append(tree.cold(workload, run))
                wall, cpu = out[tree.name, workload][-1]
                print(f"  {workload} {tree.name} run {run + 1}: wall {wall:.1f} s, CPU {cpu:.1f} s",
                      file=sys.stderr, flush=True)
    return out


def _report(results, trees, workloads, old_commit, runs, load) -> str:
    med = statistics.median
    lines = ["# Cold compile (bench_cold_compile.py)", "",
             f"{platform.node()}, python {platform.python_version()}, load average {load[0]:.1f} -> "
             f"{load[1]:.1f}; {runs} runs per tree and workload, interleaved, each a fresh process with an "
             "empty `NUMBA_CACHE_DIR`. Medians of wall / CPU (user + system) seconds.", "",
             "| workload | " + " | ".join(f"{t.name} wall / CPU" for t in trees)
             + (" | this / old, wall | this / old, CPU |" if old_commit else " |"),
             "|---|" + "---:|" * (len(trees) + (2 if old_commit else 0))]
    names = {"teapot": f"cold `python -m impl render {TEAPOT}`", "all": "all fixtures in one process"}
    for w in workloads:
        cells = [f"{med(r[0] for r in results[t.name, w]):.1f} / {med(r[1] for r in results[t.name, w]):.1f}"
                 for t in trees]
        if old_commit:
            new, old = results["this", w], results["old", w]
            cells += [f"{med(r[0] for r in new) / med(r[0] for r in old):.2f}",
                      f"{med(r[1] for r in new) / med(r[1] for r in old):.2f}"]
        lines.append(f"| {names[w]} | " + " | ".join(cells) + " |")
    if old_commit:
        lines += ["", f"old = `{old_commit}`."]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", help="commit to measure side by side (a temporary git worktree)")
    parser.add_argument("--runs", type=int, default=2, help="cold runs per tree and workload (default 2)")
    parser.add_argument("--workloads", default="teapot,all", help="teapot, all, or both (default teapot,all)")
    parser.add_argument("--profile", action="store_true", help="per-function compile times of the cold teapot")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench-cold-"))
    try:
        if args.profile:
            cache = work / "cache-profile"
            cache.mkdir()
            subprocess.run([sys.executable, "-c", PROFILE, TEAPOT, str(work / "profile.png")], cwd=ROOT,
                           env=dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), str(ROOT / "tests" / "benchmarks")]),
                                    NUMBA_CACHE_DIR=str(cache)), check=True)
            return
        trees = [Tree("this", ROOT, work)]
        old_path = work / "old"
        if args.old:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old_path), args.old],
                           check=True, capture_output=True)
            trees.append(Tree("old", old_path, work))
        workloads = [w.strip() for w in args.workloads.split(",") if w.strip()]
        load_before = os.getloadavg()[0]
        try:
            results = measure(trees, workloads, args.runs)
        finally:
            if args.old:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old_path)],
                               capture_output=True)
        text = _report(results, trees, workloads, args.old, args.runs, (load_before, os.getloadavg()[0]))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(text)
    out = ROOT / "tests" / "benchmarks" / "results" / "cold_compile.md"
    out.parent.mkdir(exist_ok=True)
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text(text)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
