"""Files referenced by a fixture (meshes, textures): resolved relative to the fixture and
confined to the fixtures folder, also through ``..`` and symbolic links."""
from __future__ import annotations

from pathlib import Path, PurePosixPath

from .schema import Checker


def file_problem(err: BaseException) -> str:
    """A short description of why a path could not be used (loop, too long, missing...)."""
    if isinstance(err, RuntimeError):
        return "a symbolic link loop"
    if isinstance(err, OSError):
        return f"{err.strerror or err}"
    return str(err)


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
    try:
        path = (base / rel).resolve()
        inside = path.is_relative_to(root.resolve())
        exists = path.is_file()
    except (OSError, RuntimeError, ValueError) as err:      # link loop, name too long, NUL byte
        ck.fail(key, "a path the file system can open", f'"{rel}" ({file_problem(err)})',
                "Check the path: no symbolic link loops, file names under 255 bytes, no NUL bytes.",
                described=True)
    if not inside:
        ck.fail(key, f"a path inside the fixtures folder {root}", f'"{rel}" (resolves to {path})',
                "Copy the file into the fixtures folder (e.g. meshes/ or textures/ next to the "
                "fixture) and refer to it there; paths may not leave the folder.", described=True)
    if not exists:
        ck.fail(key, "an existing file", f'"{rel}" (no file at {path})',
                "Check the spelling; paths are relative to the fixture file.", described=True)
    return path
