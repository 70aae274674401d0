"""A report that remembers: ``<report dir>/history.json`` keeps the verdicts and gating
metrics of the last :data:`MAX_RUNS` sessions (with the git commit, where the project is a git
checkout, and the time), rewritten atomically (temp file + rename) after every complete run.

Against the last earlier run that compared it (a run of a subset, ``-k teapot`` or one shard,
says nothing about the scenes it left out) each comparison gets ``since_last``: ``change`` is
"newly failing", "newly passing", "still failing" (with ``failing_since``, the first run of
the streak), "new" (no earlier run compared it) or "" (passing before and now), and ``moves``
lists the gates whose headroom moved by more than :data:`HEADROOM_MOVE`. A run that compared
nothing (``pytest tests/harness``) is not added. ``trend`` holds the last runs' headroom per
gate for the scene page's plot. A missing history starts one; a corrupt one is
set aside (``history.json.corrupt``) and the report says so.
"""
from __future__ import annotations

import html
import json
import math
import os
import subprocess
import time
from pathlib import Path

from .json_values import json_restore, json_safe
from .records import GoldenRecord

#: Runs kept in the history file (older ones are dropped: the file stays bounded).
MAX_RUNS = 50
#: A gate "moved" when its headroom (1 = perfect, 0 = at the threshold) changed by more than
#: this: a quarter of the whole way from a perfect match to the threshold.
HEADROOM_MOVE = 0.25
#: Runs shown in a scene page's trend plot.
TREND_RUNS = 20
FILE = "history.json"


