"""Issue 12 item 4, a report that remembers: history.json in the report folder (bounded,
atomic, with commit and time), "since last run" on the index (newly failing / passing, still
failing since, headroom moves) with its filter, trend plots on the scene pages, the terminal's
"(new failure)", and a missing or corrupt history file (the run still reports and says so)."""
import json
import subprocess

import numpy as np

from reference.exr import write_rgb_exr
from reference.goldens import read_golden
from reference.harness import history
from reference.harness.records import GoldenRecord

from builders import add_scene, results

pytest_plugins = ["pytester"]


def shift_golden(pytester, name, delta):
    """Brighten the golden's book image by ``delta`` (the hashes stay: a fail, not stale)."""
    folder = pytester.path / "golden" / name
    book = read_golden(name, pytester.path / "golden").book
    write_rgb_exr(folder / "book.exr", (book + np.float32(delta)).astype(np.float32))


def since(pytester):
    return {(r["scene"], r["pass"]): r["since_last"] for r in results(pytester)["comparisons"]}


def test_runs_are_remembered_and_changes_are_shown(project):
    pytester, fakes = project
    for name in ("a", "b", "c"):
        add_scene(pytester, fakes, name, "[fake]\n")
    originals = {n: (pytester.path / "golden" / n / "book.exr").read_bytes() for n in "bc"}
    first = pytester.runpytest_inprocess()
    assert first.ret == 0
    assert "No run history yet: history.json starts with this run." in (pytester.path / "reports" / "index.html").read_text()
    assert all(s["change"] == "" for s in since(pytester).values())
    stored = json.loads((pytester.path / "reports" / "history.json").read_text())
    assert len(stored["runs"]) == 1 and stored["runs"][0]["verdicts"]["a/book"]["status"] == "pass"
    assert set(stored["runs"][0]["verdicts"]["a/book"]["gates"]) == {
        "max_abs_error_stable", "mean_abs_error", "over_tolerance_fraction", "ssim"}

    shift_golden(pytester, "b", 0.05)             # b's book fails from now on
    shift_golden(pytester, "c", 1e-4)             # c still passes, its mean error headroom halves
    second = pytester.runpytest_inprocess()
    assert second.ret == 1
    report = pytester.path / "reports"
    second.stdout.fnmatch_lines([f"  FAIL    b [book] (new failure): {report / 'scenes' / 'b.html'}#book"])
    got = since(pytester)
    assert got[("b", "book")]["change"] == "newly failing" and got[("b", "gbuffer")]["change"] == ""
    moves = {m["metric"]: (m["before"], m["after"]) for m in got[("c", "book")]["moves"]}
    assert got[("c", "book")]["change"] == "" and moves["mean_abs_error"][0] == 1.0
    assert abs(moves["mean_abs_error"][1] - 0.5) < 0.01        # 1e-4 of the 2e-4 threshold
    index = (report / "index.html").read_text()
    assert index.count('data-changed="1"') == 2 and 'id="changed-only"' in index
    assert '<span class="gate-fail">newly failing</span>' in index
    assert "mean_abs_error headroom 1 &rarr; 0.5" in index
    page = (report / "scenes" / "b.html").read_text()
    assert "since the last run: newly failing; it was pass" in page
    assert page.count('<svg class="trend"') == 2 and "<polyline" in page

    third = pytester.runpytest_inprocess()
    assert third.ret == 1
    runs = json.loads((report / "history.json").read_text())["runs"]
    assert since(pytester)[("b", "book")] | {"moves": []} == {
        "change": "still failing", "moves": [], "failing_since": runs[1]["time"], "previous": "fail"}
    third.stdout.fnmatch_lines([f"  FAIL    b ?book? (failing since {runs[1]['time']}): *"])

    for name, data in originals.items():
        (pytester.path / "golden" / name / "book.exr").write_bytes(data)
    pytester.runpytest_inprocess()
    assert since(pytester)[("b", "book")]["change"] == "newly passing"
    assert len(json.loads((report / "history.json").read_text())["runs"]) == 4
    trend = results(pytester)["comparisons"][3]["trend"]                 # b's book, 4 runs
    assert trend["runs"] == 4 and [k for k, _ in trend["gates"]["ssim"]] == [0, 1, 2, 3]


