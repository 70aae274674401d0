"""The index's one row per scene: what failed, how badly, since when.

A scene's row folds its passes (scene x pass records) into the worst status, the worst gate
over all passes written as "metric value / threshold (ratio)", and since when it fails, from
the run history (:mod:`.history`). The ratio is ``1 - headroom`` = (value - best) /
(threshold - best): the share of the allowed error the value uses (``value / threshold`` for a
gate whose perfect value is 0), so > 1 fails and 2 means twice the allowed error. Rows come
failures first (fail / error, then stale / missing, then passes), the worst ratio first,
in pages of :data:`PAGE_SIZE` scenes (``index.html``, ``index-2.html``, ...), so the index
loads as fast with 10,000 scenes as with 100.
"""
from __future__ import annotations

import math

from . import history
from .records import GoldenRecord

#: Worst first: a scene shows the first of these that any of its passes has.
SEVERITY = ("error", "fail", "stale", "missing", "pass")
#: Scenes per index page: the load time of a page grows faster than its rows (one page of
#: 10,000 scenes took over a minute in headless Chromium, one of 200 0.7 s, one of 30 0.08 s on
#: a loaded machine; tests/benchmarks/bench_report_index.py), so the index is paged.
PAGE_SIZE = 100
#: The index's groups, in order: 0 failing, 1 needs a golden, 2 passing.
GROUP = {"error": 0, "fail": 0, "stale": 1, "missing": 1, "pass": 2}


def ratio(gate: dict) -> float:
    """(value - best) / (threshold - best) of a gating gate = 1 - headroom (inf for a
    non-finite value, nan for a gate disabled by the fixture)."""
    h = gate.get("headroom")
    if gate.get("threshold") is None or not isinstance(h, (int, float)) or math.isnan(h):
        return math.nan
    return 1.0 - h


def worst_gate(records: list[GoldenRecord]) -> dict | None:
    """The gating gate with the least headroom over the scene's passes, with its pass and
    ratio; None when no pass has a gating gate (missing golden, error)."""
    best = None
    for r in records:
        for g in r.gates:
            q = ratio(g)
            if math.isnan(q):
                continue
            if best is None or q > best["ratio"]:
                best = dict(g, ratio=q, **{"pass": r.pass_name})
    return best


def since(records: list[GoldenRecord]) -> dict:
    """Since when: ``text`` and a ``kind`` for the colour: "new failure", "failing since T",
    "newly passing", "new" (no earlier verdict) or ""; ``moves`` counts gates whose headroom
    moved since the last run."""
    infos = [(r.status, r.since_last or {}) for r in records]
    changes = {i.get("change") for _, i in infos}
    moves = sum(len(i.get("moves") or []) for _, i in infos)
    if "newly failing" in changes:
        text, kind = "new failure", "new-failure"
    elif "still failing" in changes:
        starts = sorted(i["failing_since"] for _, i in infos
                        if i.get("change") == "still failing" and i.get("failing_since"))
        text, kind = (f"failing since {starts[0]}" if starts else "still failing"), "still-failing"
    elif "newly passing" in changes and all(st == "pass" for st, _ in infos):
        text, kind = "newly passing", "newly-passing"
    elif changes == {"new"}:
        text, kind = "new", "new"
    else:
        text, kind = "", ""
    return {"text": text, "kind": kind, "moves": moves}


def scene_rows(records: list[GoldenRecord]) -> list[dict]:
    """One row per scene, failures first (see the module docstring)."""
    by_scene: dict[str, list[GoldenRecord]] = {}
    for r in records:
        by_scene.setdefault(r.scene, []).append(r)
    rows = []
    for name, recs in by_scene.items():
        status = min((r.status for r in recs), key=SEVERITY.index)
        worst = worst_gate(recs)
        first = min(recs, key=lambda r: SEVERITY.index(r.status))
        thumb = next((r for r in [first, *recs] if r.images.get("impl")), None)
        rows.append({"scene": name, "chapter": recs[0].chapter, "status": status,
                     "group": GROUP.get(status, 0), "passes": recs, "worst": worst,
                     "message": "" if worst else (first.message or "").strip().split("\n")[0],
                     "near": any(r.near_threshold for r in recs),
                     "since": since(recs), "changed": any(history.changed(r) for r in recs),
                     "thumb": thumb})
    rows.sort(key=lambda row: (row["group"], -_sortable(row["worst"]), row["scene"]))
    return rows


def _sortable(worst: dict | None) -> float:
    if worst is None:
        return math.inf                 # no gate (error, missing): first in its group
    q = worst["ratio"]
    return 1e308 if math.isinf(q) else q


def page_name(number: int) -> str:
    """The file of index page ``number`` (1-based): index.html, index-2.html, ..."""
    return "index.html" if number == 1 else f"index-{number}.html"


def summary(rows: list[dict]) -> dict:
    """The index's headline counts, over all pages."""
    failing = [r for r in rows if r["group"] == 0]
    return {"scenes": len(rows), "failing": len(failing),
            "new_failures": sum(1 for r in failing if r["since"]["kind"] == "new-failure"),
            "no_golden": sum(1 for r in rows if r["group"] == 1),
            "passing": sum(1 for r in rows if r["group"] == 2),
            "near": sum(1 for r in rows if r["near"]),
            "failing_pages": -(-len(failing) // PAGE_SIZE)}


def pages(rows: list[dict], size: int = PAGE_SIZE) -> list[dict]:
    """The index pages: ``name``, ``number``, ``rows``, ``first`` / ``last`` (1-based scene
    numbers), and ``links``: the pager's (number, file name) pairs, None for a gap."""
    count = max(1, -(-len(rows) // size))
    out = []
    for k in range(1, count + 1):
        shown = [n for n in range(1, count + 1) if n <= 2 or n > count - 2 or abs(n - k) <= 2]
        links, prev = [], 0
        for n in shown:
            if n > prev + 1:
                links.append(None)
            links.append((n, page_name(n)))
            prev = n
        out.append({"name": page_name(k), "number": k, "count": count,
                    "rows": rows[(k - 1) * size:k * size], "first": (k - 1) * size + 1,
                    "last": min(k * size, len(rows)), "links": links,
                    "prev": page_name(k - 1) if k > 1 else None,
                    "next": page_name(k + 1) if k < count else None})
    return out
