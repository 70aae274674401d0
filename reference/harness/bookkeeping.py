"""A harness session's bookkeeping, apart from pytest's hooks: what each xdist worker hands the
controller (:class:`Part`, written as ``<report dir>/.parts/<worker>-<id>.json``), merging the
parts into one, the rules for a session that compared nothing (:func:`emptiness`) and the
exit status that follows from them (:func:`exit_status`).

The emptiness rules: a session whose collection covered the scenes folder but that found no
fixture, ran no golden test (without deselecting them on purpose), or whose golden tests
produced fewer comparison records than tests fails; deselecting every golden test on purpose
(``-k``, ``-m``) or a run whose paths leave the scenes folder out (``pytest tests/chapters``)
does not, and its notes say that nothing was compared.
"""
from __future__ import annotations

import json
import math
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from impl.atomic import write_text

from . import history
from .json_values import json_restore, json_safe
from .records import GoldenRecord, SceneFacts, keep_better_facts

#: The time split of the terminal summary and the report, in order (seconds, summed over workers).
TIMINGS = ("scene loading", "impl renders", "golden reading", "comparisons", "report images")
#: Exit statuses that mean the session stopped before its tests ran.
STOPPED = (pytest.ExitCode.INTERRUPTED, pytest.ExitCode.USAGE_ERROR, pytest.ExitCode.INTERNAL_ERROR)


@dataclass
class Part:
    """What one process (an xdist worker, or the controller itself) compared."""
    worker: str
    records: list[GoldenRecord] = field(default_factory=list)
    scenes: dict[str, SceneFacts] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=lambda: dict.fromkeys(TIMINGS, 0.0))
    deselected: int = 0

    def to_json(self) -> dict:
        return json_safe({"worker": self.worker, "records": [r.to_json() for r in self.records],
                          "deselected": self.deselected, "timings": self.timings,
                          "scenes": {name: f.to_json() for name, f in self.scenes.items()}})

    @classmethod
    def from_json(cls, data: dict) -> "Part":
        data = json_restore(data)
        return cls(worker=data["worker"], records=[GoldenRecord.from_json(r) for r in data["records"]],
                   scenes={name: SceneFacts.from_json(name, f) for name, f in data["scenes"].items()},
                   timings=dict(data["timings"]), deselected=data.get("deselected", 0))

    def write(self, folder: Path) -> Path:
        """Write this part as ``folder/<worker>-<random>.json`` (atomically); returns its path."""
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / f"{self.worker}-{uuid.uuid4().hex[:8]}.json"
        write_text(path, json.dumps(self.to_json()))
        return path

    @classmethod
    def read(cls, path: Path) -> "Part":
        return cls.from_json(json.loads(path.read_text(encoding="utf-8")))


def read_parts(files: list[Path], folder: Path) -> list[Part]:
    """The parts the xdist workers wrote (``files``, removed once read, and their ``folder``
    once empty)."""
    parts = [Part.read(p) for p in files if p.is_file()]
    for p in files:
        p.unlink(missing_ok=True)
    if folder.is_dir() and not any(folder.iterdir()):
        folder.rmdir()
    return parts


def merge_parts(parts: list[Part]) -> Part:
    """One part holding every record, the best facts of each scene, the summed timings and the
    largest deselected count (every worker deselects the same tests)."""
    merged = Part(worker="merged", timings={})
    for part in parts:
        merged.records += part.records
        for facts in part.scenes.values():
            keep_better_facts(merged.scenes, facts)
        for k, v in part.timings.items():
            merged.timings[k] = merged.timings.get(k, 0.0) + v
        merged.deselected = max(merged.deselected, part.deselected)
    return merged


def scenes_in_collection(args: list[str], invocation_dir: Path, scenes_dir: Path) -> bool:
    """Whether a run with these paths collects the scenes folder (it, a fixture in it, or a
    folder above it)."""
    for arg in args:
        p = (invocation_dir / arg.split("::", 1)[0]).resolve()
        if p == scenes_dir or p.parent == scenes_dir or scenes_dir.is_relative_to(p):
            return True
    return False


