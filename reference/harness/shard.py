"""Splitting a run across machines: ``--shard=K/N`` of the harness and ``python -m reference
render --shard K/N`` (shard K of N, 1-based).

The split is deterministic (the same files give the same shards on every machine) and balanced:
scenes are dealt, costliest first, to the shard with the least total cost so far (longest
processing time first; ties go to the lower shard, then by name). A scene's cost is what its
golden's ``meta.json`` recorded (the sum of ``timings_s``, Mitsuba's render time, which grows
with the same pixels, samples and triangles as impl's); a scene without that record counts as
the median recorded cost (1 when nothing is recorded). All passes of a scene stay on one shard,
so each shard renders a scene once. Tests that are not golden comparisons are split by a
stable hash of their node id.
"""
from __future__ import annotations

import json
import statistics
import zlib
from pathlib import Path


class ShardError(ValueError):
    """A malformed ``K/N``; the message names the value and the fix."""


def parse(spec: str, option: str = "--shard") -> tuple[int, int]:
    """``"K/N"`` -> ``(K, N)`` with ``1 <= K <= N``."""
    k, sep, n = str(spec).partition("/")
    try:
        k, n = int(k), int(n)
    except ValueError:
        k = n = 0
    if not sep or not 1 <= k <= n:
        raise ShardError(f"{option}: expected K/N with 1 <= K <= N (shard K of N), got {spec!r}; "
                         f"e.g. {option}=1/4 ... {option}=4/4 on four machines")
    return k, n


def recorded_cost(golden_dir: Path, name: str) -> float | None:
    """Seconds recorded in ``golden_dir/name/meta.json`` (``timings_s``), or None."""
    try:
        meta = json.loads((Path(golden_dir) / name / "meta.json").read_text())
        times = meta["timings_s"].values()
        cost = float(sum(t for t in times if isinstance(t, (int, float)) and not isinstance(t, bool)))
    except (OSError, ValueError, KeyError, AttributeError, TypeError):
        return None
    return cost if cost > 0 else None


def costs(names, golden_dir: Path) -> dict[str, float]:
    """Every scene's cost: recorded where known, else the median of the recorded ones."""
    known = {name: recorded_cost(golden_dir, name) for name in names}
    recorded = [c for c in known.values() if c is not None]
    fill = statistics.median(recorded) if recorded else 1.0
    return {name: (c if c is not None else fill) for name, c in known.items()}


def assign(cost: dict[str, float], n: int) -> dict[str, int]:
    """Scene -> shard (1..n), longest processing time first."""
    load = [0.0] * n
    out = {}
    for name in sorted(cost, key=lambda s: (-cost[s], s)):
        k = min(range(n), key=lambda i: (load[i], i))
        out[name] = k + 1
        load[k] += cost[name]
    return out


def select(names, golden_dir: Path, k: int, n: int) -> list[str]:
    """The scenes of shard ``k`` of ``n``, in their given order."""
    names = list(dict.fromkeys(names))
    shards = assign(costs(names, golden_dir), n)
    return [name for name in names if shards[name] == k]


def nodeid_in_shard(nodeid: str, k: int, n: int) -> bool:
    """Whether a test that is not a golden comparison belongs to shard ``k`` of ``n``."""
    return zlib.crc32(nodeid.encode()) % n == k - 1
