"""``python -m reference fuzz``: draw, judge, shrink, write.

For scene k of the seed (k = first .. first + count - 1) the fixture is drawn
(:func:`.random_fixtures.draw_fixture`), written into a temporary work folder beside the fuzzer's
meshes and textures, and judged (:func:`.judge.judge`). For every scene that does not pass,
DIR receives ``NAME.toml`` (the fixture), ``NAME_shrunk.toml`` (greedily shrunk while it still
fails one of the same passes, or the same way for errors), their scene pages in ``DIR/report/``
(the harness's report: ``report/index.html``, ``report/scenes/NAME.html``), the meshes and
textures they reference, and ``DIR/summary.json`` lists every scene with its verdict. Every
file is written atomically. Exit status: 1 when any scene failed, else 0; 2 for bad arguments.
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys
import tempfile
import time
from pathlib import Path

from impl.atomic import write_bytes

from . import random_fixtures
from .random_fixtures import FEATURES, Options, draw_fixture, fixture_name, to_toml
from .judge import DEFAULT_RENDERER, Verdict, judge, load_callable, write_pages
from .shrink import shrink

MAX_COUNT = 100000
MAX_SIZE = 1024


def add_parser(sub) -> argparse.ArgumentParser:
    """The ``fuzz`` subcommand of ``python -m reference``."""
    p = sub.add_parser("fuzz", help="differential scene fuzzer: random fixtures, impl vs Mitsuba",
                       description=__doc__.split("\n\n")[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=20, help="scenes to draw (default 20)")
    p.add_argument("--seed", type=int, default=0, help="seed; the same seed draws the same scenes")
    p.add_argument("--first", type=int, default=0, help="index of the first scene (to rerun scene K alone)")
    p.add_argument("--out", type=Path, required=True, help="folder for failing fixtures, pages and summary.json")
    p.add_argument("--width", type=int, help="image width (default: drawn per scene in 96..192)")
    p.add_argument("--height", type=int, help="image height (default: drawn per scene in 64..144)")
    p.add_argument("--features", default="all",
                   help="comma-separated feature groups to draw, or 'all' (default): " + ", ".join(FEATURES))
    p.add_argument("--exclude", default="", help="comma-separated feature groups not to draw")
    p.add_argument("--shrink-budget", type=int, default=40,
                   help="most judged candidates per failure while shrinking (0: do not shrink; default 40)")
    p.add_argument("--renderer", default=DEFAULT_RENDERER, help="impl renderer, module:function (result: impl.scene.results)")
    p.add_argument("--variant", choices=("llvm_ad_rgb", "scalar_rgb"), help="Mitsuba variant (default: llvm if it works)")
    return p


def _features(args) -> frozenset:
    def names(text):
        items = [x.strip() for x in text.split(",") if x.strip()]
        unknown = [x for x in items if x not in FEATURES]
        if unknown:
            raise ValueError(f"unknown feature(s) {unknown}; expected some of {', '.join(FEATURES)}")
        return items
    chosen = set(FEATURES) if args.features.strip() == "all" else set(names(args.features))
    return frozenset(chosen - set(names(args.exclude)))


def check_args(args) -> tuple[Options, object]:
    """Validate the arguments (ValueError with one line naming the bad one)."""
    if not 1 <= args.count <= MAX_COUNT:
        raise ValueError(f"--count: expected 1..{MAX_COUNT}, got {args.count}")
    if args.first < 0 or args.seed < 0:
        raise ValueError(f"--seed and --first: expected integers >= 0, got {args.seed} and {args.first}")
    for name in ("width", "height"):
        value = getattr(args, name)
        if value is not None and not 1 <= value <= MAX_SIZE:
            raise ValueError(f"--{name}: expected 1..{MAX_SIZE} pixels, got {value}")
    if args.shrink_budget < 0:
        raise ValueError(f"--shrink-budget: expected >= 0, got {args.shrink_budget}")
    if args.out.exists() and not args.out.is_dir():
        raise ValueError(f"--out: {args.out} exists and is not a folder; name a folder")
    renderer = load_callable(args.renderer)
    return Options(args.width, args.height, _features(args)), renderer


# ------------------------------------------------------------------------------ files

def write_atomic(path: Path, data: bytes | str) -> None:
    """Write ``path`` atomically (:mod:`impl.atomic`: temp file in the same folder, fsync, rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    write_bytes(path, data.encode("utf-8") if isinstance(data, str) else data)


def write_assets(folder: Path) -> None:
    """The meshes and textures the drawn fixtures reference (random_fixtures.MESH_FILES, FILE_TEXTURES)."""
    from reference.exr import write_png
    for rel, text in random_fixtures.generated_meshes().items():
        write_atomic(folder / rel, text)
    for rel, texels in random_fixtures.generated_textures().items():
        path = folder / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        write_png(path, texels)                # atomic (impl.atomic.write_image)


# ------------------------------------------------------------------------------ the run

def judge_doc(doc: dict, name: str, work: Path, renderer, command: str) -> Verdict:
    path = work / f"{name}.toml"
    write_atomic(path, to_toml(doc))
    return judge(path, work, renderer, command)


def same_failure(original: Verdict):
    """The shrinking predicate: the candidate fails one of the passes the original failed
    (or, for an error, errors in the same stage with the same exception type)."""
    def check(v: Verdict) -> bool:
        if original.status == "fail":
            return v.status == "fail" and bool(set(v.failing) & set(original.failing))
        return v.status == original.status and v.message.split(":")[0] == original.message.split(":")[0]
    return check


def fuzz(args, opts: Options, renderer) -> int:
    from reference.variant import mitsuba
    mitsuba(args.variant)
    command = "python -m reference " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    rows, pages = [], []
    with tempfile.TemporaryDirectory(prefix="fuzz-work-") as tmp:
        work = Path(tmp)
        write_assets(work)
        for index in range(args.first, args.first + args.count):
            name = fixture_name(args.seed, index)
            doc = draw_fixture(args.seed, index, opts)
            verdict = judge_doc(doc, name, work, renderer, command)
            row = {"name": name, "index": index, "status": verdict.status, "failing": verdict.failing,
                   "message": verdict.message.splitlines()[0] if verdict.message else "",
                   "seconds": round(verdict.seconds, 3)}
            line = f"{name}  {verdict.summary()}  ({verdict.seconds:.1f}s)"
            if verdict.failed:
                write_assets(out)
                write_atomic(out / f"{name}.toml", to_toml(doc))
                is_same = same_failure(verdict)
                last = {"verdict": verdict}

                def still_fails(candidate):
                    v = judge_doc(candidate, f"{name}_shrunk", work, renderer, command)
                    if is_same(v):
                        last["verdict"] = v
                        return True
                    return False
                t = time.perf_counter()
                small, removed, calls = shrink(doc, still_fails, args.shrink_budget)
                small = dict(small, scene=dict(small["scene"], description=f"{name} shrunk: removed "
                                                + (", ".join(removed) or "nothing")))
                final = judge_doc(small, f"{name}_shrunk", work, renderer, command)
                if not is_same(final):      # cannot happen unless a renderer is non-deterministic
                    final = last["verdict"]
                write_atomic(out / f"{name}_shrunk.toml", to_toml(small))
                pages += [verdict, final]
                row.update(shrunk=f"{name}_shrunk.toml", removed=removed, shrink_calls=calls,
                           shrunk_failing=final.failing, shrink_seconds=round(time.perf_counter() - t, 3))
                line += f"\n    shrunk ({calls} tries, removed {len(removed)}): {final.summary()}"
            rows.append(row)
            print(line, flush=True)
    total = time.perf_counter() - start
    failed = [r for r in rows if r["status"] != "pass"]
    summary = {"command": command, "seed": args.seed, "first": args.first, "count": args.count,
               "width": args.width, "height": args.height, "features": sorted(opts.features),
               "renderer": args.renderer, "seconds": round(total, 2), "failed": len(failed),
               "scenes": rows}
    if pages:
        from reference.goldens import write_golden_atomic
        info = {"finished": time.strftime("%Y-%m-%d %H:%M:%S"), "workers": 1, "timings": {"fuzz run": total},
                "notes": [f"fuzz: {len(failed)} of {len(rows)} scenes failed ({command})"], "empty_reason": ""}
        write_golden_atomic("report", out, lambda folder: write_pages(folder, pages, info))
    write_atomic(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    print(f"fuzz: {len(rows)} scenes, {len(failed)} failed, {total:.1f}s; "
          + (f"fixtures and pages in {out} (report/index.html)" if failed else f"summary in {out / 'summary.json'}"))
    return 1 if failed else 0


def main(args) -> int:
    """Entry of the ``fuzz`` subcommand: bad arguments -> one line on stderr, exit status 2."""
    try:
        opts, renderer = check_args(args)
    except ValueError as err:
        print(f"python -m reference fuzz: error: {err}", file=sys.stderr)
        return 2
    return fuzz(args, opts, renderer)
