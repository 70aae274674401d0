"""Golden files: the layout of reference.goldens.GOLDEN_FILES and meta.json, staleness, atomic writes, the CLI (--check),
and the scalar_rgb fallback (in a subprocess: the variant is chosen once per process)."""
import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import refscenes as rs
from refscenes import pbr_scene, small_scene
from reference import goldens
from reference.render_golden import render_scene, write_scene_golden

REPO = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent


def test_golden_round_trip_meta_and_status(tmp_path):
    sc = small_scene()
    rendered = render_scene(sc)
    write_scene_golden(sc, rendered, tmp_path, "python -m reference render tiny")
    g = goldens.read_golden("tiny", tmp_path)
    assert g.exists and g.pbr is None and g.pbr_variance is None
    for key, arr in rendered.gbuffer.items():
        assert g.gbuffer[key].dtype == arr.dtype and np.array_equal(g.gbuffer[key], arr), key
    assert g.book.dtype == np.float32 and np.array_equal(g.book, rendered.book)
    meta = json.loads((tmp_path / "tiny" / "meta.json").read_text())
    for key in ("scene_sha256", "mitsuba_version", "drjit_version", "variant", "sampler", "spp", "filter",
                "width", "height", "command", "timings_s"):
        assert key in meta, key
    assert meta["mitsuba_version"] == "3.9.1" and meta["spp"] == 4 and (meta["width"], meta["height"]) == (32, 24)
    assert (tmp_path / "tiny" / "preview.png").stat().st_size > 100
    assert goldens.golden_status(sc, tmp_path) == "ok"
    assert goldens.golden_status(small_scene(salt="edited"), tmp_path) == "stale"
    # same fixture hash, different tessellation (impl.mesh changed): stale too
    retessellated = dataclasses.replace(sc, objects=(dataclasses.replace(
        sc.objects[0], positions=sc.objects[0].positions * 1.001),) + sc.objects[1:])
    assert retessellated.sha256 == sc.sha256
    assert goldens.golden_status(retessellated, tmp_path) == "stale"
    assert goldens.golden_status(small_scene("other"), tmp_path) == "missing"
    missing = goldens.read_golden("other", tmp_path)
    assert not missing.exists and missing.gbuffer is None and missing.book is None


def test_pbr_golden_has_mean_and_variance_and_is_stale_without_them(tmp_path):
    sc = pbr_scene()
    rendered = render_scene(sc)
    write_scene_golden(sc, rendered, tmp_path, "test")
    g = goldens.read_golden(sc.name, tmp_path)
    assert g.pbr.shape == (18, 24, 3) and g.pbr_variance.shape == (18, 24, 3)
    assert g.meta["pbr"]["spp"] >= 32 and g.meta["pbr"]["sampler"] == "independent"
    assert goldens.golden_status(sc, tmp_path) == "ok"
    (tmp_path / sc.name / "pbr_variance.exr").unlink()
    assert goldens.golden_status(sc, tmp_path) == "stale"


