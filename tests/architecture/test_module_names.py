"""The naming rule of docs/ARCHITECTURE.md ("Module names"), checked on the files of ``impl`` and
``reference``:

1. no two modules (or packages) share a name, singular or plural (``__init__``, ``__main__`` and
   the package-private ``_``-modules aside, which are per-package helpers named for their role);
2. within one package no module name extends another's (``vector``/``vector3``,
   ``euler``/``euler_angles``), except ``<concept>_class`` next to ``<concept>``;
3. the book's classes in ``impl.math`` and ``impl.geometry`` (every public class that is not a
   NamedTuple or an enum) live one per module in ``<concept>_class.py``, and such a module holds
   exactly one.
"""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CLASS_SUFFIX = "_class"
CLASS_PACKAGES = ("impl/math", "impl/geometry")
RECORD_BASES = {"NamedTuple", "Enum", "IntEnum", "IntFlag", "Flag"}


def listing(root: Path = ROOT) -> dict[str, list[str]]:
    """Package folder (relative, '/'-separated) -> the names of its modules and subpackages."""
    out = defaultdict(list)
    for top in ("impl", "reference"):
        for init in sorted((root / top).rglob("__init__.py")):
            package = init.parent
            rel = package.relative_to(root).as_posix()
            for child in sorted(package.iterdir()):
                if child.suffix == ".py":
                    out[rel].append(child.stem)
                elif (child / "__init__.py").is_file():
                    out[rel].append(child.name)
    return dict(out)


def _public(name: str) -> bool:
    return not name.startswith("_")


def _key(name: str) -> str:
    """Singular and plural are one name (``texture``/``textures``, ``frame``/``frames``)."""
    return name[:-1] if name.endswith("s") else name


def shared_names(packages: dict[str, list[str]]) -> list[str]:
    where = defaultdict(list)
    for package, names in packages.items():
        for name in names:
            if _public(name):
                where[_key(name)].append(f"{package}/{name}")
    return sorted(" and ".join(sorted(places)) for places in where.values() if len(places) > 1)


def extended_names(packages: dict[str, list[str]]) -> list[str]:
    bad = []
    for package, names in packages.items():
        public = [n for n in names if _public(n)]
        for short in public:
            for long in public:
                if long != short and long.startswith(short) and long != short + CLASS_SUFFIX:
                    bad.append(f"{package}: {long} extends {short}")
    return sorted(bad)


def book_classes(path: Path) -> list[str]:
    """Public classes defined at the top of ``path`` that are not NamedTuples or enums."""
    found = []
    for node in ast.parse(path.read_text(), str(path)).body:
        if isinstance(node, ast.ClassDef) and _public(node.name):
            bases = {b.id if isinstance(b, ast.Name) else getattr(b, "attr", "") for b in node.bases}
            if not bases & RECORD_BASES:
                found.append(node.name)
    return found


def misplaced_classes(root: Path = ROOT) -> list[str]:
    bad = []
    for package in CLASS_PACKAGES:
        for path in sorted((root / package).glob("*.py")):
            classes = book_classes(path)
            rel = path.relative_to(root).as_posix()
            if path.stem.endswith(CLASS_SUFFIX) and len(classes) != 1:
                bad.append(f"{rel} must hold exactly one class, holds {classes}")
            elif not path.stem.endswith(CLASS_SUFFIX) and classes:
                bad.append(f"{rel} holds the class(es) {classes}: move to <concept>{CLASS_SUFFIX}.py")
    return bad


def test_no_two_modules_share_a_name():
    assert shared_names(listing()) == []


def test_no_module_name_extends_another_except_class():
    assert extended_names(listing()) == []


def test_book_classes_live_in_class_modules():
    assert misplaced_classes() == []


def test_the_checks_catch_the_old_names():
    old = {"impl/math": ["vector", "vector3", "euler", "euler_angles", "quaternion", "quaternion_class",
                         "matrix", "matrix4", "transform", "_kernels", "__init__"],
           "impl/render": ["transform", "texture", "frame", "__init__"],
           "impl/geometry": ["_kernels", "__init__"],
           "impl/scene": ["visibility", "textures"], "impl": ["visibility", "__init__"],
           "reference": ["texture", "frames", "__init__"]}
    assert shared_names(old) == [
        "impl/math/transform and impl/render/transform",
        "impl/render/frame and reference/frames",
        "impl/render/texture and impl/scene/textures and reference/texture",
        "impl/scene/visibility and impl/visibility",
    ]
    assert extended_names(old) == [
        "impl/math: euler_angles extends euler",
        "impl/math: matrix4 extends matrix",
        "impl/math: vector3 extends vector",
    ]


def test_class_check_catches_a_class_outside_a_class_module(tmp_path):
    math = tmp_path / "impl" / "math"
    math.mkdir(parents=True)
    (tmp_path / "impl" / "geometry").mkdir()
    (math / "vector3.py").write_text("class Vector3:\n    pass\n")
    (math / "trig.py").write_text("from typing import NamedTuple\nclass TrigRatios(NamedTuple):\n    a: float\n")
    (math / "euler_class.py").write_text("X = 1\n")
    assert misplaced_classes(tmp_path) == [
        "impl/math/euler_class.py must hold exactly one class, holds []",
        "impl/math/vector3.py holds the class(es) ['Vector3']: move to <concept>_class.py",
    ]
