"""tests/compile_once.py: two xdist workers that need one cached kernel at once compile it once
between them (the other loads it from the disk cache), and the kernel's result is unchanged."""
from __future__ import annotations

import json
import subprocess
import sys
import textwrap

from builders import subprocess_env

KERNEL = textwrap.dedent('''
    import numba

    @numba.njit(cache=True)
    def kernel(n):
        total = 0.0
        for i in range(n):
            total += (i % 7) * 0.5
        return total
''')

CHILD = textwrap.dedent('''
    import json, os, sys, time
    from pathlib import Path
    work = Path(sys.argv[1])                     # also this script's folder, so on sys.path
    if sys.argv[2] == "locked":
        import compile_once
        compile_once.install(work / "locks", lambda module: module == "lockdemo")
    import lockdemo
    (work / f"ready-{os.getpid()}").touch()
    while len(list(work.glob("ready-*"))) < 2:   # both children call the kernel at once
        time.sleep(0.005)
    value = lockdemo.kernel(1000)
    print(json.dumps({"value": value, "misses": sum(lockdemo.kernel.stats.cache_misses.values()),
                      "hits": sum(lockdemo.kernel.stats.cache_hits.values())}))
''')


def compile_in_two_processes(tmp_path, mode: str) -> list[dict]:
    work = tmp_path / mode
    work.mkdir()
    (work / "lockdemo.py").write_text(KERNEL)
    (work / "child.py").write_text(CHILD)
    env = subprocess_env(NUMBA_CACHE_DIR=str(work / "numba-cache"))
    children = [subprocess.Popen([sys.executable, str(work / "child.py"), str(work), mode],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
                for _ in range(2)]
    out = []
    for child in children:
        stdout, stderr = child.communicate(timeout=240)
        assert child.returncode == 0, stderr[-2000:]
        out.append(json.loads(stdout.strip().splitlines()[-1]))
    return out


def test_two_workers_compile_a_cached_kernel_once_and_agree(tmp_path):
    results = compile_in_two_processes(tmp_path, "locked")
    assert sorted(r["misses"] for r in results) == [0, 1], results   # one compiled, one loaded
    assert sorted(r["hits"] for r in results) == [0, 1], results
    assert {r["value"] for r in results} == {sum((i % 7) * 0.5 for i in range(1000))}
