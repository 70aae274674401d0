"""Issue 11 section 7, the harness under faults: a golden with NaN/inf pixels, a meta.json
that is not an object or lacks its hashes, Ctrl-C in the middle of a run (a child pytest
gets SIGINT: the previous complete report stays, the partial one says "K of N compared"),
and fixture names that are not URL-safe (#, %, ?) in the report's links and images."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import quote

import numpy as np
import pytest

from reference.exr import write_rgb_exr
from reference.goldens import GoldenError, golden_status, read_golden

from builders import FAKES, add_scene, results

pytest_plugins = ["pytester"]

REPO = Path(__file__).resolve().parents[2]


def status(pytester):
    return {(r["scene"], r["pass"]): (r["status"], r["message"]) for r in results(pytester)["comparisons"]}


def test_a_golden_with_nan_or_inf_pixels_is_a_clear_error(project):
    pytester, fakes = project
    add_scene(pytester, fakes, "nan", "[fake]\n")
    add_scene(pytester, fakes, "inf", "[fake]\n")
    for name, bad in (("nan", np.nan), ("inf", np.inf)):
        book = read_golden(name, pytester.path / "golden").book.copy()
        book[3, 4, 1] = bad
        book[5, 6, 0] = bad
        write_rgb_exr(pytester.path / "golden" / name / "book.exr", book)
    res = pytester.runpytest_inprocess()
    assert res.ret == 1
    out = res.stdout.str()
    assert "math domain error" not in out and "Traceback" not in out
    got = status(pytester)
    for name in ("nan", "inf"):
        st, message = got[(name, "book")]
        assert st == "error" and got[(name, "gbuffer")][0] == "pass"
        assert f"golden/{name}/book.exr" in message and "2 pixels are NaN or infinite" in message
        assert f"python -m reference render {name}" in message
        assert message in out


@pytest.mark.parametrize("meta, problem", [
    ("[1, 2]", "expected a JSON object, got a JSON list"),
    ("{}", "has no scene_sha256"),
    ("{not json", "is not valid JSON"),
    ('{"scene_sha256": 5}', "has no scene_sha256"),
])
def test_a_bad_meta_json_is_a_per_scene_error_naming_the_file(project, meta, problem):
    pytester, fakes = project
    add_scene(pytester, fakes, "bad", "[fake]\n")
    add_scene(pytester, fakes, "good", "[fake]\n")
    meta_path = pytester.path / "golden" / "bad" / "meta.json"
    meta_path.write_text(meta)
    res = pytester.runpytest_inprocess()
    assert res.ret == 1
    got = status(pytester)
    assert got[("good", "book")][0] == "pass"
    for pass_name in ("gbuffer", "book"):
        st, message = got[("bad", pass_name)]
        assert st == "error" and str(meta_path) in message and problem in message, message
        assert "python -m reference render bad" in message and "not found" not in message
    assert "dictionary update sequence" not in res.stdout.str()
    with pytest.raises(GoldenError, match=problem):
        read_golden("bad", pytester.path / "golden")


def test_golden_status_calls_a_bad_meta_json_stale(tmp_path):
    """``python -m reference render --stale`` re-renders a golden whose meta.json is broken."""
    from types import SimpleNamespace
    scene = SimpleNamespace(name="x", sha256="0" * 64, pbr=None)
    (tmp_path / "x").mkdir()
    for meta in ("[1]", "{}", "{bad", '"text"'):
        (tmp_path / "x" / "meta.json").write_text(meta)
        assert golden_status(scene, tmp_path) == "stale"


ODD = ["hash#tag", "100%done", "why?not"]


def test_fixture_names_with_hash_percent_and_question_mark_link_correctly(project):
    pytester, fakes = project
    for name in ODD:
        add_scene(pytester, fakes, name, "[fake]\n")
    res = pytester.runpytest_inprocess()
    assert res.ret == 0, res.stdout.str()
    index = (pytester.path / "reports" / "index.html").read_text()
    for name in ODD:
        enc = quote(name)
        assert f'href="scenes/{enc}.html#book"' in index
        assert f'src="img/{enc}/book-impl.png"' in index
        assert (pytester.path / "reports" / "scenes" / f"{name}.html").is_file()
        assert (pytester.path / "reports" / "img" / name / "book-impl.png").is_file()
        page = (pytester.path / "reports" / "scenes" / f"{name}.html").read_text()
        assert f'src="../img/{enc}/book-impl.png"' in page and f'data-b="../img/{enc}/book-golden.png"' in page
        assert f"img/{name}/" not in page.replace(f"img/{enc}/", "")


HANGING = FAKES + '''

_plain_render = render


def render(scene):
    """Hang on scene "c" while the file HANG exists (a run to interrupt)."""
    root = Path(scene.path).parent.parent
    if scene.name == "c" and (root / "HANG").exists():
        (root / "hanging").write_text("1")
        import time
        time.sleep(120)
    return _plain_render(scene)
'''


def test_ctrl_c_keeps_the_previous_report_and_marks_the_partial_one(project):
    pytester, fakes = project
    (pytester.path / "fakes.py").write_text(HANGING)
    for name in "abcd":
        add_scene(pytester, fakes, name, "[fake]\n")
    env = dict(os.environ, PYTHONPATH=f"{REPO}{os.pathsep}{pytester.path}")
    env.pop("PYTEST_ADDOPTS", None)
    cmd = [sys.executable, "-m", "pytest", "-p", "no:cacheprovider"]
    first = subprocess.run(cmd, cwd=pytester.path, env=env, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stdout + first.stderr
    reports = pytester.path / "reports"
    before = {p: p.read_bytes() for p in reports.rglob("*") if p.is_file()}
    assert len(results(pytester)["comparisons"]) == 8

    (pytester.path / "HANG").write_text("1")
    # SIGINT as a terminal delivers it: a suite started in the background (``cmd &`` without job
    # control, nohup) hands SIG_IGN down to its children, and Python keeps an ignored SIGINT
    child = subprocess.Popen(cmd, cwd=pytester.path, env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not (pytester.path / "hanging").exists():
        assert child.poll() is None and time.monotonic() < deadline, child.stdout.read()
        time.sleep(0.1)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == pytest.ExitCode.INTERRUPTED, out
    after = {p: p.read_bytes() for p in reports.rglob("*") if p.is_file()
             and "interrupted" not in p.relative_to(reports).parts}
    assert after == before                                    # the previous report, untouched
    partial = reports / "interrupted"
    data = json.loads((partial / "results.json").read_text())
    assert data["session"]["interrupted"] == {"compared": 4, "collected": 8}
    assert {r["scene"] for r in data["comparisons"] if r["status"] == "pass"} == {"a", "b"}
    assert "INTERRUPTED: 4 of 8 golden comparisons" in (partial / "index.html").read_text()
    assert f"interrupted: 4 of 8 golden comparisons ran; partial report: {partial / 'index.html'}" in out
    assert f"the previous complete report is kept: {reports / 'index.html'}" in out
    assert not list(reports.glob(".incoming*"))

    (pytester.path / "HANG").unlink()                         # the next complete run replaces both
    again = subprocess.run(cmd, cwd=pytester.path, env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0 and not partial.exists()
