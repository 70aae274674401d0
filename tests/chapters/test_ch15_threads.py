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
