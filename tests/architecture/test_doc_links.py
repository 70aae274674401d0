"""Nothing in the repository points at a document that is not in it (docs/ARCHITECTURE.md):
every cited document path (``*.md``, ``*.rst``, ``*.pdf``) of every tracked text file
resolves to a file of the repository, no file cites the machine's shared work folder and no file
cites one of the lettered "contract" documents that used to live outside the repository.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCUMENT = re.compile(r"(?<![\w./-])((?:\.{1,2}/|[\w-]+/)*[\w-]+\.(?:md|rst|pdf))\b")
OUTSIDE = re.compile("/" + "work/|" + "con" + r"tract [A-F]\b")   # spelled apart: not a citation
#: paths written by the tools at run time, not committed (reports/ is .gitignored)
GENERATED = ("reports/",)
#: a fixture's text is hashed into its golden (meta.json scene_sha256): its comment is fixed when
#: the fixture next changes and its golden is re-rendered, not here
FROZEN = ("tests/scenes/ch15_pass_through_layers.toml",)


def tracked_text_files() -> list[Path]:
    try:
        names = subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True,
                               check=True).stdout.split("\n")
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout: the tracked files are unknown")
    files = []
    for name in filter(None, names):
        path = ROOT / name
        if name.startswith("golden/") or name in FROZEN or not path.is_file():
            continue
        try:
            path.read_text()
        except UnicodeDecodeError:
            continue
        files.append(path)
    return files


def broken_citations(path: Path, text: str, repo_files: set[str], basenames: set[str]) -> list[str]:
    """The cited document paths in ``text`` (from file ``path``) that name no repository file,
    and every citation of an outside folder or a lettered contract."""
    bad = []
    for lineno, line in enumerate(text.splitlines(), 1):
        for match in OUTSIDE.finditer(line):
            bad.append(f"{path.relative_to(ROOT)}:{lineno}: cites {match.group(0)!r}")
        for match in DOCUMENT.finditer(line):
            cited = match.group(1)
            if cited.startswith(GENERATED):
                continue
            if "/" not in cited:
                ok = cited in basenames
            else:
                candidates = {(path.parent / cited).resolve(), (ROOT / cited).resolve()}
                ok = any(c.is_relative_to(ROOT) and str(c.relative_to(ROOT)) in repo_files for c in candidates)
                ok = ok or any(f.endswith("/" + cited.lstrip("./")) for f in repo_files)
            if not ok:
                bad.append(f"{path.relative_to(ROOT)}:{lineno}: cites {cited!r}, which is not in the repository")
    return bad


def test_no_file_cites_a_document_outside_the_repository():
    files = tracked_text_files()
    repo_files = {str(p.relative_to(ROOT)) for p in files} | {
        n for n in subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True,
                                  check=True).stdout.split("\n") if n}
    basenames = {Path(f).name for f in repo_files}
    bad = [line for p in files for line in broken_citations(p, p.read_text(), repo_files, basenames)]
    assert bad == []


def test_the_checker_finds_missing_documents():
    repo = {"README.md", "tests/scenes/README.md", "docs/ARCHITECTURE.md"}
    names = {Path(f).name for f in repo}
    here = ROOT / "impl" / "x.py"
    missing = "DESIGN" + ".md"                    # spelled apart so that this file cites nothing
    text = (f'see {missing} "Goldens"\nsee tests/scenes/README.md and docs/ARCHITECTURE.md\n'
            "as con" "tract E says\nfrom /" "work/shared/notes" ".md\n")
    found = broken_citations(here, text, repo, names)
    assert found == [f"impl/x.py:1: cites {missing!r}, which is not in the repository",
                     "impl/x.py:3: cites 'con" "tract E'",
                     "impl/x.py:4: cites '/" "work/'"]
