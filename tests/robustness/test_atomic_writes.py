"""Issue 11 section 2: every file the project writes goes through impl.atomic, and a failed
write (a real full file system: a small tmpfs; or a simulated failure) exits 2 naming the path,
leaves no partial or temporary file and keeps the previous file intact."""
from __future__ import annotations

import errno
import os
import re
import subprocess
import uuid
from pathlib import Path

import numpy as np
import pytest

from corpus import fixture
from impl import atomic
from impl.atomic import WriteError

REPO = Path(__file__).resolve().parents[2]


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


# ---------------------------------------------------------------- a real full file system
@pytest.fixture
def small_fs(tmp_path):
    """A 1 MiB tmpfs mounted at a temp folder (root only; skipped where mounting fails)."""
    mnt = tmp_path / f"fs-{uuid.uuid4().hex[:6]}"
    mnt.mkdir()
    proc = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mnt)],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({proc.stderr.strip() or proc.returncode})")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


def fill(mnt: Path) -> None:
    """Fill the file system until a write fails with ENOSPC."""
    with open(mnt / "filler", "wb", buffering=0) as f:
        try:
            while True:
                f.write(b"\0" * 4096)
        except OSError as err:
            assert err.errno == errno.ENOSPC


def test_write_text_on_a_full_disk_raises_and_keeps_the_previous_file(small_fs):
    target = small_fs / "results.json"
    atomic.write_text(target, "previous")
    fill(small_fs)
    with pytest.raises(WriteError, match=re.escape(f"cannot write {target}: No space left on device")):
        atomic.write_text(target, "x" * 100_000)
    assert target.read_text() == "previous" and listing(small_fs) == ["filler", "results.json"]


@pytest.mark.parametrize("suffix", [".png", ".exr"])
def test_impl_render_on_a_full_disk_exits_2_and_keeps_the_previous_image(small_fs, tmp_path, capsys, suffix):
    from impl.__main__ import main
    scene = tmp_path / "scene.toml"
    scene.write_text(fixture())
    old, new = small_fs / f"old{suffix}", small_fs / f"new{suffix}"
    assert main(["render", str(scene), "-o", str(old)]) == 0
    before = old.read_bytes()
    fill(small_fs)
    for out in (old, new):
        assert main(["render", str(scene), "-o", str(out), "--pass", "normal"]) == 2
        last = capsys.readouterr().err.strip().splitlines()[-1]
        assert last.startswith(f"error: cannot write {out}: ") and "free space" in last, last
    # OpenImageIO reports a small PNG on a full disk as written (a 0-byte file): the read-back
    # check catches it, so neither a 0-byte new file nor a truncated old one is left
    assert old.read_bytes() == before and listing(small_fs) == ["filler", old.name]


SESSION = {"workers": 1, "finished": "now", "notes": [], "timings": {}, "empty_reason": ""}


def test_golden_and_report_writes_on_a_full_disk_keep_the_previous_files(small_fs, tmp_path, capsys):
    from reference.cli import main
    from reference.harness import report
    scenes = tmp_path / "scenes"
    scenes.mkdir()
    (scenes / "good.toml").write_text(fixture())
    root = small_fs / "golden"
    assert main(["render", "good", "--scenes", str(scenes), "--root", str(root)]) == 0
    before = {p.name: p.read_bytes() for p in (root / "good").iterdir()}
    report.write_report(small_fs / "reports", [], [], SESSION, {})
    pages = {p.name: p.read_bytes() for p in (small_fs / "reports").iterdir() if p.is_file()}
    fill(small_fs)
    capsys.readouterr()
    assert main(["render", "good", "--scenes", str(scenes), "--root", str(root)]) == 2
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error:")]
    assert len(lines) == 1 and lines[0].startswith(f"error: good: cannot write {root / 'good'}/"), lines
    assert "No space left" in lines[0]
    assert {p.name: p.read_bytes() for p in (root / "good").iterdir()} == before
    assert listing(root) == [".golden-run.lock", "good"]                  # no temp folder left
    with pytest.raises(WriteError, match="No space left"):
        report.write_report(small_fs / "reports", [], [], SESSION, {})
    assert {p.name: p.read_bytes() for p in (small_fs / "reports").iterdir() if p.is_file()} == pages


