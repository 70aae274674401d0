"""The pytest plugin, run in throw-away projects with pytester: statuses (pass, fail, missing,
stale, error), the empty-session rule, one render per scene, the chapters page, and the
xdist merge into one report. The scene loader and renderer are small fakes (ini options
``harness_scene_loader`` / ``harness_renderer``) so these tests do not depend on impl; the
goldens are real folders written by ``reference.goldens``. A fixture's ``[fake]``
table sets the picture, its objects' triangle counts and the render statistics (the fakes and
``add_scene``: ``tests/builders.py``; the ``project`` fixture: ``tests/harness/conftest.py``)."""
import textwrap

import pytest

from builders import add_scene, results

pytest_plugins = ["pytester"]



def test_pass_renders_once_per_scene_and_writes_the_report(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "alpha", '[scene]\ndescription = "<script>x()</script>"\n'
                                        "[fake]\nbrightness = 0.5\n")
    res = pytester.runpytest_inprocess("-v")
    res.assert_outcomes(passed=2)
    res.stdout.fnmatch_lines(["*scenes/alpha.toml::test_golden?alpha-gbuffer? PASSED*",
                              "*scenes/alpha.toml::test_golden?alpha-book? PASSED*",
                              "*report: */reports/index.html"])
    assert (pytester.path / "renders.log").read_text().split() == ["alpha"]   # once, 2 passes
    data = results(pytester)
    assert [(r["pass"], r["status"]) for r in data["comparisons"]] == [("gbuffer", "pass"), ("book", "pass")]
    book = data["comparisons"][1]["metrics"]
    for key in ("max_abs_error", "mean_abs_error", "rmse", "psnr", "over_tolerance_fraction",
                "ssim", "flip_mean", "max_abs_error_stable"):
        assert key in book
    index = (pytester.path / "reports" / "index.html").read_text()
    assert "alpha" in index and "img/alpha/book-impl.png" in index
    page = (pytester.path / "reports" / "scenes" / "alpha.html").read_text()
    assert "flicker" in page and "brightness = 0.5" in page and "scene_sha256" in page
    assert "<script>x()" not in page and "&lt;script&gt;x()" in page        # autoescaped
    for kind in ("impl", "golden", "diff", "ssim", "flip"):
        assert (pytester.path / "reports" / "img" / "alpha" / f"book-{kind}.png").is_file()


VISIBLE = textwrap.dedent("""
    [fake]
    triangles = [12, 12, 100]
    [fake.stats]
    objects_submitted = 2
    triangles_submitted = 24
    triangles_drawn = 20
    [fake.stats.timings_ms]
    raster = 1.5
    [fake.stats.visibility]
    method = "portals"
    objects_total = 3
    objects_selected = 2
    rooms_rendered = ["bedroom1", "<b>hall</b>"]
    rooms_untouched = []
    portals_tested = 4
""")


def test_render_and_visibility_stats_reach_results_json_and_the_pages(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "vis", VISIBLE)
    add_scene(pytester, fakes, "plain", "[fake]\ntriangles = [2]\n[fake.stats]\nobjects_submitted = 1\n")
    add_scene(pytester, fakes, "nogolden", VISIBLE, golden=None)
    res = pytester.runpytest_inprocess()
    res.assert_outcomes(passed=4, failed=2)
    scenes = results(pytester)["scenes"]
    assert scenes["vis"]["render"] == {
        "objects_submitted": 2, "triangles_submitted": 24, "triangles_drawn": 20,
        "timings_ms": {"raster": 1.5}, "objects_total": 3, "triangles_total": 124,
        "visibility": {"method": "portals", "objects_total": 3, "objects_selected": 2,
                       "rooms_rendered": ["bedroom1", "<b>hall</b>"], "rooms_untouched": [],
                       "portals_tested": 4}}
    assert scenes["plain"]["render"] == {"objects_submitted": 1, "objects_total": 1, "triangles_total": 2}
    assert scenes["nogolden"]["render"] is None                   # a missing golden: not rendered
    page = (pytester.path / "reports" / "scenes" / "vis.html").read_text()
    section = page[page.index('id="rendering"'):page.index("Golden provenance")]
    for text in ("2 / 3", "24 / 124", "<td>20</td>".replace("<td>", '<td class="num">'),
                 "raster 1.5", "Visibility: portals", "<td>rooms_rendered</td><td>bedroom1, &lt;b&gt;hall&lt;/b&gt;</td>",
                 "<td>rooms_untouched</td><td>none</td>", "<td>portals_tested</td><td>4</td>"):
        assert text in section, text
    assert "<b>hall" not in page                                     # autoescaped
    plain = (pytester.path / "reports" / "scenes" / "plain.html").read_text()
    assert "1 / 1" in plain and "The fixture has no [visibility] table" in plain
    missing = (pytester.path / "reports" / "scenes" / "nogolden.html").read_text()
    assert "impl did not render this scene in this session" in missing
    index = (pytester.path / "reports" / "index.html").read_text()
    assert index.count(">culled 1/3 objects</a>") == 2               # vis: gbuffer and book rows
    assert 'href="scenes/vis.html#rendering" title="portals: 2 of 3 objects submitted"' in index


