"""One compilation of each cached numba kernel per test run, however many xdist workers need it.

With an empty numba cache (a fresh clone, a CI machine) every xdist worker compiles every kernel
it calls: two workers that start on two renders compile the same render kernels at the same time,
each into the same on-disk cache, and one of the two copies is wasted work (about 12 s of CPU
for the render kernels alone). :func:`install` makes numba's ``Dispatcher.compile`` take an
inter-process lock per kernel (``fcntl.flock`` on a file named after the kernel in a folder the
workers of one run share) before it looks in the disk cache: the first worker compiles and saves
the kernel, a second one that wants it meanwhile waits and then loads it from the cache.

Only kernels with ``cache=True`` that ``owns`` accepts are locked (the others have no disk cache
to share). The lock is taken inside numba's own process-wide compiler lock, so two threads of
one process never wait on each other's file lock, and a kernel already being compiled by this
process (recursion, or typing a caller) is not locked again. A wait longer than
:data:`WAIT_SECONDS` gives up and compiles anyway: never a deadlock, at worst the old cost.
Nothing about the compiled code changes: the worker that waited loads the very entry numba
itself wrote.
"""
from __future__ import annotations

import fcntl
import hashlib
import os
import time
from pathlib import Path
from typing import Callable

#: How long a worker waits for another one's compilation before compiling the kernel itself.
WAIT_SECONDS = 300.0

_held: set[str] = set()


def _key(dispatcher) -> str:
    func = dispatcher.py_func
    return f"{func.__module__}.{func.__qualname__}"


def _acquire(path: Path, timeout: float) -> int | None:
    """An open fd holding an exclusive flock on ``path``, or None after ``timeout`` seconds."""
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o600)
    deadline = time.monotonic() + timeout
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except BlockingIOError:
            if time.monotonic() >= deadline:
                os.close(fd)
                return None
            time.sleep(0.02)


def install(lock_dir: Path, owns: Callable[[str], bool], timeout: float = WAIT_SECONDS) -> None:
    """Lock each compilation of a cached kernel whose module name ``owns`` accepts on a file in
    ``lock_dir`` (created if missing). Idempotent within a process."""
    from numba.core import caching, sigutils
    from numba.core.compiler_lock import global_compiler_lock
    from numba.core.dispatcher import Dispatcher

    if getattr(Dispatcher.compile, "_compile_once", False):
        return
    lock_dir.mkdir(parents=True, exist_ok=True)
    original = Dispatcher.compile

    def compile(self, sig):
        with global_compiler_lock:
            key = _key(self)
            args, _ = sigutils.normalize_signature(sig)
            if (key in _held or tuple(args) in self.overloads
                    or isinstance(self._cache, caching.NullCache)
                    or not owns(self.py_func.__module__)):
                return original(self, sig)
            name = hashlib.sha1(key.encode()).hexdigest()[:20] + ".lock"
            fd = _acquire(lock_dir / name, timeout)
            _held.add(key)
            try:
                return original(self, sig)
            finally:
                _held.discard(key)
                if fd is not None:
                    os.close(fd)              # closing the fd releases the flock

    compile._compile_once = True
    Dispatcher.compile = compile