def test_the_harness_on_a_full_report_disk_says_so_in_one_line(small_fs, tmp_path):
    from children import run_child
    project = tmp_path / "project"
    (project / "scenes").mkdir(parents=True)
    (project / "scenes" / "broken.toml").write_text("[scene\n")
    (project / "pytest.ini").write_text(f"[pytest]\nharness_scenes_dir = scenes\nharness_report_dir = {small_fs}\n")
    (project / "conftest.py").write_text('pytest_plugins = ["reference.harness.plugin"]\n')
    (small_fs / "index.html").write_text("previous report")
    fill(small_fs)
    proc = run_child(["-m", "pytest", "-q", "-p", "no:cacheprovider", "scenes"], cwd=project)
    assert proc.returncode == 1, proc.stdout[-3000:]
    notes = [line for line in proc.stdout.splitlines() if "the report was not written" in line]
    assert len(notes) == 1 and "No space left on device" in notes[0], proc.stdout[-3000:]
    assert (small_fs / "index.html").read_text() == "previous report"
    assert sorted(p.name for p in small_fs.iterdir()) == ["filler", "index.html"]   # no stage left


# ---------------------------------------------------------------- simulated failures
def test_a_failing_rename_removes_the_temp_file_and_names_the_path(tmp_path, monkeypatch):
    target = tmp_path / "page.html"
    target.write_text("previous")
    def refuse(src, dst):
        raise PermissionError(errno.EACCES, "Permission denied")
    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(WriteError) as err:
        atomic.write_text(target, "new")
    assert err.value.path == str(target) and "Permission denied" in str(err.value)
    assert target.read_text() == "previous" and listing(tmp_path) == ["page.html"]


def test_an_error_while_writing_propagates_and_leaves_nothing(tmp_path):
    target = tmp_path / "x.png"
    with pytest.raises(KeyboardInterrupt):
        with atomic.atomic_path(target) as tmp:
            tmp.write_bytes(b"half")
            raise KeyboardInterrupt
    with pytest.raises(WriteError, match="produced no file"):
        with atomic.atomic_path(target):
            pass
    assert listing(tmp_path) == []


def test_an_image_that_reads_back_differently_is_not_renamed_into_place(tmp_path, monkeypatch):
    """What OpenImageIO does on a full disk (every call succeeds, the file is empty),
    simulated by truncating the temp file before the read-back check."""
    target = tmp_path / "img.exr"
    atomic.write_image(target, np.ones((4, 5, 3), np.float32))
    before = target.read_bytes()
    check = atomic._check_read_back

    def truncate_then_check(path, tmp, *args):
        tmp.write_bytes(b"")
        return check(path, tmp, *args)
    monkeypatch.setattr(atomic, "_check_read_back", truncate_then_check)
    with pytest.raises(WriteError, match=re.escape(f"cannot write {target}: the written file")):
        atomic.write_image(target, np.zeros((4, 5, 3), np.float32))
    assert target.read_bytes() == before and listing(tmp_path) == ["img.exr"]


def test_written_files_keep_permissions_and_leave_no_temp_names(tmp_path):
    from impl.mesh import GENERATORS
    from impl.mesh.io import read_mesh, write_mesh
    target = tmp_path / "m.ply"
    target.write_bytes(b"old")
    os.chmod(target, 0o640)
    box = GENERATORS["box"]()
    write_mesh(target, box)
    write_mesh(tmp_path / "m.obj", box)
    assert (target.stat().st_mode & 0o777) == 0o640
    assert np.array_equal(read_mesh(target).indices, box.indices)
    assert listing(tmp_path) == ["m.obj", "m.ply"]


