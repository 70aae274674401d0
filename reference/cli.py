"""``python -m reference render [NAME ...] [--all | --missing | --stale] [--check] [--variant V]``.

Renders the goldens of the scene fixtures in the project's scenes folder into its goldens
folder, ``NAME/`` each (atomically); the folders default to the ini file's ``harness_scenes_dir``
and ``harness_golden_dir`` (``tests/scenes`` and ``golden`` when unset), relative to the ini
file's folder or, without one, the working directory (``reference.project``), with a progress
bar on stderr and a summary of what was written. ``--check``
re-renders into a temporary folder and reports the largest difference per pass against the
committed golden, writing nothing; it exits 1 if any differs beyond the re-render noise
tolerance (see ``reference.render_golden.CHECK_TOLERANCE``) or a golden is missing.

Errors follow one rule: bad arguments (an unknown fixture, a ``--scenes`` folder that does not
exist, a ``--root`` that is a file) exit 2 with one ``error:`` line naming the problem and the
fix. A fixture that fails to load, render, write or read back does not stop the run: the other
fixtures are rendered, each failure is listed at the end as one ``error: NAME: ...`` line, and
the run exits 2. A run holds ``ROOT/.golden-run.lock`` (see :func:`reference.goldens.golden_lock`);
a second run on the same folder says which run holds it and waits.

``--shard K/N`` renders shard K of N of the selection (``reference.harness.shard``);
``merge-reports SHARD_DIR... --out DIR`` turns the report folders of ``pytest --shard=K/N`` runs
into one report (``reference.harness.merge``).

Subcommands: each is a ``_parser`` subparser plus an entry ``COMMANDS[name] = function(args)``
returning the exit status; :class:`CliError` raised anywhere becomes the one-line exit 2.
"""
from __future__ import annotations

import argparse
import shlex
import sys
import tempfile
import time
from pathlib import Path

from . import goldens, project
from .fuzz import run as fuzz_run


class CliError(Exception):
    """A problem with the command line itself: printed as one ``error:`` line, exit status 2."""


class OneLineParser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr naming the problem, exit status 2 (argparse's default
    prints the usage block first). Every subcommand's parser is one (``parser_class``)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="python -m reference", description="Mitsuba golden images of the scene fixtures")
    sub = p.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    r = sub.add_parser("render", help="render goldens (golden/NAME/)")
    r.add_argument("names", nargs="*", metavar="NAME", help="fixture names (file stems in the scenes folder)")
    r.add_argument("--all", action="store_true", help="every fixture")
    r.add_argument("--missing", action="store_true", help="fixtures without a golden")
    r.add_argument("--stale", action="store_true",
                   help="fixtures whose golden has another scene or content hash, or lacks a pass")
    r.add_argument("--check", action="store_true", help="re-render into a temp folder and compare; write nothing")
    r.add_argument("--variant", choices=("llvm_ad_rgb", "scalar_rgb"),
                   help="Mitsuba variant (default: llvm if it works)")
    r.add_argument("--scenes", type=project.resolve, default=None,
                   help="fixtures folder (default: the ini file's harness_scenes_dir, else tests/scenes)")
    r.add_argument("--root", type=project.resolve, default=None,
                   help="goldens folder (default: the ini file's harness_golden_dir, else golden/)")
    r.add_argument("--shard", metavar="K/N", default=None,
                   help="render only shard K of N of the selection (balanced by recorded cost)")
    m = sub.add_parser("merge-reports", help="merge the report folders of pytest --shard runs into one")
    m.add_argument("shards", nargs="+", type=project.resolve, metavar="SHARD_DIR")
    m.add_argument("--out", type=project.resolve, required=True, metavar="DIR", help="merged report folder")
    fuzz_run.add_parser(sub)
    return p


