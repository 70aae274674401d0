"""Issue 11 (3): the loader predicts the size of what a fixture asks for before building it and
rejects more than a documented limit (impl.scene.limits) with a SceneError naming the limit,
the value asked for and the environment variable that raises it."""
from __future__ import annotations

import re
import struct
import zlib

import pytest

from impl.mesh.generators import GENERATORS, triangle_count
from impl.mesh.io import write_mesh
from impl.scene import SceneError, load_scene
from impl.scene.limits import LIMITS, OBJECT_TRIANGLES
from isolated import one_clean_line, run_isolated
from builders import obj, write_fixture

HUGE = [("icosphere", "subdivisions = 14", 20 * 4 ** 14),
        ("sphere", "rings = 100000, segments = 100000", 2 * 10 ** 10),
        ("plane", "segments = [100000, 100000]", 2 * 10 ** 10),
        ("teapot", "subdivisions = 20000", 64 * 20000 ** 2),
        ("cylinder", "segments = 100000000", 4 * 10 ** 8),
        ("sphere", f"rings = {2 ** 63 - 1}", 2 * (2 ** 63 - 1) * 32),
        ("torus", "major_segments = 100000, minor_segments = 100000", 2 * 10 ** 10),
        ("cone", "segments = 100000000", 2 * 10 ** 8)]


def test_generator_requests_past_the_limit_are_refused_before_building(tmp_path):
    """All eight requests in one child (memory-limited, 60 s): each is refused at once."""
    paths = [write_fixture(tmp_path, obj(kind, f"params = {{{params}}}\n"), f"huge{k}")
             for k, (kind, params, _) in enumerate(HUGE)]
    code = f"""
from impl.scene import load_scene, SceneError
for path in {[str(p) for p in paths]!r}:
    try:
        load_scene(path); print("LOADED", flush=True)
    except SceneError as err:
        print("ERROR", err, flush=True)
"""
    result = run_isolated(code, timeout=60)
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr[-2000:]
    lines = result.stdout.strip().splitlines()
    assert len(lines) == len(HUGE), lines
    for line, (kind, params, asked) in zip(lines, HUGE):
        assert line.startswith("ERROR") and "objects[0].params" in line, line
        assert "limit object_triangles" in line and str(asked) in line and OBJECT_TRIANGLES.env in line, line


@pytest.mark.parametrize("kind", sorted(GENERATORS))
def test_predicted_triangles_bound_what_each_generator_makes(kind):
    params = {"teapot": {"subdivisions": 3}, "icosphere": {"subdivisions": 3},
              "plane": {"segments": (3, 5)}}.get(kind, {})
    mesh = GENERATORS[kind](**params)
    predicted = triangle_count(kind, **params)
    assert mesh.triangle_count <= predicted
    if kind not in ("sphere", "teapot"):          # only these drop pole triangles afterwards
        assert mesh.triangle_count == predicted


def test_the_environment_variable_raises_and_lowers_a_limit(tmp_path, monkeypatch):
    path = write_fixture(tmp_path, obj("sphere", "params = {rings = 16, segments = 32}\n"))
    load_scene(path)                                  # 1024 triangles: under the default
    monkeypatch.setenv(OBJECT_TRIANGLES.env, "1000")
    with pytest.raises(SceneError, match=r"at most 1000 triangles in one object.*IMPL_LIMIT_OBJECT_TRIANGLES=1024"):
        load_scene(path)
    monkeypatch.setenv(OBJECT_TRIANGLES.env, "lots")
    with pytest.raises(SceneError, match="IMPL_LIMIT_OBJECT_TRIANGLES"):
        load_scene(path)


def test_array_copies_count_toward_the_scene_limit(tmp_path, monkeypatch):
    monkeypatch.setenv("IMPL_LIMIT_SCENE_TRIANGLES", "5000")
    path = write_fixture(tmp_path, obj("sphere", "array = {count = [10, 1, 1], spacing = [3, 0, 0]}\n"))
    with pytest.raises(SceneError, match=r"objects\[0\]: expected at most 5000 triangles in the scene") as err:
        load_scene(path)
    assert "9600" in str(err.value)      # 10 copies x 960 (a 16 x 32 sphere without its pole triangles)