def git_commit(folder: Path) -> str | None:
    """The checked-out commit of the git work tree holding ``folder`` (short hash), or None."""
    try:
        out = subprocess.run(["git", "-C", str(folder), "rev-parse", "--short=12", "HEAD"],
                             capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def load(report_dir: Path) -> tuple[list[dict], str]:
    """(earlier runs, oldest first; a note for the report, "" when all is well)."""
    path = report_dir / FILE
    if not path.exists():
        return [], f"No run history yet: {FILE} starts with this run."
    try:
        data = json_restore(json.loads(path.read_text(encoding="utf-8")))
        runs = data["runs"]
        if not isinstance(runs, list) or not all(isinstance(r, dict) and isinstance(r.get("verdicts"), dict)
                                                 for r in runs):
            raise ValueError("'runs' is not a list of runs with verdicts")
    except (OSError, UnicodeDecodeError, ValueError, KeyError, TypeError) as exc:
        aside = path.with_name(FILE + ".corrupt")
        try:
            os.replace(path, aside)
        except OSError:
            aside = path
        return [], (f"The run history {path} was unreadable ({type(exc).__name__}: {exc}); it was "
                    f"set aside as {aside.name} and a new history starts with this run, so nothing "
                    f"is marked as changed since the last run.")
    return runs, ""


def _key(record: GoldenRecord) -> str:
    return f"{record.scene}/{record.pass_name}"


def _headrooms(record: GoldenRecord) -> dict[str, float]:
    out = {}
    for g in record.gates:
        h = g.get("headroom")
        if g.get("threshold") is not None and isinstance(h, (int, float)) and not math.isnan(h):
            out[g["metric"]] = float(h)
    return out


def verdict(record: GoldenRecord) -> dict:
    """What the history keeps of one comparison: status, gating values and headrooms."""
    gates = {g["metric"]: [g.get("value"), g.get("headroom")] for g in record.gates
             if g.get("threshold") is not None}
    return {"status": record.status, "gates": gates}


def annotate(records: list[GoldenRecord], runs: list[dict]) -> None:
    """Set ``since_last`` and ``trend`` on every record from the earlier ``runs``."""
    recent = runs[-(TREND_RUNS - 1):]
    for r in records:
        key = _key(r)
        compared = [run for run in runs if key in run["verdicts"]]   # runs of other subsets skipped
        before = compared[-1]["verdicts"][key] if compared else None
        now_pass = r.status == "pass"
        info = {"change": "", "moves": [], "failing_since": None,
                "previous": None if before is None else before.get("status")}
        if runs:
            if before is None:
                info["change"] = "new"
            elif before.get("status") == "pass" and not now_pass:
                info["change"] = "newly failing"
            elif before.get("status") != "pass" and now_pass:
                info["change"] = "newly passing"
            elif not now_pass:
                info["change"] = "still failing"
                since = None
                for run in reversed(compared):
                    v = run["verdicts"][key]
                    if v.get("status") == "pass":
                        break
                    since = run.get("time")
                info["failing_since"] = since
            if before is not None:
                old = {m: h for m, (_, h) in before.get("gates", {}).items()
                       if isinstance(h, (int, float)) and not math.isnan(h)}
                for metric, h in _headrooms(r).items():
                    if metric in old and (math.isinf(h) or math.isinf(old[metric])
                                          or abs(h - old[metric]) > HEADROOM_MOVE):
                        if h != old[metric]:
                            info["moves"].append({"metric": metric, "before": old[metric], "after": h})
        r.since_last = info
        trend = {}
        for k, run in enumerate(recent + [{"verdicts": {key: verdict(r)}}]):
            for metric, (_, h) in run["verdicts"].get(key, {}).get("gates", {}).items():
                if isinstance(h, (int, float)):
                    trend.setdefault(metric, []).append([k, h])
        r.trend = {"runs": len(recent) + 1, "gates": trend}


def label(record: GoldenRecord) -> str:
    """" (new failure)", " (failing since T)", ... for the terminal; "" without history."""
    info = record.since_last or {}
    change = info.get("change")
    if change == "newly failing":
        return " (new failure)"
    if change == "still failing":
        return f" (failing since {info['failing_since']})" if info.get("failing_since") else " (still failing)"
    if change == "new":
        return " (new comparison)"
    return ""


def changed(record: GoldenRecord) -> bool:
    """Whether the index's "changed since last run" filter shows this comparison."""
    info = record.since_last or {}
    return info.get("change") in ("newly failing", "newly passing", "new") or bool(info.get("moves"))


def append(report_dir: Path, runs: list[dict], records: list[GoldenRecord], commit: str | None) -> Path:
    """Add this run to the history (bounded to :data:`MAX_RUNS`), atomically; a run that
    compared nothing leaves the file as it was (it would only push real runs out)."""
    path = report_dir / FILE
    if not records:
        return path
    run = {"time": time.strftime("%Y-%m-%d %H:%M:%S"), "commit": commit,
           "verdicts": {_key(r): verdict(r) for r in records}}
    data = {"format": 1, "runs": (runs + [run])[-MAX_RUNS:]}
    from impl.atomic import write_text

    return write_text(path, json.dumps(json_safe(data)))


def trend_svg(trend: dict, width: int = 240, height: int = 60) -> str:
    """An inline SVG of the headroom of each gate over the last runs (clipped to [-1, 1];
    the dashed line is the threshold, headroom 0)."""
    runs = max(int(trend.get("runs", 1)), 2)
    gates = trend.get("gates", {})
    if not gates:
        return ""
    colors = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")

    def xy(k, h):
        h = -1.0 if not isinstance(h, (int, float)) or math.isnan(h) else max(-1.0, min(1.0, h))
        return f"{4 + k * (width - 8) / (runs - 1):.1f},{4 + (1 - h) / 2 * (height - 8):.1f}"
    parts = [f'<svg class="trend" xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" role="img" aria-label="headroom per gate over the last {runs} runs">',
             f'<rect width="{width}" height="{height}" fill="#fafafa" stroke="#ccc"/>',
             f'<line x1="0" x2="{width}" y1="{height / 2:.1f}" y2="{height / 2:.1f}" stroke="#999" '
             f'stroke-dasharray="3,3"><title>threshold (headroom 0)</title></line>']
    for i, (metric, points) in enumerate(sorted(gates.items())):
        color = colors[i % len(colors)]
        path = " ".join(xy(k, h) for k, h in points)
        parts.append(f'<polyline fill="none" stroke="{color}" stroke-width="1.5" points="{path}">'
                     f'<title>{html.escape(metric)}</title></polyline>')
        for k, h in points[-1:]:
            cx, cy = xy(k, h).split(",")
            parts.append(f'<circle cx="{cx}" cy="{cy}" r="2.5" fill="{color}"><title>{html.escape(metric)}: '
                         f'headroom {h:.3g} (this run)</title></circle>')
    parts.append("</svg>")
    return "".join(parts)
