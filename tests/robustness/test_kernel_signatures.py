"""One type specialisation per kernel (issue 14 §1): the kernels get their array inputs in one
form (C-contiguous, fixed dtype, read-only: ``impl._kernel_cache.kernel_input`` and
``impl.render.layout.read_only``), so a process that renders a loaded fixture (the loader's
read-only mesh arrays) and a generated mesh (writeable arrays) compiles -- or loads from the
cache -- each kernel once, not once per combination of read-only flags. Checked in a fresh
subprocess, so that no other test's direct kernel calls count."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from impl._kernel_cache import kernel_input
from impl.render.layout import Geometry, read_only

ROOT = Path(__file__).resolve().parents[2]

PROGRAM = """
import dataclasses, json
import numpy as np
from impl.render import render
from impl.render import fragment, placement, raster
from impl.scene import load_scene

scene = load_scene("tests/scenes/ch15_teapot_phong.toml")      # read-only loader arrays
render(scene)
obj = scene.objects[0]
assert not obj.positions.flags.writeable
writeable = {name: np.array(getattr(obj, name)) for name in ("positions", "normals", "indices")
             if getattr(obj, name) is not None}
render(dataclasses.replace(scene, objects=(dataclasses.replace(obj, **writeable),)))   # writeable copies
print(json.dumps({name: len(kernel.signatures) for name, kernel in (
    ("rasterize_rows", raster.rasterize_rows), ("setup_vertices", raster.setup_vertices),
    ("shade_range", fragment.shade_range),
    ("transform_vertices", placement.transform_vertices))}))
"""


def test_loaded_and_generated_meshes_share_one_specialisation_of_each_kernel():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", PROGRAM], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads(out.stdout.strip().splitlines()[-1]) == {"rasterize_rows": 1, "setup_vertices": 1, "shade_range": 1,
                                                              "transform_vertices": 1}


CLIPPER = """
import json
from impl.render import clip, crossing, render
from impl.scene import load_scene

def compiled():
    return [len(k.signatures) for k in (crossing.clip_crossing, clip.clip_homogeneous, clip.clip_polygon_plane)]

render(load_scene("tests/scenes/ch15_teapot_phong.toml"))     # inside the view volume: no clipping
inside = compiled()
render(load_scene("tests/scenes/ch15_clipping.toml"))         # triangles crossing the near plane
clip.clip_to_view_volume([[0.0, 0.0, 0.5, 1.0], [2.0, 0.0, 0.5, 1.0], [0.0, 2.0, 0.5, 1.0]])
print(json.dumps({"inside": inside, "crossing": compiled()}))
"""


def test_the_clipper_is_compiled_only_for_a_frame_that_needs_it_and_once(tmp_path):
    """A scene inside the view volume compiles no clipper (:mod:`impl.render.crossing`); one with
    triangles crossing a plane compiles it, in one specialisation shared with
    ``clip_to_view_volume`` (not a ``Literal[int](3)`` one for the triangle's three corners).
    An empty numba cache: a kernel loaded from the cache brings its callees' code along, and
    they would not count."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", CLIPPER], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads(out.stdout.strip().splitlines()[-1]) == {"inside": [0, 0, 0], "crossing": [1, 1, 1]}


def test_kernel_inputs_are_read_only_contiguous_views_of_the_fixed_dtype():
    column = np.arange(12.0).reshape(4, 3)[:, 1]            # strided, writeable
    frozen = kernel_input(column, np.float64)
    assert frozen.flags.c_contiguous and not frozen.flags.writeable
    np.testing.assert_array_equal(frozen, column)
    whole = np.zeros((5, 3))
    view = kernel_input(whole, np.float64)
    assert np.shares_memory(view, whole) and whole.flags.writeable   # no copy; the caller's array untouched
    assert kernel_input(np.arange(3), np.int32).dtype == np.int32
    geometry = read_only(Geometry(np.zeros((3, 4)), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 2)),
                                  np.zeros((1, 3), np.int32), np.zeros(1, np.int32)))
    assert type(geometry) is Geometry
    assert all(not a.flags.writeable and a.flags.c_contiguous for a in geometry)
    assert geometry.tris.dtype == np.int32 and geometry.clip.dtype == np.float64