def test_strips_and_files_count_their_triangles(tmp_path, monkeypatch):
    monkeypatch.setenv("IMPL_LIMIT_OBJECT_TRIANGLES", "3")
    strip = obj("strip", "vertices = [[0,0,0],[0,1,0],[1,0,0],[1,1,0],[2,0,0],[2,1,0]]\n"
                         "indices = [0, 1, 2, 3, 4, 5]\n")
    with pytest.raises(SceneError, match=r"objects\[0\]\.mesh: expected at most 3 triangles"):
        load_scene(write_fixture(tmp_path, strip))
    monkeypatch.delenv("IMPL_LIMIT_OBJECT_TRIANGLES")
    from impl.mesh.generators import box
    write_mesh(tmp_path / "box.ply", box())
    monkeypatch.setenv("IMPL_LIMIT_MESH_VERTICES", "20")
    with pytest.raises(SceneError, match=r"at most 20 vertices in a mesh file.*got 24.*IMPL_LIMIT_MESH_VERTICES=24"):
        load_scene(write_fixture(tmp_path, obj("file", 'file = "box.ply"\n')))


def png(width: int, height: int, channels: int = 1) -> bytes:
    """A valid 8-bit PNG of zeros, compressed row block by row block (a 'PNG bomb' when large)."""
    colour = {1: 0, 3: 2, 4: 6}[channels]
    chunk = lambda kind, data: (struct.pack(">I", len(data)) + kind + data  # noqa: E731
                                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    compressor, parts = zlib.compressobj(9), []
    rows = bytes(1 + width * channels) * 256
    for start in range(0, height, 256):
        parts.append(compressor.compress(rows[: (1 + width * channels) * min(256, height - start)]))
    parts.append(compressor.flush())
    header = struct.pack(">IIBBBBB", width, height, 8, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", b"".join(parts)) + chunk(b"IEND", b"")


@pytest.mark.parametrize("width, height", [(16384, 16384), (20000, 20000)])
def test_huge_textures_are_refused_from_their_header(tmp_path, width, height):
    (tmp_path / "big.png").write_bytes(png(width, height))
    path = write_fixture(tmp_path, obj("quad", '[objects.material]\ntexture = "big.png"\n'))
    code = f"""
from impl.scene import load_scene, SceneError
try:
    load_scene({str(path)!r}); print("LOADED")
except SceneError as err:
    print("ERROR", err)
"""
    line = one_clean_line(run_isolated(code, memory=2 << 30, timeout=60))   # decoding would need >= 1 GB
    assert "objects[0].material.texture" in line and "limit texture_pixels" in line, line
    assert f"{width * height}" in line and "IMPL_LIMIT_TEXTURE_PIXELS" in line, line


@pytest.mark.parametrize("cut", [30, 0.5])
def test_a_truncated_png_is_one_line_with_a_reason(tmp_path, cut):
    data = png(64, 48, 3)
    (tmp_path / "cut.png").write_bytes(data[: cut if isinstance(cut, int) else int(len(data) * cut)])
    with pytest.raises(SceneError) as err:
        load_scene(write_fixture(tmp_path, obj("quad", '[objects.material]\ntexture = "cut.png"\n')))
    message = str(err.value)
    assert "\n" not in message and "objects[0].material.texture" in message
    assert re.search(r"cut\.png: \w", message), message          # a reason, not an empty one


def test_a_small_png_still_loads(tmp_path):
    (tmp_path / "small.png").write_bytes(png(8, 4, 3))
    scene = load_scene(write_fixture(tmp_path, obj("quad", '[objects.material]\ntexture = "small.png"\n')))
    assert scene.objects[0].material.texture.texels.shape == (4, 8, 3)


def test_fixture_size_and_sample_count_are_limited(tmp_path, monkeypatch):
    path = write_fixture(tmp_path, obj())
    monkeypatch.setenv("IMPL_LIMIT_FIXTURE_BYTES", "50")
    with pytest.raises(SceneError, match=r"\(file\): expected at most 50 bytes in a fixture file"):
        load_scene(path)
    monkeypatch.delenv("IMPL_LIMIT_FIXTURE_BYTES")
    big = write_fixture(tmp_path, "[image]\nwidth = 4096\nheight = 4096\nssaa = 8\n" + obj(), "big")
    with pytest.raises(SceneError, match=r"image.ssaa: expected at most 134217728 samples"):
        load_scene(big)


def test_every_limit_is_documented_in_the_fixture_readme():
    from pathlib import Path
    readme = (Path(__file__).resolve().parents[1] / "scenes" / "README.md").read_text()
    for limit in LIMITS:
        assert limit.env in readme and f"{limit.default:_}".replace("_", ",") in readme, limit.env
