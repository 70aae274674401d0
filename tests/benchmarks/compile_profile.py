"""Where a test run's numba compiles go (issue 14 section 4), not collected by pytest.

A pytest plugin and its summary. Run the suite with it, an empty numba cache and a folder for its
records (every xdist worker writes one JSON file there when it finishes)::

    mkdir /tmp/nb /tmp/prof
    NUMBA_CACHE_DIR=/tmp/nb COMPILE_PROFILE_DIR=/tmp/prof PYTHONPATH=tests/benchmarks \\
        python -m pytest -n auto --dist loadgroup -p compile_profile
    python tests/benchmarks/compile_profile.py /tmp/prof

Each record holds, per compiled function (module.qualname), the compile CPU time exclusive of
the functions it compiled in turn (numba's ``numba:compile`` events, as
``bench_cold_compile.py --profile``), how many times it was compiled (type specialisations), and
the worker's whole CPU time. Subprocesses that tests start are not counted. The listener,
:class:`CompileTimes`, is also what ``bench_cold_compile.py --profile`` uses.
"""
from __future__ import annotations

import collections
import json
import os
import sys
import time
from pathlib import Path

from numba.core import event

ENV_VAR = "COMPILE_PROFILE_DIR"


class CompileTimes(event.Listener):
    """numba ``numba:compile`` listener: per function (module.qualname), the compile CPU seconds
    exclusive of the functions it compiled in turn, inclusive of them, and the compile count."""

    def __init__(self):
        self.exclusive, self.inclusive, self.count = (collections.Counter() for _ in range(3))
        self._stack = []

    def on_start(self, event):
        self._stack.append([time.process_time(), 0.0])

    def on_end(self, event):
        start, children = self._stack.pop()
        spent = time.process_time() - start
        if self._stack:
            self._stack[-1][1] += spent
        func = getattr(event.data["dispatcher"], "py_func", event.data["dispatcher"])
        name = f"{func.__module__}.{func.__qualname__}"
        self.exclusive[name] += spent - children
        self.inclusive[name] += spent
        self.count[name] += 1


_times = CompileTimes()


def pytest_configure(config):
    if not os.environ.get(ENV_VAR):
        raise SystemExit(f"compile_profile: set ${ENV_VAR} to the folder for its records")
    event.register("numba:compile", _times)


def pytest_unconfigure(config):
    folder = Path(os.environ[ENV_VAR])
    folder.mkdir(parents=True, exist_ok=True)
    record = {"exclusive": _times.exclusive, "count": _times.count, "process_cpu": time.process_time()}
    (folder / f"{os.getpid()}.json").write_text(json.dumps(record))


def summary(folder: Path, top: int = 25) -> str:
    """The records of ``folder`` as a Markdown table: per worker, then the costliest functions."""
    exclusive, count, lines = collections.Counter(), collections.Counter(), []
    lines += ["| process | compile CPU (s) | compiles | process CPU (s) |", "|---|---:|---:|---:|"]
    for path in sorted(folder.glob("*.json")):
        record = json.loads(path.read_text())
        exclusive.update(record["exclusive"])
        count.update(record["count"])
        lines.append(f"| {path.stem} | {sum(record['exclusive'].values()):.1f} | {sum(record['count'].values())} | "
                     f"{record['process_cpu']:.1f} |")
    lines += ["", f"All processes: {sum(exclusive.values()):.1f} s of compile CPU in {sum(count.values())} "
              f"compiles of {len(exclusive)} functions.", "",
              "| function | compile CPU (s) | compiles |", "|---|---:|---:|"]
    lines += [f"| {name} | {spent:.2f} | {count[name]} |" for name, spent in exclusive.most_common(top)]
    return "\n".join(lines)


if __name__ == "__main__":
    print(summary(Path(sys.argv[1])))
