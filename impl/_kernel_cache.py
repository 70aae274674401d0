"""Numba's on-disk kernel cache, keyed on the source of the whole package.

Plain ``numba.njit(cache=True)`` stamps a cached kernel with the content of the one file that
defines it. A kernel that calls (and so inlines) a helper from another module, or reads a global
constant of another module (numba freezes globals at compile time), keeps its old machine code
after that other module changes: after a ``git pull`` the images are silently wrong until the
cache is deleted. :func:`install` puts locators in front of numba's own ones that, for functions
defined under ``impl/``, stamp the cache with a fingerprint of every ``.py`` file of the package
(:func:`source_fingerprint`): any change to any module recompiles every cached kernel once.

Where the cache lives (the same places numba uses, in numba's order of preference):
``$NUMBA_CACHE_DIR`` when set (a CI machine can keep that folder between runs), else the
``__pycache__`` folder next to each kernel module, else numba's user-wide cache folder.

The package's kernels are compiled with ``no_cfunc_wrapper=True``: numba otherwise builds, for
every compiled function, a C-callable wrapper that only a kernel passed as a first-class function
value would use (none is), a few milliseconds of each cold compile.
"""
from __future__ import annotations

import functools
import hashlib
import pickle
import os
from pathlib import Path

import numpy as np
from numba.core import caching

PACKAGE_DIR = Path(__file__).resolve().parent


def _numba_class(name: str):
    """A class of numba.core.caching by its current name (older numba: with a leading ``_``)."""
    return getattr(caching, name, None) or getattr(caching, "_" + name)


@functools.lru_cache(maxsize=None)
def source_fingerprint(package_dir: Path = PACKAGE_DIR) -> str:
    """SHA-256 over the relative path and bytes of every ``.py`` file under ``package_dir``
    (``__pycache__`` folders, which hold the cache itself, are not walked)."""
    files = []
    for folder, subfolders, names in os.walk(package_dir):
        subfolders[:] = [d for d in subfolders if d != "__pycache__"]
        rel = os.path.relpath(folder, package_dir).replace(os.sep, "/")
        files += [(name if rel == "." else f"{rel}/{name}", os.path.join(folder, name))
                  for name in names if name.endswith(".py")]
    digest = hashlib.sha256()
    for rel, path in sorted(files):
        digest.update(rel.encode())
        digest.update(b"\0")
        with open(path, "rb") as f:
            digest.update(f.read())
        digest.update(b"\0")
    return digest.hexdigest()


def _in_package(py_file: str) -> bool:
    try:
        return Path(py_file).resolve().is_relative_to(PACKAGE_DIR)
    except OSError:
        return False


class _PackageStampMixin:
    """A numba cache locator whose source stamp is the package's fingerprint, for impl only."""

    def get_source_stamp(self):
        return ("impl", source_fingerprint())

    @classmethod
    def from_function(cls, py_func, py_file):
        if not _in_package(py_file):
            return None
        return super().from_function(py_func, py_file)


class PackageUserProvidedLocator(_PackageStampMixin, _numba_class("UserProvidedCacheLocator")):
    """``$NUMBA_CACHE_DIR`` (numba's ``config.CACHE_DIR``), package-stamped."""


class PackageInTreeLocator(_PackageStampMixin, _numba_class("InTreeCacheLocator")):
    """``__pycache__`` next to the kernel's module, package-stamped."""


class PackageUserWideLocator(_PackageStampMixin, _numba_class("UserWideCacheLocator")):
    """Numba's user-wide cache folder (read-only checkouts), package-stamped."""


LOCATORS = (PackageUserProvidedLocator, PackageInTreeLocator, PackageUserWideLocator)


def _stale_when_unreadable(load_index):
    """numba's index loader, with an index that no longer unpickles read as stale (an empty
    index: every kernel recompiles once and the index is rewritten), as numba reads an index of
    another source stamp. numba unpickles the stamp together with the kernel signatures, and a
    signature names the classes of its named-tuple arguments: after a module defining one was
    renamed or removed (a ``git pull``), a kept cache folder raised ModuleNotFoundError."""
    @functools.wraps(load_index)
    def load(self):
        try:
            return load_index(self)
        except (ImportError, AttributeError, EOFError, pickle.UnpicklingError):
            return {}
    load.stale_when_unreadable = True
    return load


def install() -> None:
    """Put the package-stamped locators first in numba's list, and make an unreadable cache
    index stale instead of an error (idempotent).

    Must run before any ``cache=True`` kernel of the package is decorated: numba picks a
    function's locator when the decorator enables caching. ``impl/__init__.py`` calls it.
    """
    classes = _numba_class("CacheImpl")._locator_classes
    missing = [cls for cls in LOCATORS if cls not in classes]
    classes[:0] = missing
    index_file = _numba_class("IndexDataCacheFile")
    if not getattr(index_file._load_index, "stale_when_unreadable", False):
        index_file._load_index = _stale_when_unreadable(index_file._load_index)


def kernel_input(array, dtype=np.float64) -> np.ndarray:
    """``array`` as a compiled kernel's read-only input: C-contiguous, of ``dtype``, and flagged
    read-only (a view, no copy, when it already is contiguous of that dtype). One form at every
    kernel boundary gives each kernel one type specialisation (numba compiles a kernel again for
    each new combination of dtypes, layouts and read-only flags of its arguments), so a cold run
    compiles it once whether the array came from the scene loader (read-only) or was computed."""
    view = np.ascontiguousarray(array, dtype=dtype).view()
    view.flags.writeable = False
    return view
