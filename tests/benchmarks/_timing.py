"""Timing helpers shared by the benchmark scripts ``tests/benchmarks/bench_*.py``.

Each helper calls ``fn`` once untimed (numba compilation, caches, first-touch page faults), then
times ``repeat`` calls with ``time.perf_counter``. The machine is shared: report ratios against
an anchor measured in the same run. The minimum is the figure least disturbed by other
processes; the median is the typical one. Import as ``from _timing import best_of`` (a bench
script's own folder is first on ``sys.path``).
"""

import statistics
import time

__all__ = ["call_times", "best_of", "median_of"]


def call_times(fn, repeat):
    """Wall times (seconds) of ``repeat`` calls of ``fn``, after one untimed warm-up call."""
    fn()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return times


def best_of(fn, repeat=5):
    """Minimum wall time of ``repeat`` calls (after a warm-up call)."""
    return min(call_times(fn, repeat))


def median_of(fn, repeat=5):
    """Median wall time of ``repeat`` calls (after a warm-up call)."""
    return statistics.median(call_times(fn, repeat))