def test_fail_missing_stale_and_error_statuses(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "bright", "[fake]\nbrightness = 0.6\n", golden_body="[fake]\nbrightness = 0.5\n")
    add_scene(pytester, fakes, "nogolden", "[fake]\n", golden=None)
    add_scene(pytester, fakes, "old", "[fake]\n", golden="stale")
    add_scene(pytester, fakes, "boom", "[fake]\nraise = true\n")
    add_scene(pytester, fakes, "typo", "[compare.book]\nssimm = 0.9\n")
    res = pytester.runpytest_inprocess()
    assert res.ret == pytest.ExitCode.TESTS_FAILED
    out = res.stdout.str()
    assert "bright [book]: FAIL against its golden" in out and "mean_abs_error" in out
    assert "python -m reference render nogolden" in out
    assert "old [book]: STALE golden" in out and "--stale" in out and "would pass" in out
    assert "renderer exploded" in out
    assert "To render the missing goldens: python -m reference render nogolden" in out
    assert "To re-render the stale goldens (after checking the change was intended): python -m reference render old" in out
    assert "compare.book.ssimm: expected one of the keys" in out and "Did you mean 'ssim'" in out
    status = {(r["scene"], r["pass"]): r["status"] for r in results(pytester)["comparisons"]}
    assert status[("bright", "book")] == "fail" and status[("bright", "gbuffer")] == "pass"
    assert status[("nogolden", "book")] == "missing" and status[("old", "gbuffer")] == "stale"
    assert status[("boom", "book")] == "error" and status[("typo", "book")] == "error"
    index = (pytester.path / "reports" / "index.html").read_text()
    assert index.count('data-status="fail"') == 1 and "failures only" in index


def test_pbr_pass_is_a_z_test_against_the_golden_variance(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "lambert", "[pbr]\n[fake]\nbrightness = 0.5\n")
    add_scene(pytester, fakes, "biased", "[pbr]\n[fake]\nbrightness = 0.52\n",
              golden_body="[pbr]\n[fake]\nbrightness = 0.5\n")
    res = pytester.runpytest_inprocess("-k", "pbr")
    res.assert_outcomes(passed=1, failed=1)
    # a 4 % brightness error hides under the per-pixel noise (z < 1) but not under the bias bound
    res.stdout.fnmatch_lines(["*biased ?pbr?: FAIL against its golden*", "*bias_relative_significant = *"])
    pbr = {r["scene"]: r for r in results(pytester)["comparisons"]}
    assert pbr["lambert"]["metrics"]["spp"] == 64 and pbr["lambert"]["metrics"]["dof"] == 7
    assert pbr["lambert"]["metrics"]["z_pass_fraction"] == 1.0
    assert pbr["biased"]["metrics"]["bias_relative"] > 0.005
    assert pbr["biased"]["metrics"]["z_pass_fraction"] > 0.99
    assert (pytester.path / "reports" / "img" / "biased" / "pbr-z.png").is_file()


def test_a_session_that_compares_nothing_fails(project):
    pytester, _ = project
    pytester.makepyfile(test_other="def test_x():\n    pass\n")
    res = pytester.runpytest_inprocess()                     # scenes folder is empty
    assert res.ret == pytest.ExitCode.TESTS_FAILED
    res.stdout.fnmatch_lines(["*FAILED: no scene fixture (*.toml) in *scenes*nothing was compared*"])


def test_deselecting_every_golden_test_on_purpose_passes_and_says_so(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "alpha", "[fake]\n")
    pytester.makepyfile(test_other="def test_x():\n    pass\n")
    res = pytester.runpytest_inprocess("-k", "test_x")
    assert res.ret == pytest.ExitCode.OK
    res.stdout.fnmatch_lines(["*Nothing was compared: all 2 golden tests of the 1 fixtures were deselected*"])
    res = pytester.runpytest_inprocess("test_other.py")     # scenes folder not in the run
    assert res.ret == pytest.ExitCode.OK
    res.stdout.fnmatch_lines(["*Golden comparisons were not collected*"])


def test_k_selects_scenes_and_passes(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "teapot_phong", "[fake]\n")
    add_scene(pytester, fakes, "sphere", "[fake]\n")
    res = pytester.runpytest_inprocess("-k", "teapot", "--collect-only", "-q")
    res.stdout.fnmatch_lines(["*test_golden?teapot_phong-gbuffer?", "*test_golden?teapot_phong-book?"])
    assert "sphere" not in res.stdout.str()
    res = pytester.runpytest_inprocess("-k", "book")
    res.assert_outcomes(passed=2)


