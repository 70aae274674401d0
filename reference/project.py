"""Where a project's scenes, goldens and reports live, for the command line: the harness
settings of the project's pytest ini file, found the way pytest finds it (the first of
``pytest.ini``, ``.pytest.ini``, ``pyproject.toml`` with ``[tool.pytest.ini_options]``,
``tox.ini`` with ``[pytest]``, ``setup.cfg`` with ``[tool:pytest]`` in the working directory
or a folder above it), relative to that file's folder; without one, the defaults relative to
the working directory. Never relative to where this package is installed.
"""
from __future__ import annotations

import configparser
import tomllib
from dataclasses import dataclass
from pathlib import Path

#: The harness's ini keys and their defaults (the pytest plugin registers the same ones).
DEFAULTS = {"harness_scenes_dir": "tests/scenes", "harness_golden_dir": "golden",
            "harness_report_dir": "reports"}


@dataclass(frozen=True)
class Project:
    base: Path                  # the ini file's folder, else the working directory
    ini: Path | None
    settings: dict[str, str]

    def folder(self, key: str) -> Path:
        """The folder of ini key ``key`` (e.g. ``harness_golden_dir``), absolute."""
        value = Path(self.settings.get(key, DEFAULTS[key])).expanduser()
        return value if value.is_absolute() else self.base / value

    @property
    def scenes(self) -> Path:
        return self.folder("harness_scenes_dir")

    @property
    def goldens(self) -> Path:
        return self.folder("harness_golden_dir")

    @property
    def reports(self) -> Path:
        return self.folder("harness_report_dir")


def _ini_section(path: Path) -> dict | None:
    """The pytest settings of one candidate file, or None when it is not pytest's ini."""
    try:
        if path.name == "pyproject.toml":
            table = tomllib.loads(path.read_text(encoding="utf-8")).get("tool", {}).get("pytest", {})
            section = table.get("ini_options") if isinstance(table, dict) else None
            return {k: str(v) for k, v in section.items()} if isinstance(section, dict) else None
        parser = configparser.ConfigParser(interpolation=None)
        parser.read(path, encoding="utf-8")
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError, configparser.Error):
        return None
    name = {"setup.cfg": "tool:pytest", "tox.ini": "pytest"}.get(path.name, "pytest")
    if parser.has_section(name):
        return dict(parser[name])
    return {} if path.name in ("pytest.ini", ".pytest.ini") else None


def find(start: Path | None = None) -> Project:
    """The project around ``start`` (default: the working directory)."""
    start = (start or Path.cwd()).resolve()
    for folder in (start, *start.parents):
        for name in ("pytest.ini", ".pytest.ini", "pyproject.toml", "tox.ini", "setup.cfg"):
            candidate = folder / name
            if candidate.is_file():
                section = _ini_section(candidate)
                if section is not None:
                    return Project(folder, candidate, section)
    return Project(start, None, {})


def resolve(path: str | Path, base: Path | None = None) -> Path:
    """``path`` made absolute against ``base`` (default: the working directory)."""
    path = Path(path).expanduser()
    return path if path.is_absolute() else (base or Path.cwd()) / path
