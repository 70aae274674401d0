"""The typed records of a harness session: one :class:`GoldenRecord` per scene x pass
comparison, one :class:`SceneFacts` per scene, one :class:`SuiteOutcome` per other test. The
plugin fills them, the report, the run history and ``merge-reports`` read them by attribute.

``results.json`` stores them as JSON objects (``comparisons``, ``scenes``, ``tests``):
:meth:`to_json` writes the same keys as before the records were typed (``pass`` for
:attr:`GoldenRecord.pass_name`; ``diff_scale``, ``since_last`` and ``trend`` only where set),
and :meth:`from_json` reads them back, filling the defaults of keys an older or hand-written
file leaves out, so xdist part files and shard folders round-trip.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

#: A comparison's statuses, in the order the report counts them.
STATUSES = ("pass", "fail", "missing", "stale", "error")


@dataclass
class GoldenRecord:
    """One golden comparison (scene x pass) and everything its report row and section show."""
    scene: str
    pass_name: str
    nodeid: str = ""
    fixture: str = ""                       # the fixture's path relative to the rootdir
    chapter: int | str = ""
    status: str = "error"                   # one of STATUSES
    message: str = ""                       # the failure message (also the test's longrepr)
    metrics: dict = field(default_factory=dict)
    gates: list[dict] = field(default_factory=list)   # reference.harness.compare's gate rows
    params: dict = field(default_factory=dict)        # the resolved policy's parameters
    overrides: dict = field(default_factory=dict)     # the fixture's [compare] overrides
    images: dict[str, str] = field(default_factory=dict)   # kind -> PNG path in the report
    near_threshold: bool = False
    worker: str = "main"
    timings: dict[str, float] = field(default_factory=dict)
    diff_scale: float | None = None         # the signed-diff heatmap's scale (with the images)
    since_last: dict | None = None          # reference.harness.history.annotate
    trend: dict | None = None
    worst_headroom: float | None = None     # reference.harness.report.write_report

    @property
    def key(self) -> tuple[str, str]:
        return self.scene, self.pass_name

    def gating_headrooms(self) -> list[float]:
        """The headroom of every gate with a threshold (1 = perfect, 0 = at the threshold)."""
        return [g["headroom"] for g in self.gates if g["threshold"] is not None]

    def to_json(self) -> dict:
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.name in _OPTIONAL and value is None:
                continue
            out["pass" if f.name == "pass_name" else f.name] = value
        return out

    @classmethod
    def from_json(cls, data: dict) -> "GoldenRecord":
        names = {f.name for f in dataclasses.fields(cls)}
        kw = {("pass_name" if k == "pass" else k): v for k, v in data.items()}
        return cls(**{k: v for k, v in kw.items() if k in names})


_OPTIONAL = ("diff_scale", "since_last", "trend", "worst_headroom")


@dataclass
class SceneFacts:
    """What the report shows of one scene besides its comparisons."""
    name: str
    fixture: str = ""
    fixture_text: str = ""
    chapter: int | str = ""
    description: str = ""
    disabled: list[str] = field(default_factory=list)   # passes its [compare].passes leaves out
    golden_meta: dict | None = None
    sha256: str = ""                        # set once the scene loaded
    render: dict | None = None              # reference.harness.report.render_facts, once rendered

    def to_json(self) -> dict:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "name"}

    @classmethod
    def from_json(cls, name: str, data: dict) -> "SceneFacts":
        names = {f.name for f in dataclasses.fields(cls)} - {"name"}
        return cls(name=name, **{k: v for k, v in data.items() if k in names})

    def better_than(self, other: "SceneFacts | None") -> bool:
        """Whether these facts should replace ``other`` when sessions or shards are merged:
        prefer the facts of a worker that loaded the scene, then of one that rendered it."""
        return other is None or not other.sha256 or (not other.render and bool(self.render))


def keep_better_facts(scenes: dict[str, SceneFacts], facts: SceneFacts) -> None:
    """Put ``facts`` into ``scenes`` unless the facts there are better (:meth:`SceneFacts.better_than`)."""
    if facts.better_than(scenes.get(facts.name)):
        scenes[facts.name] = facts


@dataclass
class SuiteOutcome:
    """The outcome of a test that is not a golden comparison (the chapters page)."""
    nodeid: str
    outcome: str = "passed"                 # passed, failed, error, skipped
    duration: float = 0.0
    message: str = ""

    def add(self, report) -> None:
        """Fold one phase's pytest report (setup, call, teardown) into the outcome."""
        self.duration += report.duration
        if report.when == "call" or report.outcome != "passed":
            if report.outcome == "skipped" and self.outcome == "passed":
                self.outcome = "skipped"
            elif report.outcome == "failed":
                self.outcome = "failed" if report.when == "call" else "error"
                self.message = report.longreprtext[-2000:]

    def to_json(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_json(cls, data: dict) -> "SuiteOutcome":
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in data.items() if k in names})


def worst_headroom(record: GoldenRecord) -> float:
    """The smallest headroom of a record's gating metrics (nan without one)."""
    heads = record.gating_headrooms()
    return min(heads) if heads else math.nan
