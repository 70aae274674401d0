"""Post-transform vertex cache (14.1.4): FIFO simulation and triangle reordering.

The book leaves the replacement policy open; FIFO (the usual hardware model) is simulated.
ACMR = vertices sent (cache misses) per triangle; it can drop below 1 on a well-ordered
grid. The reordering is Forsyth's linear-speed vertex cache optimisation (a greedy
score of cache position and remaining valence), in the spirit of ref [14] (Hoppe).
"""

from dataclasses import dataclass

import numba
import numpy as np


@dataclass(frozen=True)
class CacheStats:
    misses: int           # vertices sent to the GPU
    triangles: int

    @property
    def acmr(self) -> float:
        """Average cache miss ratio: vertices sent per triangle."""
        return self.misses / self.triangles if self.triangles else 0.0


@numba.njit(cache=True, no_cfunc_wrapper=True)
def _fifo_misses(flat, vertex_count, cache_size):
    inserted = np.full(vertex_count, -(1 << 60), dtype=np.int64)
    misses = 0
    for v in flat:
        # In a FIFO, a vertex is still cached iff fewer than cache_size misses followed it.
        if misses - inserted[v] > cache_size:
            inserted[v] = misses
            misses += 1
    return misses


def simulate_fifo_cache(indices, cache_size=16) -> CacheStats:
    """Count cache misses of drawing ``indices`` in order through a FIFO of ``cache_size``."""
    indices = np.asarray(indices)
    if indices.ndim != 2 or indices.shape[1] != 3:
        raise ValueError(f"indices: expected shape (F, 3), got {indices.shape}")
    if not isinstance(cache_size, (int, np.integer)) or cache_size < 1:
        raise ValueError(f"cache_size: expected an integer >= 1, got {cache_size!r}")
    flat = np.ascontiguousarray(indices.ravel(), dtype=np.int64)
    count = int(flat.max()) + 1 if flat.size else 0
    return CacheStats(int(_fifo_misses(flat, count, cache_size)), len(indices))


@numba.njit(cache=True, no_cfunc_wrapper=True)
def _vertex_score(position, remaining, cache_size):
    if remaining == 0:
        return -1.0
    score = 0.0
    if position >= 0:
        score = 0.75 if position < 3 else (1.0 - (position - 3) / (cache_size - 3)) ** 1.5
    return score + 2.0 / np.sqrt(remaining)


@numba.njit(cache=True, no_cfunc_wrapper=True)
def _forsyth_order(indices, vertex_count, cache_size):
    triangles = indices.shape[0]
    valence = np.zeros(vertex_count, dtype=np.int64)
    for t in range(triangles):
        for k in range(3):
            valence[indices[t, k]] += 1
    offsets = np.zeros(vertex_count + 1, dtype=np.int64)
    offsets[1:] = np.cumsum(valence)
    adjacent = np.empty(3 * triangles, dtype=np.int64)
    fill = offsets[:-1].copy()
    for t in range(triangles):
        for k in range(3):
            v = indices[t, k]
            adjacent[fill[v]] = t
            fill[v] += 1
    remaining = valence.copy()
    position = np.full(vertex_count, -1, dtype=np.int64)
    vertex_score = np.empty(vertex_count)
    for v in range(vertex_count):
        vertex_score[v] = _vertex_score(-1, remaining[v], cache_size)
    best, best_score = -1, -np.inf
    for t in range(triangles):
        score = vertex_score[indices[t, 0]] + vertex_score[indices[t, 1]] + vertex_score[indices[t, 2]]
        if score > best_score:
            best, best_score = t, score
    emitted = np.zeros(triangles, dtype=np.bool_)
    slots = cache_size + 3                  # room for the 3 new vertices before eviction
    cache = np.full(slots, -1, dtype=np.int64)
    staged = np.full(slots, -1, dtype=np.int64)
    order = np.empty(triangles, dtype=np.int64)
    scan = 0
    for n in range(triangles):
        if best < 0:                        # nothing live in the cache: next unused triangle
            while emitted[scan]:
                scan += 1
            best = scan
        emitted[best] = True
        order[n] = best
        a, b, c = indices[best, 0], indices[best, 1], indices[best, 2]
        staged[:] = -1
        staged[0], staged[1], staged[2] = a, b, c
        m = 3
        for i in range(slots):
            v = cache[i]
            if v >= 0 and v != a and v != b and v != c and m < slots:
                staged[m] = v
                m += 1
        for k in range(3):
            remaining[indices[best, k]] -= 1
        for i in range(slots):
            v = staged[i]
            if v >= 0:
                position[v] = i if i < cache_size else -1
                vertex_score[v] = _vertex_score(position[v], remaining[v], cache_size)
        best, best_score = -1, -np.inf
        for i in range(cache_size):
            v = staged[i]
            if v < 0:
                continue
            for j in range(offsets[v], offsets[v + 1]):
                t = adjacent[j]
                if emitted[t]:
                    continue
                score = vertex_score[indices[t, 0]] + vertex_score[indices[t, 1]] + vertex_score[indices[t, 2]]
                if score > best_score:
                    best, best_score = t, score
        cache[:] = -1
        cache[:cache_size] = staged[:cache_size]
    return order


def optimize_triangle_order(indices, cache_size=32):
    """Reorder triangles (Forsyth) so that shared vertices are drawn close together.

    Returns the permuted ``(F, 3) int32`` list (each triangle keeps its vertex order). The
    modelled cache is LRU of ``cache_size`` (>= 4); it also lowers FIFO miss counts.
    """
    indices = np.asarray(indices)
    if indices.ndim != 2 or indices.shape[1] != 3:
        raise ValueError(f"indices: expected shape (F, 3), got {indices.shape}")
    if not isinstance(cache_size, (int, np.integer)) or cache_size < 4:
        raise ValueError(f"cache_size: expected an integer >= 4, got {cache_size!r}")
    flat = np.ascontiguousarray(indices, dtype=np.int64)
    count = int(flat.max()) + 1 if flat.size else 0
    order = _forsyth_order(flat, count, cache_size)
    return np.ascontiguousarray(indices[order], dtype=np.int32)
