"""Process start-up benchmark (not collected by pytest): ``python tests/benchmarks/bench_startup.py``.

Same run, same machine, ratios only (issue 14 §1-2); every run is timed in wall time and in
process CPU time (user + system of the subprocess, which a loaded machine inflates far less):
  * warm: the process wall of ``python -m impl render`` on a small fixture (numba cache filled by
    an untimed first run) against the wall of ``python -c "import numba"``, alternated, median
    of ``--repeat`` runs each -- target <= 2x;
  * numba's floor: the process wall of a script that imports numba and calls one trivial
    ``@njit(cache=True)`` kernel from a filled cache, alternated with the runs above. Loading any
    cached kernel makes numba build its typing and lowering registries first (in an
    environment with scipy that imports ``scipy.linalg`` for its BLAS probe), so this is the
    least a process that runs a numba kernel can cost, whatever the package does;
  * cold: the process wall of the first render of a canonical fixture with an empty
    ``NUMBA_CACHE_DIR`` (every kernel compiled), median of ``--cold`` runs;
  * with ``--old COMMIT``: both again for that commit, checked out into a temporary git worktree,
    measured interleaved with this tree's runs, and the ratios new / old;
  * with ``--installed PYTHON`` (repeatable): both again for the package installed in another
    environment (e.g. a fresh venv's ``bin/python`` with the wheel and only the ``io`` extra: no
    scipy, no cffi), with that interpreter's ``import numba`` as the anchor; it runs outside the
    checkout, so that environment's ``impl`` is the one imported.
Every tree's first, untimed run writes its ``.pyc`` files (``PYTHONDONTWRITEBYTECODE`` is dropped
from the children's environment: a user's second run finds them, as an installed wheel's first).
Writes tests/benchmarks/results/startup.md.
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
WARM_FIXTURE = "tests/scenes/ch15_sphere_lit.toml"
COLD_FIXTURE = "tests/scenes/ch15_teapot_phong.toml"
ONE_KERNEL = """import numba


@numba.njit(cache=True)
def one(x):
    return x + 1


one(1)
"""


def _wall(args, env, cwd) -> tuple[float, float]:
    """(wall, CPU) seconds of one subprocess run; CPU = its user + system time, which a loaded
    machine inflates far less than the wall time."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(args, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


class Tree:
    """A checkout of the project whose ``impl`` a subprocess imports (PYTHONPATH), or with
    ``path=None`` the ``impl`` installed for ``python`` (run from ``work``, outside the checkout)."""

    def __init__(self, name: str, path: Path | None, work: Path, python: str = sys.executable):
        self.name, self.path, self.python = name, path, python
        self.cwd = path or work
        self.cache = work / f"numba-{name}"
        self.out = work / f"{name}.png"
        self.work = work

    def env(self, cache_dir: Path) -> dict:
        env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir))
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        if self.path is None:
            env.pop("PYTHONPATH", None)
        else:
            env["PYTHONPATH"] = str(self.path)
        return env

    def render(self, fixture: str, cache_dir: Path) -> tuple[float, float]:
        scene = (self.path or ROOT) / fixture
        return _wall([self.python, "-m", "impl", "render", str(scene), "-o", str(self.out)],
                     self.env(cache_dir), self.cwd)

    def import_numba(self) -> tuple[float, float]:
        return _wall([self.python, "-c", "import numba"], self.env(self.cache), self.cwd)

    def one_kernel(self) -> tuple[float, float]:
        """numba's floor: one trivial cached kernel called (the script in a folder of its own per
        tree, so each tree's interpreter keeps its own cache of it)."""
        script = self.work / f"one-kernel-{self.name}" / "one_kernel.py"
        if not script.exists():
            script.parent.mkdir()
            script.write_text(ONE_KERNEL)
        return _wall([self.python, str(script)], self.env(script.parent / "cache"), script.parent)


def measure(trees, repeat: int, cold_runs: int, work: Path) -> dict:
    for tree in trees:  # untimed: fills each tree's caches and its .pyc files
        tree.render(WARM_FIXTURE, tree.cache)
        tree.one_kernel()
    warm = {t.name: [] for t in trees}
    numba = {t.name: [] for t in trees}
    floor = {t.name: [] for t in trees}
    for _ in range(repeat):
        for tree in trees:
            numba[tree.name].append(tree.import_numba())
            floor[tree.name].append(tree.one_kernel())
            warm[tree.name].append(tree.render(WARM_FIXTURE, tree.cache))
    cold = {t.name: [] for t in trees}
    for i in range(cold_runs):
        for tree in trees:
            empty = work / f"cold-{tree.name}-{i}"
            empty.mkdir()
            cold[tree.name].append(tree.render(COLD_FIXTURE, empty))
            shutil.rmtree(empty, ignore_errors=True)
    med = statistics.median

    def figures(runs, anchors=None):
        wall, cpu = [r[0] for r in runs], [r[1] for r in runs]
        out = {"wall": med(wall) if runs else float("nan"), "cpu": med(cpu) if runs else float("nan")}
        if anchors is not None:
            out["wall_ratio"] = med(w / a[0] for w, a in zip(wall, anchors))
            out["cpu_ratio"] = med(c / a[1] for c, a in zip(cpu, anchors))
        return out

    return {t.name: {"numba": figures(numba[t.name]), "warm": figures(warm[t.name], numba[t.name]),
                     "floor": figures(floor[t.name], numba[t.name]),
                     "warm_floor": figures(warm[t.name], floor[t.name]), "cold": figures(cold[t.name])}
            for t in trees}


