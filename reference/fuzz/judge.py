"""One fuzzed fixture judged exactly as the golden harness judges a committed one.

The golden is made by reference's own golden rendering (:func:`reference.render_golden.render_scene`,
written by :func:`~reference.render_golden.write_scene_golden` into a temporary golden folder and
read back with :func:`reference.goldens.read_golden`, so it passes through the same EXR files),
impl renders through the harness's renderer spec (result: :mod:`impl.scene.results`;
``impl.visibility.driver:render_scene`` by default),
and every pass is decided by the harness's policies (:mod:`reference.harness.options`) and
metrics (:func:`reference.harness.compare.compare_pass`). Nothing here decides pass or fail.
"""
from __future__ import annotations

import importlib
import tempfile
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from reference.harness import options, report
from reference.harness.compare import Comparison, compare_pass
from reference.harness.records import GoldenRecord, SceneFacts

DEFAULT_RENDERER = "impl.visibility.driver:render_scene"


def load_callable(spec: str):
    """``module:function`` -> the function (the harness's renderer convention)."""
    module, _, attr = spec.partition(":")
    if not module or not attr:
        raise ValueError(f"renderer: expected 'module:function', got {spec!r}")
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as err:
        raise ValueError(f"renderer: cannot load {spec!r} ({err})") from None


@dataclass
class Verdict:
    """The outcome of one fixture: ``status`` is "pass", "fail" (a gate failed), "error" (impl
    or reference raised) or "invalid" (the fixture does not load: a fuzzer bug)."""
    name: str
    status: str
    failing: dict[str, list[str]] = field(default_factory=dict)   # pass -> failed gates
    message: str = ""
    records: list[GoldenRecord] = field(default_factory=list)     # harness records (report)
    facts: SceneFacts | None = None                               # harness scene facts (report)
    comparisons: dict[str, Comparison] = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def failed(self) -> bool:
        return self.status != "pass"

    def summary(self) -> str:
        if self.status == "pass":
            return "pass"
        if self.failing:
            return "FAIL " + "; ".join(f"{p}: {', '.join(lines)}" for p, lines in self.failing.items())
        return f"{self.status.upper()} {self.message.splitlines()[0] if self.message else ''}"


def judge(path: Path, root: Path, renderer=None, command: str = "python -m reference fuzz") -> Verdict:
    """Load ``path`` (files resolved inside ``root``), render it with impl and Mitsuba, and
    compare every pass the scene has with the harness's policies."""
    from impl.scene import SceneError, load_scene
    from reference.goldens import read_golden
    from reference.harness.plugin import pbr_sampling
    from reference.render_golden import render_scene, write_scene_golden

    renderer = renderer or load_callable(DEFAULT_RENDERER)
    t0 = time.perf_counter()
    text = path.read_text(encoding="utf-8")
    verdict = Verdict(path.stem, "error")
    verdict.facts = SceneFacts(path.stem, fixture=path.name, fixture_text=text, chapter=15)
    try:
        scene = load_scene(path, root=root)
    except SceneError as err:
        verdict.status, verdict.message = "invalid", f"the fuzzer drew an invalid fixture: {err}"
        return verdict
    verdict.facts.chapter, verdict.facts.description = scene.chapter, scene.description
    verdict.facts.sha256 = scene.sha256
    stage = "impl"
    try:
        impl = renderer(scene)
        verdict.facts.render = report.render_facts(getattr(impl, "stats", {}), scene)
        stage = "reference"
        rendered = render_scene(scene)
        with tempfile.TemporaryDirectory(prefix="fuzz-golden-") as tmp:
            write_scene_golden(scene, rendered, Path(tmp), command)
            golden = read_golden(scene.name, Path(tmp))
        verdict.facts.golden_meta = dict(golden.meta)
        stage = "comparison"
        spp, dof = pbr_sampling(golden.meta)
        for pass_name in options.active_passes(scene.compare, scene.pbr is not None, path.name):
            policy = options.resolve(scene.compare, pass_name, path.name)
            comp = compare_pass(pass_name, policy, impl, golden, ssaa=scene.image.ssaa, spp=spp, dof=dof,
                                scene=scene)      # the plugin's call: edge and texel ties need the scene
            verdict.comparisons[pass_name] = comp
            verdict.records.append(_record(verdict.name, pass_name, path.name, scene.chapter, policy, comp))
            if comp.status != "pass":
                verdict.failing[pass_name] = comp.failure_lines()
    except Exception as exc:          # noqa: BLE001 - a crash on a valid fixture is a finding
        verdict.status = "error"
        verdict.message = f"{stage} raised {type(exc).__name__}: {exc}\n{traceback.format_exc(limit=6)}"
        verdict.failing = {}
        verdict.seconds = time.perf_counter() - t0
        return verdict
    verdict.status = "fail" if verdict.failing else "pass"
    verdict.seconds = time.perf_counter() - t0
    return verdict


def _record(name, pass_name, fixture, chapter, policy, comp: Comparison) -> GoldenRecord:
    """A comparison record as the harness plugin makes it (what the report reads)."""
    lines = comp.failure_lines()
    return GoldenRecord(scene=name, pass_name=pass_name, nodeid=f"{fixture}::fuzz[{name}-{pass_name}]",
                        fixture=fixture, chapter=chapter, status=comp.status,
                        message=(f"{name} [{pass_name}]: FAIL\n  " + "\n  ".join(lines)) if lines else "",
                        metrics=comp.metrics, gates=comp.gates, params=policy.params,
                        overrides=policy.overrides, near_threshold=comp.near_threshold, worker="fuzz")


def write_pages(report_dir: Path, verdicts: list[Verdict], info: dict) -> Path:
    """The harness report (index and one scene page per verdict) of ``verdicts`` in
    ``report_dir``: the comparison images, then :func:`reference.harness.report.write_report`."""
    records, facts = [], {}
    for v in verdicts:
        for rec in v.records:
            rec.images, rec.diff_scale = report.write_comparison_images(
                v.comparisons[rec.pass_name], report_dir, v.name, rec.pass_name)
            records.append(rec)
        scene = v.facts or SceneFacts(v.name)
        if not v.records:            # an error or invalid fixture: one record carrying the message
            records.append(GoldenRecord(scene=v.name, pass_name="gbuffer", nodeid=v.name, fixture=scene.fixture,
                                        chapter=scene.chapter, status="error", message=v.message, worker="fuzz"))
        facts[v.name] = scene
    return report.write_report(report_dir, records, [], info, facts)
