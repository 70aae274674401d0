"""pytest plugin: every scene fixture becomes one golden test per pass, and the session ends
with an HTML report (``reports/``), also when tests fail, also under pytest-xdist.

Registered for every project that installs the package by the ``pytest11`` entry point
``reference.harness.plugin`` (the module's own name, so a conftest's ``pytest_plugins =
["reference.harness.plugin"]`` or ``-p reference.harness.plugin`` loads it once). It is active
in a session when ``--scenes-dir`` is given, the ini file sets ``harness_scenes_dir``, or the
default scenes folder ``tests/scenes`` exists; otherwise it only registers its options.
Folders: command-line options relative to the working directory, ini values relative to the
ini file's folder (pytest's rootdir without one).

* Collection: each ``<scenes dir>/NAME.toml`` yields ``test_golden[NAME-gbuffer]``,
  ``test_golden[NAME-book]`` and, where the fixture has ``[pbr]``, ``test_golden[NAME-pbr]``
  (or the passes its ``[compare].passes`` lists); ``-k NAME`` selects scenes, ``-k book`` passes.
* Each worker loads and renders a scene once and reads its golden once (``cache.TimedCache``;
  a scene's passes are adjacent in the collection, so xdist's chunks keep them on one worker).
* Statuses: pass, fail, missing (no golden: fails and prints ``python -m reference render NAME``),
  stale (``reference.goldens.golden_state``: the fixture or its tessellation changed; fails with
  its own status), error (the scene does not load or impl raises). Each comparison is a
  ``records.GoldenRecord``. A session that compared nothing fails or not by the rules of
  ``bookkeeping.emptiness`` (deselecting every golden test on purpose does not fail).
* Render statistics (``stats``, keys :data:`impl.scene.results.RENDER_STATS`, with ``stats["visibility"]`` of a ``[visibility]``
  fixture) are kept per scene (``records.SceneFacts.render``, ``scenes[NAME]["render"]`` of
  results.json) and shown on the scene page and, as the culled share, on the index.
* xdist: every worker writes its ``bookkeeping.Part`` to ``<report dir>/.parts/<worker>-<id>.json``;
  the controller merges them into ONE report at session end.
"""
from __future__ import annotations

import importlib
import os
import re
import shutil
import time
import traceback
from pathlib import Path

import pytest

from impl.atomic import WriteError
from impl.scene import SceneError, read_document
from reference import project
from reference.goldens import GoldenError, golden_state, nonfinite_pixels

from . import bookkeeping, history, options, report, shard
from .cache import TimedCache
from .compare import compare_pass
from .records import GoldenRecord, SceneFacts, SuiteOutcome


#: The user property that marks a golden test's reports (its value: ``NAME-PASS``). Reports
#: carry their item's user properties through pytest-xdist, so the controller tells golden
#: tests from the others by it, wherever the scenes folder lies relative to pytest's rootdir.
GOLDEN_PROPERTY = "golden_test"


#: The node id of a golden test (as xdist's workers list their collection to the controller).
GOLDEN_ID = re.compile(r"\.toml::test_golden\[[^\]]*\]$")


def is_golden_report(report) -> bool:
    """Whether a test report (also one relayed by an xdist worker) is a golden test's."""
    return any(prop[0] == GOLDEN_PROPERTY for prop in getattr(report, "user_properties", ()))


class GoldenFailure(AssertionError):
    """A golden test that did not pass; its message is the whole story (no traceback)."""


def pytest_addoption(parser):
    group = parser.getgroup("golden", "golden-image harness (reference.harness)")
    group.addoption("--scenes-dir", default=None, help="scene fixtures folder (ini harness_scenes_dir)")
    group.addoption("--golden-dir", default=None, help="goldens folder (ini harness_golden_dir)")
    group.addoption("--report-dir", default=None, help="HTML report folder (ini harness_report_dir)")
    group.addoption("--shard", default=None, metavar="K/N",
                    help="run shard K of N (scenes balanced by their golden's recorded cost, other "
                         "tests by node id); merge the shards' reports with python -m reference "
                         "merge-reports")
    # "" = unset: the default of reference.project.DEFAULTS (tests/scenes, golden, reports)
    parser.addini("harness_scenes_dir", "scene fixtures folder (default tests/scenes)", default="")
    parser.addini("harness_golden_dir", "goldens folder (default golden)", default="")
    parser.addini("harness_report_dir", "report folder (default reports)", default="")
    parser.addini("harness_scene_loader", "module:function loading a fixture",
                  default="impl.scene:load_scene")
    parser.addini("harness_renderer", "module:function rendering a Scene (result: impl.scene.results)",
                  default="impl.visibility.driver:render_scene")
    parser.addini("harness_golden_reader", "module:function reading a golden (layout: reference.goldens)",
                  default="reference.goldens:read_golden")