def _progress(k: int, n: int, label: str, start: float) -> None:
    """A one-line progress bar on stderr (one line per step when stderr is not a terminal)."""
    width = 28
    done = int(width * k / max(n, 1))
    line = f"[{'#' * done}{'.' * (width - done)}] {k}/{n} {time.perf_counter() - start:6.1f}s {label[:40]:<40}"
    sys.stderr.write(f"\r{line}" if sys.stderr.isatty() else f"{line}\n")
    sys.stderr.flush()


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def one_line(err: BaseException) -> str:
    """An exception as one line: SceneError, WriteError and our ValueErrors already name the
    file and the fix; anything else (a Mitsuba error) gets its type in front."""
    text = " ".join(str(err).split()) or "(no message)"
    if isinstance(err, (ValueError, OSError)):
        return text
    return f"{type(err).__name__}: {text}"


def fixtures_in(scenes: Path) -> dict[str, Path]:
    """``{name: path}`` of the fixtures in the ``--scenes`` folder, which must exist and hold some."""
    from impl.scene import list_fixtures

    found = list_fixtures(scenes) if scenes.is_dir() else []
    if not found:
        what = "holds no *.toml fixtures" if scenes.is_dir() else "is not a folder"
        raise CliError(f"--scenes {scenes}: {what}; pass the folder holding the NAME.toml fixtures "
                       f"(default: the ini file's harness_scenes_dir, else tests/scenes)")
    return {p.stem: p for p in found}


def golden_root(root: Path) -> Path:
    """The resolved ``--root``: an existing folder or a path where one can be made."""
    resolved = goldens.resolve_root(root)
    if resolved.exists() and not resolved.is_dir():
        raise CliError(f"--root {root}: {resolved} is a file, not a folder; pass a folder for the "
                       f"goldens (default golden/)")
    try:
        resolved.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise CliError(f"--root {root}: cannot create {resolved} ({err.strerror or err}); pass a "
                       f"writable folder") from None
    return resolved


def select(args, fixtures: dict[str, Path], scene, failures: dict[str, str]) -> list[str]:
    """The fixture names to render, in order, without repeats; ``scene(name)`` loads one (a
    fixture that fails to load for ``--missing``/``--stale`` lands in ``failures``)."""
    if not (args.names or args.all or args.missing or args.stale):
        raise CliError("name the fixtures to render, or pass --all, --missing or --stale")
    chosen = list(args.names)
    unknown = [n for n in chosen if n not in fixtures]
    if unknown:
        raise CliError(f"unknown fixture(s) {unknown}; expected names of {args.scenes}/*.toml, "
                       f"e.g. {sorted(fixtures)[:3]}")
    if args.all:
        chosen += list(fixtures)
    if args.missing or args.stale:
        for name in fixtures:
            try:
                status = goldens.golden_status(scene(name), args.root)
            except Exception as err:              # noqa: BLE001 -- listed, the run goes on
                failures[name] = one_line(err)
                continue
            if (args.missing and status == "missing") or (args.stale and status == "stale"):
                chosen.append(name)
    return [n for n in dict.fromkeys(chosen) if n not in failures]


def check_one(name: str, scene, rendered, root: Path, command: str):
    """Re-render ``name`` into a temp folder and compare with ``root/name`` -> a summary row."""
    from .render_golden import Rendered, compare, tolerance, write_scene_golden

    with tempfile.TemporaryDirectory() as tmp:
        write_scene_golden(scene, rendered, Path(tmp), command)
        fresh = goldens.read_golden(name, Path(tmp))
    old = goldens.read_golden(name, root)
    diffs = compare(old, Rendered(fresh.gbuffer, fresh.book, fresh.pbr, fresh.pbr_variance))
    bad = [key for key, d in diffs.items() if d > tolerance(key)]
    state = goldens.golden_state(scene, old)
    status = state.status if state.status in ("ok", "missing") else "stale"
    return (name, status, rendered.timings, diffs, bad)


