"""The render CLI and image output (``python -m impl render``, ``impl.render.write_image``), and
every fixture in tests/scenes rendering without error."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from impl.__main__ import main
from impl.render import render, write_image
from impl.scene import list_fixtures, load_scene

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = list_fixtures(ROOT / "tests" / "scenes")


def read(path):
    import OpenImageIO as oiio
    buf = oiio.ImageBuf(str(path))
    return buf.get_pixels(oiio.FLOAT), buf.spec()


@pytest.mark.parametrize("fixture", FIXTURES, ids=[p.stem for p in FIXTURES])
def test_every_fixture_renders(fixture):
    scene = load_scene(fixture)
    res = render(scene)
    h, w = scene.image.height, scene.image.width
    assert res.color.shape == (h, w, 3) and np.all(np.isfinite(res.color))
    assert res.gbuffer["object_id"].max() <= len(scene.objects)
    assert res.stats["triangles_submitted"] >= res.stats["triangles_drawn"]
    bare = render(scene, gbuffer=False)     # what `python -m impl render` computes for the colour pass
    assert bare.gbuffer == {} and bare.color.tobytes() == res.color.tobytes()


def test_png_and_exr_outputs(tmp_path):
    scene = load_scene(FIXTURES[0])
    res = render(scene)
    png, exr = tmp_path / "c.png", tmp_path / "d.exr"
    write_image(png, res)
    write_image(exr, res, "depth")
    img, spec = read(png)
    assert spec.format.basetype.name == "UINT8" or str(spec.format) == "uint8"
    # PNG = round(255 * clamp(linear)), no sRGB encoding
    assert np.max(np.abs(img - np.round(np.clip(res.color, 0, 1) * 255) / 255)) < 1e-6
    depth, spec = read(exr)
    assert spec.channelnames == ("Z",)
    assert np.array_equal(depth[..., 0], res.gbuffer["depth"])      # float32 kept, inf included
    for name in ("normal", "uv", "id"):
        write_image(tmp_path / f"{name}.png", res, name)
        write_image(tmp_path / f"{name}.exr", res, name)
    ids, spec = read(tmp_path / "id.exr")
    assert spec.channelnames == ("object_id", "triangle_id")
    assert np.array_equal(ids[..., 0].astype(int), res.gbuffer["object_id"])
    with pytest.raises(ValueError, match=r"\.png or \.exr"):
        write_image(tmp_path / "x.jpg", res)
    with pytest.raises(ValueError, match="pass"):
        write_image(tmp_path / "x.png", res, "albedo")


def test_cli_renders_and_matches_the_python_call(tmp_path):
    out = tmp_path / "x.exr"
    assert main(["render", str(FIXTURES[0]), "-o", str(out), "--ssaa", "2"]) == 0
    img, _ = read(out)
    assert np.array_equal(img, render(load_scene(FIXTURES[0]), ssaa=2).color)


@pytest.mark.parametrize("pass_name, wants_gbuffer", [("color", False), ("depth", True), ("normal", True),
                                                    ("uv", True), ("id", True)])
def test_cli_computes_the_gbuffer_only_for_a_gbuffer_pass(tmp_path, monkeypatch, pass_name, wants_gbuffer):
    """The colour pass is written without computing the G-buffer (which at ssaa > 1 costs a
    second raster and shading pass at the pixel centres); every other pass gets it."""
    import impl.visibility.driver as driver
    asked = []
    real = driver.render_scene

    def spy(scene, **kwargs):
        asked.append(kwargs.get("gbuffer", True))
        return real(scene, **kwargs)

    monkeypatch.setattr(driver, "render_scene", spy)
    assert main(["render", str(FIXTURES[0]), "-o", str(tmp_path / "x.exr"), "--pass", pass_name]) == 0
    assert asked == [wants_gbuffer]


@pytest.mark.parametrize("args, message", [
    (["render", "missing.toml", "-o", "x.png"], "no such file"),
    (["render", "{fixture}", "-o", "x.jpg"], ".png or .exr"),
    (["render", "{fixture}", "-o", "nofolder/x.png"], "does not exist"),
    (["render", "{bad}", "-o", "x.png"], "expected"),
    (["render", "{fixture}", "-o", "x.png", "--ssaa", "0"], "ssaa"),
])
def test_cli_bad_input_exits_2_with_one_line(tmp_path, capsys, args, message):
    bad = tmp_path / "bad.toml"
    bad.write_text('[scene]\nchapter = 15\n[image]\nwidth = 0\n')
    args = [a.format(fixture=FIXTURES[0], bad=bad) for a in args]
    args = [str(tmp_path / a) if a.endswith(".png") or a.endswith(".jpg") else a for a in args]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("error: ") and message in err[-1]


def test_cli_as_a_module_subprocess(tmp_path):
    out = tmp_path / "o.png"
    proc = subprocess.run([sys.executable, "-m", "impl", "render", str(FIXTURES[0]), "-o", str(out),
                           "--pass", "normal"], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert out.exists() and "wrote" in proc.stderr
