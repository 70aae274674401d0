"""Both cores (impl/render/threads.py): every fixture renders bit-identically with 1, 2 and 3
threads (colour and every G-buffer channel, culled and full, and the drawn-triangle count), with
the size thresholds set to 0 so that even the small fixtures take the threaded kernels (the
test checks that they did); the thread count comes from the argument or ``$IMPL_THREADS``."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import impl.render.fragment as fragment
import impl.render.pipeline as pipeline
import impl.render.threads as threads_mod
from impl.render import render
from impl.render.threads import resolve_threads
from impl.scene import load_scene
from impl.visibility import render_scene

SCENES = Path(__file__).resolve().parents[1] / "scenes"
FIXTURES = sorted(p.stem for p in SCENES.glob("*.toml"))


@lru_cache(maxsize=None)
def scene(name):
    return load_scene(SCENES / f"{name}.toml")


@pytest.fixture
def always_threaded(monkeypatch):
    """Thresholds 0 (every pass is worth threads) and a count of the threaded kernel calls."""
    for name in ("PARALLEL_MIN_TRIANGLES", "PARALLEL_MIN_SAMPLES", "PARALLEL_MIN_POINTS"):
        monkeypatch.setattr(threads_mod, name, 0)
    calls = {"raster": 0, "shade": 0}

    def counting(key, fn):
        def wrapper(*args, **kwargs):
            calls[key] += 1
            return fn(*args, **kwargs)
        return wrapper

    monkeypatch.setattr(pipeline, "rasterize_threaded", counting("raster", pipeline.rasterize_threaded))
    monkeypatch.setattr(pipeline, "shade_samples_threaded", counting("shade", fragment.shade_samples_threaded))
    return calls


def assert_identical(a, b, what):
    np.testing.assert_array_equal(a.color, b.color, err_msg=f"{what}: color")
    assert list(a.gbuffer) == list(b.gbuffer)
    for key in a.gbuffer:
        assert a.gbuffer[key].dtype == b.gbuffer[key].dtype
        np.testing.assert_array_equal(a.gbuffer[key], b.gbuffer[key], err_msg=f"{what}: {key}")
    assert a.stats["triangles_drawn"] == b.stats["triangles_drawn"], what


@pytest.mark.parametrize("name", FIXTURES)
def test_every_fixture_renders_bit_identically_on_several_threads(name, always_threaded):
    sc = scene(name)
    one = render_scene(sc, threads=1)
    assert always_threaded == {"raster": 0, "shade": 0}      # one thread: the single-threaded kernels
    for n in (2, 3):
        assert_identical(one, render_scene(sc, threads=n), f"{name} culled, {n} threads")
    assert always_threaded["raster"] >= 2 and always_threaded["shade"] >= 2
    if sc.visibility.get("method"):
        full = render(sc, objects=range(len(sc.objects)), threads=1)
        assert_identical(full, render(sc, objects=range(len(sc.objects)), threads=2), f"{name} full")


def test_supersampled_and_colour_only_frames_too(always_threaded):
    sc = scene("ch15_teapot_phong")
    for kwargs in ({"ssaa": 3}, {"gbuffer": False}):
        assert_identical(render(sc, threads=1, **kwargs), render(sc, threads=2, **kwargs), str(kwargs))


def test_thread_count_from_argument_or_environment(monkeypatch):
    monkeypatch.delenv("IMPL_THREADS", raising=False)
    assert resolve_threads(None) == 1
    monkeypatch.setenv("IMPL_THREADS", "2")
    assert resolve_threads(None) == 2 and resolve_threads(3) == 3 and resolve_threads(np.int64(4)) == 4
    for bad in ("two", "0", "-1", "1.5"):
        monkeypatch.setenv("IMPL_THREADS", bad)
        with pytest.raises(ValueError, match=r"\$IMPL_THREADS a whole number >= 1"):
            resolve_threads(None)
    for bad in (0, 1.5, True, "2"):
        with pytest.raises(ValueError, match="threads a whole number >= 1"):
            render(scene("ch15_teapot_phong"), threads=bad)


def test_environment_variable_reaches_the_threaded_kernels(monkeypatch, always_threaded):
    monkeypatch.setenv("IMPL_THREADS", "2")
    render(scene("ch15_teapot_phong"))
    assert always_threaded["raster"] == 1 and always_threaded["shade"] == 1


def _mixed_scene():
    """Objects split across the threads' runs of triangles: several objects, mirrored, detached,
    layered (transparent), and one without triangles."""
    from builders import make_material, make_object, make_scene

    from impl.mesh.generators import box, uv_sphere
    b, s = box((1.0, 2.0, 0.5)), uv_sphere(0.7, 6, 8)
    glass = make_material(opacity=0.5)
    return make_scene([
        make_object(b.positions, b.indices, normals=b.normals, position=(1, 0, 5), scale=[1, 2, 3], name="box"),
        make_object(s.positions, s.indices, position=(-1, 0, 6), scale=[-1, 1, 1], name="mirrored, detached"),
        make_object(s.positions, np.zeros((0, 3), np.int32), name="no triangles"),
        make_object(s.positions, s.indices, normals=s.normals, position=(0, 1, 7), material=glass, name="glass")])


def test_frame_packing_on_several_threads_is_the_same(always_threaded):
    """The triangle packing (index check, re-indexing, mirroring, triangle objects, triangle
    lists) split over runs of triangles gives the one-thread arrays."""
    from impl.render.camera import world_to_clip
    from impl.render.frame import pack_frame_geometry
    sc = _mixed_scene()
    view_clip = world_to_clip(sc.camera, 64, 48)[2]
    one = pack_frame_geometry(sc, range(4), view_clip, 1)
    for n in (2, 3, 7):
        many = pack_frame_geometry(sc, range(4), view_clip, n)
        for key in ("tris", "tri_obj", "opaque", "transparent", "positions", "normals", "clip"):
            a, b = getattr(one, key), getattr(many, key)
            assert a.dtype == b.dtype, key
            np.testing.assert_array_equal(a, b, err_msg=f"{key}, {n} threads")
        assert_identical(render(sc, threads=1), render(sc, threads=n), f"mixed scene, {n} threads")


@pytest.mark.parametrize("threads", [2, 3])
def test_bad_indices_are_found_whichever_thread_packs_them(always_threaded, threads):
    """The same error, naming the first bad object and its whole index range, when the bad
    indices lie in another thread's run (the last triangle of the last object)."""
    from builders import make_object, make_scene
    sc = _mixed_scene()
    quad = make_object([[0, 0, 2], [0, 1, 2], [1, 0, 2], [1, 1, 2]], [[0, 1, 2], [1, 3, 2], [2, 3, -1], [0, 1, 5]],
                       name="broken")
    bad = make_scene(list(sc.objects) + [quad])
    with pytest.raises(ValueError, match=r"object 'broken': expected \(F, 3\) indices in \[0, 4\), got range "
                                         r"\[-1, 5\]; fix the mesh's index list"):
        render(bad, threads=threads)