def run_render(args) -> int:
    from impl.scene import load_scene

    from .harness import shard
    from .render_golden import render_scene, tolerance, write_scene_golden
    from .variant import chosen_variant, mitsuba

    try:
        shard_of = shard.parse(args.shard) if args.shard else None
    except shard.ShardError as err:
        raise CliError(str(err)) from None
    fixtures = fixtures_in(args.scenes)
    root = golden_root(args.root)
    loaded, failures = {}, {}

    def scene_of(name):                   # each fixture is loaded (and hashed) once per run
        if name not in loaded:
            loaded[name] = load_scene(fixtures[name], root=args.scenes)
        return loaded[name]

    with goldens.golden_lock(root, exclusive=not args.check, say=_say):
        names = select(args, fixtures, scene_of, failures)
        if shard_of is not None:
            names = shard.select(names, root, *shard_of)
        if not names and not failures:
            print("nothing to render: every selected golden is up to date")
            return 0
        mitsuba(args.variant)
        command = "python -m reference " + " ".join(shlex.quote(a) for a in sys.argv[1:])
        if not args.check:
            goldens.remove_leftovers(root)
        start = time.perf_counter()
        rows, differ = [], []
        for k, name in enumerate(names):
            _progress(k, len(names), name, start)
            try:
                scene = scene_of(name)
                rendered = render_scene(scene)
                if args.check:
                    rows.append(check_one(name, scene, rendered, root, command))
                    if rows[-1][1] != "ok" or rows[-1][4]:
                        differ.append(name)
                else:
                    write_scene_golden(scene, rendered, root, command)
                    rows.append((name, "written", rendered.timings, None, None))
            except ImportError:
                raise                             # a missing package: main names the install
            except Exception as err:          # noqa: BLE001 -- one fixture must not stop the run
                failures[name] = one_line(err)
        _progress(len(names), len(names), "done", start)
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    total = time.perf_counter() - start
    for name, status, timings, diffs, bad in rows:
        t = " ".join(f"{k}={v:.2f}s" for k, v in timings.items())
        line = f"{name:<36} {status:<8} {t}"
        if status in ("missing", "stale"):
            line += f"  (re-render: python -m reference render {name})"
        elif diffs is not None:
            worst = max(diffs.items(), key=lambda kv: kv[1] / tolerance(kv[0]))
            line += f"  max diff {worst[0]}={worst[1]:.3g}"
            if bad:
                line += "  DIFFERS: " + ", ".join(f"{b}={diffs[b]:.3g}" for b in bad)
        print(line)
    verb = "checked" if args.check else "wrote"
    print(f"{verb} {len(rows)} golden(s) in {root} with {chosen_variant()} in {total:.1f}s")
    if differ:
        print(f"{len(differ)} differ or are missing/stale: {' '.join(differ)}")
    if failures:
        for name, message in failures.items():
            _say(f"error: {name}: {message}")
        if len(failures) > 1 or rows:
            _say(f"{len(failures)} fixture(s) failed ({' '.join(failures)}); the other {len(rows)} "
                 f"were {'checked' if args.check else 'rendered'}")
        return 2
    return 1 if differ else 0


def run_merge(args) -> int:
    """``merge-reports``: the shards' report folders into one report."""
    from .harness import merge
    try:
        index = merge.merge(args.shards, args.out)
    except merge.MergeError as err:
        raise CliError(str(err)) from None
    print(f"merged {len(args.shards)} report folder(s) into {index}")
    return 0


COMMANDS = {"render": run_render, "fuzz": fuzz_run.main, "merge-reports": run_merge}


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if getattr(args, "scenes", 0) is None or getattr(args, "root", 0) is None:
        where = project.find()
        args.scenes = args.scenes or where.scenes
        args.root = args.root or where.goldens
    try:
        return COMMANDS[args.command](args)
    except CliError as err:
        _say(f"error: {err}")
    except ModuleNotFoundError as exc:     # the suite extra is not installed
        _say(f"error: python -m reference {args.command} needs the Python package {exc.name}, "
             f"which is not installed; install it with: pip install \"mathprimer3d[suite]\"")
    except KeyboardInterrupt:
        _say("interrupted: the goldens finished so far are written, the one in progress is not "
             "(its previous version is intact)")
        return 130
    return 2
