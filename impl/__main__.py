"""Command line: ``python -m impl render SCENE.toml -o out.png|out.exr [--pass P] [--ssaa N]``.

Bad input (a fixture that fails validation, an unknown pass, an unwritable output) and a
missing optional dependency (OpenImageIO for images, pyvista for mesh files: the ``io`` extra)
exit with status 2 and one line on stderr naming the problem and the fix. The image is written
atomically (:mod:`impl.atomic`): a failed write (e.g. a full disk) exits 2 and leaves no partial
file and any previous file at that path intact; Ctrl-C exits 130 with one line.

Run as a process (``python -m impl``), the command imports its modules with the garbage
collector paused and then freezes them (:func:`gc.freeze`): those objects live until the process
exits, so the cyclic collector need not scan them, neither while they are imported, nor while
numba builds its typing registries on the first kernel call, nor at exit (about 0.2 s of a 1 s
warm run; issue 14 section 2). Objects made later (the scene, the frame, OpenImageIO's) are
collected as usual. Called in-process (``main(argv)``), it leaves the caller's collector alone.
"""
from __future__ import annotations

import argparse
import gc
import sys
import time
from pathlib import Path


class OneLineParser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr naming the problem, exit status 2 (argparse's default
    prints the usage block first)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _parser() -> argparse.ArgumentParser:
    from impl.scene.limits import MAX_SSAA

    parser = OneLineParser(prog="python -m impl", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    r = sub.add_parser("render", help="render a scene fixture with impl.render")
    r.add_argument("scene", type=Path, help="scene fixture (.toml), e.g. tests/scenes/ch15_sphere_lit.toml")
    r.add_argument("-o", "--output", type=Path, required=True, help="output image: .png (8-bit) or .exr (float)")
    r.add_argument("--pass", dest="pass_name", default="color",
                   choices=("color", "depth", "normal", "uv", "id"), help="what to write (default color)")
    r.add_argument("--ssaa", type=int, default=None,
                   help=f"N for NxN supersampling (1..{MAX_SSAA}; default: the fixture's)")
    return parser


def _fail(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return 2


def main(argv=None, *, own_process: bool = False) -> int:
    """The command; ``own_process``: this process runs only the command (``python -m impl``),
    so its modules may be frozen out of the garbage collector (see the module doc)."""
    if own_process:
        _import_frozen()
    args = _parser().parse_args(argv)
    try:
        return _render(args)
    except KeyboardInterrupt:
        print(f"interrupted; {args.output} was not written (any previous file there is unchanged)",
              file=sys.stderr)
        return 130


def _import_frozen() -> None:
    """Import the modules :func:`_render` uses with the collector paused, then ``gc.freeze()``
    them; only while nothing is frozen yet, so that a process that runs the command several
    times (runpy, as the robustness tests' batches do) never freezes what a run left to collect."""
    if gc.get_freeze_count():
        return
    enabled = gc.isenabled()
    gc.disable()
    try:
        import impl.optional, impl.render, impl.scene, impl.scene.limits, impl.visibility.driver  # noqa: F401
    finally:
        gc.freeze()
        if enabled:
            gc.enable()


def _render(args) -> int:
    from impl.optional import MissingDependency
    from impl.render import write_image
    from impl.visibility.driver import render_scene
    from impl.scene import load_scene
    from impl.scene.limits import MAX_SSAA

    if args.output.suffix.lower() not in (".png", ".exr"):
        return _fail(f"output {str(args.output)!r}: expected a file ending in .png or .exr; "
                     f"pass e.g. -o out.png")
    if not args.output.parent.exists():
        return _fail(f"output folder {str(args.output.parent)!r} does not exist; create it first")
    if args.ssaa is not None and not 1 <= args.ssaa <= MAX_SSAA:
        return _fail(f"--ssaa: expected an integer in 1..{MAX_SSAA}, got {args.ssaa}; pass e.g. --ssaa 4")
    if not args.scene.is_file():
        return _fail(f"scene {str(args.scene)!r}: no such file; pass a fixture such as "
                     f"tests/scenes/ch15_sphere_lit.toml")
    try:
        scene = load_scene(args.scene)
    except (ValueError, MissingDependency) as exc:  # SceneError names the file, key and fix
        return _fail(" ".join(str(exc).split()))
    start = time.perf_counter()
    print(f"rendering {scene.name}: {scene.image.width}x{scene.image.height}, "
          f"{len(scene.objects)} objects ...", file=sys.stderr, flush=True)
    try:
        # the colour pass needs no G-buffer (with ssaa > 1 that is a second raster and shading pass)
        result = render_scene(scene, ssaa=args.ssaa, gbuffer=args.pass_name != "color")
        write_image(args.output, result, args.pass_name)
    except (ValueError, OSError, MissingDependency) as exc:   # OSError: impl.atomic.WriteError
        return _fail(" ".join(str(exc).split()))
    stats = result.stats
    print(f"wrote {args.output} ({args.pass_name}): {stats['triangles_drawn']}/"
          f"{stats['triangles_submitted']} triangles drawn in {time.perf_counter() - start:.2f} s",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(own_process=True))
