"""``python -m reference merge-reports SHARD_DIR... --out DIR``: the report folders of the
shards of one run (``pytest --shard=K/N --report-dir SHARD_DIR``) made into one report, the
same ``index.html``, scene pages, ``chapters.html`` and ``results.json`` that a single run
would have written, apart from timings (summed over the shards) and the finishing time.

Each shard's ``results.json`` holds every record, test outcome and scene fact its pages were
made from; the merge concatenates them, copies the comparison images and writes the pages
again with ``report.write_report``. The new report is built in a temporary folder next to
``DIR`` and moved into place only when complete.
"""
from __future__ import annotations

import json
import shutil
import uuid
from pathlib import Path

from . import report
from .records import GoldenRecord, SceneFacts, SuiteOutcome, keep_better_facts


class MergeError(ValueError):
    """A shard folder that cannot be merged; the message names the folder and the fix."""


def _load(folder: Path) -> dict:
    path = folder / "results.json"
    if not path.is_file():
        raise MergeError(f"{folder}: no results.json, so it is not a harness report folder; pass "
                         f"the --report-dir of each shard (pytest --shard=K/N --report-dir DIR)")
    try:
        data = report.json_restore(json.loads(path.read_text(encoding="utf-8")))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise MergeError(f"{path}: unreadable ({exc}); re-run that shard") from None
    if not isinstance(data, dict) or not isinstance(data.get("comparisons"), list):
        raise MergeError(f"{path}: expected the harness's results.json (an object with "
                         f"'comparisons'); re-run that shard")
    return data


def merge(shard_dirs: list[Path], out_dir: Path) -> Path:
    """Merge the shard report folders into ``out_dir``; returns the index path."""
    shard_dirs = [Path(d).resolve() for d in shard_dirs]
    out_dir = Path(out_dir).resolve()
    if not shard_dirs:
        raise MergeError("merge-reports: expected at least one shard report folder")
    if out_dir in shard_dirs:
        raise MergeError(f"--out {out_dir}: is one of the shard folders; write the merged report "
                         f"to a folder of its own")
    shards = [_load(d) for d in shard_dirs]
    records: list[GoldenRecord] = []
    tests: dict[str, SuiteOutcome] = {}
    scenes: dict[str, SceneFacts] = {}
    notes, timings = [], {}
    owner: dict[tuple[str, str], Path] = {}
    for folder, data in zip(shard_dirs, shards):
        for r in map(GoldenRecord.from_json, data["comparisons"]):
            if r.key in owner:
                raise MergeError(f"{folder}: {r.scene} [{r.pass_name}] is also in {owner[r.key]}; the "
                                 f"folders must come from disjoint shards of one run")
            owner[r.key] = folder
            r.message = r.message.replace(f"{folder}/scenes/", f"{out_dir}/scenes/")
            r.worst_headroom = None                 # recomputed by write_report
            records.append(r)
        for t in data.get("tests", []):
            tests.setdefault(t["nodeid"], SuiteOutcome.from_json(t))
        for name, facts in data.get("scenes", {}).items():
            keep_better_facts(scenes, SceneFacts.from_json(name, facts))
        session = data.get("session", {})
        for note in session.get("notes", []):
            if note not in notes and not note.startswith(("To render the missing", "To re-render the stale",
                                                          "Nothing was compared")):
                notes.append(note)
        for k, v in session.get("timings", {}).items():
            if isinstance(v, (int, float)):
                timings[k] = timings.get(k, 0.0) + v
    notes += report.fix_notes(records)
    sessions = [d.get("session", {}) for d in shards]
    info = {"finished": max(str(s.get("finished", "")) for s in sessions),
            "workers": max(int(s.get("workers", 1)) for s in sessions), "shard": None,
            "merged_shards": len(shards), "timings": timings, "notes": notes,
            "empty_reason": " ".join(notes), "history": sessions[0].get("history")}

    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_dir.parent / f".{out_dir.name}.merge-{uuid.uuid4().hex[:8]}"
    try:
        tmp.mkdir()
        for name, folder in {scene: folder for (scene, _), folder in owner.items()}.items():
            src = folder / "img" / name
            if src.is_dir():
                shutil.copytree(src, tmp / "img" / name, dirs_exist_ok=True)
        report.write_report(tmp, records, list(tests.values()), info, scenes)
        out_dir.mkdir(exist_ok=True)
        report.publish(tmp, out_dir)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out_dir / "index.html"
