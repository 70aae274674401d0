"""Small fixture texts for the robustness tests."""
from __future__ import annotations

from pathlib import Path

BASE = """[scene]
chapter = 15
[camera]
position = [0, 0, -5]
target = [0, 0, 0]
"""


def write_fixture(folder: Path, body: str, name: str = "scene") -> Path:
    """A fixture with a camera and ``body`` (objects and other tables) in ``folder``."""
    path = folder / f"{name}.toml"
    path.write_text(BASE + body)
    return path


def obj(mesh: str = "sphere", extra: str = "") -> str:
    return f'[[objects]]\nmesh = "{mesh}"\n{extra}'
