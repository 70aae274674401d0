"""Triangle strips and fans (14.1.5, 14.1.6) converted to and from indexed triangle lists.

Strip rule: vertices k, k+1, k+2 form triangle k; the winding alternates, so every odd
(0-based) triangle is emitted as (s[k+1], s[k], s[k+2]) to make all of them clockwise
(fig. 14.3). Degenerate triangles (a vertex repeated) join strips and are dropped (fig.
14.5); the parity stays by position, also for triangles skipped by a "don't draw" flag
(fig. 14.6; the printed CW on row 8 is an erratum: row 8 is odd, i.e. CCW-listed).
"""

import numpy as np

from .topology import repeats_a_vertex


def _as_index_vector(name, value):
    array = np.asarray(value)
    if array.ndim != 1 or (array.size and not np.issubdtype(array.dtype, np.integer)):
        raise ValueError(f"{name}: expected a 1-D sequence of vertex indices, got shape {array.shape}, "
                         f"dtype {array.dtype}")
    return array.astype(np.int64)


def _as_triangles(indices):
    array = np.asarray(indices)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"indices: expected shape (F, 3), got {array.shape}")
    return array.astype(np.int64)


def strip_triangles_all(strip, parity=0):
    """Every triangle of a strip, parity-corrected, degenerate ones included ``(N-2, 3)``.

    ``parity=1`` is for platforms that let the first triangle be counter-clockwise-listed.
    """
    s = _as_index_vector("strip", strip)
    if parity not in (0, 1):
        raise ValueError(f"parity: expected 0 (first triangle clockwise) or 1, got {parity!r}")
    if len(s) < 3:
        return np.zeros((0, 3), dtype=np.int32)
    k = np.arange(len(s) - 2)
    odd = (k % 2 == 1 - parity)
    first = np.where(odd, s[k + 1], s[k])
    second = np.where(odd, s[k], s[k + 1])
    return np.stack([first, second, s[k + 2]], 1).astype(np.int32)


def strip_to_triangles(strip, skip=None, parity=0):
    """Decode a strip into clockwise triangles ``(F, 3) int32`` (swap/parity rule),
    dropping degenerate joins; ``skip`` (bool per strip vertex) is the "don't draw" flag:
    the triangle that ends on a flagged vertex is not drawn (fig. 14.6)."""
    triangles = strip_triangles_all(strip, parity)
    keep = ~repeats_a_vertex(triangles)
    if skip is not None:
        skip = np.asarray(skip, dtype=bool)
        if skip.shape != (len(triangles) + 2,):
            raise ValueError(f"skip: expected one flag per strip vertex ({len(triangles) + 2}), got {skip.shape}")
        keep &= ~skip[2:]
    return triangles[keep]


def _directed_edge_table(triangles):
    table = {}
    for t, (a, b, c) in enumerate(triangles):
        for p, q, r in ((a, b, c), (b, c, a), (c, a, b)):
            table.setdefault((int(p), int(q)), []).append((t, int(r)))
    return table


def triangles_to_strips(indices):
    """Greedy stripification: a list of strips (int32 arrays), each decoding (with
    :func:`strip_to_triangles`) to its triangles with the same orientation. A mesh of t
    triangles in s strips sends t + 2s vertices (14.1.5). Degenerate input triangles are
    dropped (a strip cannot carry them)."""
    triangles = _as_triangles(indices)
    triangles = triangles[~repeats_a_vertex(triangles)]
    table = _directed_edge_table(triangles)
    used = np.zeros(len(triangles), dtype=bool)

    def next_triangle(p, q):
        for t, r in table.get((p, q), ()):
            if not used[t]:
                return t, r
        return None

    strips = []
    for start in range(len(triangles)):
        if used[start]:
            continue
        a, b, c = (int(x) for x in triangles[start])
        # Rotate the first triangle so that the strip can continue across its last edge.
        rotations = [(a, b, c), (b, c, a), (c, a, b)]
        used[start] = True
        best = max(rotations, key=lambda r: next_triangle(r[2], r[1]) is not None)
        strip = list(best)
        while True:
            k = len(strip) - 2                      # position of the next triangle
            p, q = strip[-2], strip[-1]
            found = next_triangle(q, p) if k % 2 == 1 else next_triangle(p, q)
            if found is None:
                break
            used[found[0]] = True
            strip.append(found[1])
        strips.append(np.array(strip, dtype=np.int32))
    return strips


def join_strips(strips):
    """Join strips into one with degenerate triangles: ``..., a_last, a_last, b_first,
    b_first, ...`` (4 degenerates), plus one more ``a_last`` when b would start on the
    odd parity (the "swap", 5 degenerates) (figs. 14.4, 14.5)."""
    joined = []
    for strip in strips:
        strip = _as_index_vector("strip", strip).tolist()
        if not strip:
            continue
        if joined:
            joined.append(joined[-1])
            if len(joined) % 2 == 0:                # b_first (2nd copy) would sit at an odd start
                joined.append(joined[-1])
            joined.append(strip[0])
        joined.extend(strip)
    return np.array(joined, dtype=np.int32)


def triangles_to_strip(indices):
    """One strip for the whole list (greedy strips joined by degenerates)."""
    return join_strips(triangles_to_strips(indices))


def fan_to_triangles(fan):
    """Fan (14.1.6, fig. 14.7): triangles (f0, f[k+1], f[k+2]) share the first vertex;
    n + 2 vertices give n triangles, all with the same winding."""
    f = _as_index_vector("fan", fan)
    if len(f) < 3:
        return np.zeros((0, 3), dtype=np.int32)
    k = np.arange(len(f) - 2)
    return np.stack([np.full_like(k, f[0]), f[k + 1], f[k + 2]], 1).astype(np.int32)


def triangles_to_fan(indices):
    """The fan ``[centre, a, b, c, ...]`` of triangles that all share one vertex and follow
    each other around it (each (centre, x, y) up to rotation); ``ValueError`` otherwise."""
    triangles = _as_triangles(indices)
    if len(triangles) == 0:
        return np.zeros(0, dtype=np.int32)
    common = set(triangles[0].tolist())
    for t in triangles[1:]:
        common &= set(t.tolist())
    if not common:
        raise ValueError("triangles_to_fan: expected triangles sharing one vertex, got none shared by all")
    for centre in sorted(common):
        rolled = [np.roll(t, -int(np.flatnonzero(t == centre)[0])) for t in triangles]
        step = {int(t[1]): int(t[2]) for t in rolled}
        if len(step) != len(rolled):
            continue
        starts = set(step) - set(step.values())
        start = starts.pop() if starts else int(rolled[0][1])
        fan = [centre, start]
        while fan[-1] in step and len(fan) < len(rolled) + 2:
            fan.append(step[fan[-1]])
        if len(fan) == len(rolled) + 2:
            return np.array(fan, dtype=np.int32)
    raise ValueError("triangles_to_fan: the triangles around the shared vertex do not form one "
                     "consecutive fan; split them into several fans or use a strip")
