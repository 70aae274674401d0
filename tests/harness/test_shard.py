"""Issue 12 items 3 and 5: ``--shard=K/N`` (deterministic, balanced by the goldens' recorded
cost), ``python -m reference merge-reports`` (two shards merged = one run's verdicts, records
and pages, apart from timings), ``python -m reference render --shard``, the gating metrics as
JUnit properties, and the terminal summary's list of failing scenes with their pages."""
import json
import re
import shutil
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import pytest

from reference.cli import main as reference_main
from reference.harness import merge, shard

from builders import add_scene, results

pytest_plugins = ["pytester"]


def test_parse_accepts_k_of_n_and_names_the_fix():
    assert shard.parse("2/3") == (2, 3)
    for bad in ("0/2", "3/2", "1", "a/b", "1/0", ""):
        with pytest.raises(shard.ShardError, match=r"expected K/N with 1 <= K <= N .* e\.g\. --shard=1/4"):
            shard.parse(bad)


def test_assignment_is_balanced_by_cost_and_deterministic():
    cost = {"big": 10.0, "a": 3.0, "b": 3.0, "c": 2.0, "d": 2.0, "e": 1.0}
    shards = shard.assign(cost, 2)
    assert shards == shard.assign(dict(reversed(cost.items())), 2)        # order does not matter
    loads = [sum(c for n, c in cost.items() if shards[n] == k) for k in (1, 2)]
    assert shards["big"] == 1 and sorted(loads) == [10.0, 11.0]          # LPT: 10 | 3+3+2+2+1
    assert set(shard.assign(cost, 8).values()) == set(range(1, 7))       # more shards than scenes


def test_recorded_costs_come_from_meta_json_and_unknowns_get_the_median(tmp_path):
    for name, t in (("slow", {"book": 5.0, "gbuffer": 1.0}), ("fast", {"book": 0.5}), ("mid", {"book": 2.0})):
        (tmp_path / name).mkdir()
        (tmp_path / name / "meta.json").write_text(json.dumps({"timings_s": t}))
    (tmp_path / "broken").mkdir()
    (tmp_path / "broken" / "meta.json").write_text("[1, 2]")
    cost = shard.costs(["slow", "fast", "mid", "broken", "new"], tmp_path)
    assert cost == {"slow": 6.0, "fast": 0.5, "mid": 2.0, "broken": 2.0, "new": 2.0}
    names = ["slow", "fast", "mid", "broken", "new"]
    one, two = shard.select(names, tmp_path, 1, 2), shard.select(names, tmp_path, 2, 2)
    assert sorted(one + two) == sorted(names) and not set(one) & set(two)
    assert one == ["slow", "fast"] and two == ["mid", "broken", "new"]    # 6.5 | 6 (a tie goes to shard 1)


def comparable(report_dir):
    """results.json without what may differ between a single and a sharded run (timings,
    workers, finishing time; the report folder named in messages)."""
    data = json.loads((report_dir / "results.json").read_text())
    for r in data["comparisons"]:
        r.pop("timings"), r.pop("worker")
        r["message"] = r["message"].replace(str(report_dir), "REPORT_DIR")
    for t in data["tests"]:
        t.pop("duration")
    session = {k: v for k, v in data["session"].items() if k in ("notes", "empty_reason")}
    return {"comparisons": data["comparisons"], "tests": data["tests"], "scenes": data["scenes"],
            "counts": data["counts"], "session": session}


