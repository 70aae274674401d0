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


@numba.njit(cache=True)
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


def _vertex_score(position, remaining, cache_size):
    if remaining == 0:
        return -1.0
    score = 0.0
    if position >= 0:
        score = 0.75 if position < 3 else (1.0 - (position - 3) / (cache_size - 3)) ** 1.5
    return score + 2.0 * remaining ** -0.5


def optimize_triangle_order(indices, cache_size=32):
    """Reorder triangles (Forsyth) so that shared vertices are drawn close together.

    Returns the permuted ``(F, 3) int32`` list (each triangle keeps its vertex order). The
    modelled cache is LRU of ``cache_size``; it also lowers FIFO miss counts.
    """
    indices = np.asarray(indices)
    if indices.ndim != 2 or indices.shape[1] != 3:
        raise ValueError(f"indices: expected shape (F, 3), got {indices.shape}")
    count = int(indices.max()) + 1 if indices.size else 0
    triangles_of = [[] for _ in range(count)]
    for t, tri in enumerate(indices.tolist()):
        for v in tri:
            triangles_of[v].append(t)
    remaining = np.array([len(ts) for ts in triangles_of])
    position = np.full(count, -1)
    vertex_score = np.array([_vertex_score(-1, r, cache_size) for r in remaining])
    triangle_score = vertex_score[indices].sum(1)
    emitted = np.zeros(len(indices), dtype=bool)
    order, cache, scan = [], [], 0
    best = int(np.argmax(triangle_score)) if len(indices) else -1
    while len(order) < len(indices):
        if best < 0:
            while emitted[scan]:
                scan += 1
            best = scan
        emitted[best] = True
        order.append(best)
        tri = indices[best].tolist()
        for v in tri:
            remaining[v] -= 1
            triangles_of[v].remove(best)
        cache = tri + [v for v in cache if v not in tri]
        evicted, cache = cache[cache_size:], cache[:cache_size]
        for v in evicted:
            position[v] = -1
        touched = set(cache) | set(evicted)
        for k, v in enumerate(cache):
            position[v] = k
        for v in touched:
            vertex_score[v] = _vertex_score(position[v], remaining[v], cache_size)
        best, best_score = -1, -np.inf
        for v in touched:
            for t in triangles_of[v]:
                score = vertex_score[indices[t]].sum()
                triangle_score[t] = score
                if v in cache and score > best_score:
                    best, best_score = t, score
    return np.ascontiguousarray(indices[np.array(order, dtype=np.int64)], dtype=np.int32)
