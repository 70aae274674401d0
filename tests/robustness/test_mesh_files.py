"""Issue 11 (1): no mesh file crashes the process. A corpus of malformed PLY and OBJ files
(every class of damage, generated here) is read in child processes under a memory limit and a
timeout: each must end in one MeshFileError naming the file and the problem, and the scene
loader must turn it into one SceneError line. Round trips keep float64 positions exactly."""
from __future__ import annotations

import numpy as np
import pytest

from builders import fixture_toml
from impl.mesh.generators import box, teapot
from impl.mesh.io import MeshFileError, read_mesh, write_mesh
from impl.mesh.trimesh import TriMesh
from impl.scene import SceneError, load_scene
from isolated import one_clean_line, run_isolated
from mesh_corpus import corpus

READ_ALL = """
import sys
from pathlib import Path
from impl.mesh.io import read_mesh, MeshFileError
for path in sorted(Path({folder!r}).iterdir()):
    print("FILE", path.name, flush=True)            # the last FILE line names a file that crashed
    try:
        mesh = read_mesh(path)
        print("READ", mesh.vertex_count, mesh.triangle_count, flush=True)
    except MeshFileError as err:
        print("ERROR", err, flush=True)
"""


def test_every_malformed_mesh_file_gives_one_clean_error(tmp_path):
    """One child reads the whole corpus (one interpreter start instead of 36): each file must
    give exactly one MeshFileError line naming it; a native crash fails with the file's name."""
    files = corpus()
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    result = run_isolated(READ_ALL.format(folder=str(tmp_path)))
    lines = result.stdout.strip().splitlines()
    assert result.returncode == 0, f"crashed (rc {result.returncode}) on {lines[-1:]}: {result.stderr[-1500:]}"
    assert "Traceback" not in result.stderr, result.stderr[-2000:]
    assert len(lines) == 2 * len(files), lines
    for name_line, outcome in zip(lines[::2], lines[1::2]):
        name = name_line.removeprefix("FILE ")
        assert outcome.startswith("ERROR "), (name, outcome)
        assert str(tmp_path / name) in outcome and outcome.endswith("."), (name, outcome)


def fixture(tmp_path, mesh_file: str) -> str:
    scene = tmp_path / "scene.toml"
    scene.write_text(fixture_toml(scene={"chapter": 14}, camera={"position": [0, 0, -5], "target": [0, 0, 0]},
                                  objects=[{"mesh": "file", "file": mesh_file}]))
    return str(scene)


@pytest.mark.parametrize("name", ["truncated_binary.ply", "obj_vt_index_out_of_range.obj"])   # both crashed VTK
def test_scene_with_a_malformed_mesh_gives_one_scene_error(tmp_path, name):
    (tmp_path / name).write_bytes(corpus()[name])
    code = f"""
from impl.scene import load_scene, SceneError
try:
    load_scene({fixture(tmp_path, name)!r})
    print("LOADED")
except SceneError as err:
    print("ERROR", err)
"""
    line = one_clean_line(run_isolated(code))
    assert line.startswith("ERROR ") and "objects[0].file" in line and name in line, line


def test_scene_error_keeps_the_readers_problem_and_fix(tmp_path):
    (tmp_path / "bad.ply").write_bytes(corpus()["nan_vertex.ply"])
    with pytest.raises(SceneError) as err:
        load_scene(fixture(tmp_path, "bad.ply"))
    assert "vertex position 1 is not finite" in err.value.got
    assert err.value.fix.startswith("Every value must be a finite number")


def positions_float32_cannot_hold(rng, n=50):
    p = rng.normal(size=(n, 3)) * 10.0
    assert np.any(p.astype(np.float32).astype(np.float64) != p)
    return p


@pytest.mark.parametrize("suffix", [".ply", ".obj"])
def test_written_float64_positions_survive_exactly(tmp_path, suffix):
    rng = np.random.default_rng(7)
    mesh = teapot(3)
    mesh = TriMesh(mesh.positions + rng.normal(size=mesh.positions.shape) * 1e-9, mesh.indices,
                   mesh.normals, mesh.uvs)
    path = tmp_path / f"pot{suffix}"
    write_mesh(path, mesh)
    back = read_mesh(path)
    np.testing.assert_array_equal(back.positions, mesh.positions)    # exact: no float32 round trip
    np.testing.assert_array_equal(back.indices, mesh.indices)


def _ply(fmt: str, body: bytes, vertex_type="double", faces=1) -> bytes:
    head = (f"ply\nformat {fmt} 1.0\nelement vertex 3\nproperty {vertex_type} x\nproperty {vertex_type} y\n"
            f"property {vertex_type} z\nelement face {faces}\nproperty list uint8 uint32 vertex_indices\n"
            "end_header\n")
    return head.encode() + body


def test_ascii_and_big_endian_doubles_are_exact(tmp_path):
    p = positions_float32_cannot_hold(np.random.default_rng(1), 3)
    ascii_body = "".join(" ".join(f"{x:.17g}" for x in row) + "\n" for row in p) + "3 0 1 2\n"
    (tmp_path / "a.ply").write_bytes(_ply("ascii", ascii_body.encode()))
    big = p.astype(">f8").tobytes() + b"\x03" + np.array([0, 1, 2], ">u4").tobytes()
    (tmp_path / "b.ply").write_bytes(_ply("binary_big_endian", big))
    for name in ("a.ply", "b.ply"):
        mesh = read_mesh(tmp_path / name)
        np.testing.assert_array_equal(mesh.positions, p)
        np.testing.assert_array_equal(mesh.indices, [[0, 1, 2]])


