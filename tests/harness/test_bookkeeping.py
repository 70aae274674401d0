"""The harness's parts apart from pytest: the one cache (reference/harness/cache.py), the typed
records and their results.json form (records.py), and the session bookkeeping (bookkeeping.py:
xdist parts, merging, the rules for a session that compared nothing, the exit status)."""
from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from reference.harness import bookkeeping
from reference.harness.cache import TimedCache
from reference.harness.records import GoldenRecord, SceneFacts, SuiteOutcome, keep_better_facts, worst_headroom

#: The keys of a comparison in results.json, in order, as the harness wrote them before the
#: records were typed (a full record: with images, history and headroom).
RESULTS_KEYS = ["scene", "pass", "nodeid", "fixture", "chapter", "status", "message", "metrics", "gates",
                "params", "overrides", "images", "near_threshold", "worker", "timings", "diff_scale",
                "since_last", "trend", "worst_headroom"]
GATE = {"metric": "ssim", "threshold": 0.99, "value": 0.995, "headroom": 0.5, "bound": "min", "passed": True}


# ---------------------------------------------------------------- cache

def test_the_cache_computes_once_per_key_and_drops_the_least_recently_used():
    calls = []
    cache = TimedCache(lambda x: calls.append(x) or x * 10, size=2)
    assert cache("a", 1)[0] == 10 and cache("b", 2)[0] == 20
    value, seconds = cache("a", 1)                   # a hit: no call, no time
    assert (value, seconds) == (10, 0.0) and calls == [1, 2]
    cache("c", 3)                                    # evicts b (a was used more recently)
    assert "a" in cache and "b" not in cache and "c" in cache
    cache("b", 2)
    assert calls == [1, 2, 3, 2] and cache.seconds > 0


def test_a_failing_computation_is_timed_and_not_cached():
    def boom(x):
        raise RuntimeError(x)
    cache = TimedCache(boom)
    for _ in range(2):
        with pytest.raises(RuntimeError):
            cache("k", "no")
    assert "k" not in cache and cache.seconds > 0
    with pytest.raises(ValueError, match="size >= 1"):
        TimedCache(boom, size=0)


# ---------------------------------------------------------------- records

def full_record() -> GoldenRecord:
    return GoldenRecord(scene="s", pass_name="book", nodeid="scenes/s.toml::test_golden[s-book]",
                        fixture="scenes/s.toml", chapter=15, status="pass", metrics={"ssim": 0.995},
                        gates=[GATE], images={"impl": "img/s/book-impl.png"}, diff_scale=0.1,
                        since_last={"change": ""}, trend={"runs": 1, "gates": {}}, worst_headroom=0.5)


def test_records_keep_the_results_json_format():
    data = full_record().to_json()
    assert list(data) == RESULTS_KEYS
    assert GoldenRecord.from_json(data) == full_record()
    # a record that stopped before its images (missing, error) has no diff_scale, as before
    assert "diff_scale" not in GoldenRecord("s", "gbuffer", status="missing").to_json()
    # what older or hand-written files leave out gets the defaults
    assert GoldenRecord.from_json({"scene": "s", "pass": "book"}) == GoldenRecord("s", "book")
    facts = SceneFacts("s", fixture="f.toml", sha256="ab", render={"triangles_drawn": 3})
    assert list(facts.to_json()) == ["fixture", "fixture_text", "chapter", "description", "disabled",
                                     "golden_meta", "sha256", "render"]
    assert SceneFacts.from_json("s", facts.to_json()) == facts
    assert list(SuiteOutcome("t::x").to_json()) == ["nodeid", "outcome", "duration", "message"]


def test_worst_headroom_ignores_gates_without_a_threshold():
    r = GoldenRecord("s", "book", gates=[GATE, dict(GATE, threshold=None, headroom=-5.0)])
    assert worst_headroom(r) == 0.5
    assert worst_headroom(GoldenRecord("s", "book")) != worst_headroom(GoldenRecord("s", "book"))   # nan


def test_scene_facts_of_a_worker_that_loaded_and_rendered_win():
    scenes = {}
    keep_better_facts(scenes, SceneFacts("s"))                           # setup error: nothing loaded
    keep_better_facts(scenes, SceneFacts("s", sha256="ab"))
    assert scenes["s"].sha256 == "ab"
    keep_better_facts(scenes, SceneFacts("s", sha256="ab", render={"n": 1}))
    keep_better_facts(scenes, SceneFacts("s", sha256="ab"))               # does not replace a render
    keep_better_facts(scenes, SceneFacts("s"))
    assert scenes["s"].render == {"n": 1}


def phase(when, outcome, duration=0.5, text=""):
    return SimpleNamespace(when=when, outcome=outcome, duration=duration, longreprtext=text)


def test_suite_outcomes_fold_the_phases():
    t = SuiteOutcome("a::b")
    for rep in (phase("setup", "passed"), phase("call", "failed", text="boom"), phase("teardown", "passed")):
        t.add(rep)
    assert (t.outcome, t.duration, t.message) == ("failed", 1.5, "boom")
    t = SuiteOutcome("a::c")
    t.add(phase("setup", "failed", text="fixture broke"))
    assert (t.outcome, t.message) == ("error", "fixture broke")
    t = SuiteOutcome("a::d")
    t.add(phase("setup", "skipped"))
    assert t.outcome == "skipped"


# ---------------------------------------------------------------- parts and merging

