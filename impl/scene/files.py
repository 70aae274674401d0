"""Files referenced by a fixture (meshes, textures): resolved relative to the fixture and
confined to the fixtures folder, also through ``..`` and symbolic links."""
from __future__ import annotations

from pathlib import Path, PurePosixPath

from .schema import Checker


def resolve_inside(ck: Checker, key: str, value: str, base: Path, root: Path,
                   suffixes: tuple[str, ...]) -> Path:
    """The existing file ``base / value``; it must lie inside ``root`` once links are resolved
    and end in one of ``suffixes``."""
    rel = ck.string(key, value)
    listed = " or ".join(suffixes)
    if PurePosixPath(rel).is_absolute() or Path(rel).is_absolute() or "\\" in rel:
        ck.fail(key, f"a relative path with forward slashes inside {root}", rel,
                "Copy the file into the fixtures folder and give its path relative to the fixture.")
    if not rel.lower().endswith(suffixes):
        ck.fail(key, f"a file ending in {listed}", rel, f"Convert the file to {listed}.")
    path = (base / rel).resolve()
    if not path.is_relative_to(root.resolve()):
        ck.fail(key, f"a path inside the fixtures folder {root}", f'"{rel}" (resolves to {path})',
                "Copy the file into the fixtures folder (e.g. meshes/ or textures/ next to the "
                "fixture) and refer to it there; paths may not leave the folder.", described=True)
    if not path.is_file():
        ck.fail(key, "an existing file", f'"{rel}" (no file at {path})',
                "Check the spelling; paths are relative to the fixture file.", described=True)
    return path
