"""The ``project`` fixture of the harness tests: a throw-away pytester project whose harness
loads and renders scenes with the fakes of ``tests/builders.py`` (``FAKES``, ``FAKE_INI``).
The test modules that use it declare ``pytest_plugins = ["pytester"]``."""
from types import ModuleType

import pytest

# pytester's in-process runs drop modules first imported inside them; re-importing a
# nanobind extension (OpenImageIO) in one process aborts it, so import them here, once.
import flip_evaluator  # noqa: F401
import jinja2  # noqa: F401
import OpenImageIO  # noqa: F401
import scipy.special  # noqa: F401
import skimage.metrics  # noqa: F401

from builders import FAKE_INI, FAKES


@pytest.fixture
def project(pytester):
    """(pytester, the fakes module): an ini naming the fakes, a conftest loading the plugin,
    an empty ``scenes/`` folder."""
    pytester.makefile(".ini", pytest=FAKE_INI)
    pytester.makepyfile(conftest='pytest_plugins = ["reference.harness.plugin"]', fakes=FAKES)
    (pytester.path / "scenes").mkdir()
    fakes = ModuleType("fakes")
    exec(FAKES, fakes.__dict__)
    return pytester, fakes
