"""How many threads a render uses: the ``threads`` argument of :func:`impl.render.render`, else
the environment variable ``IMPL_THREADS``, else 1 (one thread: the single-threaded kernels).

With N > 1 the opaque rasterisation splits the sample rows into interleaved bands drawn by N
threads, each drawing only the triangles binned to its bands (:mod:`impl.render.row_bands`),
and the frame packing, the vertex transform, the buffer clearing, the dense shading and the
vertex lighting split their triangles, vertices, rows, samples and points into runs; every
sample and point is computed by the same code from the same inputs, so the image and the
G-buffer are bit-identical to the single-threaded ones. Small frames stay on one thread (below
``PARALLEL_MIN_*``, handing work to threads costs more than it saves). The threads are Python
threads of one shared pool running numba kernels compiled with ``nogil=True`` (and numpy,
which releases the GIL in its loops).
"""
from __future__ import annotations

import numbers
import os
import threading
from concurrent.futures import ThreadPoolExecutor

__all__ = ["ENV_VAR", "PARALLEL_MIN_POINTS", "PARALLEL_MIN_SAMPLES", "PARALLEL_MIN_TRIANGLES", "executor",
           "resolve_threads", "runs", "worth_threads"]

ENV_VAR = "IMPL_THREADS"
#: a pass uses several threads from this many triangles (rasterising), samples (rasterising,
#: shading) or points (vertex lighting) on
PARALLEL_MIN_TRIANGLES = 4096
PARALLEL_MIN_SAMPLES = 256 * 256
PARALLEL_MIN_POINTS = 4096


def resolve_threads(threads=None) -> int:
    """The thread count to use: ``threads`` if given, else ``$IMPL_THREADS``, else 1."""
    source = "threads"
    if threads is None:
        raw = os.environ.get(ENV_VAR, "").strip()
        if not raw:
            return 1
        source, threads = f"${ENV_VAR}", raw
        try:
            threads = int(raw)
        except ValueError:
            threads = raw
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral) or threads < 1:
        raise ValueError(f"render: expected {source} a whole number >= 1 (1 = single-threaded), got "
                         f"{threads!r}; e.g. {ENV_VAR}=2 for both cores of a 2-core machine")
    return int(threads)


def worth_threads(threads: int, triangles: int = 0, samples: int = 0, points: int = 0) -> bool:
    """Whether a pass of this size runs on ``threads`` > 1 threads (see ``PARALLEL_MIN_*``)."""
    return threads > 1 and (triangles >= PARALLEL_MIN_TRIANGLES or samples >= PARALLEL_MIN_SAMPLES
                            or points >= PARALLEL_MIN_POINTS)


def runs(n: int, parts: int) -> list[tuple[int, int]]:
    """``n`` items split into ``parts`` contiguous runs [lo, hi), in order, sizes within one."""
    return [(p * n // parts, (p + 1) * n // parts) for p in range(parts)]


def executor(threads: int) -> ThreadPoolExecutor:
    """A shared pool of at least ``threads`` worker threads (grown on demand, kept for the
    process) that runs the GIL-free kernels."""
    global _POOL, _POOL_SIZE
    with _POOL_LOCK:
        if _POOL is None or _POOL_SIZE < threads:
            _POOL, _POOL_SIZE = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="impl-render"), threads
        return _POOL


_POOL: ThreadPoolExecutor | None = None
_POOL_SIZE = 0
_POOL_LOCK = threading.Lock()