def pytest_configure(config):
    config.addinivalue_line("markers", "golden: a golden-image comparison of the harness "
                                       "(-m golden / -m 'not golden')")
    if not harness_wanted(config):
        return
    harness = Harness(config)
    _include_scenes(config, harness.scenes_dir)
    config.pluginmanager.register(harness, "golden-harness")
    if config.pluginmanager.hasplugin("xdist"):
        config.pluginmanager.register(XdistMerge(harness), "golden-harness-xdist")


def _active_harness(request) -> "Harness":
    harness = request.config.pluginmanager.get_plugin("golden-harness")
    if harness is None:
        pytest.skip("the golden harness is not active in this session (no --scenes-dir, no "
                    "harness_scenes_dir in the ini file, no tests/scenes folder)")
    return harness


@pytest.fixture
def golden_report_dir(request) -> Path:
    """Where this session's report is being written (the browser check drops its screenshot
    there); it replaces the report folder's previous report when the session ends."""
    return _active_harness(request).stage_dir


@pytest.fixture
def golden_dir(request) -> Path:
    """The goldens folder this session compares against (``--golden-dir``)."""
    return _active_harness(request).golden_dir


@pytest.fixture
def scenes_dir(request) -> Path:
    """The scene fixtures folder of this session (``--scenes-dir``)."""
    return _active_harness(request).scenes_dir


def option_path(config, option: str, ini: str) -> Path:
    """A harness folder: the command-line option relative to the working directory pytest was
    started from, else the ini value relative to the ini file's folder (pytest's rootdir when
    there is no ini file); never relative to where this package is installed."""
    value = config.getoption(option)
    base = config.invocation_params.dir
    if not value:
        value = config.getini(ini) or project.DEFAULTS[ini]
        base = config.inipath.parent if config.inipath else config.rootpath
    p = Path(value).expanduser()
    return (p if p.is_absolute() else base / p).resolve()


def harness_wanted(config) -> bool:
    """Whether this session runs the harness (see the module docstring)."""
    return bool(config.getoption("scenes_dir") or config.getini("harness_scenes_dir")) \
        or option_path(config, "scenes_dir", "harness_scenes_dir").is_dir()


def _include_scenes(config, scenes_dir: Path) -> None:
    """A run without explicit paths (pytest's testpaths or working directory) also collects the
    scenes folder when it lies outside them: ``pytest --scenes-dir ../elsewhere`` compares."""
    if config.args_source == pytest.Config.ArgsSource.ARGS or not scenes_dir.is_dir():
        return
    base = config.invocation_params.dir
    for arg in config.args:
        p = (base / arg.split("::", 1)[0]).resolve()
        if scenes_dir == p or scenes_dir.is_relative_to(p):
            return
    config.args.append(str(scenes_dir))


def _load_callable(spec: str):
    module, _, attr = spec.partition(":")
    if not attr:
        raise pytest.UsageError(f"harness option: expected 'module:function', got {spec!r}")
    return getattr(importlib.import_module(module), attr)


def pbr_sampling(meta: dict) -> tuple[int | None, int | None]:
    """(spp, degrees of freedom of the variance estimate) of a golden's pbr pass: meta.json's
    ``pbr.spp`` (else ``spp``) and ``pbr.images - 1`` when the variance was estimated from
    that many independent images (else None: treated as known)."""
    pbr = meta.get("pbr") if isinstance(meta.get("pbr"), dict) else {}
    spp = pbr.get("spp", meta.get("spp"))
    images = pbr.get("images")
    return spp, (int(images) - 1 if isinstance(images, int) and images > 1 else None)


class XdistMerge:
    """Controller side of the xdist merge: learns each worker's part file."""

    def __init__(self, harness):
        self.harness = harness

    def pytest_xdist_node_collection_finished(self, node, ids):
        self.harness.collected = max(self.harness.collected, sum(map(bool, map(GOLDEN_ID.search, ids))))

    def pytest_testnodedown(self, node, error):
        part = getattr(node, "workeroutput", {}).get("harness_part")
        if part:
            self.harness.part_files.append(Path(part))
        self.harness.workers += 1


