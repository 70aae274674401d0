"""The index's rows and pages (reference/harness/index_rows.py): one row per scene with its
worst status, worst gate as value / threshold (ratio), since when; failures first, the worst
first; pages of PAGE_SIZE scenes, each scene on exactly one page, stale pages of an earlier,
longer run removed. The browser side is tests/harness/test_browser.py."""
import math
import re

from reference.harness import index_rows, report
from reference.harness.records import GoldenRecord
import synthetic_report


def gate(metric, value, threshold, best=0.0, bound="max"):
    headroom = (threshold - value) / (threshold - best) if math.isfinite(value) else -math.inf
    return {"metric": metric, "bound": bound, "threshold": threshold, "value": value,
            "passed": headroom >= 0, "headroom": headroom}


def rec(scene, pass_name, status, gates=(), change="", since=None, moves=(), images=None):
    return GoldenRecord(scene=scene, pass_name=pass_name, status=status, gates=list(gates), images=images or {},
                        chapter=15, since_last={"change": change, "failing_since": since, "moves": list(moves)})


def test_the_ratio_is_the_share_of_the_allowed_error_used():
    assert index_rows.ratio(gate("mean_abs_error", 4e-4, 2e-4)) == 2.0            # value / threshold
    assert math.isclose(index_rows.ratio(gate("ssim", 0.98, 0.99, best=1.0, bound="min")), 2.0)
    assert index_rows.ratio(gate("mean_abs_error", math.nan, 2e-4)) == math.inf
    assert math.isnan(index_rows.ratio({"metric": "x", "threshold": None, "headroom": math.nan}))


def test_one_row_per_scene_failures_first_the_worst_first():
    records = [
        rec("a_pass", "gbuffer", "pass", [gate("id_mismatch_fraction", 0, 1e-3)], images={"impl": "img/a/g.png"}),
        rec("a_pass", "book", "pass", [gate("mean_abs_error", 1e-4, 2e-4)], change="newly passing"),
        rec("b_bad", "gbuffer", "pass", [gate("id_mismatch_fraction", 0, 1e-3)], images={"impl": "img/b/g.png"}),
        rec("b_bad", "book", "fail", [gate("mean_abs_error", 4e-4, 2e-4), gate("ssim", 0.995, 0.99, 1.0, "min")],
            change="newly failing", images={"impl": "img/b/b.png"}),
        rec("c_worse", "book", "fail", [gate("ssim", 0.9, 0.99, 1.0, "min")], change="still failing",
            since="2026-12-10 09:00:00"),
        rec("c_worse", "pbr", "fail", [gate("z_pass_fraction", 0.5, 0.99, 1.0, "min")], change="still failing",
            since="2026-12-01 09:00:00"),
        rec("d_nogolden", "book", "missing"),
        rec("e_error", "book", "error", change="new"),
    ]
    records[-1].message = "compare.book.ssimm: expected one of the keys\nmore"
    rows = index_rows.scene_rows(records)
    assert [r["scene"] for r in rows] == ["e_error", "c_worse", "b_bad", "d_nogolden", "a_pass"]
    assert [r["status"] for r in rows] == ["error", "fail", "fail", "missing", "pass"]
    err, worse, bad, _, ok = rows
    assert err["worst"] is None and err["message"] == "compare.book.ssimm: expected one of the keys"
    assert err["since"]["text"] == "new"
    assert (worse["worst"]["pass"], worse["worst"]["metric"]) == ("pbr", "z_pass_fraction")
    assert math.isclose(worse["worst"]["ratio"], 50.0)
    assert worse["since"]["text"] == "failing since 2026-12-01 09:00:00"          # the earliest streak
    assert (bad["worst"]["pass"], bad["worst"]["metric"], bad["worst"]["ratio"]) == ("book", "mean_abs_error", 2.0)
    assert bad["since"] == {"text": "new failure", "kind": "new-failure", "moves": 0}
    assert bad["thumb"].pass_name == "book"                                       # the failing pass's picture
    assert ok["since"]["text"] == "newly passing" and ok["thumb"].pass_name == "gbuffer"
    assert ok["worst"]["ratio"] == 0.5


def test_pages_and_their_pager():
    rows = [{"scene": f"s{k}"} for k in range(250)]
    pages = index_rows.pages(rows, size=100)
    assert [p["name"] for p in pages] == ["index.html", "index-2.html", "index-3.html"]
    assert [(p["first"], p["last"], len(p["rows"])) for p in pages] == [(1, 100, 100), (101, 200, 100), (201, 250, 50)]
    assert pages[0]["prev"] is None and pages[0]["next"] == "index-2.html" and pages[2]["next"] is None
    many = index_rows.pages([{}] * 2000, size=100)[9]                    # page 10 of 20
    assert many["links"] == [(1, "index.html"), (2, "index-2.html"), None, *((n, f"index-{n}.html") for n in range(8, 13)),
                             None, (19, "index-19.html"), (20, "index-20.html")]
    assert index_rows.pages([])[0]["rows"] == [] and len(index_rows.pages([])) == 1


def test_a_long_report_is_paged_and_a_shorter_rerun_removes_the_extra_pages(tmp_path):
    out = tmp_path / "report"
    n = 2 * index_rows.PAGE_SIZE + 10
    synthetic_report.build(out, n)
    names = sorted(p.name for p in out.glob("index*.html"))
    assert names == ["index-2.html", "index-3.html", "index.html"]
    seen = []
    for k, name in enumerate(("index.html", "index-2.html", "index-3.html"), 1):
        text = (out / name).read_text()
        seen += re.findall(r'<details class="scene" data-scene="([^"]+)"', text)
        assert f"page {k} of 3" in text
    assert sorted(seen) == [f"scene_{k:05d}" for k in range(n)]
    first = (out / "index.html").read_text()
    failing = [k for k in range(n) if synthetic_report.scene_kind(k) in ("bad", "worse")]
    assert f"{len(failing)} of {n} scenes failing" in first and "the failing ones are on page 1)" in first
    assert all(f'data-scene="scene_{k:05d}"' in first for k in failing)                # all on page 1
    groups = re.findall(r'<details class="scene" [^>]*data-group="(\d)"', first)
    assert groups == sorted(groups) and set(groups) == {"0", "1", "2"}

    every = (out / "all-scenes.html").read_text()                 # the A-Z page: all, by name, linked
    assert re.findall(r'<li><a href="scenes/(scene_\d+)\.html">\1</a>', every) == [f"scene_{k:05d}" for k in range(n)]
    assert '<a href="all-scenes.html">' in first

    stage = tmp_path / "stage"
    synthetic_report.build(stage, 12)
    report.publish(stage, out)
    assert sorted(p.name for p in out.glob("index*.html")) == ["index.html"]
    assert "page 1 of" not in (out / "index.html").read_text()
