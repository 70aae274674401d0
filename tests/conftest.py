"""Test-suite wiring: the golden-image harness plugin (reference/harness/plugin.py) turns
every fixture in tests/scenes/ into golden tests and writes the reports in reports/.

Under xdist the controller makes one folder of compile locks for the run and hands it to its
workers, which compile each cached ``impl`` kernel once between them (``compile_once.py``)."""
import shutil
import tempfile
from pathlib import Path

import pytest

pytest_plugins = ["reference.harness.plugin"]

LOCK_DIR = "compile_lock_dir"


def _impl(module: str) -> bool:
    return module == "impl" or module.startswith("impl.")


def pytest_configure(config):
    workerinput = getattr(config, "workerinput", None)
    if workerinput is not None and LOCK_DIR in workerinput:
        import compile_once
        compile_once.install(Path(workerinput[LOCK_DIR]), _impl)


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node):
    """xdist controller, once per worker: the run's lock folder (made on first use)."""
    config = node.config
    if not hasattr(config, "_compile_lock_dir"):
        config._compile_lock_dir = tempfile.mkdtemp(prefix="mathprimer3d-compile-locks-")
    node.workerinput[LOCK_DIR] = config._compile_lock_dir


def pytest_unconfigure(config):
    folder = getattr(config, "_compile_lock_dir", None)
    if folder:
        shutil.rmtree(folder, ignore_errors=True)
