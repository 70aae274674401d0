"""The HTML reports of the golden harness (Jinja2, autoescaped, offline, no network assets).

``reports/index.html``     one row per scene, failures first (:mod:`.index_rows`): status,
                           worst gate as value / threshold (ratio), since when, one lazy
                           thumbnail; a click opens its passes (gates, metrics, culling,
                           thumbnails); filters (plain CSS) and sortable columns; pages of
                           ``index_rows.PAGE_SIZE`` scenes (``index-2.html``, ...)
``reports/all-scenes.html`` every scene by name, with its status and a link to its page
``reports/scenes/N.html``  per scene: impl | golden | flicker | signed diff | SSIM | FLIP | pass maps,
                           gates and every metric, rendering / culling statistics, golden
                           provenance, the fixture text
``reports/chapters.html``  the numerical suites (tests/chapters/test_chNN_*) per chapter
``reports/results.json``   every record with every metric, for tools
"""
from __future__ import annotations

import json
import math
import re
import shutil
import time
import urllib.parse
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from impl.atomic import synced_once, write_text

from . import history, images, index_rows
from .json_values import json_restore, json_safe  # noqa: F401  (report.json_safe / json_restore)
from .compare import Comparison
from .records import STATUSES, GoldenRecord, SceneFacts, SuiteOutcome, worst_headroom

GENERATED = ("index.html", "all-scenes.html", "chapters.html", "results.json", "scenes", "img", ".parts",
             "browser-check.png", "interrupted")
INDEX_PAGES = "index-[0-9]*.html"  # the index's pages after the first (index_rows.page_name)
PARTIAL = "interrupted"          # where an interrupted session's partial report goes
PANEL_WIDTH = 256


def clear(out_dir: Path) -> None:
    """Remove what an earlier run generated (never anything else, e.g. the README)."""
    for p in [out_dir / name for name in GENERATED] + sorted(out_dir.glob(INDEX_PAGES)):
        if p.is_dir():
            shutil.rmtree(p, ignore_errors=True)
        elif p.exists():
            p.unlink()


def publish(stage: Path, out_dir: Path, partial: bool = False) -> Path:
    """Move a finished report from ``stage`` into ``out_dir`` (replacing what an earlier run
    generated there), or, for an interrupted session, into ``out_dir/interrupted`` (the previous
    complete report stays). Returns the index path."""
    target = out_dir / PARTIAL if partial else out_dir
    if partial:
        shutil.rmtree(target, ignore_errors=True)
        stage.rename(target)
        return target / "index.html"
    clear(out_dir)
    for entry in stage.iterdir():
        entry.rename(out_dir / entry.name)
    stage.rmdir()
    return out_dir / "index.html"


def write_comparison_images(comp: Comparison, out_dir: Path, scene: str,
                            pass_name: str) -> tuple[dict[str, str], float]:
    """PNG files of one comparison under ``img/<scene>/``; returns paths relative to
    ``out_dir`` and the scale of the signed diff heatmap."""
    folder = out_dir / "img" / scene
    folder.mkdir(parents=True, exist_ok=True)
    rel = {}

    def path(kind):
        rel[kind] = f"img/{scene}/{pass_name}-{kind}.png"
        return out_dir / rel[kind]

    images.write_linear(path("impl"), comp.images["impl"])
    images.write_linear(path("golden"), comp.images["golden"])
    scale = images.write_signed(path("diff"), comp.maps["signed_diff"])
    if "ssim" in comp.maps:
        images.write_map(path("ssim"), comp.maps["ssim"], 0.0, 1.0, images.GRAY)
    if "flip" in comp.maps:
        images.write_map(path("flip"), comp.maps["flip"], 0.0, 1.0)
    if "gbuffer_errors" in comp.maps:
        images.write_classes(path("gbuffer_errors"), comp.maps["gbuffer_errors"])
    if "z" in comp.maps:
        images.write_map(path("z"), comp.maps["z"], 0.0, 2.0)
    return rel, scale


