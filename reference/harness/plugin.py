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
* Each worker loads and renders a scene once (a small LRU cache; a scene's passes are adjacent
  in the collection, so xdist's chunks keep them on one worker), reads its golden once.
* Statuses: pass, fail, missing (no golden: fails and prints ``python -m reference render NAME``),
  stale (scene sha256 differs from meta.json's: fails with its own status), error (the scene
  does not load or impl raises). A session whose collection covered the scenes folder but that
  found no fixture, or whose golden tests produced no comparison record, fails. Deselecting
  every golden test on purpose (``-k``, or running only ``tests/chapters``) does not fail; the
  terminal summary says that nothing was compared.
* Render statistics (``stats``, keys :data:`impl.scene.results.RENDER_STATS`, with ``stats["visibility"]`` of a ``[visibility]``
  fixture) are kept per scene (``scenes[NAME]["render"]`` of results.json) and shown on the
  scene page and, as the culled share, on the index.
* xdist: every worker writes ``<report dir>/.parts/<worker>-<id>.json``; the controller merges
  them into ONE report at session end.
"""
from __future__ import annotations

import importlib
import json
import math
import os
import re
import shutil
import time
import uuid
from collections import OrderedDict
from pathlib import Path

import numpy as np
import pytest

from impl.atomic import WriteError, write_text
from impl.scene import SceneError, read_document
from reference import project
from reference.goldens import GoldenError, scene_content_sha256

from . import history, options, report, shard
from .compare import compare_pass

#: Scenes, renders and goldens kept per worker; a scene's passes are adjacent in the
#: collection, so a small cache gives one load/render/read per scene and bounded memory.
RENDER_CACHE_SIZE = 4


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


def stale_reason(scene, golden) -> str:
    """Why a golden no longer belongs to its scene ("" if it does): the fixture (or a file it
    references) changed (``scene_sha256``), or the unchanged fixture now loads to different
    arrays (``scene_content_sha256``, where the golden records it)."""
    recorded = golden.meta.get("scene_sha256")
    if recorded != scene.sha256:
        return (f"the scene's sha256 {scene.sha256[:12]} differs from {golden.path}/meta.json's "
                f"{str(recorded)[:12]}: the fixture or a mesh/texture it references changed after "
                f"the golden was rendered")
    if "scene_content_sha256" in golden.meta:
        now = scene_content_sha256(scene)
        if now != golden.meta["scene_content_sha256"]:
            return (f"the fixture is unchanged but loads to different arrays (content sha256 "
                    f"{now[:12]} vs meta.json's {golden.meta['scene_content_sha256'][:12]}): "
                    f"impl.scene / impl.mesh tessellate it differently since the golden was rendered")
    return ""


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
        self.records: dict[tuple[str, str], dict] = {}
        self.scene_facts: dict[str, dict] = {}
        self.timings = {k: 0.0 for k in ("scene loading", "impl renders", "golden reading",
                                         "comparisons", "report images")}
        self.renders: OrderedDict = OrderedDict()
        self.scenes: dict[Path, object] = {}
        self.goldens: dict[str, object] = {}
        self.tests: dict[str, dict] = {}
        self.golden_nodeids: set[str] = set()
        self.deselected = 0
        self.part_files: list[Path] = []
        self.workers = 0
        self.t_start = time.perf_counter()
        self.notes: list[str] = []
        self.index_path: Path | None = None

    # ------------------------------------------------------------------ collection
    def pytest_report_header(self, config):
        return [f"golden harness: scenes {self.scenes_dir}, goldens {self.golden_dir}, "
                f"report {self.report_dir}/index.html"]

    def pytest_collect_file(self, file_path, parent):
        if file_path.suffix == ".toml" and file_path.parent.resolve() == self.scenes_dir:
            return SceneFile.from_parent(parent, path=file_path)
        return None

    # ------------------------------------------------------------------ services (cached)
    def load_scene(self, path: Path):
        if path not in self.scenes:
            t = time.perf_counter()
            loader = _load_callable(self.config.getini("harness_scene_loader"))
            try:
                self.scenes[path] = loader(path, root=self.scenes_dir)
            finally:
                self.timings["scene loading"] += time.perf_counter() - t
            while len(self.scenes) > RENDER_CACHE_SIZE:
                self.scenes.pop(next(iter(self.scenes)))
        return self.scenes[path]

    def render(self, scene):
        key = str(scene.path)
        if key in self.renders:
            self.renders.move_to_end(key)
            return self.renders[key], 0.0
        t = time.perf_counter()
        result = _load_callable(self.config.getini("harness_renderer"))(scene)
        dt = time.perf_counter() - t
        self.timings["impl renders"] += dt
        self.renders[key] = result
        while len(self.renders) > RENDER_CACHE_SIZE:
            self.renders.popitem(last=False)
        return result, dt

    def golden(self, name: str):
        if name not in self.goldens:
            t = time.perf_counter()
            reader = _load_callable(self.config.getini("harness_golden_reader"))
            self.goldens[name] = reader(name, root=self.golden_dir)
            self.timings["golden reading"] += time.perf_counter() - t
            while len(self.goldens) > RENDER_CACHE_SIZE:
                self.goldens.pop(next(iter(self.goldens)))
        return self.goldens[name]

    # ------------------------------------------------------------------ one golden test
    def run_item(self, item: "GoldenItem") -> None:
        name, pass_name = item.scene_name, item.pass_name
        rel = os.path.relpath(item.path, self.config.rootpath)
        record = {"scene": name, "pass": pass_name, "nodeid": item.nodeid, "fixture": rel,
                  "chapter": item.raw.get("scene", {}).get("chapter", ""), "status": "error",
                  "message": "", "metrics": {}, "gates": [], "params": {}, "overrides": {},
                  "images": {}, "near_threshold": False, "worker": self.worker_id, "timings": {}}
        self.records[(name, pass_name)] = record
        facts = self.scene_facts.setdefault(name, {
            "fixture": rel, "fixture_text": item.text, "chapter": record["chapter"],
            "description": item.raw.get("scene", {}).get("description", ""),
            "disabled": item.disabled, "golden_meta": None, "sha256": "", "render": None})
        try:
            if item.setup_error is not None:
                raise item.setup_error
            scene = self.load_scene(item.path)
            facts["sha256"] = scene.sha256
            policy = options.resolve(scene.compare, pass_name, rel)
            record["params"], record["overrides"] = policy.params, policy.overrides
            golden = self.golden(name)
            facts["golden_meta"] = dict(golden.meta) if golden.exists else None
            broken = self._nonfinite(golden, pass_name)
            if broken:
                record["message"] = (f"{name} [{pass_name}]: ERROR bad golden: {broken}.\n"
                                     f"  Re-render it: python -m reference render {name}")
                raise GoldenFailure(record["message"])
            missing = self._missing(golden, pass_name)
            if missing:
                record["status"] = "missing"
                record["message"] = (f"{name} [{pass_name}]: MISSING golden ({missing}).\n"
                                     f"  Render it with:  python -m reference render {name}")
                raise GoldenFailure(record["message"])
            impl, dt = self.render(scene)
            record["timings"]["render"] = dt
            facts["render"] = report.render_facts(getattr(impl, "stats", {}), scene)
            t = time.perf_counter()
            spp, dof = pbr_sampling(golden.meta)
            comp = compare_pass(pass_name, policy, impl, golden, ssaa=scene.image.ssaa,
                                spp=spp, dof=dof, scene=scene)
            record["timings"]["compare"] = time.perf_counter() - t
            self.timings["comparisons"] += record["timings"]["compare"]
            record.update(metrics=comp.metrics, gates=comp.gates, status=comp.status)
            for gate in comp.gates:          # --junitxml carries them (record_property)
                item.user_properties.append((f"{pass_name}.{gate['metric']}", gate["value"]))
            t = time.perf_counter()
            record["images"], record["diff_scale"] = report.write_comparison_images(
                comp, self.stage_dir, name, pass_name)
            self.timings["report images"] += time.perf_counter() - t
            page = self.report_dir / "scenes" / f"{name}.html#{pass_name}"
            reason = stale_reason(scene, golden)
            if reason:
                record["status"] = "stale"
                verdict = "would pass" if comp.status == "pass" else "would fail: " + "; ".join(comp.failure_lines())
                record["message"] = (
                    f"{name} [{pass_name}]: STALE golden: {reason}.\n"
                    f"  A stale golden is not a regression verdict: the picture may have changed on purpose.\n"
                    f"  If the change was intended: python -m reference render {name}   (all: --stale)\n"
                    f"  A regression is a FAIL against a fresh golden. Against this stale one it {verdict}.\n"
                    f"  report: {page}")
                raise GoldenFailure(record["message"])
            record["near_threshold"] = comp.near_threshold
            if comp.status != "pass":
                record["message"] = (f"{name} [{pass_name}]: FAIL against its golden\n  "
                                     + "\n  ".join(comp.failure_lines()) + f"\n  report: {page}")
                raise GoldenFailure(record["message"])
        except GoldenFailure:
            raise
        except GoldenError as exc:                  # meta.json unreadable: names file and fix
            record["message"] = f"{name} [{pass_name}]: ERROR bad golden: {exc}"
            raise GoldenFailure(record["message"]) from None
        except KeyboardInterrupt:                   # not compared: the report says "K of N"
            del self.records[(name, pass_name)]
            raise
        except Exception as exc:
            record["status"] = "error"
            record["message"] = f"{name} [{pass_name}]: ERROR {type(exc).__name__}: {exc}"
            raise
        finally:
            item.user_properties.append(("golden_status", record["status"]))

    @staticmethod
    def _nonfinite(golden, pass_name: str) -> str:
        """What in the golden files of ``pass_name`` is NaN or infinite ("" if nothing); only
        G-buffer depth may be +inf (the background)."""
        if pass_name == "gbuffer":
            files = {k: ("gbuffer.exr", a) for k, a in (golden.gbuffer or {}).items()}
        else:
            keys = ["book"] if pass_name == "book" else ["pbr", "pbr_variance"]
            files = {k: (f"{k}.exr", getattr(golden, k)) for k in keys}
        for key, (filename, a) in files.items():
            if a is None or a.dtype.kind != "f":
                continue
            bad = np.isnan(a) | (a == -np.inf) if key == "depth" else ~np.isfinite(a)
            count = int(bad.reshape(a.shape[0], a.shape[1], -1).any(-1).sum())
            if count:
                where = f" in {key}" if pass_name == "gbuffer" else ""
                return (f"{golden.path / filename}: {count} pixels are NaN or infinite{where} "
                        f"(a golden must be finite; only depth may be +inf, on the background)")
        return ""

    @staticmethod
    def _missing(golden, pass_name: str) -> str:
        if not golden.exists:
            return f"{golden.path}/meta.json not found"
        need = {"gbuffer": ["gbuffer"], "book": ["book"], "pbr": ["pbr", "pbr_variance"]}[pass_name]
        absent = [k for k in need if getattr(golden, k) is None]
        return f"{golden.path}: no {', '.join(k + '.exr' for k in absent)}" if absent else ""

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

    # ------------------------------------------------------------------ other tests' outcomes
    def pytest_runtest_logreport(self, report):
        if self.is_worker:
            return
        if is_golden_report(report):
            self.golden_nodeids.add(report.nodeid)
            return
        t = self.tests.setdefault(report.nodeid, {"nodeid": report.nodeid, "outcome": "passed",
                                                  "duration": 0.0, "message": ""})
        t["duration"] += report.duration
        if report.when == "call" or report.outcome != "passed":
            if report.outcome == "skipped" and t["outcome"] == "passed":
                t["outcome"] = "skipped"
            elif report.outcome == "failed":
                t["outcome"] = "failed" if report.when == "call" else "error"
                t["message"] = report.longreprtext[-2000:]

    # ------------------------------------------------------------------ session end
    @pytest.hookimpl(tryfirst=True)
    def pytest_sessionstart(self, session):
        if not self.is_worker and not self.config.option.collectonly:
            shutil.rmtree(self.stage_dir, ignore_errors=True)    # left by a killed session
            self.stage_dir.mkdir(parents=True)

    def pytest_collection_finish(self, session):
        self.collected = sum(isinstance(i, GoldenItem) for i in session.items)

    def _part(self) -> dict:
        return {"worker": self.worker_id, "records": list(self.records.values()),
                "deselected": self.deselected,
                "scenes": self.scene_facts, "timings": self.timings}

    def pytest_sessionfinish(self, session, exitstatus):
        if self.config.option.collectonly:
            return
        if self.is_worker:
            folder = self.stage_dir / ".parts"
            folder.mkdir(parents=True, exist_ok=True)
            part = folder / f"{self.worker_id}-{uuid.uuid4().hex[:8]}.json"
            write_text(part, json.dumps(report.json_safe(self._part())))
            self.config.workeroutput["harness_part"] = str(part)
            return
        parts = [self._part()] + [report.json_restore(json.loads(p.read_text()))
                                  for p in self.part_files if p.is_file()]
        for p in self.part_files:
            p.unlink(missing_ok=True)
        if (self.stage_dir / ".parts").is_dir() and not any((self.stage_dir / ".parts").iterdir()):
            (self.stage_dir / ".parts").rmdir()
        records, scenes = [], {}
        timings = {k: 0.0 for k in self.timings}
        for part in parts:
            records += part["records"]
            for name, facts in part["scenes"].items():   # prefer the facts of a worker that rendered
                have = scenes.get(name, {})
                if not have.get("sha256") or (not have.get("render") and facts.get("render")):
                    scenes[name] = facts
            for k, v in part["timings"].items():
                timings[k] = timings.get(k, 0.0) + v
        deselected = max([self.deselected] + [part.get("deselected", 0) for part in parts])
        failed = self._emptiness(records, session.exitstatus, deselected)
        self.notes += report.fix_notes(records)
        runs, history_note = history.load(self.report_dir)
        history.annotate(records, runs)
        timings["numeric and other tests (sum of durations)"] = sum(t["duration"] for t in self.tests.values())
        timings["session wall"] = time.perf_counter() - self.t_start
        info = {"finished": time.strftime("%Y-%m-%d %H:%M:%S"), "workers": max(self.workers, 1),
                "shard": "/".join(map(str, self.shard)) if self.shard else None,
                "timings": timings, "notes": self.notes,
                "empty_reason": " ".join(self.notes),
                "history": {"runs": len(runs), "note": history_note,
                            "previous": runs[-1].get("time") if runs else None}}
        if exitstatus == pytest.ExitCode.INTERRUPTED:
            self.interrupted = info["interrupted"] = {"compared": len(records),
                                                      "collected": max(self.collected, len(records))}
        t = time.perf_counter()
        self.records_merged, self.timings_merged = records, timings
        try:
            report.write_report(self.stage_dir, records, list(self.tests.values()), info, scenes)
            self.index_path = report.publish(self.stage_dir, self.report_dir,
                                             partial=self.interrupted is not None)
            if self.interrupted is None:
                history.append(self.report_dir, runs, records, history.git_commit(self.config.rootpath))
        except WriteError as exc:  # a full disk, a read-only folder: one line, the old pages kept
            shutil.rmtree(self.stage_dir, ignore_errors=True)
            self.notes.append(f"FAILED: the report was not written: {exc}")
            self.index_path, failed = self.report_dir / "index.html (not written)", True
        except Exception:          # a report bug must fail the session loudly, not hide results
            import traceback
            shutil.rmtree(self.stage_dir, ignore_errors=True)    # the previous report stays
            self.notes.append("FAILED: writing the report raised:\n" + traceback.format_exc())
            self.index_path, failed = self.report_dir / "index.html (not written)", True
        timings["report pages"] = time.perf_counter() - t
        if failed and session.exitstatus in (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED):
            session.exitstatus = pytest.ExitCode.TESTS_FAILED

    def _scenes_in_collection(self) -> bool:
        invocation = self.config.invocation_params.dir
        for arg in self.config.args:
            p = (invocation / arg.split("::", 1)[0]).resolve()
            if p == self.scenes_dir or p.parent == self.scenes_dir or self.scenes_dir.is_relative_to(p):
                return True
        return False

    def _emptiness(self, records, exitstatus, deselected: int) -> bool:
        """Decide whether "nothing was compared" fails the session (see the module docstring)."""
        if not self._scenes_in_collection():
            self.notes.append("Golden comparisons were not collected (the scenes folder is not "
                              "among this run's paths).")
            return False
        fixtures = sorted(self.scenes_dir.glob("*.toml")) if self.scenes_dir.is_dir() else []
        if not fixtures:
            self.notes.append(f"FAILED: no scene fixture (*.toml) in {self.scenes_dir}: nothing "
                              f"was compared. Add fixtures or point --scenes-dir at them.")
            return True
        if not self.golden_nodeids:
            if exitstatus in (pytest.ExitCode.INTERRUPTED, pytest.ExitCode.USAGE_ERROR,
                              pytest.ExitCode.INTERNAL_ERROR):
                self.notes.append("FAILED: the session was interrupted before any golden "
                                  "comparison ran (see the errors above).")
                return True
            if deselected:
                self.notes.append(f"Nothing was compared: all {deselected} golden tests of the "
                                  f"{len(fixtures)} fixtures were deselected (-k/-m/--deselect) on purpose.")
                return False
            self.notes.append(f"FAILED: {len(fixtures)} fixtures in {self.scenes_dir} but no golden "
                              f"test ran.")
            return True
        if not records:
            self.notes.append(f"FAILED: {len(self.golden_nodeids)} golden tests ran but no "
                              f"comparison record reached the controller (a worker crashed?).")
            return True
        fixtures_names = {p.stem for p in fixtures}
        unused = sorted(p.name for p in self.golden_dir.iterdir()
                        if p.is_dir() and not p.name.startswith(".") and p.name not in fixtures_names) \
            if self.golden_dir.is_dir() else []
        if unused:
            self.notes.append(f"Unused goldens (no fixture in {self.scenes_dir}): {', '.join(unused)}; "
                              f"delete them if their fixture was removed on purpose.")
        if len(records) < len(self.golden_nodeids):
            self.notes.append(f"FAILED: {len(self.golden_nodeids)} golden tests ran but only "
                              f"{len(records)} comparison records were merged.")
            return True
        return False

    def pytest_terminal_summary(self, terminalreporter):
        if self.is_worker or self.index_path is None:
            return
        tr = terminalreporter
        tr.section("golden harness")
        counts = {}
        for r in self.records_merged:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
        near = sum(1 for r in self.records_merged if r.get("near_threshold"))
        tr.write_line("comparisons: " + (", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
                                         or "none") + (f" (near threshold: {near})" if near else ""))
        for note in self.notes:
            tr.write_line(note)
        failing = [r for r in self.records_merged if r["status"] != "pass"]
        for r in sorted(failing, key=lambda r: (r["scene"], r["pass"])):
            tr.write_line(f"  {r['status'].upper():<7} {r['scene']} [{r['pass']}]{history.label(r)}: "
                          f"{self.report_dir / 'scenes' / (r['scene'] + '.html')}#{r['pass']}")
        tr.write_line("time split (s; summed over workers): " + ", ".join(
            f"{k} {v:.2f}" for k, v in self.timings_merged.items() if not math.isnan(v)))
        if self.interrupted:
            previous = self.report_dir / "index.html"
            tr.write_line(f"interrupted: {self.interrupted['compared']} of "
                          f"{self.interrupted['collected']} golden comparisons ran; partial "
                          f"report: {self.index_path}")
            tr.write_line(f"the previous complete report is kept: {previous}" if previous.is_file()
                          else "there is no previous complete report")
            return
        tr.write_line(f"report: {self.index_path}")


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
        if isinstance(excinfo.value, ValueError) and type(excinfo.value).__name__ == "SceneError":
            return f"{self.scene_name}: scene fixture error: {excinfo.value}"
        return super().repr_failure(excinfo, style="short")

    def reportinfo(self):
        return self.path, None, f"golden {self.scene_name} [{self.pass_name}]"