def test_a_float_property_is_its_float32_value(tmp_path):
    """A PLY 'float' stores float32: the value read is exactly that float32 (as VTK read it)."""
    (tmp_path / "f.ply").write_bytes(_ply("ascii", b"0.1 0.2 0.3\n1 0 0\n0 1 0\n3 0 1 2\n", "float"))
    mesh = read_mesh(tmp_path / "f.ply")
    np.testing.assert_array_equal(mesh.positions[0], np.float32([0.1, 0.2, 0.3]).astype(np.float64))


def test_polygons_are_split_along_the_shorter_diagonal_and_mixed_sizes_keep_order(tmp_path):
    # a kite: diagonal 0-2 (length 4) is longer than 1-3 (length 2) -> split along 1-3
    path = tmp_path / "poly.obj"
    path.write_text("v 0 0 0\nv 1 2 0\nv 0 4 0\nv -1 2 0\nv 5 0 0\nv 6 0 0\nv 6 1 0\nv 5.5 2 0\nv 5 1 0\n"
                    "f 1 2 3 4\nf 5 6 7 8 9\nf 1 2 4\n")
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 3], [1, 2, 3],               # quad, diagonal 1-3
                                                 [4, 5, 6], [4, 6, 7], [4, 7, 8],    # pentagon: fan
                                                 [0, 1, 3]])


def test_obj_corners_with_their_own_uvs_become_separate_vertices(tmp_path):
    path = tmp_path / "seam.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0.5\n"
                    "f 1/1 2/2 3/3\nf 2/5 4/4 3/3\n")
    mesh = read_mesh(path)
    assert mesh.vertex_count == 5             # vertex 2 is used with two different uvs
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 2], [3, 4, 2]])
    np.testing.assert_array_equal(mesh.positions[3], [1, 0, 0])
    np.testing.assert_allclose(mesh.uvs[3], [0.5, 0.5])


def test_other_suffixes_are_refused_before_any_reader_runs(tmp_path):
    (tmp_path / "m.stl").write_bytes(b"solid x\nendsolid x\n")
    with pytest.raises(MeshFileError, match="expected a file ending in .obj or .ply"):
        read_mesh(tmp_path / "m.stl")


def test_limits_are_checked_against_the_header_before_reading(tmp_path):
    write_mesh(tmp_path / "box.ply", box())
    with pytest.raises(MeshFileError) as err:
        read_mesh(tmp_path / "box.ply", max_vertices=10)
    assert err.value.limit == "vertices" and err.value.asked == 24
    write_mesh(tmp_path / "box.obj", box())
    with pytest.raises(MeshFileError) as err:
        read_mesh(tmp_path / "box.obj", max_faces=5)
    assert err.value.limit == "faces"


OBJ_LAYOUTS = {
    "plain": "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n",
    "uv": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
    "normal": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 -1\nf 1//1 2//1 3//1\n",
    "all": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 -1\nf 1/1/1 2/2/1 3/3/1\n",
    "relative": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -1 -2\n",
    "polygons": "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf 2 5 3\n",
    "w_and_comments": "# c\no thing\nv 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\ng g\ns off\nusemtl m\nf 1 2 3\n",
    "crlf": "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
}


@pytest.mark.parametrize("name", sorted(OBJ_LAYOUTS))
def test_the_bulk_obj_parser_agrees_with_the_line_parser(tmp_path, name):
    from impl.mesh import obj
    path = tmp_path / f"{name}.obj"
    path.write_text(OBJ_LAYOUTS[name], newline="")
    data = path.read_bytes()
    fast = obj._tables_fast(path, data, None, None)
    assert fast is not None, "the usual layouts take the bulk path"
    for a, b in zip(fast, obj._tables_by_line(path, data, None, None)):
        np.testing.assert_array_equal(a, b)


def test_unusual_layouts_take_the_line_parser_and_read_the_same(tmp_path):
    from impl.mesh import obj
    usual, unusual = tmp_path / "a.obj", tmp_path / "b.obj"
    usual.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    unusual.write_text("v\t0 0 0\n  v 1 0 0\nv 0 1 0\n f 1 2 3\n")
    assert obj._tables_fast(unusual, unusual.read_bytes(), None, None) is None
    a, b = read_mesh(usual), read_mesh(unusual)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.indices, b.indices)


@pytest.mark.parametrize("face", ["1/2/3/1 2/3 1/2/3", "1/1/1/1 2/2 3/3/3", "3/3 1/1/1/1 2/2/2"])
def test_malformed_corners_that_cancel_out_in_a_slash_count_are_refused(tmp_path, face):
    """The bulk OBJ path checked the total number of slashes only, so corners with too many and
    too few slashes could average out and be read as wrong (in-range) indices instead of refused."""
    text = ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 1\n"
            "vn 0 0 1\n" + "f 1/1/1 2/2/2 3/3/3\n" * 3 + f"f {face}\n")
    path = tmp_path / "cancel.obj"
    path.write_text(text)
    with pytest.raises(MeshFileError, match="bad face corner"):
        read_mesh(path)
