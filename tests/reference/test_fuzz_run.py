"""The differential fuzzer end to end (``python -m reference fuzz``): a small fixed-seed run at
64x48 must pass, a deliberately wrong renderer must be caught and shrunk, bad arguments exit 2.

The two runs render with impl and Mitsuba (about 10-30 s together on 2 cores): marked slow and
kept on one xdist worker."""
from __future__ import annotations

import json

import numpy as np
import pytest

from impl.render import render
from impl.scene import load_scene
from reference import cli
from reference.fuzz import run

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("fuzz")]

SMALL = ["--seed", "4", "--width", "64", "--height", "48"]


def _args(tmp_path, *extra):
    return cli._parser().parse_args(["fuzz", *SMALL, "--out", str(tmp_path / "out"), *extra])


def test_small_fixed_seed_run_passes(tmp_path, capsys):
    """Scenes 0-4 of seed 4 at 64x48 (every pass of each judged with the harness's policies)
    agree: exit 0, a summary, and no fixture written."""
    out = tmp_path / "out"
    assert cli.main(["fuzz", "--count", "5", *SMALL, "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [s["status"] for s in summary["scenes"]] == ["pass"] * 5, summary["scenes"]
    assert [s["name"] for s in summary["scenes"]] == [f"fuzz_s4_000{k}" for k in range(5)]
    assert not list(out.glob("*.toml")) and not (out / "report").exists()
    assert "5 scenes, 0 failed" in capsys.readouterr().out


def brighter_render(scene, **kw):
    """impl's renderer with a 3 % colour error on object 1: what the fuzzer must catch."""
    result = render(scene, **kw)
    hit = result.gbuffer["object_id"] == 1
    result.color = np.where(hit[..., None], result.color * 1.03 + 0.01, result.color).astype(np.float32)
    return result


def test_a_wrong_renderer_is_caught_shrunk_and_reported(tmp_path, capsys):
    args = _args(tmp_path, "--count", "2", "--shrink-budget", "12")
    opts, _ = run.check_args(args)
    assert run.fuzz(args, opts, brighter_render) == 1
    out = args.out
    summary = json.loads((out / "summary.json").read_text())
    failed = [s for s in summary["scenes"] if s["status"] == "fail"]
    assert failed and summary["failed"] == len(failed)
    for s in failed:
        name = s["name"]
        assert "book" in s["failing"] and "book" in s["shrunk_failing"]
        original = load_scene(out / f"{name}.toml", root=out)
        shrunk = load_scene(out / f"{name}_shrunk.toml", root=out)
        assert s["removed"], "nothing could be removed although only object 1's colour is wrong"
        assert len(shrunk.objects) <= len(original.objects) and len(shrunk.lights) <= len(original.lights)
        for page in (name, f"{name}_shrunk"):
            html = (out / "report" / "scenes" / f"{page}.html").read_text()
            assert "max_abs_error_stable" in html and "fail" in html
    assert (out / "report" / "index.html").is_file()
    assert not list(out.glob(".*tmp*")) and not list((out / "report").parent.glob(".report*"))
    printed = capsys.readouterr().out
    assert "FAIL book" in printed and "shrunk (" in printed


@pytest.mark.parametrize("argv, words", [
    (["--count", "0"], "--count"),
    (["--features", "fogg"], "unknown feature"),
    (["--exclude", "pbr,nope"], "unknown feature"),
    (["--width", "0"], "--width"),
    (["--shrink-budget", "-1"], "--shrink-budget"),
    (["--renderer", "no_such_module:render"], "renderer"),
    (["--renderer", "render"], "module:function"),
])
def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys, argv, words):
    assert cli.main(["fuzz", "--out", str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and words in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv", [["--count", "x", "--out", "o"], ["--count", "3"]])
def test_argparse_errors_exit_2_with_one_line(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        cli.main(["fuzz", *argv])
    assert exc.value.code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1


@pytest.mark.parametrize("name", ["ch15_tie_room_corner", "ch15_tie_texel_edge"])
def test_the_judge_gives_the_harness_verdict_on_tie_fixtures(name, scenes_dir):
    """The fuzzer judges as the harness does, tie rules included (they need the loaded scene:
    judged without it, these committed fixtures fail their id/albedo and book gates)."""
    from reference.fuzz.judge import judge
    verdict = judge(scenes_dir / f"{name}.toml", scenes_dir)
    assert verdict.status == "pass", verdict.summary()
    assert {r.pass_name for r in verdict.records} == {"gbuffer", "book"}
