"""The one error type of scene loading: every message names the file, the key path, what was
expected, what was found and how to fix it."""
from __future__ import annotations

from pathlib import Path


class SceneError(ValueError):
    """A scene fixture that cannot be loaded.

    ``str(err)`` reads ``<file>: <key path>: expected <what>, got <value>. <how to fix>``;
    the parts are kept as attributes (``file``, ``key``, ``expected``, ``got``, ``fix``).
    """

    def __init__(self, file: str | Path, key: str, expected: str, got: str, fix: str):
        self.file, self.key, self.expected, self.got, self.fix = str(file), key, expected, got, fix
        super().__init__(f"{file}: {key}: expected {expected}, got {got}. {fix}")


def show(value, limit: int = 80) -> str:
    """A short printable form of a fixture value (TOML-ish: strings quoted, long values cut)."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, str):
        text = '"' + value + '"'
    elif isinstance(value, dict):
        text = "a table {" + ", ".join(value) + "}"
    else:
        text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