def unused_goldens(golden_dir: Path, fixtures: set[str]) -> list[str]:
    """The golden folders with no fixture of that name."""
    if not golden_dir.is_dir():
        return []
    return sorted(p.name for p in golden_dir.iterdir()
                  if p.is_dir() and not p.name.startswith(".") and p.name not in fixtures)


def emptiness(*, collected: bool, scenes_dir: Path, golden_dir: Path, golden_tests_ran: int,
              records: int, exitstatus, deselected: int) -> tuple[bool, list[str]]:
    """(whether "nothing was compared" fails the session, the notes for the terminal and the
    report) -- the rules of the module docstring. ``collected``: the run's paths cover the
    scenes folder; ``golden_tests_ran``: golden test reports seen; ``records``: comparison
    records merged."""
    if not collected:
        return False, ["Golden comparisons were not collected (the scenes folder is not among "
                       "this run's paths)."]
    fixtures = sorted(scenes_dir.glob("*.toml")) if scenes_dir.is_dir() else []
    if not fixtures:
        return True, [f"FAILED: no scene fixture (*.toml) in {scenes_dir}: nothing was compared. "
                      f"Add fixtures or point --scenes-dir at them."]
    if not golden_tests_ran:
        if exitstatus in STOPPED:
            return True, ["FAILED: the session was interrupted before any golden comparison ran "
                          "(see the errors above)."]
        if deselected:
            return False, [f"Nothing was compared: all {deselected} golden tests of the "
                           f"{len(fixtures)} fixtures were deselected (-k/-m/--deselect) on purpose."]
        return True, [f"FAILED: {len(fixtures)} fixtures in {scenes_dir} but no golden test ran."]
    if not records:
        return True, [f"FAILED: {golden_tests_ran} golden tests ran but no comparison record "
                      f"reached the controller (a worker crashed?)."]
    notes = []
    unused = unused_goldens(golden_dir, {p.stem for p in fixtures})
    if unused:
        notes.append(f"Unused goldens (no fixture in {scenes_dir}): {', '.join(unused)}; delete "
                     f"them if their fixture was removed on purpose.")
    if records < golden_tests_ran:
        notes.append(f"FAILED: {golden_tests_ran} golden tests ran but only {records} comparison "
                     f"records were merged.")
        return True, notes
    return False, notes


def exit_status(exitstatus, failed: bool):
    """The session's exit status: a failed harness turns OK (or "no tests collected") into
    TESTS_FAILED; any other status stays."""
    if failed and exitstatus in (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED):
        return pytest.ExitCode.TESTS_FAILED
    return exitstatus


def summary_lines(merged: Part, notes: list[str], report_dir: Path, index_path: Path,
                  interrupted: dict | None) -> list[str]:
    """The terminal summary's "golden harness" section: the counts, the notes, one line per
    comparison that did not pass (with its page), the time split and where the report is."""
    counts: dict[str, int] = {}
    for r in merged.records:
        counts[r.status] = counts.get(r.status, 0) + 1
    near = sum(1 for r in merged.records if r.near_threshold)
    lines = ["comparisons: " + (", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "none")
             + (f" (near threshold: {near})" if near else "")]
    lines += notes
    for r in sorted((r for r in merged.records if r.status != "pass"), key=lambda r: r.key):
        lines.append(f"  {r.status.upper():<7} {r.scene} [{r.pass_name}]{history.label(r)}: "
                     f"{report_dir / 'scenes' / (r.scene + '.html')}#{r.pass_name}")
    lines.append("time split (s; summed over workers): " + ", ".join(
        f"{k} {v:.2f}" for k, v in merged.timings.items() if not math.isnan(v)))
    if interrupted:
        previous = report_dir / "index.html"
        lines.append(f"interrupted: {interrupted['compared']} of {interrupted['collected']} golden "
                     f"comparisons ran; partial report: {index_path}")
        lines.append(f"the previous complete report is kept: {previous}" if previous.is_file()
                     else "there is no previous complete report")
    else:
        lines.append(f"report: {index_path}")
    return lines
