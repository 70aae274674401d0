"""What ``python -m impl render`` loads (issue 14 §2): a fixture without a ``[visibility]`` table
imports none of chapter 16's structures and none of the mesh-editing modules, and the process
freezes its imported modules out of the garbage collector (``gc.freeze``, see impl/__main__.py)
while an in-process ``main(argv)`` leaves the caller's collector alone. Checked in fresh
subprocesses, exactly as ``-m`` runs the command (``runpy``), so no other test's imports count."""
from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "tests" / "scenes"

#: modules the command must not import for a fixture that does not use them
UNUSED = ("impl.visibility.select", "impl.visibility.bsp", "impl.visibility.grid", "impl.visibility.octree",
          "impl.visibility.quadtree", "impl.visibility.object_bsp", "impl.visibility.portal",
          "impl.visibility.pvs", "impl.visibility.occlusion_culling", "impl.visibility.occlusion_query",
          "impl.visibility.frustum", "impl.visibility.split", "impl.mesh.collapse",
          "impl.mesh.edit_tri_mesh", "impl.mesh.half_edge", "impl.mesh.progressive",
          "impl.mesh.vertex_cache", "impl.mesh.io")

#: runs ``python -m impl ARGS`` as ``-m`` does, then reports what the process holds at exit
PROGRAM = """
import atexit, gc, json, runpy, sys
report, sys.argv = sys.argv[1], ["impl", *sys.argv[2:]]

def dump():
    with open(report, "w") as f:
        json.dump({"modules": sorted(sys.modules), "frozen": gc.get_freeze_count()}, f)

atexit.register(dump)
runpy.run_module("impl", run_name="__main__", alter_sys=True)
"""


def run_cli(tmp_path, *args):
    report = tmp_path / "report.json"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run([sys.executable, "-c", PROGRAM, str(report), *map(str, args)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)
    return proc, json.loads(report.read_text())


def test_render_imports_only_what_the_fixture_uses(tmp_path):
    proc, held = run_cli(tmp_path, "render", SCENES / "ch15_sphere_lit.toml", "-o", tmp_path / "s.png")
    assert proc.returncode == 0 and (tmp_path / "s.png").exists(), proc.stderr
    assert [m for m in UNUSED if m in held["modules"]] == []
    assert "impl.visibility.driver" in held["modules"]


def test_render_freezes_the_imported_modules_out_of_the_collector(tmp_path):
    proc, held = run_cli(tmp_path, "render", SCENES / "ch15_sphere_lit.toml", "-o", tmp_path / "s.png")
    assert proc.returncode == 0, proc.stderr
    # at least every object that importing numba leaves for the collector to track
    numba_objects = subprocess.run([sys.executable, "-c", "import gc, numba; print(len(gc.get_objects()))"],
                                   capture_output=True, text=True, check=True).stdout
    assert held["frozen"] >= int(numba_objects), (held["frozen"], numba_objects)


#: runs the command twice in one process (as the robustness batches do), leaving a reference
#: cycle between the runs; prints whether the collector could still free it afterwards
TWICE = """
import gc, runpy, sys, weakref
scene, out = sys.argv[1:]
class Node: pass
def run():
    sys.argv = ["impl", "render", scene, "-o", out]
    try:
        runpy.run_module("impl", run_name="__main__", alter_sys=True)
    except SystemExit:
        pass
run()
a, b = Node(), Node()
a.other, b.other = b, a
probe = weakref.ref(a)
del a, b
run()
gc.collect()
print("collected" if probe() is None else "frozen")
"""


def test_a_second_run_in_the_same_process_freezes_nothing_more(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    args = [sys.executable, "-c", TWICE, str(SCENES / "ch15_sphere_lit.toml"), str(tmp_path / "s.png")]
    proc = subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["collected"], proc.stdout + proc.stderr


def test_visibility_fixture_still_loads_its_structures(tmp_path):
    proc, held = run_cli(tmp_path, "render", SCENES / "ch16_grid_city.toml", "-o", tmp_path / "g.png")
    assert proc.returncode == 0, proc.stderr
    assert {"impl.visibility.select", "impl.visibility.grid"} <= set(held["modules"])


def test_objects_made_after_the_freeze_are_collected_at_exit(tmp_path):
    """A textured fixture imports OpenImageIO after the freeze; frozen nanobind objects would
    make it print leak warnings at exit. Output: the two progress lines, nothing else."""
    proc, _ = run_cli(tmp_path, "render", SCENES / "ch15_pbr_plane_point.toml", "-o", tmp_path / "t.exr")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 2 and lines[0].startswith("rendering") and lines[1].startswith("wrote"), proc.stderr


def test_in_process_main_leaves_the_callers_collector_alone(tmp_path):
    from impl.__main__ import main

    before = gc.get_freeze_count()
    assert main(["render", str(SCENES / "ch15_sphere_lit.toml"), "-o", str(tmp_path / "s.png")]) == 0
    assert gc.get_freeze_count() == before