class Harness:
    def __init__(self, config):
        self.config = config
        self.scenes_dir = option_path(config, "scenes_dir", "harness_scenes_dir")
        self.golden_dir = option_path(config, "golden_dir", "harness_golden_dir")
        self.report_dir = option_path(config, "report_dir", "harness_report_dir")
        # this session's report is built here and replaces the previous one only when complete
        self.stage_dir = self.report_dir / ".incoming"
        self.collected = 0                  # golden tests selected (for "K of N compared")
        self.interrupted: dict | None = None
        spec = config.getoption("shard")
        try:
            self.shard = shard.parse(spec) if spec else None
        except shard.ShardError as exc:
            raise pytest.UsageError(str(exc)) from None
        self.is_worker = hasattr(config, "workerinput")
        self.worker_id = config.workerinput["workerid"] if self.is_worker else "main"
        self.records: dict[tuple[str, str], GoldenRecord] = {}
        self.scene_facts: dict[str, SceneFacts] = {}
        self.timings = {"comparisons": 0.0, "report images": 0.0}
        self.scenes = TimedCache(lambda path: self._service("harness_scene_loader")(path, root=self.scenes_dir))
        self.renders = TimedCache(lambda scene: self._service("harness_renderer")(scene))
        self.goldens = TimedCache(lambda name: self._service("harness_golden_reader")(name, root=self.golden_dir))
        self.tests: dict[str, SuiteOutcome] = {}
        self.golden_nodeids: set[str] = set()
        self.deselected = 0
        self.part_files: list[Path] = []
        self.workers = 0
        self.t_start = time.perf_counter()
        self.notes: list[str] = []
        self.index_path: Path | None = None
        self.merged = bookkeeping.Part(worker="merged")

    def _service(self, ini: str):
        return _load_callable(self.config.getini(ini))

    # ------------------------------------------------------------------ collection
    def pytest_report_header(self, config):
        return [f"golden harness: scenes {self.scenes_dir}, goldens {self.golden_dir}, "
                f"report {self.report_dir}/index.html"]

    def pytest_collect_file(self, file_path, parent):
        if file_path.suffix == ".toml" and file_path.parent.resolve() == self.scenes_dir:
            return SceneFile.from_parent(parent, path=file_path)
        return None

    @pytest.hookimpl(trylast=True)           # after -k / -m: balance what is left
    def pytest_collection_modifyitems(self, session, config, items):
        if self.shard is None:
            return
        k, n = self.shard
        scenes = shard.select([i.scene_name for i in items if isinstance(i, GoldenItem)],
                              self.golden_dir, k, n)
        keep = set(scenes)
        kept, dropped = [], []
        for item in items:
            mine = (item.scene_name in keep if isinstance(item, GoldenItem)
                    else shard.nodeid_in_shard(item.nodeid, k, n))
            (kept if mine else dropped).append(item)
        if dropped:
            config.hook.pytest_deselected(items=dropped)
            items[:] = kept

    def pytest_deselected(self, items):
        self.deselected += sum(isinstance(i, GoldenItem) for i in items)

    def pytest_collection_finish(self, session):
        self.collected = sum(isinstance(i, GoldenItem) for i in session.items)

    # ------------------------------------------------------------------ one golden test
    def run_item(self, item: "GoldenItem") -> None:
        name, pass_name = item.scene_name, item.pass_name
        rel = os.path.relpath(item.path, self.config.rootpath)
        chapter = item.raw.get("scene", {}).get("chapter", "")
        record = GoldenRecord(scene=name, pass_name=pass_name, nodeid=item.nodeid, fixture=rel,
                              chapter=chapter, worker=self.worker_id)
        self.records[record.key] = record
        facts = self.scene_facts.setdefault(name, SceneFacts(
            name, fixture=rel, fixture_text=item.text, chapter=chapter, disabled=item.disabled,
            description=item.raw.get("scene", {}).get("description", "")))
        try:
            if item.setup_error is not None:
                raise item.setup_error
            self._compare(item, record, facts)
        except GoldenFailure:
            raise
        except GoldenError as exc:                  # meta.json unreadable: names file and fix
            _fail(record, "error", f"ERROR bad golden: {exc}")
        except KeyboardInterrupt:                   # not compared: the report says "K of N"
            del self.records[record.key]
            raise
        except Exception as exc:
            record.status = "error"
            record.message = f"{name} [{pass_name}]: ERROR {type(exc).__name__}: {exc}"
            raise
        finally:
            item.user_properties.append(("golden_status", record.status))

    def _compare(self, item: "GoldenItem", record: GoldenRecord, facts: SceneFacts) -> None:
        """Load, check the golden, render, compare, write the images; raise GoldenFailure
        unless the comparison passes."""
        name, pass_name = record.scene, record.pass_name
        scene, _ = self.scenes(item.path, item.path)
        facts.sha256 = scene.sha256
        policy = options.resolve(scene.compare, pass_name, record.fixture)
        record.params, record.overrides = policy.params, policy.overrides
        golden, _ = self.goldens(name, name)
        facts.golden_meta = dict(golden.meta) if golden.exists else None
        broken = nonfinite_pixels(golden, pass_name)
        if broken:
            _fail(record, "error", f"ERROR bad golden: {broken}.\n"
                                   f"  Re-render it: python -m reference render {name}")
        state = golden_state(scene, golden, [pass_name])
        if state.status in ("missing", "incomplete"):
            _fail(record, "missing", f"MISSING golden ({state.reason}).\n"
                                     f"  Render it with:  python -m reference render {name}")
        impl, record.timings["render"] = self.renders(str(scene.path), scene)
        facts.render = report.render_facts(getattr(impl, "stats", {}), scene)
        t = time.perf_counter()
        spp, dof = pbr_sampling(golden.meta)
        comp = compare_pass(pass_name, policy, impl, golden, ssaa=scene.image.ssaa,
                            spp=spp, dof=dof, scene=scene)
        record.timings["compare"] = time.perf_counter() - t
        self.timings["comparisons"] += record.timings["compare"]
        record.metrics, record.gates, record.status = comp.metrics, comp.gates, comp.status
        for gate in comp.gates:          # --junitxml carries them (record_property)
            item.user_properties.append((f"{pass_name}.{gate['metric']}", gate["value"]))
        t = time.perf_counter()
        record.images, record.diff_scale = report.write_comparison_images(
            comp, self.stage_dir, name, pass_name)
        self.timings["report images"] += time.perf_counter() - t
        page = self.report_dir / "scenes" / f"{name}.html#{pass_name}"
        if state.status == "stale":
            verdict = "would pass" if comp.status == "pass" else "would fail: " + "; ".join(comp.failure_lines())
            _fail(record, "stale", (
                f"STALE golden: {state.reason}.\n"
                f"  A stale golden is not a regression verdict: the picture may have changed on purpose.\n"
                f"  If the change was intended: python -m reference render {name}   (all: --stale)\n"
                f"  A regression is a FAIL against a fresh golden. Against this stale one it {verdict}.\n"
                f"  report: {page}"))
        record.near_threshold = comp.near_threshold
        if comp.status != "pass":
            _fail(record, comp.status, "FAIL against its golden\n  " + "\n  ".join(comp.failure_lines())
                  + f"\n  report: {page}")

    # ------------------------------------------------------------------ other tests' outcomes
    def pytest_runtest_logreport(self, report):
        if self.is_worker:
            return
        if is_golden_report(report):
            self.golden_nodeids.add(report.nodeid)
            return
        self.tests.setdefault(report.nodeid, SuiteOutcome(report.nodeid)).add(report)

    # ------------------------------------------------------------------ session end
    @pytest.hookimpl(tryfirst=True)
    def pytest_sessionstart(self, session):
        if not self.is_worker and not self.config.option.collectonly:
            shutil.rmtree(self.stage_dir, ignore_errors=True)    # left by a killed session
            self.stage_dir.mkdir(parents=True)

    def _part(self) -> bookkeeping.Part:
        timings = {"scene loading": self.scenes.seconds, "impl renders": self.renders.seconds,
                   "golden reading": self.goldens.seconds, **self.timings}
        return bookkeeping.Part(self.worker_id, list(self.records.values()), dict(self.scene_facts),
                                {k: timings[k] for k in bookkeeping.TIMINGS}, self.deselected)

    def pytest_sessionfinish(self, session, exitstatus):
        if self.config.option.collectonly:
            return
        if self.is_worker:
            self.config.workeroutput["harness_part"] = str(self._part().write(self.stage_dir / ".parts"))
            return
        merged = self.merged = bookkeeping.merge_parts(
            [self._part()] + bookkeeping.read_parts(self.part_files, self.stage_dir / ".parts"))
        failed, notes = bookkeeping.emptiness(
            collected=bookkeeping.scenes_in_collection(self.config.args, self.config.invocation_params.dir,
                                                       self.scenes_dir),
            scenes_dir=self.scenes_dir, golden_dir=self.golden_dir, golden_tests_ran=len(self.golden_nodeids),
            records=len(merged.records), exitstatus=session.exitstatus, deselected=merged.deselected)
        self.notes += notes + report.fix_notes(merged.records)
        runs, history_note = history.load(self.report_dir)
        history.annotate(merged.records, runs)
        timings = merged.timings
        timings["numeric and other tests (sum of durations)"] = sum(t.duration for t in self.tests.values())
        timings["session wall"] = time.perf_counter() - self.t_start
        info = {"finished": time.strftime("%Y-%m-%d %H:%M:%S"), "workers": max(self.workers, 1),
                "shard": "/".join(map(str, self.shard)) if self.shard else None,
                "timings": timings, "notes": self.notes,
                "empty_reason": " ".join(self.notes),
                "history": {"runs": len(runs), "note": history_note,
                            "previous": runs[-1].get("time") if runs else None}}
        if exitstatus == pytest.ExitCode.INTERRUPTED:
            self.interrupted = info["interrupted"] = {"compared": len(merged.records),
                                                      "collected": max(self.collected, len(merged.records))}
        t = time.perf_counter()
        failed = self._write_report(merged, info, runs) or failed
        timings["report pages"] = time.perf_counter() - t
        session.exitstatus = bookkeeping.exit_status(session.exitstatus, failed)

    def _write_report(self, merged: bookkeeping.Part, info: dict, runs: list[dict]) -> bool:
        """Write and publish the report (and add this run to the history); True when it could
        not be written (the previous report stays)."""
        try:
            report.write_report(self.stage_dir, merged.records, list(self.tests.values()), info, merged.scenes)
            self.index_path = report.publish(self.stage_dir, self.report_dir,
                                             partial=self.interrupted is not None)
            if self.interrupted is None:
                history.append(self.report_dir, runs, merged.records, history.git_commit(self.config.rootpath))
            return False
        except WriteError as exc:  # a full disk, a read-only folder: one line, the old pages kept
            self.notes.append(f"FAILED: the report was not written: {exc}")
        except Exception:          # a report bug must fail the session loudly, not hide results
            self.notes.append("FAILED: writing the report raised:\n" + traceback.format_exc())
        shutil.rmtree(self.stage_dir, ignore_errors=True)    # the previous report stays
        self.index_path = self.report_dir / "index.html (not written)"
        return True

    def pytest_terminal_summary(self, terminalreporter):
        if self.is_worker or self.index_path is None:
            return
        terminalreporter.section("golden harness")
        for line in bookkeeping.summary_lines(self.merged, self.notes, self.report_dir, self.index_path,
                                              self.interrupted):
            terminalreporter.write_line(line)