def _report(results, old_commit, repeat, cold_runs, load, installed=()) -> str:
    lines = ["# Process start-up (bench_startup.py)", "",
             f"{platform.node()}, python {platform.python_version()}, load average "
             f"{load[0]:.1f} -> {load[1]:.1f}; medians of {repeat} warm runs (alternated with "
             f"`python -c \"import numba\"`) and {cold_runs} cold runs per tree.", "",
             f"Warm: `python -m impl render {WARM_FIXTURE}` on a filled cache. Cold: `python -m impl "
             f"render {COLD_FIXTURE}` with an empty `NUMBA_CACHE_DIR` (fresh process).", "",
             "Wall and CPU (user + system of the process) seconds, medians; the ratios are medians of the "
             "per-run ratios to the `import numba` run next to it (the same interpreter's). numba's floor: "
             "a script that imports numba and calls one trivial `@njit(cache=True)` kernel from a filled "
             "cache (numba builds its registries before it loads any cached kernel), run next to them.", "",
             *[f"`installed-{k}`: the package installed for `{python}`, run outside the checkout."
               for k, python in enumerate(installed, 1)], *([""] if installed else []),
             "| tree | `import numba` wall / CPU | warm render wall / CPU | warm / import numba, wall | "
             "warm / import numba, CPU | numba's floor / import numba, wall | warm / numba's floor, wall | "
             "cold first render wall / CPU |", "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, r in results.items():
        n, w, f, c = r["numba"], r["warm"], r["floor"], r["cold"]
        cold = f"{c['wall']:.1f} / {c['cpu']:.1f}" if cold_runs else "not run"
        lines.append(f"| {name} | {n['wall']:.2f} / {n['cpu']:.2f} | {w['wall']:.2f} / {w['cpu']:.2f} | "
                     f"{w['wall_ratio']:.2f} | {w['cpu_ratio']:.2f} | {f['wall_ratio']:.2f} | "
                     f"{r['warm_floor']['wall_ratio']:.2f} | {cold} |")
    if "old" in results:
        new, old = results["this"], results["old"]
        cold = (f", cold first render wall {new['cold']['wall'] / old['cold']['wall']:.2f}x "
                f"(CPU {new['cold']['cpu'] / old['cold']['cpu']:.2f}x)" if cold_runs else "")
        lines += ["", f"Against `{old_commit}` (measured interleaved in the same run): warm wall "
                  f"{new['warm']['wall'] / old['warm']['wall']:.2f}x (CPU {new['warm']['cpu'] / old['warm']['cpu']:.2f}x)"
                  f"{cold}."]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", help="commit to measure side by side (a temporary git worktree)")
    parser.add_argument("--installed", metavar="PYTHON", action="append", default=[],
                        help="also measure the impl installed for this interpreter (e.g. a venv's "
                             "bin/python); repeatable")
    parser.add_argument("--repeat", type=int, default=7, help="warm runs per tree (default 7)")
    parser.add_argument("--cold", type=int, default=2, help="cold runs per tree (default 2)")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench-startup-"))
    trees = [Tree("this", ROOT, work)]
    old_path = work / "old"
    try:
        if args.old:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old_path),
                            args.old], check=True, capture_output=True)
            trees.append(Tree("old", old_path, work))
        trees += [Tree(f"installed-{k}", None, work, python) for k, python in enumerate(args.installed, 1)]
        load_before = os.getloadavg()[0]
        results = measure(trees, args.repeat, args.cold, work)
        text = _report(results, args.old, args.repeat, args.cold, (load_before, os.getloadavg()[0]),
                       args.installed)
    finally:
        if args.old and old_path.exists():
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old_path)],
                           capture_output=True)
        shutil.rmtree(work, ignore_errors=True)
    print(text)
    out = ROOT / "tests" / "benchmarks" / "results" / "startup.md"
    tmp = out.with_suffix(".md.tmp")
    tmp.write_text(text)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