def test_an_interrupted_write_leaves_the_previous_golden(tmp_path, monkeypatch):
    sc = small_scene()
    rendered = render_scene(sc)
    write_scene_golden(sc, rendered, tmp_path, "first")
    before = {p.name: p.read_bytes() for p in (tmp_path / "tiny").iterdir()}
    calls = []

    def failing_write(path, rgb):          # dies after gbuffer.exr was written into the temp folder
        calls.append(path)
        raise KeyboardInterrupt("simulated interruption")
    monkeypatch.setattr(goldens, "write_rgb_exr", failing_write)
    with pytest.raises(KeyboardInterrupt):
        write_scene_golden(sc, rendered, tmp_path, "second")
    assert calls and calls[0].parent != tmp_path / "tiny"       # it was writing elsewhere
    after = {p.name: p.read_bytes() for p in (tmp_path / "tiny").iterdir()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tiny"]


def test_leftovers_of_an_interrupted_swap_are_restored_or_removed(tmp_path):
    (tmp_path / ".a.tmp-1234").mkdir()
    (tmp_path / ".b.old-99").mkdir()          # interrupted between the two renames
    (tmp_path / ".b.old-99" / "meta.json").write_text("{}")
    goldens.remove_leftovers(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b"]
    assert (tmp_path / "b" / "meta.json").exists()


def _run(args, **kw):
    env = dict(os.environ, PYTHONPATH=f"{REPO}{os.pathsep}{HERE}")
    return subprocess.run([sys.executable, *args], cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=300, **kw)


def test_cli_renders_then_check_passes_and_detects_a_change(tmp_path):
    name = "ch15_sphere_lit"
    assert (REPO / "tests" / "scenes" / f"{name}.toml").is_file(), f"the CLI test renders tests/scenes/{name}.toml"
    out = _run(["-m", "reference", "render", name, "--root", str(tmp_path)])
    assert out.returncode == 0, out.stderr
    assert f"wrote 1 golden(s) in {tmp_path}" in out.stdout and name in out.stdout
    assert "1/1" in out.stderr                 # the progress bar
    check = _run(["-m", "reference", "render", name, "--root", str(tmp_path), "--check"])
    assert check.returncode == 0, check.stdout + check.stderr
    book = tmp_path / name / "book.exr"
    img = goldens.read_rgb_exr(book)
    img[10, 10] += 0.01
    goldens.write_rgb_exr(book, img)
    stamp = book.read_bytes()
    check = _run(["-m", "reference", "render", name, "--root", str(tmp_path), "--check"])
    assert check.returncode == 1 and "DIFFERS: book=0.01" in check.stdout
    assert book.read_bytes() == stamp           # --check writes nothing
    bad = _run(["-m", "reference", "render", "no_such_scene", "--root", str(tmp_path)])
    assert bad.returncode != 0 and "unknown fixture" in bad.stderr


SCALAR_SCRIPT = """
import sys, numpy as np, warnings
from reference.variant import mitsuba, chosen_variant
mitsuba("scalar_rgb")
from refscenes import small_scene
from reference.render_golden import render_scene
r = render_scene(small_scene())
np.savez(sys.argv[1], book=r.book, variant=chosen_variant(), **r.gbuffer)
"""


def test_scalar_fallback_renders_the_same_images(tmp_path):
    """scalar_rgb (per-ray Python loop) vs llvm_ad_rgb (vectorised): same hits, same book
    colours (float32 ray casts in both: 1e-5), including culling, textures and blending."""
    out = _run(["-c", SCALAR_SCRIPT, str(tmp_path / "scalar.npz")])
    assert out.returncode == 0, out.stderr
    scalar = np.load(tmp_path / "scalar.npz")
    assert str(scalar["variant"]) == "scalar_rgb"
    ours = render_scene(small_scene())
    for key in ("object_id", "triangle_id"):
        assert np.mean(scalar[key] != ours.gbuffer[key]) < 0.002, key
    same = scalar["object_id"] == ours.gbuffer["object_id"]
    np.testing.assert_allclose(scalar["depth"][same], ours.gbuffer["depth"][same], rtol=1e-5)
    close = np.isclose(scalar["book"], ours.book, atol=1e-5).all(axis=-1)
    assert close.mean() > 0.995


FALLBACK_SCRIPT = """
import os, warnings
os.environ.pop("DRJIT_LIBLLVM_PATH", None)
os.environ.pop("REFERENCE_VARIANT", None)
import reference.variant as v
v.find_libllvm = lambda: None          # a machine without LLVM >= 16
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    v.mitsuba()
print(v.chosen_variant())
print([str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)])
"""


def test_without_llvm_16_the_variant_falls_back_to_scalar_with_a_hint():
    out = _run(["-c", FALLBACK_SCRIPT])
    assert out.returncode == 0, out.stderr
    variant, warnings_text = out.stdout.strip().splitlines()[-2:]
    assert variant == "scalar_rgb" and "apt-get install libllvm19" in warnings_text


def test_the_variant_cannot_change_within_a_process():
    from reference.variant import chosen_variant, mitsuba
    mitsuba()
    other = "scalar_rgb" if chosen_variant() == "llvm_ad_rgb" else "llvm_ad_rgb"
    with pytest.raises(ValueError, match="already uses"):
        mitsuba(other)


def test_a_scene_without_objects_renders_the_background():
    sc = rs.scene("void", [], width=8, height=6, background=(0.3, 0.2, 0.1))
    r = render_scene(sc)
    assert (r.gbuffer["object_id"] == 0).all()
    np.testing.assert_allclose(r.book, np.broadcast_to([0.3, 0.2, 0.1], (6, 8, 3)), atol=1e-7)


def test_meta_scene_path_is_relative_to_the_repository():
    """meta.json must not record where this checkout happens to live."""
    from reference.render_golden import _repo_relative
    assert _repo_relative(REPO / "tests" / "scenes" / "ch15_ssaa.toml") == "tests/scenes/ch15_ssaa.toml"
    assert _repo_relative("/elsewhere/fixture.toml") == "fixture.toml"
    meta = json.loads((REPO / "golden" / "ch15_ssaa" / "meta.json").read_text())
    assert meta["scene_path"] == "tests/scenes/ch15_ssaa.toml"
