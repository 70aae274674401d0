"""A corpus of bad scene fixtures (issue 11) and the small good fixture they are edits of.

Each :class:`Case` is a fixture text (or raw bytes), the extra files it refers to, and the
fragments that the one-line error must contain: the key path (or ``(toml)``) and a word of the
expectation. ``write_corpus(folder)`` writes every case as ``folder/NAME.toml`` (plus ``meshes/``),
so the same files go through ``python -m impl render``, ``python -m reference render`` and the
harness.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

GOOD = """\
[scene]
chapter = 15
description = "robustness corpus: the good fixture the bad ones are edits of"
[image]
width = 16
height = 12
[camera]
position = [0, 0, -4]
target = [0, 0, 0]
fov_x = 60
{camera}
[[objects]]
{object}
[[lights]]
type = "directional"
direction = [1, -1, 1]
"""
SPHERE = 'mesh = "sphere"\nparams = { radius = 1.0, rings = 6, segments = 12 }'


def fixture(camera: str = "", obj: str = SPHERE) -> str:
    return GOOD.format(camera=camera, object=obj)


@dataclass
class Case:
    name: str
    text: str | bytes
    expect: tuple[str, ...]                       # fragments of the one error line
    files: dict[str, str] = field(default_factory=dict)
    issue: str = ""                               # where in issue 11 it comes from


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
         ("objects[0].mesh", "no triangles"),
         files={"meshes/lines.obj": "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"}, issue="4: zero triangles"),
    Case("bad_weld_collapses", fixture(obj='mesh = "box"\nweld = 100'), ("objects[0].mesh", "merged every triangle away"),
         issue="4: zero triangles"),
    Case("bad_strip_degenerate", fixture(obj='mesh = "strip"\nvertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n'
                                             'indices = [0, 0, 1, 1, 2, 2]'),
         ("objects[0].mesh", "no triangles"), issue="4: zero triangles"),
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
        for rel, text in case.files.items():
            (folder / rel).parent.mkdir(parents=True, exist_ok=True)
            (folder / rel).write_text(text)
    (folder.parent / "outside.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return folder
