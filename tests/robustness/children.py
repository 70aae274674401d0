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


BATCH = r'''
import json, os, runpy, sys, traceback
module, cases, out = sys.argv[1], json.loads(sys.argv[2]), sys.argv[3]
results = []
for k, argv in enumerate(cases):
    path = f"{out}.{k}"
    sys.stdout.flush(); sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
    os.dup2(fd, 1); os.dup2(fd, 2)
    sys.argv = [module, *argv]
    try:
        runpy.run_module(module, run_name="__main__", alter_sys=True)
        code = 0
    except SystemExit as exc:
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    except BaseException:
        traceback.print_exc()
        code = 1
    sys.stdout.flush(); sys.stderr.flush()
    os.dup2(saved[0], 1); os.dup2(saved[1], 2)
    for f in (fd, *saved):
        os.close(f)
    with open(path, encoding="utf-8", errors="replace") as f:
        results.append({"code": code, "output": f.read()})
with open(out, "w") as f:
    json.dump(results, f)
'''


def run_module_batch(module: str, cases: list[list], workdir: Path) -> list[dict]:
    """``python -m MODULE ARGS`` for each ``ARGS`` of ``cases``, executed exactly as ``-m`` does
    (``runpy``) one after the other in ONE child under the memory limit, so the imports are paid
    once; each case's stdout and stderr (file descriptors 1 and 2, so a native library's prints
    are caught too) and exit status come back as ``{"code", "output"}``. A native crash kills the
    child and fails here."""
    import json
    out = workdir / f"batch-{module}.json"
    proc = run_child(["-c", BATCH, module, json.dumps([[str(a) for a in c] for c in cases]), out])
    assert proc.returncode == 0, proc.stderr[-3000:]
    results = json.loads(out.read_text())
    assert len(results) == len(cases)
    for result in results:
        assert "Traceback" not in result["output"], result["output"][-3000:]
    return results
