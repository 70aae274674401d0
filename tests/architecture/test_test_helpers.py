"""Tests share helpers through ``tests/builders.py`` (on the path by pytest's ``pythonpath`` ini
option) and conftest fixtures, never by importing another test module or by editing
``sys.path``; the standalone scripts of ``tests/benchmarks`` (run as ``python tests/benchmarks/X.py``,
outside pytest) are the exception. Subprocess scripts written inside test modules count too."""
from __future__ import annotations

import re
import tomllib
from pathlib import Path

from builders import fixture_toml

TESTS = Path(__file__).resolve().parents[1]
PATH_EDIT = re.compile(r"\bsys\.path\.(?:insert|append|extend)\b|\bsys\.path\s*\[|\bsys\.path\s*=")
TEST_IMPORT = re.compile(r"^\s*(?:from\s+(?:tests\.)?(?:\w+\.)*test_\w+\s+import|import\s+(?:tests\.)?(?:\w+\.)*test_\w+)",
                         re.MULTILINE)


def helper_and_test_files() -> list[Path]:
    return sorted(p for p in TESTS.rglob("*.py") if "benchmarks" not in p.relative_to(TESTS).parts
                  and p != Path(__file__).resolve())


def test_rules_see_what_they_forbid():
    assert PATH_EDIT.search("    sys.path.insert(0, here)") and PATH_EDIT.search("sys.path[:0] = [x]")
    assert TEST_IMPORT.search("x = 1\n    from test_ch15_pipeline import make_scene\n")
    assert TEST_IMPORT.search("from tests.chapters.test_ch15_raster import raster_direct")
    assert not TEST_IMPORT.search("from builders import make_scene")


def offences(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    out = []
    if PATH_EDIT.search(text):
        out.append(f"{path}: edits sys.path; import shared helpers from tests/builders.py")
    found = TEST_IMPORT.search(text)
    if found:
        out.append(f"{path}: {found.group(0).strip()!r} imports a test module; move what it shares "
                   f"to tests/builders.py")
    return out


def test_no_test_module_imports_another_or_edits_sys_path():
    files = helper_and_test_files()
    assert len(files) > 50, "tests/ not found"
    found = [line for path in files for line in offences(path)]
    assert not found, "\n".join(found)


def test_fixture_toml_writes_each_table_once_in_order():
    text = fixture_toml(image={"width": 8, "height": 6}, objects=[{"mesh": "sphere", "params": {"radius": 1.0}},
                                                                   'mesh = "box"\n[objects.material]\ndiffuse = [1, 0, 0]'],
                        lights=[{"type": "directional", "direction": [1, -1, 1]}], extra="[fog]\nstart = 1\n")
    assert text.startswith("[scene]\nchapter = 15\n[image]\nwidth = 8\nheight = 6\n[camera]\n")
    assert tomllib.loads(text) == {
        "scene": {"chapter": 15}, "image": {"width": 8, "height": 6},
        "camera": {"position": [0, 0, -4], "target": [0, 0, 0]},
        "objects": [{"mesh": "sphere", "params": {"radius": 1.0}}, {"mesh": "box", "material": {"diffuse": [1, 0, 0]}}],
        "lights": [{"type": "directional", "direction": [1, -1, 1]}], "fog": {"start": 1}}
