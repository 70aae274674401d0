"""Issue 11: nothing a user feeds the command lines or the harness crashes a run or loses a file.

The bad fixtures of ``corpus.py`` go through ``python -m impl render``, ``python -m reference
render`` and the harness (a pytest subprocess on a temporary project), each child under an
address-space limit (``RLIMIT_AS``) and a timeout: exit status 2 (the harness: an "error"
status per scene), one ``error:`` line naming the file, the key and the fix, no traceback, no
native crash (a negative return code), no partial file, previous outputs intact.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from children import error_lines, run_child, run_module_batch
from corpus import CASES, write_corpus


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    return write_corpus(tmp_path_factory.mktemp("corpus") / "scenes")


def test_the_corpus_covers_every_case_it_lists(corpus):
    assert len(CASES) >= 12 and len({c.name for c in CASES}) == len(CASES)
    assert sorted(p.stem for p in corpus.glob("*.toml")) == sorted(["good"] + [c.name for c in CASES])


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_loader_rejects_each_bad_fixture_with_a_scene_error(corpus, case):
    from impl.scene import SceneError, load_scene
    with pytest.raises(SceneError) as err:
        load_scene(corpus / f"{case.name}.toml")
    assert all(part in str(err.value) for part in case.expect), str(err.value)


def test_impl_render_rejects_each_bad_fixture_in_one_line(corpus, tmp_path):
    outs = []
    for case in CASES:
        out = tmp_path / case.name / "out.png"
        out.parent.mkdir()
        out.write_bytes(b"previous output")
        outs.append(out)
    results = run_module_batch("impl", [["render", corpus / f"{c.name}.toml", "-o", out]
                                        for c, out in zip(CASES, outs)], tmp_path)
    for case, out, result in zip(CASES, outs, results):
        lines = result["output"].strip().splitlines()
        assert result["code"] == 2 and len(lines) == 1, (case.name, result)
        assert lines[0].startswith(f"error: {corpus / case.name}.toml: "), lines[0]
        assert all(part in lines[0] for part in case.expect), (case.expect, lines[0])
        assert out.read_bytes() == b"previous output" and os.listdir(out.parent) == ["out.png"]


def test_impl_render_is_a_real_child_process_too(corpus, tmp_path):
    """One bad fixture through a plain ``python -m impl render`` (the batch above runs it with
    runpy, as -m does)."""
    proc = run_child(["-m", "impl", "render", corpus / "bad_fov.toml", "-o", tmp_path / "x.png"])
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "camera.fov_x" in proc.stderr
    assert not (tmp_path / "x.png").exists()


def test_reference_render_all_renders_the_good_fixture_and_lists_every_bad_one(corpus, tmp_path):
    root = tmp_path / "golden"
    proc = run_child(["-m", "reference", "render", "--all", "--scenes", corpus, "--root", root])
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert (root / "good" / "meta.json").is_file() and "good" in proc.stdout
    lines = error_lines(proc.stderr)
    assert len(lines) == len(CASES), proc.stderr
    for case, line in zip(sorted(CASES, key=lambda c: c.name), lines):
        assert line.startswith(f"error: {case.name}: {corpus / case.name}.toml: "), line
        assert all(part in line for part in case.expect), (case.expect, line)
    assert f"{len(CASES)} fixture(s) failed" in proc.stderr
    assert sorted(p.name for p in root.iterdir()) == [".golden-run.lock", "good"]
    # --missing loads every fixture to decide: the broken ones are listed, nothing is rendered
    again = run_child(["-m", "reference", "render", "--missing", "--scenes", corpus, "--root", root])
    assert again.returncode == 2 and len(error_lines(again.stderr)) == len(CASES), again.stderr
    assert "wrote 0 golden(s)" in again.stdout


def test_reference_render_argument_errors_exit_2_in_one_line(corpus, tmp_path):
    runs = [(["--all", "--scenes", tmp_path / "nonexistent"], "--scenes"),
            (["--all", "--scenes", tmp_path], "holds no *.toml fixtures"),
            (["--all", "--scenes", corpus, "--root", corpus / "good.toml"], "is a file, not a folder"),
            (["no_such_fixture", "--scenes", corpus, "--root", tmp_path / "g"], "unknown fixture"),
            (["--scenes", corpus, "--root", tmp_path / "g"], "name the fixtures"),
            (["bad_fov", "--scenes", corpus, "--root", tmp_path / "g"], "camera.fov_x")]
    results = run_module_batch("reference", [["render", *args] for args, _ in runs], tmp_path)
    for (args, message), result in zip(runs, results):
        lines = error_lines(result["output"])
        assert result["code"] == 2 and len(lines) == 1 and message in lines[0], (args, result)
    assert not (tmp_path / "g" / "bad_fov").exists()


HARNESS_INI = "[pytest]\nharness_scenes_dir = scenes\nharness_golden_dir = golden\nharness_report_dir = reports\n"


def test_the_harness_gives_each_bad_fixture_an_error_status(corpus, tmp_path):
    project = tmp_path / "project"
    write_corpus(project / "scenes")
    (project / "pytest.ini").write_text(HARNESS_INI)
    (project / "conftest.py").write_text('pytest_plugins = ["reference.harness.plugin"]\n')
    proc = run_child(["-m", "pytest", "-q", "-p", "no:cacheprovider", "scenes"], cwd=project)
    assert proc.returncode == 1, proc.stdout[-3000:]          # tests failed; pytest itself did not
    results = json.loads((project / "reports" / "results.json").read_text())
    by_scene = {}
    for record in results["comparisons"]:
        by_scene.setdefault(record["scene"], []).append(record)
    assert sorted(by_scene) == sorted(["good"] + [c.name for c in CASES])
    assert {r["status"] for r in by_scene["good"]} == {"missing"}
    for case in CASES:
        for record in by_scene[case.name]:
            assert record["status"] == "error", (case.name, record)
            assert f"{case.name}.toml" in record["message"]
            key = case.expect[0]
            assert key in record["message"] or (key == "(toml)" and "TOML" in record["message"]), record["message"]


@pytest.mark.parametrize("module, argv, message", [
    ("impl", ["render", "s.toml", "-o", "o.png", "--bogus"], "unrecognized arguments: --bogus"),
    ("impl", ["render", "scene.toml"], "-o/--output"),
    ("impl", [], "command"),
    ("reference", ["render", "--bogus"], "unrecognized arguments: --bogus"),
    ("reference", ["fuzz", "--count", "x", "--out", "o"], "--count"),
    ("reference", ["merge-reports"], "required"),
])
def test_bad_command_line_arguments_are_one_line_exit_2(module, argv, message, tmp_path):
    """argparse's own errors print a usage block and then the error: two or more lines. Both
    command lines keep the one-line rule for bad arguments too."""
    [result] = run_module_batch(module, [argv], tmp_path)
    lines = [line for line in result["output"].splitlines() if line.strip()]
    assert result["code"] == 2 and len(lines) == 1 and message in lines[0], result