def fix_notes(records: list[GoldenRecord]) -> list[str]:
    """The commands that make the missing goldens and re-render the stale ones."""
    notes = []
    for status, what in (("missing", "render the missing goldens"),
                         ("stale", "re-render the stale goldens (after checking the change was intended)")):
        names = sorted({r.scene for r in records if r.status == status})
        if names:
            notes.append(f"To {what}: python -m reference render {' '.join(names)}")
    return notes


def _fmt(v, digits: int = 6):
    if v is None:
        return "\u2014"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return f"{v:.{digits}g}"
    return str(v)


def _stat(v) -> str:
    """One statistic as compact text: lists comma-separated (rooms: "bedroom1, hallway"),
    nested lists in parentheses (rectangles), dicts as "key: value; ..."."""
    if isinstance(v, dict):
        return "; ".join(f"{k}: {_stat(x)}" for k, x in v.items()) or "none"
    if isinstance(v, (list, tuple)):
        if not v:
            return "none"
        return ", ".join(f"({_stat(x)})" if isinstance(x, (list, tuple)) else _stat(x) for x in v)
    return _fmt(v, 4)


def render_facts(stats: dict, scene) -> dict:
    """What the report keeps of one impl render: its ``stats`` (the keys of
    :data:`impl.scene.results.RENDER_STATS`: objects and triangles submitted, triangles drawn,
    ``timings_ms`` and, for a ``[visibility]`` fixture, ``visibility`` = the statistics of
    ``impl.visibility.select_objects``, chapter 16) plus the fixture's totals ``objects_total`` /
    ``triangles_total``; JSON-safe."""
    objects = getattr(scene, "objects", None)
    facts = dict(stats or {})
    if objects is not None:
        facts["objects_total"] = len(objects)
        facts["triangles_total"] = int(sum(len(o.indices) for o in objects))
    return json_safe(facts)


def culling_badge(render: dict | None) -> dict | None:
    """The index's culling cell of a scene whose render used ``[visibility]`` (else None):
    text "culled C/N objects", a tooltip with the method and triangle counts, and the culled
    share for sorting."""
    vis = (render or {}).get("visibility")
    if not isinstance(vis, dict):
        return None
    total = vis.get("objects_total", render.get("objects_total"))
    chosen = vis.get("objects_selected", render.get("objects_submitted"))
    if not isinstance(total, int) or not isinstance(chosen, int):
        return {"text": f"{vis.get('method', '?')}: no counts", "title": "", "fraction": None}
    tris = (f", {vis['triangles_selected']} of {vis['triangles_total']} triangles"
            if "triangles_selected" in vis and "triangles_total" in vis else "")
    return {"text": f"culled {total - chosen}/{total} objects",
            "title": f"{vis.get('method', '?')}: {chosen} of {total} objects submitted{tris}",
            "fraction": (total - chosen) / total if total else 0.0}


def _sortval(v):
    if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
        v = float(v)
        return "" if math.isnan(v) else ("1e308" if v == math.inf else ("-1e308" if v == -math.inf else repr(v)))
    return ""


def _env():
    import jinja2
    import markupsafe
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(Path(__file__).parent / "templates"),
                             autoescape=True)
    env.filters["fmt"] = _fmt
    env.filters["sortval"] = _sortval
    env.filters["stat"] = _stat
    env.filters["ratio"] = lambda q: f"{q:,.0f}" if isinstance(q, float) and 1e3 <= q < math.inf else _fmt(q, 3)
    env.filters["trend_svg"] = lambda trend: markupsafe.Markup(history.trend_svg(trend or {}))
    env.globals["changed"] = history.changed
    env.filters["url"] = lambda path: urllib.parse.quote(str(path))   # "a#b" -> "a%23b"
    return env


CHAPTER_FILE = re.compile(r"(?:^|/)test_ch(\d+)_[^/]*\.py$")


