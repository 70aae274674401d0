"""A corpus of bad scene fixtures (issue 11) and the small good fixture they are edits of.

Each :class:`Case` is a fixture text (or raw bytes), the extra files it refers to, and the
fragments that the one-line error must contain: the key path (or ``(toml)``) and a word of the
expectation. ``write_corpus(folder)`` writes every case as ``folder/NAME.toml`` (plus ``meshes/``),
so the same files go through ``python -m impl render``, ``python -m reference render`` and the
harness.
"""
from __future__ import annotations

import os
import struct
import tempfile
import zlib
from dataclasses import dataclass, field
from pathlib import Path

from builders import DIRECTIONAL, fixture_toml

#: The [camera] table of the good fixture; ``fixture(camera=...)`` appends lines to it.
CAMERA = "position = [0, 0, -4]\ntarget = [0, 0, 0]\nfov_x = 60\n"
SPHERE = 'mesh = "sphere"\nparams = { radius = 1.0, rings = 6, segments = 12 }'


def fixture(camera: str = "", obj: str = SPHERE) -> str:
    """The good fixture, with ``camera`` lines added to its [camera] table and ``obj`` as the
    body of its one [[objects]] table."""
    return fixture_toml(scene={"chapter": 15, "description": "robustness corpus: the good fixture "
                                                           "the bad ones are edits of"},
                        image={"width": 16, "height": 12}, camera=CAMERA + camera, objects=[obj],
                        lights=[DIRECTIONAL])


@dataclass
class Case:
    name: str
    text: str | bytes
    expect: tuple[str, ...]                       # fragments of the one error line
    files: dict[str, str | bytes] = field(default_factory=dict)
    issue: str = ""                               # where in issue 11 it comes from
    links: dict[str, str] = field(default_factory=dict)   # symbolic link -> its target