def test_parts_round_trip_through_their_file_and_merge(tmp_path):
    worker = bookkeeping.Part("gw0", [GoldenRecord("b", "book", status="fail", gates=[dict(GATE, headroom=float("-inf"))])],
                              {"b": SceneFacts("b", sha256="x", render={"n": 2})},
                              dict.fromkeys(bookkeeping.TIMINGS, 1.0), deselected=3)
    path = worker.write(tmp_path / ".parts")
    assert path.parent == tmp_path / ".parts" and path.name.startswith("gw0-")
    back = bookkeeping.Part.read(path)
    assert back == worker and back.records[0].gates[0]["headroom"] == float("-inf")   # "-inf" restored
    main = bookkeeping.Part("main", [GoldenRecord("a", "book", status="pass")], {"b": SceneFacts("b")},
                            dict.fromkeys(bookkeeping.TIMINGS, 0.5), deselected=3)
    merged = bookkeeping.merge_parts([main, back])
    assert [r.key for r in merged.records] == [("a", "book"), ("b", "book")]
    assert merged.scenes["b"].render == {"n": 2} and merged.deselected == 3
    assert merged.timings == dict.fromkeys(bookkeeping.TIMINGS, 1.5) and list(merged.timings) == list(bookkeeping.TIMINGS)


# ---------------------------------------------------------------- a session that compared nothing

def folders(tmp_path, fixtures=("a", "b"), goldens=("a", "b", "old")):
    scenes, golden = tmp_path / "scenes", tmp_path / "golden"
    scenes.mkdir()
    for name in fixtures:
        (scenes / f"{name}.toml").write_text("")
    for name in goldens:
        (golden / name).mkdir(parents=True)
    (golden / ".a.tmp-1").mkdir()
    return dict(scenes_dir=scenes, golden_dir=golden)


def rule(tmp_path, fixtures=("a", "b"), **kw):
    args = dict(collected=True, golden_tests_ran=4, records=4, exitstatus=pytest.ExitCode.OK, deselected=0)
    return bookkeeping.emptiness(**folders(tmp_path, fixtures), **(args | kw))


def test_emptiness_rules(tmp_path_factory):
    def t():
        return tmp_path_factory.mktemp("rule")
    assert rule(t(), collected=False) == (False, ["Golden comparisons were not collected (the scenes "
                                                  "folder is not among this run's paths)."])
    failed, notes = rule(t(), fixtures=())
    assert failed and notes[0].startswith("FAILED: no scene fixture (*.toml) in ")
    failed, notes = rule(t(), golden_tests_ran=0, records=0, exitstatus=pytest.ExitCode.INTERRUPTED)
    assert failed and "interrupted before any golden comparison ran" in notes[0]
    failed, notes = rule(t(), golden_tests_ran=0, records=0, deselected=4)
    assert not failed and notes == ["Nothing was compared: all 4 golden tests of the 2 fixtures were "
                                    "deselected (-k/-m/--deselect) on purpose."]
    failed, notes = rule(t(), golden_tests_ran=0, records=0)
    assert failed and notes[0].endswith("but no golden test ran.")
    failed, notes = rule(t(), records=0)
    assert failed and "no comparison record reached the controller" in notes[0]
    failed, notes = rule(t(), records=3)
    assert failed and notes[0].startswith("Unused goldens (no fixture in ") and ": old; delete" in notes[0]
    assert notes[1] == "FAILED: 4 golden tests ran but only 3 comparison records were merged."
    assert rule(t())[0] is False


def test_exit_status_only_turns_success_into_failure():
    ok, empty, failed, stop = (pytest.ExitCode.OK, pytest.ExitCode.NO_TESTS_COLLECTED,
                               pytest.ExitCode.TESTS_FAILED, pytest.ExitCode.INTERRUPTED)
    assert [bookkeeping.exit_status(s, True) for s in (ok, empty, failed, stop)] == [failed, failed, failed, stop]
    assert [bookkeeping.exit_status(s, False) for s in (ok, empty, stop)] == [ok, empty, stop]


def test_scenes_in_collection(tmp_path):
    scenes = tmp_path / "tests" / "scenes"
    for args, expected in ((["tests"], True), (["tests/scenes"], True), (["tests/scenes/a.toml::x"], True),
                           (["tests/chapters"], False), ([], False), (["."], True)):
        assert bookkeeping.scenes_in_collection(args, tmp_path, scenes) is expected, args
    assert bookkeeping.unused_goldens(Path(tmp_path / "nowhere"), set()) == []


def test_summary_lines_list_counts_failures_with_their_pages_and_the_report(tmp_path):
    merged = bookkeeping.Part("merged", [GoldenRecord("b", "book", status="fail", since_last={"change": "newly failing"}),
                                         GoldenRecord("a", "gbuffer", status="pass", near_threshold=True),
                                         GoldenRecord("a", "book", status="stale")],
                              timings={"scene loading": 1.0, "report pages": float("nan")})
    lines = bookkeeping.summary_lines(merged, ["a note"], tmp_path, tmp_path / "index.html", None)
    assert lines == ["comparisons: fail 1, pass 1, stale 1 (near threshold: 1)", "a note",
                     f"  STALE   a [book]: {tmp_path}/scenes/a.html#book",
                     f"  FAIL    b [book] (new failure): {tmp_path}/scenes/b.html#book",
                     "time split (s; summed over workers): scene loading 1.00",
                     f"report: {tmp_path / 'index.html'}"]
    partial = tmp_path / "interrupted" / "index.html"
    lines = bookkeeping.summary_lines(bookkeeping.Part("m", timings={}), [], tmp_path, partial,
                                      {"compared": 0, "collected": 8})
    assert lines[0] == "comparisons: none" and lines[-2:] == [
        f"interrupted: 0 of 8 golden comparisons ran; partial report: {partial}",
        "there is no previous complete report"]