def test_chapters_page_counts_per_chapter(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "alpha", "[fake]\n")
    chapters = pytester.mkpydir("chapters")
    (chapters / "test_ch05_vectors.py").write_text(
        "def test_ok():\n    pass\n\ndef test_broken():\n    assert 1 == 2\n")
    (chapters / "test_ch12_planes.py").write_text("def test_plane():\n    pass\n")
    res = pytester.runpytest_inprocess()
    res.assert_outcomes(passed=4, failed=1)
    page = (pytester.path / "reports" / "chapters.html").read_text()
    assert "chapter 5" in page and "chapter 12" in page and "test_broken" in page
    groups = {t["nodeid"]: t["outcome"] for t in results(pytester)["tests"]}
    assert groups["chapters/test_ch05_vectors.py::test_broken"] == "failed"


def test_xdist_workers_merge_into_one_report(project):
    pytester, fakes = project
    for name in ("a", "b", "c", "d"):
        add_scene(pytester, fakes, name, f"[fake]\nbrightness = {0.3 + 0.1 * 'abcd'.index(name)}\n"
                  + VISIBLE.replace("[fake]\n", "") * (name == "c"))
    res = pytester.runpytest_subprocess("-n", "2")
    res.assert_outcomes(passed=8)
    data = results(pytester)
    assert data["scenes"]["c"]["render"]["visibility"]["rooms_rendered"] == ["bedroom1", "<b>hall</b>"]
    assert all(data["scenes"][n]["render"] == {"objects_total": 0, "triangles_total": 0} for n in "abd")
    assert "bedroom1, &lt;b&gt;hall&lt;/b&gt;" in (pytester.path / "reports" / "scenes" / "c.html").read_text()
    assert len(data["comparisons"]) == 8 and data["session"]["workers"] == 2
    assert {r["worker"] for r in data["comparisons"]} == {"gw0", "gw1"}
    assert {(r["scene"], r["pass"]) for r in data["comparisons"]} == {
        (s, p) for s in "abcd" for p in ("gbuffer", "book")}
    renders = (pytester.path / "renders.log").read_text().split()
    assert sorted(set(renders)) == list("abcd")
    index = (pytester.path / "reports" / "index.html").read_text()
    assert index.count('class="row"') == 8 and "merged from 2 xdist workers" in index
    assert not (pytester.path / "reports" / ".parts").exists()       # parts merged, then removed


def test_xdist_loadgroup_keeps_each_scene_on_one_worker(project):
    pytester, fakes = project
    for name in ("a", "b", "c", "d"):
        add_scene(pytester, fakes, name, "[fake]\n")
    res = pytester.runpytest_subprocess("-n", "2", "--dist", "loadgroup")
    res.assert_outcomes(passed=8)
    assert sorted((pytester.path / "renders.log").read_text().split()) == list("abcd")  # once each
    workers = {}
    for r in results(pytester)["comparisons"]:
        workers.setdefault(r["scene"], set()).add(r["worker"])
    assert all(len(w) == 1 for w in workers.values())


def test_scenes_outside_the_rootdir_are_golden_tests(project, tmp_path_factory):
    """Issue 10 section 5: the verdict does not depend on where pytest's rootdir is."""
    pytester, fakes = project
    outside = tmp_path_factory.mktemp("elsewhere") / "scenes"
    outside.mkdir()
    assert not outside.is_relative_to(pytester.path)
    add_scene(pytester, fakes, "alpha", "[fake]\n", scenes=outside)
    add_scene(pytester, fakes, "beta", "[fake]\n", scenes=outside)
    pytester.makepyfile(test_other="def test_x():\n    pass\n")
    for args in ((f"--scenes-dir={outside}",), ("--scenes-dir", str(outside), str(outside), "test_other.py")):
        res = pytester.runpytest_inprocess(*args)
        assert res.ret == pytest.ExitCode.OK, res.stdout.str()
        res.assert_outcomes(passed=5)
        out = res.stdout.str()
        assert "no golden test ran" not in out and "comparisons: pass 4" in out
        data = results(pytester)
        assert [t["nodeid"] for t in data["tests"]] == ["test_other.py::test_x"]   # golden time not "numeric"
        assert {(r["scene"], r["status"]) for r in data["comparisons"]} == {("alpha", "pass"), ("beta", "pass")}
    res = pytester.runpytest_inprocess(f"--scenes-dir={outside}", "-k", "alpha")
    assert res.ret == pytest.ExitCode.OK
    res.assert_outcomes(passed=2, deselected=3)
    assert "Nothing was compared" not in res.stdout.str()        # some ran: not "all deselected"
    res = pytester.runpytest_inprocess(f"--scenes-dir={outside}", "-m", "not golden")
    assert res.ret == pytest.ExitCode.OK
    res.stdout.fnmatch_lines(["*Nothing was compared: all 4 golden tests of the 2 fixtures were deselected*"])
