"""Run a snippet of Python in a child process under a memory limit (RLIMIT_AS) and a timeout,
so that a native crash, a runaway allocation or a hang fails one test instead of the session."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MEMORY_LIMIT = 3 << 30          # bytes of address space (numba and OpenImageIO need ~1.5 GB mapped)
TIMEOUT = 60                    # seconds


def run_isolated(code: str, *, memory: int = MEMORY_LIMIT, timeout: float = TIMEOUT,
                 env: dict | None = None) -> subprocess.CompletedProcess:
    """``code`` in a fresh interpreter that imports this checkout's ``impl``."""
    prelude = f"import resource\nresource.setrlimit(resource.RLIMIT_AS, ({memory}, {memory}))\n"
    child_env = {**os.environ, "PYTHONPATH": str(REPO), **(env or {})}
    return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True,
                          timeout=timeout, env=child_env, cwd=REPO)


def one_clean_line(result: subprocess.CompletedProcess) -> str:
    """The child's single output line; asserts exit 0 (no crash), no traceback, one line."""
    assert result.returncode == 0, f"child died (rc {result.returncode}): {result.stderr[-2000:]}"
    assert "Traceback" not in result.stderr, result.stderr[-2000:]
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1, result.stdout
    return lines[0]
