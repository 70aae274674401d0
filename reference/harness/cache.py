"""The harness's one cache: the last few results of an expensive step (loading a scene, rendering
it, reading its golden), least recently used dropped first, with the seconds its misses took."""
from __future__ import annotations

import time
from collections import OrderedDict
from typing import Callable, Hashable

#: Scenes, renders and goldens kept per worker; a scene's passes are adjacent in the
#: collection, so a small cache gives one load/render/read per scene and bounded memory.
CACHE_SIZE = 4


class TimedCache:
    """``cache(key, *args)`` returns ``(compute(*args), seconds)`` -- computed on the first call
    for ``key`` (``seconds`` it took; also when ``compute`` raises, which caches nothing) and
    kept for the next calls (``seconds`` 0.0) while it is among the ``size`` most recently used
    keys. :attr:`seconds` sums every miss."""

    def __init__(self, compute: Callable, size: int = CACHE_SIZE):
        if size < 1:
            raise ValueError(f"TimedCache: expected a size >= 1, got {size}")
        self.compute, self.size = compute, size
        self.values: OrderedDict = OrderedDict()
        self.seconds = 0.0

    def __call__(self, key: Hashable, *args):
        if key in self.values:
            self.values.move_to_end(key)
            return self.values[key], 0.0
        t = time.perf_counter()
        try:
            value = self.compute(*args)
        finally:
            dt = time.perf_counter() - t
            self.seconds += dt
        self.values[key] = value
        while len(self.values) > self.size:
            self.values.popitem(last=False)
        return value, dt

    def __contains__(self, key: Hashable) -> bool:
        return key in self.values