def _fail(record: GoldenRecord, status: str, text: str) -> None:
    """End a golden test: ``record`` gets ``status`` and the message ``NAME [PASS]: text``."""
    record.status, record.message = status, f"{record.scene} [{record.pass_name}]: {text}"
    raise GoldenFailure(record.message) from None


class SceneFile(pytest.File):
    """A scene fixture: one item per compared pass."""

    def collect(self):
        harness = self.config.pluginmanager.get_plugin("golden-harness")
        text = self.path.read_text(encoding="utf-8", errors="replace")
        error, raw = None, {}
        try:
            _, raw = read_document(self.path)        # size, syntax and nesting checked: no RecursionError
        except SceneError as exc:
            error = exc
        available = options.available_passes("pbr" in raw)
        passes, disabled = available, []
        if error is None:
            try:
                passes = options.active_passes(raw.get("compare", {}), "pbr" in raw, str(self.path))
                disabled = [p for p in available if p not in passes]
            except options.CompareOptionsError as exc:
                error = exc
        xdist = self.config.pluginmanager.hasplugin("xdist")
        for pass_name in passes:
            item = GoldenItem.from_parent(self, name=f"test_golden[{self.path.stem}-{pass_name}]",
                                          pass_name=pass_name, setup_error=error, raw=raw,
                                          text=text, disabled=disabled, harness=harness)
            if xdist:
                item.add_marker(pytest.mark.xdist_group(self.path.stem))
            yield item


class GoldenItem(pytest.Item):
    def __init__(self, *, pass_name, setup_error, raw, text, disabled, harness, **kw):
        super().__init__(**kw)
        self.pass_name, self.setup_error, self.raw = pass_name, setup_error, raw
        self.text, self.disabled, self.harness = text, disabled, harness
        self.scene_name = self.path.stem
        self.user_properties.append((GOLDEN_PROPERTY, f"{self.scene_name}-{pass_name}"))
        self.add_marker(pytest.mark.golden)

    def runtest(self):
        self.harness.run_item(self)

    def repr_failure(self, excinfo, style=None):
        if isinstance(excinfo.value, (GoldenFailure, options.CompareOptionsError)):
            return str(excinfo.value)
        if isinstance(excinfo.value, SceneError):
            return f"{self.scene_name}: scene fixture error: {excinfo.value}"
        return super().repr_failure(excinfo, style="short")

    def reportinfo(self):
        return self.path, None, f"golden {self.scene_name} [{self.pass_name}]"