def test_a_corrupt_history_is_set_aside_and_the_run_still_reports(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "a", "[fake]\n")
    (pytester.path / "reports").mkdir()
    (pytester.path / "reports" / "history.json").write_text('{"runs": [1, 2')
    res = pytester.runpytest_inprocess()
    assert res.ret == 0
    index = (pytester.path / "reports" / "index.html").read_text()
    assert "was unreadable (JSONDecodeError" in index and "history.json.corrupt" in index
    assert (pytester.path / "reports" / "history.json.corrupt").read_text() == '{"runs": [1, 2'
    assert len(json.loads((pytester.path / "reports" / "history.json").read_text())["runs"]) == 1
    (pytester.path / "reports" / "history.json").write_text('{"runs": {"not": "a list"}}')
    assert pytester.runpytest_inprocess().ret == 0
    assert "runs&#39; is not a list of runs" in (pytester.path / "reports" / "index.html").read_text()


def test_the_history_is_bounded_atomic_and_names_the_commit(tmp_path):
    records = [GoldenRecord(scene="s", pass_name="book", status="pass",
                            gates=[{"metric": "ssim", "threshold": 0.999, "value": 1.0, "headroom": 1.0}])]
    runs = []
    for _ in range(history.MAX_RUNS + 7):
        history.append(tmp_path, runs, records, "abc123")
        runs, note = history.load(tmp_path)
        assert note == ""
    assert len(runs) == history.MAX_RUNS and runs[-1]["commit"] == "abc123"
    assert [p.name for p in tmp_path.iterdir()] == ["history.json"]          # no temp files left
    assert history.git_commit(tmp_path) is None                               # not a git checkout
    subprocess.run(["git", "init", "-q", str(tmp_path / "repo")], check=True)
    subprocess.run(["git", "-C", str(tmp_path / "repo"), "-c", "user.name=t", "-c", "user.email=t@t",
                    "commit", "-q", "--allow-empty", "-m", "x"], check=True)
    head = subprocess.run(["git", "-C", str(tmp_path / "repo"), "rev-parse", "--short=12", "HEAD"],
                          capture_output=True, text=True).stdout.strip()
    assert history.git_commit(tmp_path / "repo") == head


def test_trend_svg_clips_to_the_plot_and_marks_the_threshold():
    svg = history.trend_svg({"runs": 3, "gates": {"ssim": [[0, 1.0], [1, -5.0], [2, float("nan")]]}})
    assert svg.startswith('<svg class="trend"') and 'stroke-dasharray="3,3"' in svg
    points = svg.split('points="')[1].split('"')[0].split()
    ys = [float(p.split(",")[1]) for p in points]
    assert ys == [4.0, 56.0, 56.0]                            # 1 at the top, below -1 clipped
    assert history.trend_svg({"runs": 1, "gates": {}}) == ""


def _record(scene, status):
    return GoldenRecord(scene=scene, pass_name="book", status=status,
                        gates=[{"metric": "ssim", "threshold": 0.999, "value": 0.9, "headroom": -1.0}])


def test_a_run_of_a_subset_or_of_nothing_does_not_make_the_other_scenes_new(tmp_path):
    """Each comparison is judged against the last run that compared it: a `-k a` run in between
    leaves b "still failing since" its first failure, not "new"; a run that compared nothing
    (`pytest tests/harness`) is not added to the file at all."""
    runs = []
    for records in ([_record("a", "pass"), _record("b", "fail")],      # the full run
                    [_record("a", "pass")],                             # a run of -k a
                    []):                                                # a run that compared nothing
        history.append(tmp_path, runs, records, None)
        runs, _ = history.load(tmp_path)
    assert [sorted(r["verdicts"]) for r in runs] == [["a/book", "b/book"], ["a/book"]]
    now = [_record("a", "pass"), _record("b", "fail"), _record("c", "pass")]
    history.annotate(now, runs)
    a, b, c = (r.since_last for r in now)
    assert a["change"] == "" and a["previous"] == "pass"
    assert b["change"] == "still failing" and b["previous"] == "fail"
    assert b["failing_since"] == runs[0]["time"]
    assert c["change"] == "new" and c["previous"] is None