def page(report_dir, name):
    """A page without timings (the time split, chapters' "time s" cells, the finishing time)
    and with its own folder's name neutral."""
    text = (report_dir / name).read_text().replace(str(report_dir), "REPORT_DIR")
    text = re.sub(r"<h2>Time split</h2>.*?</table>", "", text, flags=re.S)
    text = re.sub(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d", "FINISHED", text)
    text = re.sub(r'<td class="num">[0-9.e+-]+</td>\n<td>(?=(<div class="gate-fail">|</td>))', "", text)
    text = text.replace("&middot; merged from 2 shards", "")
    return "\n".join(line for line in text[text.index("<h1>"):].splitlines() if line.strip())


def test_two_shards_merged_equal_one_run(project):
    pytester, fakes = project
    for k, name in enumerate("abcdef"):
        add_scene(pytester, fakes, name, f"[fake]\nbrightness = {0.3 + 0.05 * k}\n")
    add_scene(pytester, fakes, "dim", "[fake]\nbrightness = 0.2\n", golden_body="[fake]\nbrightness = 0.3\n")
    add_scene(pytester, fakes, "nogolden", "[fake]\n", golden=None)
    pytester.makepyfile(test_other="".join(f"def test_{k}():\n    assert {k} != 3\n\n" for k in range(6)))
    # child processes: three whole sessions in one worker's process are what crashed xdist once
    single = pytester.runpytest_subprocess("--report-dir=single")
    assert single.ret == 1
    runs = [pytester.runpytest_subprocess(f"--shard={k}/2", "--report-dir", f"shard{k}") for k in (1, 2)]
    ran = [results_of(pytester.path / f"shard{k}") for k in (1, 2)]
    assert all(ran) and not ran[0] & ran[1] and ran[0] | ran[1] == set("abcdef") | {"dim", "nogolden"}
    assert all("deselected" in r.stdout.str() for r in runs)
    assert reference_main(["merge-reports", str(pytester.path / "shard1"), str(pytester.path / "shard2"),
                           "--out", str(pytester.path / "merged")]) == 0
    merged, one = pytester.path / "merged", pytester.path / "single"
    assert comparable(merged) == comparable(one)
    assert {r["status"] for r in comparable(merged)["comparisons"]} == {"pass", "fail", "missing"}
    for name in ("chapters.html", "index.html", "all-scenes.html", *(f"scenes/{s}.html" for s in ("a", "dim", "nogolden"))):
        assert page(merged, name) == page(one, name), name
    assert sorted(p.name for p in (merged / "img").iterdir()) == sorted(p.name for p in (one / "img").iterdir())
    for img in (one / "img").rglob("*.png"):
        assert (merged / img.relative_to(one)).read_bytes() == img.read_bytes()
    # a report folder that is not one, and overlapping shards: one line, exit 2, nothing written
    assert reference_main(["merge-reports", str(pytester.path / "shard1"), str(pytester.path / "shard1"),
                           "--out", str(pytester.path / "bad")]) == 2
    assert reference_main(["merge-reports", str(pytester.path / "scenes"), "--out", str(pytester.path / "bad")]) == 2
    assert not (pytester.path / "bad").exists()


def results_of(report_dir):
    return {r["scene"] for r in json.loads((report_dir / "results.json").read_text())["comparisons"]}


def test_shard_option_space_form_and_bad_value(project):
    pytester, fakes = project
    for name in "ab":
        add_scene(pytester, fakes, name, "[fake]\n")
    res = pytester.runpytest_inprocess("--shard", "2/2")
    assert res.ret == 0 and len(results_of(pytester.path / "reports")) == 1
    res = pytester.runpytest_inprocess("--shard=3/2")
    assert res.ret == pytest.ExitCode.USAGE_ERROR
    assert "--shard: expected K/N with 1 <= K <= N" in res.stderr.str()


def test_junit_properties_and_failing_scenes_in_the_summary(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "good", "[fake]\n")
    add_scene(pytester, fakes, "dim", "[fake]\nbrightness = 0.2\n", golden_body="[fake]\nbrightness = 0.5\n")
    res = pytester.runpytest_inprocess("--junitxml=junit.xml")
    assert res.ret == 1
    page = pytester.path / "reports" / "scenes" / "dim.html"
    res.stdout.fnmatch_lines([f"  FAIL    dim [book]: {page}#book"])
    assert "good [" not in res.stdout.str().split("golden harness")[-1]
    cases = {c.get("name"): {p.get("name"): p.get("value") for p in c.iter("property")}
             for c in ET.parse(pytester.path / "junit.xml").getroot().iter("testcase")}
    book = cases["test_golden[dim-book]"]
    assert book["golden_status"] == "fail" and float(book["book.mean_abs_error"]) > 2e-4
    assert {"book.ssim", "book.max_abs_error_stable", "book.over_tolerance_fraction"} <= set(book)
    assert cases["test_golden[good-gbuffer]"]["golden_status"] == "pass"
    assert float(cases["test_golden[good-gbuffer]"]["gbuffer.id_mismatch_fraction"]) == 0.0


def test_reference_render_shard_renders_its_share(tmp_path, monkeypatch, capsys):
    import reference.render_golden as rg
    import reference.variant as variant
    (tmp_path / "scenes").mkdir()
    text = (__import__("pathlib").Path(__file__).parents[1] / "scenes" / "ch15_sphere_lit.toml").read_text()
    names = ["s1", "s2", "s3", "s4", "s5"]
    for name in names:
        (tmp_path / "scenes" / f"{name}.toml").write_text(text)
    rendered = []
    monkeypatch.setattr(variant, "mitsuba", lambda v=None: None)
    monkeypatch.setattr(variant, "chosen_variant", lambda: "fake")
    monkeypatch.setattr(rg, "render_scene", lambda scene: rendered.append(scene.name) or SimpleNamespace(timings={}))
    monkeypatch.setattr(rg, "write_scene_golden", lambda *a: None)
    args = ["render", "--all", "--scenes", str(tmp_path / "scenes"), "--root", str(tmp_path / "g")]
    shares = []
    for k in (1, 2, 3):
        rendered.clear()
        assert reference_main(args + ["--shard", f"{k}/3"]) == 0
        shares.append(list(rendered))
    assert sorted(sum(shares, [])) == names and all(shares)
    assert shares == [shard.select(names, tmp_path / "g", k, 3) for k in (1, 2, 3)]
    assert reference_main(args + ["--shard", "4/3"]) == 2
    assert "--shard: expected K/N" in capsys.readouterr().err
