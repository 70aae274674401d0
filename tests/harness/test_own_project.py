"""Issue 12 item 2: the harness in a project of one's own. A throw-away project outside this
repository (a scenes folder, an ini file) renders its goldens with ``python -m reference
render --scenes ... --root ...`` and runs the real harness (impl's loader and renderer,
Mitsuba's goldens) with ``python -m pytest --scenes-dir scenes --golden-dir golden
--report-dir reports`` in both the space and the ``=`` form, from the project folder and from
a subfolder, and with the folders in the ini file. Child processes, as a user would run them;
``-p reference.harness.plugin`` stands for the ``pytest11`` entry point, which only an install
registers (the same plugin name, so the project's own conftest loading it too is harmless);
where the installed package already has it (CI installs before testing) it is used as is."""
import json
import os
import subprocess
import sys
import tomllib
from importlib.metadata import entry_points
from pathlib import Path

import pytest

from builders import DIRECTIONAL, fixture_toml

REPO = Path(__file__).resolve().parents[2]
PLUGIN = "reference.harness.plugin"
#: ``-p PLUGIN`` where the installed package predates its entry point (an old editable install)
LOAD = [] if any(ep.name == PLUGIN for ep in entry_points(group="pytest11")) else ["-p", PLUGIN]

BALL = fixture_toml(scene={"chapter": 15, "description": "A small lit sphere"},
                    image={"width": 40, "height": 30, "background": [0.05, 0.05, 0.08]},
                    camera={"position": [0, 0, -4], "target": [0, 0, 0], "fov_x": 60},
                    ambient={"color": [0.1, 0.1, 0.1]},
                    objects=[{"mesh": "sphere", "params": {"radius": 1.0, "rings": 8, "segments": 16},
                              "shading": "gouraud", "material": {"diffuse": [0.8, 0.5, 0.2]}}],
                    lights=[DIRECTIONAL])


def run(args, cwd, check=True):
    env = dict(os.environ, PYTHONPATH=str(REPO))
    env.pop("PYTEST_ADDOPTS", None)
    proc = subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=600)
    if check and proc.returncode != 0:
        raise AssertionError(f"{args} -> {proc.returncode}\n{proc.stdout}\n{proc.stderr}")
    return proc


def make_project(root: Path, ini: str) -> Path:
    (root / "scenes").mkdir(parents=True)
    (root / "scenes" / "ball.toml").write_text(BALL)
    (root / "scenes" / "box.toml").write_text(BALL.replace('mesh = "sphere"', 'mesh = "box"')
                                              .replace("params = { radius = 1.0, rings = 8, segments = 16 }",
                                                       "params = { size = [1.2, 1.2, 1.2] }"))
    (root / "pytest.ini").write_text(ini)
    (root / "conftest.py").write_text('pytest_plugins = ["reference.harness.plugin"]\n')
    (root / "sub").mkdir()
    return root


def statuses(report_dir: Path) -> dict:
    data = json.loads((report_dir / "results.json").read_text())
    return {(r["scene"], r["pass"]): r["status"] for r in data["comparisons"]}


def test_a_project_of_ones_own_renders_goldens_and_runs_the_harness(tmp_path):
    project = make_project(tmp_path / "proj", "[pytest]\n")
    out = run(["-m", "reference", "render", "--scenes", "scenes", "--root", "golden", "--all"], project)
    assert f"wrote 2 golden(s) in {project / 'golden'}" in out.stdout
    assert (project / "golden" / "ball" / "meta.json").is_file()
    # the box changes after its golden was made (stale), a third scene has none (missing)
    box = project / "scenes" / "box.toml"
    box.write_text(box.read_text().replace("0.8, 0.5, 0.2", "0.2, 0.5, 0.8"))
    (project / "scenes" / "new.toml").write_text(BALL)

    space = ["-m", "pytest", *LOAD, "-p", "no:cacheprovider",
             "--scenes-dir", "scenes", "--golden-dir", "golden", "--report-dir", "reports"]
    res = run(space, project, check=False)
    assert res.returncode == 1, res.stdout + res.stderr
    expected = {("ball", "gbuffer"): "pass", ("ball", "book"): "pass",
                ("box", "gbuffer"): "stale", ("box", "book"): "stale",
                ("new", "gbuffer"): "missing", ("new", "book"): "missing"}
    assert statuses(project / "reports") == expected
    assert "Traceback" not in res.stdout and "python -m reference render new" in res.stdout
    for page in ("index.html", "chapters.html", "scenes/ball.html", "scenes/box.html"):
        assert (project / "reports" / page).is_file(), page
    assert 'data-status="stale"' in (project / "reports" / "index.html").read_text()

    # the = form, from a subfolder: the folders are relative to the working directory
    eq = ["-m", "pytest", *LOAD, "-p", "no:cacheprovider",
          "--scenes-dir=../scenes", "--golden-dir=../golden", "--report-dir=../reports2"]
    res = run(eq, project / "sub", check=False)
    assert res.returncode == 1, res.stdout + res.stderr
    assert statuses(project / "reports2") == expected
    assert not (project / "sub" / "reports").exists()


def test_the_folders_can_come_from_the_ini_file_from_any_directory(tmp_path):
    project = make_project(tmp_path / "proj", "[pytest]\nharness_scenes_dir = scenes\n"
                                              "harness_golden_dir = refimg\nharness_report_dir = out\n")
    run(["-m", "reference", "render", "ball"], project / "sub")      # ini folders, from a subfolder
    assert (project / "refimg" / "ball" / "meta.json").is_file()
    run(["-m", "reference", "render", "--missing"], project)
    assert (project / "refimg" / "box" / "meta.json").is_file()
    res = run(["-m", "pytest", *LOAD, "-p", "no:cacheprovider"], project / "sub")
    assert set(statuses(project / "out").values()) == {"pass"} and len(statuses(project / "out")) == 4
    assert "comparisons: pass 4" in res.stdout


def test_the_plugin_is_registered_by_a_pytest11_entry_point_named_like_its_module():
    meta = tomllib.loads((REPO / "pyproject.toml").read_text())
    points = meta["project"]["entry-points"]["pytest11"]
    assert points == {"reference.harness.plugin": "reference.harness.plugin"}
