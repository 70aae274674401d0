"""``python -m reference render [NAME ...] [--all | --missing | --stale] [--check] [--variant V]``.

Renders the goldens of the scene fixtures in the project's scenes folder into its goldens
folder, ``NAME/`` each (atomically); the folders default to the ini file's ``harness_scenes_dir``
and ``harness_golden_dir`` (``tests/scenes`` and ``golden`` when unset), relative to the ini
file's folder or, without one, the working directory (``reference.project``), with a progress bar on stderr and a summary of what was written. ``--check``
re-renders into a temporary folder and reports the largest difference per pass against the
committed golden, writing nothing; it exits 1 if any differs beyond the re-render noise
tolerance (see ``reference.render_golden.CHECK_TOLERANCE``) or a golden is missing.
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


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m reference", description="Mitsuba golden images of the scene fixtures")
    sub = p.add_subparsers(dest="command", required=True)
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
    fuzz_run.add_parser(sub)
    return p


def _progress(k: int, n: int, label: str, start: float) -> None:
    """A one-line progress bar on stderr (one line per step when stderr is not a terminal)."""
    width = 28
    done = int(width * k / max(n, 1))
    line = f"[{'#' * done}{'.' * (width - done)}] {k}/{n} {time.perf_counter() - start:6.1f}s {label[:40]:<40}"
    sys.stderr.write(f"\r{line}" if sys.stderr.isatty() else f"{line}\n")
    sys.stderr.flush()


def select(args, fixtures: dict[str, Path], scene) -> list[str]:
    """The fixture names to render, in order, without repeats; ``scene(name)`` loads one."""
    chosen = list(args.names)
    unknown = [n for n in chosen if n not in fixtures]
    if unknown:
        raise SystemExit(f"error: unknown fixture(s) {unknown}; expected names of {args.scenes}/*.toml, "
                         f"e.g. {sorted(fixtures)[:3]}")
    if args.all:
        chosen += list(fixtures)
    if args.missing or args.stale:
        for name in fixtures:
            status = goldens.golden_status(scene(name), args.root)
            if (args.missing and status == "missing") or (args.stale and status == "stale"):
                chosen.append(name)
    if not (args.names or args.all or args.missing or args.stale):
        raise SystemExit("error: name the fixtures to render, or pass --all, --missing or --stale")
    return list(dict.fromkeys(chosen))


def run_render(args) -> int:
    from impl.scene import list_fixtures, load_scene

    from .render_golden import Rendered, compare, render_scene, tolerance, write_scene_golden
    from .variant import chosen_variant, mitsuba

    fixtures = {p.stem: p for p in list_fixtures(args.scenes)}
    loaded = {}

    def scene_of(name):                   # each fixture is loaded (and hashed) once per run
        if name not in loaded:
            loaded[name] = load_scene(fixtures[name], root=args.scenes)
        return loaded[name]
    names = select(args, fixtures, scene_of)
    if not names:
        print("nothing to render: every selected golden is up to date")
        return 0
    mitsuba(args.variant)
    command = "python -m reference " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    if not args.check:
        goldens.remove_leftovers(args.root)
    start = time.perf_counter()
    rows, failed = [], []
    for k, name in enumerate(names):
        _progress(k, len(names), name, start)
        scene = scene_of(name)
        rendered = render_scene(scene)
        if args.check:
            with tempfile.TemporaryDirectory() as tmp:
                write_scene_golden(scene, rendered, Path(tmp), command)
                fresh = goldens.read_golden(name, Path(tmp))
            old = goldens.read_golden(name, args.root)
            diffs = compare(old, Rendered(fresh.gbuffer, fresh.book, fresh.pbr, fresh.pbr_variance))
            bad = [key for key, d in diffs.items() if d > tolerance(key)]
            status = "missing" if not old.exists else goldens.golden_status(scene, args.root)
            if bad or status != "ok":
                failed.append(name)
            rows.append((name, status, rendered.timings, diffs, bad))
        else:
            write_scene_golden(scene, rendered, args.root, command)
            rows.append((name, "written", rendered.timings, None, None))
    _progress(len(names), len(names), "done", start)
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    total = time.perf_counter() - start
    root = goldens.resolve_root(args.root)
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
    if failed:
        print(f"{len(failed)} differ or are missing/stale: {' '.join(failed)}")
        return 1
    return 0


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if getattr(args, "scenes", 0) is None or getattr(args, "root", 0) is None:
        where = project.find()
        args.scenes = args.scenes or where.scenes
        args.root = args.root or where.goldens
    try:
        if args.command == "render":
            return run_render(args)
        if args.command == "fuzz":
            return fuzz_run.main(args)
    except ModuleNotFoundError as exc:     # the suite extra is not installed
        print(f"error: python -m reference {args.command} needs the Python package {exc.name}, "
              f"which is not installed; install it with: pip install \"mathprimer3d[suite]\"",
              file=sys.stderr)
    return 2
