"""Issue 12 item 1: an install that is not this checkout. Every default folder comes from the
working directory or the ini file (``reference.project``), never from where the package is
installed; a missing optional dependency is one line naming the ``pip install`` that fixes
it (``impl.optional``; the reference CLI names the suite extra). The wheel itself is built
and installed into a fresh venv by ``.ci/run``."""
import sys
from pathlib import Path

import pytest

from impl.optional import MissingDependency, require
from reference import goldens, project
from reference.cli import main as reference_main
from builders import DIRECTIONAL, fixture_toml

TINY = fixture_toml(image={"width": 8, "height": 6}, camera={"position": [0, 0, -4], "target": [0, 0, 0], "fov_x": 60},
                    objects=[{"mesh": "sphere", "params": {"radius": 1.0, "rings": 4, "segments": 8},
                              "material": {"diffuse": [0.8, 0.5, 0.2]}}],
                    lights=[DIRECTIONAL])


def test_the_project_is_found_from_the_ini_file_like_pytest(tmp_path):
    (tmp_path / "a" / "b").mkdir(parents=True)
    assert project.find(tmp_path / "a" / "b").base == tmp_path / "a" / "b"      # no ini: cwd
    assert project.find(tmp_path / "a").goldens == tmp_path / "a" / "golden"
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")          # not pytest's
    assert project.find(tmp_path / "a" / "b").ini is None
    (tmp_path / "a" / "tox.ini").write_text("[tox]\n")                            # not pytest's
    (tmp_path / "setup.cfg").write_text("[tool:pytest]\nharness_golden_dir = ref\n")
    found = project.find(tmp_path / "a" / "b")
    assert found.ini == tmp_path / "setup.cfg" and found.goldens == tmp_path / "ref"
    assert found.scenes == tmp_path / "tests" / "scenes"
    (tmp_path / "a" / "pyproject.toml").write_text(
        "[tool.pytest.ini_options]\nharness_scenes_dir = 'fx'\nharness_golden_dir = '/abs/g'\n")
    found = project.find(tmp_path / "a" / "b")
    assert found.base == tmp_path / "a" and found.scenes == tmp_path / "a" / "fx"
    assert found.goldens == Path("/abs/g") and found.reports == tmp_path / "a" / "reports"


def test_relative_golden_roots_are_relative_to_the_working_directory(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert goldens.resolve_root("golden") == tmp_path / "golden"
    assert goldens.read_golden("nothing", "golden").path == tmp_path / "golden" / "nothing"
    assert not hasattr(goldens, "REPO_ROOT")


def test_reference_cli_defaults_come_from_the_ini_file_not_the_package(tmp_path, monkeypatch, capsys):
    """Selection and the folders it reports, without rendering: --missing over an ini's folders."""
    (tmp_path / "fx").mkdir()
    (tmp_path / "fx" / "tiny.toml").write_text(TINY)
    (tmp_path / "pytest.ini").write_text("[pytest]\nharness_scenes_dir = fx\nharness_golden_dir = ref\n")
    (tmp_path / "sub").mkdir()
    monkeypatch.chdir(tmp_path / "sub")
    monkeypatch.setitem(sys.modules, "mitsuba", None)       # stops right before rendering
    assert reference_main(["render", "--missing"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and 'needs the Python package mitsuba' in err
    assert 'pip install "mathprimer3d[suite]"' in err and "Traceback" not in err
    assert not (tmp_path / "sub" / "golden").exists()


def test_a_missing_optional_dependency_is_one_line_naming_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "OpenImageIO", None)
    with pytest.raises(MissingDependency) as info:
        require("OpenImageIO", "writing PNG/EXR images")
    message = str(info.value)
    assert "\n" not in message and 'pip install "mathprimer3d[io]"' in message
    assert message.startswith("writing PNG/EXR images needs the Python package OpenImageIO")
    assert isinstance(info.value, ImportError)


def test_impl_cli_without_openimageio_exits_2_with_one_line(tmp_path, monkeypatch, capsys):
    from impl.__main__ import main
    fixture = tmp_path / "tiny.toml"
    fixture.write_text(TINY)
    monkeypatch.setitem(sys.modules, "OpenImageIO", None)
    assert main(["render", str(fixture), "-o", str(tmp_path / "out.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == ("error: writing PNG/EXR images needs the Python package OpenImageIO, which "
                       "is not installed (import of OpenImageIO halted; None in sys.modules); "
                       'install it with: pip install "mathprimer3d[io]"')
    assert not (tmp_path / "out.png").exists()


def test_mesh_files_need_no_pyvista_but_its_examples_name_the_extra(tmp_path, monkeypatch):
    from impl.mesh.generators import box
    from impl.mesh.io import load_pyvista_example, read_mesh, write_mesh
    monkeypatch.setitem(sys.modules, "pyvista", None)
    write_mesh(tmp_path / "m.ply", box())             # OBJ/PLY are impl.mesh's own readers
    assert read_mesh(tmp_path / "m.ply").triangle_count == 12
    with pytest.raises(MissingDependency, match=r'loading pyvista\'s example meshes needs .*pip install "mathprimer3d\[io\]"'):
        load_pyvista_example("ant")