def png_header(width: int, height: int) -> bytes:
    """A PNG that declares ``width`` x ``height`` grey pixels and holds a few (a bomb's header)."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) \
        + chunk(b"IDAT", zlib.compress(b"\0" * 4096)) + chunk(b"IEND", b"")


def truncated_png() -> bytes:
    """The first half of a valid 32 x 32 noisy RGB PNG."""
    import numpy as np
    from impl.atomic import write_image
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "noise.png"
        write_image(path, np.random.default_rng(0).integers(0, 256, (32, 32, 3), dtype=np.uint8))
        data = path.read_bytes()
    return data[: len(data) // 2]


PLY_HEADER = ("ply\nformat {fmt} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\n"
              "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n")


def mesh_file(name: str) -> str:
    return f'mesh = "file"\nfile = "meshes/{name}"'


CASES = [
    Case("bad_fov", fixture().replace("fov_x = 60", "fov_x = 190"), ("camera.fov_x", "expected"),
         issue="validation"),
    Case("bad_unknown_key", fixture("fovx = 60"), ("camera.fovx", "Did you mean"), issue="validation"),
    Case("bad_toml_syntax", "[scene\nchapter = 15\n", ("(toml)", "syntax"), issue="validation"),
    Case("bad_not_utf8", b"\xff\xfe[scene]\n\x00\x81", ("(toml)", "UTF-8"), issue="validation"),
    Case("bad_empty", "", ("scene", "missing"), issue="validation"),
    Case("bad_mesh_file_missing", fixture(obj='mesh = "file"\nfile = "meshes/nope.obj"'),
         ("objects[0].file", "existing file"), issue="validation"),
    Case("bad_path_escape", fixture(obj='mesh = "file"\nfile = "../outside.obj"'),
         ("objects[0].file", "inside the fixtures folder"), issue="path confinement"),
    Case("bad_obj_lines_only", fixture(obj='mesh = "file"\nfile = "meshes/lines.obj"'),
         ("objects[0].file", "no faces"),
         files={"meshes/lines.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"}, issue="4: zero triangles"),
    Case("bad_weld_collapses", fixture(obj='mesh = "box"\nweld = 100'), ("objects[0].mesh", "merged every triangle away"),
         issue="4: zero triangles"),
    Case("bad_strip_degenerate", fixture(obj='mesh = "strip"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n'
                                             'indices = [0, 0, 1, 1, 2, 2]'),
         ("objects[0].mesh", "no triangles"), issue="4: zero triangles"),
    # issue 11 sections 1, 3 and 6 (the loader's checks of task inputs), through the command lines
    Case("bad_ply_truncated", fixture(obj=mesh_file("cut.ply")), ("objects[0].file",),
         files={"meshes/cut.ply": PLY_HEADER.format(fmt="binary_little_endian", nv=4).encode() + b"\0" * 10},
         issue="1: truncated binary PLY"),
    Case("bad_ply_huge_count", fixture(obj=mesh_file("huge.ply")), ("objects[0].file",),
         files={"meshes/huge.ply": PLY_HEADER.format(fmt="ascii", nv=4294967295) + "0 0 0\n"},
         issue="1: PLY header count"),
    Case("bad_ply_negative_count", fixture(obj=mesh_file("neg.ply")), ("objects[0].file",),
         files={"meshes/neg.ply": PLY_HEADER.format(fmt="ascii", nv=-5)}, issue="1: PLY header count"),
    Case("bad_obj_nan", fixture(obj=mesh_file("nan.obj")), ("objects[0].file",),
         files={"meshes/nan.obj": "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, issue="1: NaN vertex"),
    Case("bad_icosphere_huge", fixture(obj='mesh = "icosphere"\nparams = { subdivisions = 14 }'),
         ("objects[0].params", "limit object_triangles"), issue="3: size limit"),
    Case("bad_png_bomb", fixture(obj='mesh = "quad"\n[objects.material]\ntexture = "textures/bomb.png"'),
         ("objects[0].material.texture",), files={"textures/bomb.png": png_header(20000, 20000)},
         issue="3: texture size limit"),
    Case("bad_png_truncated", fixture(obj='mesh = "quad"\n[objects.material]\ntexture = "textures/cut.png"'),
         ("objects[0].material.texture", "end of file"), files={"textures/cut.png": truncated_png()},
         issue="texture file damaged (libpng printed its own line)"),
    Case("bad_png_header_cut", fixture(obj='mesh = "quad"\n[objects.material]\ntexture = "textures/head.png"'),
         ("objects[0].material.texture", "IHDR"), files={"textures/head.png": truncated_png()[:40]},
         issue="texture header damaged (libpng printed its own line when the file was opened)"),
    Case("bad_png_chunk_type", fixture(obj='mesh = "quad"\n[objects.material]\ntexture = "textures/zero.png"'),
         ("objects[0].material.texture", "bad header"), files={"textures/zero.png": b"\x89PNG\r\n\x1a\n" + bytes(100)},
         issue="texture with an invalid first chunk (libpng printed its own line at open)"),
    Case("bad_weld_huge", fixture(obj=SPHERE + "\nweld = 1e308"), ("objects[0].weld",), issue="6: edge value"),
    Case("bad_quaternion_huge", fixture(obj=SPHERE + "\nquaternion = [1e308, 1e308, 0, 0]"),
         ("objects[0].quaternion",), issue="6: edge value"),
    Case("bad_nested_deep", fixture(obj=SPHERE + "\nname = " + "[" * 5000 + "]" * 5000), ("(toml)",),
         issue="6: nesting"),
    Case("bad_symlink_loop", fixture(obj=mesh_file("loop_a.ply")), ("objects[0].file",),
         links={"meshes/loop_a.ply": "loop_b.ply", "meshes/loop_b.ply": "loop_a.ply"}, issue="6: link loop"),
    Case("bad_long_name", fixture(obj=mesh_file("a" * 300 + ".ply")), ("objects[0].file",),
         issue="6: long file name"),
    Case("bad_near_tiny", fixture("near = 1e-300"), ("camera.near", "float32"), issue="4: Mitsuba camera"),
    Case("bad_far_huge", fixture("far = 1e39"), ("camera.far", "float32"), issue="4: Mitsuba camera"),
]


def write_corpus(folder: Path, cases=CASES, good: tuple[str, ...] = ("good",)) -> Path:
    """Write the good fixture(s) and the cases into ``folder`` (created); returns it."""
    folder.mkdir(parents=True, exist_ok=True)
    for name in good:
        (folder / f"{name}.toml").write_text(fixture())
    for case in cases:
        path = folder / f"{case.name}.toml"
        path.write_bytes(case.text if isinstance(case.text, bytes) else case.text.encode())
        for rel, data in case.files.items():
            (folder / rel).parent.mkdir(parents=True, exist_ok=True)
            (folder / rel).write_bytes(data if isinstance(data, bytes) else data.encode())
        for rel, target in case.links.items():
            (folder / rel).parent.mkdir(parents=True, exist_ok=True)
            if not (folder / rel).is_symlink():
                os.symlink(target, folder / rel)
    (folder.parent / "outside.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return folder
