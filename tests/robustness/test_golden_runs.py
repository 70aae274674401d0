"""Issue 11 sections 4 and 5 for ``python -m reference render``: corrupt goldens (a meta.json
that is a list or binary, a truncated book.exr) are stale or a one-line error, not a
traceback; two runs on one golden folder do not kill each other (the second says which run
holds the folder and waits)."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from corpus import fixture
from reference import goldens
from reference.cli import main
from children import error_lines, run_child

REPO = Path(__file__).resolve().parents[2]


def scenes_with(folder: Path, names, size=(16, 12)) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name in names:
        text = fixture().replace("width = 16", f"width = {size[0]}").replace("height = 12", f"height = {size[1]}")
        (folder / f"{name}.toml").write_text(text)
    return folder


def test_stale_rerenders_goldens_whose_meta_json_is_a_list_or_binary(tmp_path, capsys):
    scenes = scenes_with(tmp_path / "scenes", ["a", "b", "c"])
    root = tmp_path / "golden"
    assert main(["render", "--all", "--scenes", str(scenes), "--root", str(root)]) == 0
    (root / "a" / "meta.json").write_text("[1, 2]")
    (root / "b" / "meta.json").write_bytes(b"\x89PNG\xff\xfe\x00")
    capsys.readouterr()
    assert main(["render", "--stale", "--scenes", str(scenes), "--root", str(root)]) == 0
    out = capsys.readouterr().out
    assert "wrote 2 golden(s)" in out and "a " in out and "b " in out
    assert all(goldens.golden_status(goldens_scene(scenes, n), root) == "ok" for n in "abc")


def goldens_scene(scenes: Path, name: str):
    from impl.scene import load_scene
    return load_scene(scenes / f"{name}.toml")


def test_a_corrupt_meta_json_is_named_when_read(tmp_path):
    meta = tmp_path / "meta.json"
    meta.write_text("[]")
    with pytest.raises(ValueError, match=r"meta\.json: expected a JSON object, got a JSON list"):
        goldens.read_meta(meta)
    meta.write_bytes(b"\xff\x00")
    with pytest.raises(ValueError, match=r"meta\.json: expected a UTF-8 JSON object, got unreadable"):
        goldens.read_meta(meta)


def test_check_with_a_truncated_golden_exits_2_naming_the_file_and_the_reason(tmp_path, capsys):
    scenes = scenes_with(tmp_path / "scenes", ["c", "d"])
    root = tmp_path / "golden"
    assert main(["render", "--all", "--scenes", str(scenes), "--root", str(root)]) == 0
    book = root / "c" / "book.exr"
    book.write_bytes(book.read_bytes()[: book.stat().st_size // 2])
    capsys.readouterr()
    assert main(["render", "--all", "--check", "--scenes", str(scenes), "--root", str(root)]) == 2
    captured = capsys.readouterr()
    lines = error_lines(captured.err)
    assert len(lines) == 1 and lines[0].startswith(f"error: c: cannot read {book}: "), captured.err
    assert len(lines[0]) > len(f"error: c: cannot read {book}: ") + 10         # a reason, not nothing
    assert "d " in captured.out and "checked 1 golden(s)" in captured.out      # d was still checked


def wait_for(predicate, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.02)
    return False


HOLD = """
import sys
from reference.goldens import golden_lock
with golden_lock(sys.argv[1]):
    print("held", flush=True)
    sys.stdin.read()                       # until the test closes stdin
"""


def child_env() -> dict:
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]))


def test_a_golden_run_waits_while_another_process_holds_the_folder(tmp_path):
    """A second process holds the lock (deterministically, however loaded the machine is): the
    run says who holds the folder, waits without touching it, and renders once it is free."""
    scenes = scenes_with(tmp_path / "scenes", ["w0", "w1"])
    root = tmp_path / "golden"
    (root / ".w0.tmp-1-abcd").mkdir(parents=True)          # a leftover the run will clean up
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(root)], cwd=REPO, env=child_env(),
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    err = tmp_path / "run.err"
    try:
        assert holder.stdout.readline().strip() == "held"
        with open(err, "w") as err_file:
            run = subprocess.Popen([sys.executable, "-m", "reference", "render", "--all", "--scenes", str(scenes),
                                    "--root", str(root)], cwd=REPO, env=child_env(), stdout=subprocess.PIPE,
                                   stderr=err_file, text=True)
            message = f"another golden run (pid {holder.pid}) holds {root}; waiting"
            assert wait_for(lambda: message in err.read_text(), timeout=120), err.read_text()
            time.sleep(0.5)
            assert run.poll() is None                          # still waiting
            assert (root / ".w0.tmp-1-abcd").is_dir() and not (root / "w0").exists()
            holder.stdin.close()                               # the holder lets go
            out, _ = run.communicate(timeout=120)
    finally:
        for proc in (holder, locals().get("run")):
            if proc is not None and proc.poll() is None:
                proc.kill()
    assert run.returncode == 0, err.read_text()
    assert "wrote 2 golden(s)" in out
    assert sorted(p.name for p in root.iterdir()) == [goldens.LOCK_NAME, "w0", "w1"]


def test_two_golden_runs_at_once_both_finish_and_leave_consistent_goldens(tmp_path):
    """Two real ``reference render --all`` on one folder, the second started while the first
    holds it: before the lock, the second run's start-up cleanup deleted the first run's live
    temp folder and the first died. Whether they overlap depends on the machine's load, so only
    the outcome is asserted here (the waiting itself is the test above)."""
    names = [f"s{k}" for k in range(6)]
    scenes = scenes_with(tmp_path / "scenes", names, size=(96, 72))
    root = tmp_path / "golden"
    root.mkdir()
    lock = root / goldens.LOCK_NAME
    args = [sys.executable, "-m", "reference", "render", "--all", "--scenes", str(scenes), "--root", str(root)]
    first = subprocess.Popen(args, cwd=REPO, env=child_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True)
    try:
        assert wait_for(lambda: lock.is_file() and lock.read_text().strip() == str(first.pid), timeout=120)
        second = run_child(["-m", "reference", "render", "--all", "--scenes", scenes, "--root", root])
        out, err = first.communicate(timeout=180)
    finally:
        if first.poll() is None:
            first.kill()
    assert first.returncode == 0, err
    assert second.returncode == 0, second.stderr
    assert f"wrote {len(names)} golden(s)" in out and f"wrote {len(names)} golden(s)" in second.stdout
    assert sorted(p.name for p in root.iterdir()) == sorted([goldens.LOCK_NAME] + names)
    for name in names:
        assert goldens.golden_status(goldens_scene(scenes, name), root) == "ok"
        assert goldens.read_golden(name, root).book.shape == (72, 96, 3)


def test_leftovers_of_a_dead_run_are_cleaned_under_the_lock(tmp_path):
    (tmp_path / ".x.tmp-999999-abcd").mkdir()
    with goldens.golden_lock(tmp_path):
        assert (tmp_path / goldens.LOCK_NAME).read_text().strip() == str(os.getpid())
        goldens.remove_leftovers(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [goldens.LOCK_NAME]
