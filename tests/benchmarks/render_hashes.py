"""Bit-identity check of the renderer across a code change: hash every fixture's images.

For every ``tests/scenes/*.toml`` fixture this renders the colour image and the G-buffer (every
channel) and hashes each array's dtype, shape and bytes; a fixture with a ``[visibility]`` table
is rendered twice, culled (its method's selection) and full (every object submitted). Run it
from the checkout whose renderer is to be checked::

    python tests/benchmarks/render_hashes.py --save /tmp/before.json       # on the old commit
    python tests/benchmarks/render_hashes.py --check /tmp/before.json      # after the change
    python tests/benchmarks/render_hashes.py --against COMMIT              # both, side by side

``--against`` checks COMMIT out into a temporary git worktree, saves its hashes there (in a
subprocess importing that worktree's ``impl``) and checks the current checkout against them.
``--threads N`` renders with N threads (when the renderer takes the argument). Exits 1 and
lists every differing (fixture, variant, array) when anything differs. The hashes depend on the
CPU (numpy's SIMD paths), so a baseline is only comparable on the machine that made it.
"""
from __future__ import annotations

import argparse
import hashlib
import inspect
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _digest(array) -> str:
    import numpy as np

    a = np.ascontiguousarray(array)
    h = hashlib.sha256(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.tobytes())
    return h.hexdigest()[:24]


def _renderers():
    """(culled renderer, full renderer) for the checkout on ``sys.path``: the [visibility]
    driver when there is one, else ``impl.render.render`` (which honoured it itself)."""
    try:
        from impl.visibility.driver import render_scene as culled
    except ImportError:
        from impl.render import render as culled
    from impl.render import render as full
    return culled, full


def fixture_hashes(scenes_dir: Path, threads: int | None = None) -> dict:
    """{fixture: {variant: {array: hash}}} for every fixture in ``scenes_dir``."""
    from impl.scene import load_scene

    culled, full = _renderers()
    extra = {}
    if threads is not None:
        if "threads" not in inspect.signature(full).parameters:
            raise SystemExit("render_hashes: this checkout's render() takes no threads argument")
        extra["threads"] = threads
    out = {}
    for path in sorted(scenes_dir.glob("*.toml")):
        scene = load_scene(path)
        variants = {"culled": lambda: culled(scene, **extra)}
        if scene.visibility.get("method"):
            variants["full"] = lambda: full(scene, objects=range(len(scene.objects)), **extra)
        entry = {}
        for variant, run in variants.items():
            result = run()
            arrays = {"color": _digest(result.color)}
            arrays.update({f"gbuffer.{k}": _digest(v) for k, v in sorted(result.gbuffer.items())})
            arrays["triangles_drawn"] = str(result.stats["triangles_drawn"])
            arrays["objects_submitted"] = str(result.stats["objects_submitted"])
            entry[variant] = arrays
        out[path.stem] = entry
        print(f"  {path.stem}: {', '.join(entry)}", file=sys.stderr, flush=True)
    return out


def compare(before: dict, after: dict) -> list[str]:
    """Every (fixture, variant, array) whose hash differs, or that one side lacks."""
    problems = []
    for name in sorted(set(before) | set(after)):
        b, a = before.get(name), after.get(name)
        if b is None or a is None:
            problems.append(f"{name}: only {'after' if b is None else 'before'}")
            continue
        for variant in sorted(set(b) | set(a)):
            bv, av = b.get(variant, {}), a.get(variant, {})
            for key in sorted(set(bv) | set(av)):
                if bv.get(key) != av.get(key):
                    problems.append(f"{name} [{variant}] {key}: {bv.get(key)} -> {av.get(key)}")
    return problems


def _write(path: Path, data: dict) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=1, sort_keys=True))
    os.replace(tmp, path)


def _save_at_commit(commit: str, out: Path, scenes_dir: Path) -> None:
    with tempfile.TemporaryDirectory(prefix="render_hashes_") as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), commit],
                       check=True, capture_output=True)
        try:
            env = dict(os.environ, PYTHONPATH=str(tree))
            subprocess.run([sys.executable, str(Path(__file__).resolve()), "--save", str(out),
                            "--scenes", str(scenes_dir)], cwd=tree, env=env, check=True)
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                           check=False, capture_output=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", type=Path, help="write this checkout's hashes to FILE")
    group.add_argument("--check", type=Path, help="compare this checkout's hashes with FILE")
    group.add_argument("--against", metavar="COMMIT", help="compare with COMMIT (temporary worktree)")
    parser.add_argument("--scenes", type=Path, default=ROOT / "tests" / "scenes")
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args(argv)
    if args.against:
        with tempfile.TemporaryDirectory(prefix="render_hashes_") as tmp:
            baseline = Path(tmp) / "before.json"
            _save_at_commit(args.against, baseline, args.scenes)
            before = json.loads(baseline.read_text())
    elif args.check:
        before = json.loads(args.check.read_text())
    now = fixture_hashes(args.scenes, args.threads)
    if args.save:
        _write(args.save, now)
        print(f"saved {len(now)} fixtures to {args.save}")
        return 0
    problems = compare(before, now)
    for line in problems:
        print(line)
    print(f"{len(now)} fixtures: {'IDENTICAL' if not problems else f'{len(problems)} differences'}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
