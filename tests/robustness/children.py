"""Running the command lines as child processes, as a user would: under an address-space
limit and a timeout, asserting no native crash and no traceback."""
from __future__ import annotations

import os
import resource
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MEMORY_LIMIT = 3 << 30      # bytes of address space per child: numba and Mitsuba's LLVM fit in 2 GiB
TIMEOUT = 120               # seconds per child; the slowest here takes under 10


def run_child(args, cwd=REPO, timeout=TIMEOUT) -> subprocess.CompletedProcess:
    """``python ARGS`` under the memory limit; asserts it neither crashed natively (a signal)
    nor printed a traceback."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    proc = subprocess.run([sys.executable, *map(str, args)], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout, preexec_fn=limit)
    assert proc.returncode >= 0, f"killed by signal {-proc.returncode}: {proc.stderr[-3000:]}"
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr[-3000:]
    return proc


def parallel(fn, items, workers=4):
    with ThreadPoolExecutor(workers) as pool:
        return list(pool.map(fn, items))


def error_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("error:")]