# ---------------------------------------------------------------- no writer bypasses impl.atomic
WRITERS = re.compile(r"\.write_(text|bytes)\(|\bopen\([^)]*['\"][wax]b?\+?['\"]|ImageOutput\.create|"
                     r"savefig\(|imwrite\(|np\.save|json\.dump\(|shutil\.(copy|move)")


#: writes that need no atomic helper, with the reason
EXEMPT = {("reference/harness/merge.py", "shutil.copytree"):
          "copies finished images into a private staging folder that is published as a whole"}


def test_every_writer_in_impl_and_reference_goes_through_impl_atomic():
    sources = [p for d in ("impl", "reference") for p in (REPO / d).rglob("*.py")]
    assert len(sources) > 50
    offending = [f"{p.relative_to(REPO)}:{k + 1}: {line.strip()}" for p in sources
                 if p.name != "atomic.py" for k, line in enumerate(p.read_text().splitlines())
                 if WRITERS.search(line) and not any(
                     p.relative_to(REPO).as_posix() == f and what in line for f, what in EXEMPT)]
    assert offending == []


def test_the_writer_scan_catches_a_direct_write():
    assert WRITERS.search('(out / "index.html").write_text(html)')
    assert WRITERS.search('with open(path, "wb") as f:')
    assert WRITERS.search("out = oiio.ImageOutput.create(str(path))")
    assert not WRITERS.search('write_text(out / "index.html", html)')


def test_an_rgba_png_stores_its_colours_as_given(tmp_path):
    """OpenImageIO divides a PNG's colours by alpha unless told the data is straight alpha;
    textures are read straight (impl.scene.texture_images), so what is written must come back."""
    from impl.scene.texture_images import read_texture
    rgba = np.random.default_rng(1).integers(0, 256, (6, 7, 4), dtype=np.uint8)
    atomic.write_image(tmp_path / "t.png", rgba)
    assert np.array_equal(np.round(read_texture(tmp_path / "t.png") * 255).astype(np.uint8), rgba)


def test_synced_once_defers_every_fsync_to_one_sync_and_still_renames_atomically(tmp_path, monkeypatch):
    """A report's many pages: inside ``synced_once`` no file or folder is fsync'ed one by one,
    one ``os.sync()`` runs at the end (also after an error), nested blocks sync once, and every
    file is still renamed into place complete (no temp names left); outside it fsync is back."""
    calls = {"fsync": 0, "sync": 0}
    real_fsync = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (calls.__setitem__("fsync", calls["fsync"] + 1), real_fsync(fd)))
    monkeypatch.setattr(os, "sync", lambda: calls.__setitem__("sync", calls["sync"] + 1))
    with atomic.synced_once():
        with atomic.synced_once():
            for k in range(20):
                atomic.write_text(tmp_path / f"page{k}.html", f"<p>{k}</p>")
        assert calls == {"fsync": 0, "sync": 0}
    assert calls == {"fsync": 0, "sync": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(f"page{k}.html" for k in range(20))
    assert (tmp_path / "page7.html").read_text() == "<p>7</p>"
    with pytest.raises(RuntimeError), atomic.synced_once():
        raise RuntimeError("a template bug")
    assert calls["sync"] == 2
    atomic.write_text(tmp_path / "after.html", "x")
    assert calls["fsync"] == 2                              # the file and its folder, as before


def test_a_report_is_written_with_one_sync(tmp_path, monkeypatch):
    from reference.harness import report

    calls = {"fsync": 0, "sync": 0}
    monkeypatch.setattr(os, "fsync", lambda fd: calls.__setitem__("fsync", calls["fsync"] + 1))
    monkeypatch.setattr(os, "sync", lambda: calls.__setitem__("sync", calls["sync"] + 1))
    report.write_report(tmp_path / "reports", [], [], SESSION, {})
    assert (tmp_path / "reports" / "index.html").is_file() and (tmp_path / "reports" / "results.json").is_file()
    assert calls == {"fsync": 0, "sync": 1}