def group_tests(tests: list[SuiteOutcome]) -> list[dict]:
    """Group test outcomes: per chapter for ``test_chNN_*.py`` files, per folder otherwise."""
    groups: dict[tuple, dict] = {}
    for t in tests:
        path = t.nodeid.split("::", 1)[0]
        m = CHAPTER_FILE.search(path)
        key = (0, int(m.group(1)), "") if m else (1, 0, str(Path(path).parent))
        g = groups.setdefault(key, {"title": f"chapter {int(m.group(1))}" if m else f"{Path(path).parent}",
                                    "files": set(), "passed": 0, "failed": 0, "skipped": 0,
                                    "duration": 0.0, "failures": []})
        g["files"].add(path)
        g["duration"] += t.duration
        outcome = t.outcome
        if outcome == "passed":
            g["passed"] += 1
        elif outcome == "skipped":
            g["skipped"] += 1
        else:
            g["failed"] += 1
            g["failures"].append(t)
    out = []
    for key in sorted(groups):
        g = groups[key]
        g["files"] = sorted(g["files"])
        out.append(g)
    return out


@synced_once()              # many small pages in a staging folder: one sync, not one per page
def write_report(out_dir: Path, records: list[GoldenRecord], tests: list[SuiteOutcome], session: dict,
                 scenes: dict[str, SceneFacts]) -> Path:
    """Write index.html, one page per scene, chapters.html and results.json; returns the
    index path. ``records`` are the per scene x pass results, ``tests`` the outcomes of the
    other tests, ``scenes`` per-scene facts (fixture text, golden meta, disabled passes)."""
    t0 = time.perf_counter()
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "scenes").mkdir(exist_ok=True)
    env = _env()
    order = {p: k for k, p in enumerate(("gbuffer", "book", "pbr"))}
    records = sorted(records, key=lambda r: (r.scene, order.get(r.pass_name, 9)))
    tests = sorted(tests, key=lambda t: t.nodeid)        # one order, however the run was split
    scenes = dict(sorted(scenes.items()))
    for r in records:
        r.worst_headroom = worst_headroom(r)
    counts = Counter(r.status for r in records)
    counts = {st: counts.get(st, 0) for st in STATUSES}
    counts["near"] = sum(1 for r in records if r.near_threshold)
    common = {"root": "", "panel_width": PANEL_WIDTH}
    screenshot = "browser-check.png" if (out_dir / "browser-check.png").exists() else None

    by_scene = defaultdict(list)
    for r in records:
        by_scene[r.scene].append(r)
    gradients = {"diverging": images.css_gradient(images.DIVERGING),
                 "gray": images.css_gradient(images.GRAY), "magma": images.css_gradient(images.MAGMA)}
    scene_tpl = env.get_template("scene.html")
    for name, recs in by_scene.items():
        facts = scenes.get(name) or SceneFacts(name, chapter=recs[0].chapter)
        html = scene_tpl.render(common | {"root": "../"}, scene=facts, records=recs,
                                gradients=gradients, classes=images.GBUFFER_CLASSES)
        write_text(out_dir / "scenes" / f"{name}.html", html)

    timings = dict(session.get("timings", {}))
    session = dict(session, timings=timings)
    rows = index_rows.scene_rows(records)
    culling = {name: culling_badge(facts.render) for name, facts in scenes.items()}
    index_tpl = env.get_template("index.html")
    for page in index_rows.pages(rows):
        write_text(out_dir / page["name"], index_tpl.render(
            common, records=records, page=page, summary=index_rows.summary(rows), counts=counts,
            statuses=STATUSES, session=session, screenshot=screenshot, culling=culling))
    write_text(out_dir / "all-scenes.html", env.get_template("all_scenes.html").render(
        common, rows=sorted(rows, key=lambda row: row["scene"])))

    groups = group_tests(tests)
    totals = {"total": len(tests), "passed": sum(g["passed"] for g in groups),
              "failed": sum(g["failed"] for g in groups), "skipped": sum(g["skipped"] for g in groups)}
    write_text(out_dir / "chapters.html", env.get_template("chapters.html").render(
        common, groups=groups, totals=totals))

    timings["report writing"] = time.perf_counter() - t0
    results = {"session": session, "counts": counts, "comparisons": [r.to_json() for r in records],
               "tests": [t.to_json() for t in tests],
               "scenes": {name: facts.to_json() for name, facts in scenes.items()}}
    write_text(out_dir / "results.json", json.dumps(json_safe(results), indent=1))
    return out_dir / "index.html"

