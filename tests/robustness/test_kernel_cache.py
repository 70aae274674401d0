"""Numba's kernel cache is keyed on the whole package's source (impl._kernel_cache).

Plain ``cache=True`` stamps a cached kernel with its own file only, so a kernel that inlined a
helper from another module kept the old machine code after that module changed (a ``git pull``
gave silently wrong images). These tests copy the package into a temporary folder, add a kernel
module that calls a helper module, and run it in fresh processes with the cache in that folder.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import impl
from impl import _kernel_cache

PACKAGE = Path(impl.__file__).resolve().parent

KERNEL = """
import numba
from impl._probe_helper import value

@numba.njit(cache=True)
def probe():
    return value()
"""

RUN = """
from impl._probe_kernel import probe
print(probe(), probe.stats.cache_hits.get(probe.signatures[0], 0) if probe.signatures else 0)
"""


def _copy_package(tmp_path: Path) -> Path:
    target = tmp_path / "impl"
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    (target / "_probe_kernel.py").write_text(KERNEL)
    return target


def _run(tmp_path: Path, cache_dir: Path | None) -> tuple[int, int]:
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT")}
    env["PYTHONPATH"] = str(tmp_path)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = str(cache_dir)
    out = subprocess.run([sys.executable, "-B", "-c", RUN], env=env, cwd=tmp_path,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    value, hits = out.stdout.split()
    return int(value), int(hits)


def _helper(package: Path, value: int) -> None:
    (package / "_probe_helper.py").write_text(f"import numba\n\n@numba.njit\ndef value():\n    return {value}\n")


def test_changed_helper_module_recompiles_cached_kernel(tmp_path):
    package = _copy_package(tmp_path)
    _helper(package, 1)
    assert _run(tmp_path, None) == (1, 0)          # compiled, written to impl/__pycache__
    assert _run(tmp_path, None) == (1, 1)          # unchanged source: loaded from the cache
    _helper(package, 22)                            # only the helper's module changes
    assert _run(tmp_path, None) == (22, 0)         # plain cache=True would print "1 1" here
    assert _run(tmp_path, None) == (22, 1)


def test_numba_cache_dir_is_used_and_package_stamped(tmp_path):
    package = _copy_package(tmp_path)
    cache = tmp_path / "ci-cache"
    _helper(package, 3)
    assert _run(tmp_path, cache) == (3, 0)
    assert any(cache.rglob("*.nbi")), "NUMBA_CACHE_DIR holds the index"
    assert not any(package.rglob("*.nbi")), "nothing cached in the tree when NUMBA_CACHE_DIR is set"
    assert _run(tmp_path, cache) == (3, 1)
    _helper(package, 44)
    assert _run(tmp_path, cache) == (44, 0)


def test_fingerprint_covers_every_module(tmp_path):
    package = _copy_package(tmp_path)
    before = _kernel_cache.source_fingerprint(package)
    (package / "geometry" / "__init__.py").write_text("# changed\n")
    assert _kernel_cache.source_fingerprint.__wrapped__(package) != before


def test_locators_only_claim_the_package(tmp_path):
    outside = tmp_path / "elsewhere.py"
    outside.write_text("def f():\n    return 0\n")
    ns: dict = {}
    exec(compile(outside.read_text(), str(outside), "exec"), ns)
    for cls in _kernel_cache.LOCATORS:
        assert cls.from_function(ns["f"], str(outside)) is None


PAIR_KERNEL = """
import numba
from impl.{module} import Pair

@numba.njit(cache=True)
def probe(pair):
    return pair.a + pair.b
"""

PAIR_RUN = """
from impl._probe_kernel import Pair, probe
print(probe(Pair(2, 3)), probe.stats.cache_hits.get(probe.signatures[0], 0))
"""


def test_a_cache_naming_a_removed_module_is_stale_not_an_error(tmp_path):
    """A kept cache folder whose index names a class of a module that is gone (renamed by a
    ``git pull``) recompiles instead of raising ModuleNotFoundError."""
    package = _copy_package(tmp_path)
    pair = "from typing import NamedTuple\n\n\nclass Pair(NamedTuple):\n    a: int\n    b: int\n"
    (package / "_probe_pair.py").write_text(pair)
    (package / "_probe_kernel.py").write_text(PAIR_KERNEL.format(module="_probe_pair"))
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "NUMBA_DISABLE_JIT")}
    env.update(PYTHONPATH=str(tmp_path), NUMBA_CACHE_DIR=str(tmp_path / "cache"))

    def run():
        out = subprocess.run([sys.executable, "-B", "-c", PAIR_RUN], env=env, cwd=tmp_path, capture_output=True,
                             text=True, timeout=300)
        assert out.returncode == 0, out.stderr[-2000:]
        return out.stdout.split()

    assert run() == ["5", "0"]
    assert run() == ["5", "1"]                       # cached
    (package / "_probe_pair.py").rename(package / "_probe_pairs.py")
    (package / "_probe_kernel.py").write_text(PAIR_KERNEL.format(module="_probe_pairs"))
    assert run() == ["5", "0"]                       # recompiled, no ModuleNotFoundError
    assert run() == ["5", "1"]

