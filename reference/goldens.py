"""Golden images on disk: the one definition of the golden file layout (:data:`GOLDEN_FILES`),
atomic writing, reading and staleness.

``golden/NAME/`` holds ``gbuffer.exr`` (the channels of
:data:`impl.scene.results.GBUFFER_CHANNELS` as float32 EXR channels ``depth``, ``normal.X``, ...),
``book.exr`` (RGB), for ``[pbr]`` scenes ``pbr.exr`` (mean) and ``pbr_variance.exr`` (per-pixel
variance of ONE sample: the standard error of the mean is ``sqrt(var / spp)``), ``preview.png``
and ``meta.json``. A golden is *stale* when ``meta.json``'s ``scene_sha256`` differs from the
loaded scene's ``sha256``, when ``scene_content_sha256`` differs from a hash of the loaded
arrays (the fixture is unchanged but ``impl.scene``/``impl.mesh`` now tessellate it
differently), or when a pass the scene needs is absent: :func:`golden_state`, the one rule.

Relative ``root`` folders are resolved against the working directory (the harness and the
command line pass absolute folders taken from the project's ini file, ``reference.project``);
nothing is ever resolved against where this package is installed.
"""
from __future__ import annotations

import dataclasses
import fcntl
import hashlib
import json
import os
import shutil
import uuid
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from impl.atomic import WriteError, write_text
from impl.scene.results import GBUFFER_CHANNELS

from .exr import read_exr, read_rgb_exr, write_exr, write_png, write_rgb_exr

FORMAT_VERSION = 1

# G-buffer channel -> (EXR channel suffixes, dtype); ids are stored as exact float32 integers.
GBUFFER_LAYOUT: dict[str, tuple[tuple[str, ...], type]] = {
    name: (ch.components, ch.dtype) for name, ch in GBUFFER_CHANNELS.items()}
IMAGE_FILES = {"book": "book.exr", "pbr": "pbr.exr", "pbr_variance": "pbr_variance.exr"}
#: Every file of ``golden/NAME/`` and what it holds (the golden file layout).
GOLDEN_FILES = {
    "gbuffer.exr": "the gbuffer pass: GBUFFER_LAYOUT channels at the pixel centres",
    IMAGE_FILES["book"]: "the book pass: RGB, the book's shading on Mitsuba's hits, NxN-averaged",
    IMAGE_FILES["pbr"]: "the pbr pass ([pbr] fixtures only): RGB mean of Mitsuba's integrator",
    IMAGE_FILES["pbr_variance"]: "the pbr pass: per-pixel variance of one sample",
    "preview.png": "8-bit preview of the book pass",
    "meta.json": "the fixture's hashes (scene_sha256, scene_content_sha256), Mitsuba/drjit "
                 "versions, variant, sampler, spp, filter, resolution, command, timings, passes",
}


def resolve_root(root: str | Path = "golden") -> Path:
    """``root`` made absolute against the working directory."""
    root = Path(root).expanduser()
    return root if root.is_absolute() else Path.cwd() / root


@dataclass
class Golden:
    """One scene's golden images; ``None`` fields where a file is absent."""
    name: str
    path: Path
    meta: dict = field(default_factory=dict)
    gbuffer: dict[str, np.ndarray] | None = None
    book: np.ndarray | None = None
    pbr: np.ndarray | None = None
    pbr_variance: np.ndarray | None = None

    @property
    def exists(self) -> bool:
        return bool(self.meta)


class GoldenError(ValueError):
    """A golden folder whose files cannot be used; the message names the file and the fix."""


def gbuffer_to_channels(gbuffer: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Flatten G-buffer arrays to named (H, W) channels ("normal.X", ...)."""
    missing = set(GBUFFER_LAYOUT) - set(gbuffer)
    if missing:
        raise ValueError(f"G-buffer: expected keys {sorted(GBUFFER_LAYOUT)}, missing {sorted(missing)}")
    channels = {}
    for key, (suffixes, _) in GBUFFER_LAYOUT.items():
        a = np.asarray(gbuffer[key])
        if not suffixes:
            channels[key] = a.astype(np.float32)
        for k, s in enumerate(suffixes):
            channels[f"{key}.{s}"] = a[..., k].astype(np.float32)
    return channels


def channels_to_gbuffer(channels: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Inverse of :func:`gbuffer_to_channels`, with the channels' dtypes."""
    out = {}
    for key, (suffixes, dtype) in GBUFFER_LAYOUT.items():
        names = [key] if not suffixes else [f"{key}.{s}" for s in suffixes]
        absent = [n for n in names if n not in channels]
        if absent:
            raise ValueError(f"gbuffer.exr: expected channels {names}, missing {absent}")
        a = channels[names[0]] if not suffixes else np.stack([channels[n] for n in names], -1)
        out[key] = np.rint(a).astype(dtype) if dtype is np.int32 else a.astype(dtype)
    return out


def read_golden(name: str, root: str | Path = "golden") -> Golden:
    """Read ``root/name/`` (see :data:`GOLDEN_FILES`); a missing folder gives a Golden with
    ``exists == False``, a meta.json that is not an object with ``scene_sha256`` raises
    :class:`GoldenError`."""
    folder = resolve_root(root) / name
    golden = Golden(name=name, path=folder)
    meta_path = folder / "meta.json"
    if not meta_path.is_file():
        return golden
    golden.meta = read_meta(meta_path)
    if (folder / "gbuffer.exr").is_file():
        golden.gbuffer = channels_to_gbuffer(read_exr(folder / "gbuffer.exr"))
    for key, filename in IMAGE_FILES.items():
        if (folder / filename).is_file():
            setattr(golden, key, read_rgb_exr(folder / filename))
    return golden


def read_meta(path: Path) -> dict:
    """``meta.json`` as a dict with a ``scene_sha256`` string; a :class:`GoldenError` (a
    ``ValueError``) naming the file, what is wrong and the re-render otherwise."""
    path = Path(path)
    fix = f"re-render the golden: python -m reference render {path.parent.name}"
    try:
        meta = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise GoldenError(f"{path}: expected a UTF-8 JSON object, got unreadable content ({err}) "
                          f"(it is not valid JSON); {fix}") from None
    if not isinstance(meta, dict):
        raise GoldenError(f"{path}: expected a JSON object, got a JSON {type(meta).__name__}; {fix}")
    if not isinstance(meta.get("scene_sha256"), str):
        raise GoldenError(f"{path} has no scene_sha256 (the hash of the fixture it was rendered "
                          f"from); {fix}")
    return meta


HASH_SIGNIFICANT_BITS = 20     # float content is hashed rounded to this many significant bits
HASH_ZERO_BELOW = 2.0 ** -24    # and values smaller in magnitude than this count as zero


def _quantize(x) -> np.ndarray:
    """``x`` as float64 rounded to :data:`HASH_SIGNIFICANT_BITS` significant bits, tiny values
    and -0.0 as 0.0: what the content hash sees of a float array.

    numpy's transcendental functions (sin, cos, arctan2 ...) dispatch to CPU-specific SIMD code
    (AVX-512 or not) whose results differ in the last bits, so the same fixture tessellates to
    arrays that differ by a few ulps from one machine to the next. Hashing the raw bytes made
    every golden with a sphere, a teapot or a rotated object "stale" on another CPU. Rounding to
    20 bits (about 1e-6 relative, far below anything a 1/255 image or a G-buffer gate can see)
    absorbs those ulps: a value flips to the next step only when it lies within a few ulps of a
    rounding midpoint, a chance of about 2^-30 per value. Rounding at an exponent boundary is
    consistent (both sides round onto the power of two)."""
    x = np.asarray(x)
    if x.dtype.kind == "c":
        return np.stack([_quantize(x.real), _quantize(x.imag)], -1)
    x = x.astype(np.float64)
    mantissa, exponent = np.frexp(x)
    q = np.ldexp(np.round(mantissa * 2.0 ** HASH_SIGNIFICANT_BITS), exponent - HASH_SIGNIFICANT_BITS)
    q = np.where(np.abs(x) < HASH_ZERO_BELOW, 0.0, q)
    return np.where(np.isfinite(x), q, x) + 0.0


def _feed(h, x) -> None:
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        for f in dataclasses.fields(x):
            if f.name in ("path", "sha256"):           # where the checkout lives is not content
                continue
            value = getattr(x, f.name)
            if f.metadata.get("hashed_unless_default") and value == f.default:
                continue                               # a later field at its (old) default
            h.update(f.name.encode())
            _feed(h, value)
    elif isinstance(x, (np.ndarray, np.generic)):      # bytes, not repr (stable across numpy versions)
        x = np.asarray(x)
        h.update(f"{x.dtype.str}{x.shape}".encode())
        if x.dtype.kind in "fc":
            x = _quantize(x)
        h.update(np.ascontiguousarray(x).tobytes())
    elif isinstance(x, float):
        h.update(_quantize(np.float64(x)).tobytes())
    elif isinstance(x, (list, tuple)):
        h.update(f"[{len(x)}".encode())
        for item in x:
            _feed(h, item)
    elif isinstance(x, dict):
        h.update(f"{{{len(x)}".encode())
        for key in sorted(x, key=str):
            h.update(str(key).encode())
            _feed(h, x[key])
    elif not isinstance(x, Path):
        h.update(repr(x).encode())


def scene_content_sha256(scene) -> str:
    """sha256 of everything a renderer reads from the loaded scene (arrays, numbers, strings;
    file paths excluded), so that a change of tessellation code makes a golden stale. Floats are
    hashed through :func:`_quantize`, so the same fixture hashes the same on every CPU. A field
    marked ``impl.scene.model.HASHED_UNLESS_DEFAULT`` is hashed only when it differs from its
    default, so adding such a field (its default = the old behaviour) keeps old goldens fresh."""
    h = hashlib.sha256()
    _feed(h, scene)
    return h.hexdigest()


#: The golden images each pass is compared against (fields of :class:`Golden`).
PASS_IMAGES = {"gbuffer": ("gbuffer",), "book": ("book",), "pbr": ("pbr", "pbr_variance")}
_FILE_OF = {"gbuffer": "gbuffer.exr", **IMAGE_FILES}


def scene_passes(scene) -> tuple[str, ...]:
    """The passes a scene's golden holds: gbuffer and book, and pbr for a ``[pbr]`` fixture."""
    return ("gbuffer", "book") + (("pbr",) if scene.pbr is not None else ())


@dataclass(frozen=True)
class GoldenState:
    """What a golden is to the scene it was rendered from (:func:`golden_state`)."""
    status: str         # "ok", "missing", "incomplete", "stale" or "unhashed"
    reason: str = ""    # "" when ok; else what is wrong, naming the file

    @property
    def needs_render(self) -> bool:
        """Whether ``python -m reference render --stale`` re-renders it (every state but ok
        and missing, which ``--missing`` renders)."""
        return self.status not in ("ok", "missing")


def golden_state(scene, golden: Golden, passes=None) -> GoldenState:
    """The one rule for whether ``golden`` belongs to ``scene``, for the harness (one pass) and
    for ``render --missing / --stale`` (every pass of :func:`scene_passes`, the default). The
    first that applies:

    * ``missing``: no ``meta.json``;
    * ``incomplete``: a file of one of ``passes`` is absent;
    * ``stale``: ``scene_sha256`` differs from the scene's (the fixture or a mesh/texture it
      references changed), or ``scene_content_sha256`` differs from a hash of the loaded arrays
      (the fixture is unchanged but impl.scene / impl.mesh tessellate it differently);
    * ``unhashed``: ``meta.json`` predates ``scene_content_sha256`` (the harness compares
      against it, ``--stale`` re-renders it);
    * ``ok``."""
    if not golden.exists:
        return GoldenState("missing", f"{golden.path}/meta.json not found")
    absent = [_FILE_OF[k] for p in (scene_passes(scene) if passes is None else passes) for k in PASS_IMAGES[p]
              if getattr(golden, k) is None]
    if absent:
        return GoldenState("incomplete", f"{golden.path}: no {', '.join(absent)}")
    meta = golden.meta
    recorded = meta.get("scene_sha256")
    if recorded != scene.sha256:
        return GoldenState("stale", f"the scene's sha256 {scene.sha256[:12]} differs from {golden.path}/meta.json's "
                                    f"{str(recorded)[:12]}: the fixture or a mesh/texture it references changed "
                                    f"after the golden was rendered")
    if "scene_content_sha256" not in meta:
        return GoldenState("unhashed", f"{golden.path}/meta.json has no scene_content_sha256 (an older golden)")
    now = scene_content_sha256(scene)
    if now != meta["scene_content_sha256"]:
        return GoldenState("stale", f"the fixture is unchanged but loads to different arrays (content sha256 "
                                    f"{now[:12]} vs meta.json's {meta['scene_content_sha256'][:12]}): "
                                    f"impl.scene / impl.mesh tessellate it differently since the golden was rendered")
    return GoldenState("ok")


def nonfinite_pixels(golden: Golden, pass_name: str) -> str:
    """What in the golden images of ``pass_name`` is NaN or infinite ("" if nothing); only
    G-buffer depth may be +inf (the background)."""
    if pass_name == "gbuffer":
        files = {k: ("gbuffer.exr", a) for k, a in (golden.gbuffer or {}).items()}
    else:
        files = {k: (_FILE_OF[k], getattr(golden, k)) for k in PASS_IMAGES[pass_name]}
    for key, (filename, a) in files.items():
        if a is None or a.dtype.kind != "f":
            continue
        bad = np.isnan(a) | (a == -np.inf) if key == "depth" else ~np.isfinite(a)
        count = int(bad.reshape(a.shape[0], a.shape[1], -1).any(-1).sum())
        if count:
            where = f" in {key}" if pass_name == "gbuffer" else ""
            return (f"{golden.path / filename}: {count} pixels are NaN or infinite{where} "
                    f"(a golden must be finite; only depth may be +inf, on the background)")
    return ""


def golden_status(scene, root: str | Path = "golden") -> str:
    """"missing", "stale" (:meth:`GoldenState.needs_render`, or a golden that cannot be read:
    re-rendering replaces it) or "ok": what ``render --missing / --stale`` select by."""
    try:
        state = golden_state(scene, read_golden(scene.name, root))
    except (ValueError, OSError):       # GoldenError (meta.json), an unreadable EXR
        return "stale"
    return "stale" if state.needs_render else state.status


def write_golden_folder(folder: Path, *, gbuffer: dict, book: np.ndarray, meta: dict,
                        preview: np.ndarray, pbr: np.ndarray | None = None,
                        pbr_variance: np.ndarray | None = None) -> None:
    """Write every file of one golden into ``folder`` (which must exist)."""
    write_exr(folder / "gbuffer.exr", gbuffer_to_channels(gbuffer))
    write_rgb_exr(folder / "book.exr", book)
    if pbr is not None:
        write_rgb_exr(folder / "pbr.exr", pbr)
        write_rgb_exr(folder / "pbr_variance.exr", pbr_variance)
    write_png(folder / "preview.png", preview)
    write_text(folder / "meta.json", json.dumps(dict(meta, format_version=FORMAT_VERSION),
                                                indent=2, sort_keys=True) + "\n")


def write_golden_atomic(name: str, root: str | Path, write) -> Path:
    """Call ``write(tmp_folder)`` to fill a temporary folder next to ``root/name``, then swap
    it into place. If ``write`` raises, the previous golden is left untouched."""
    root = resolve_root(root)
    root.mkdir(parents=True, exist_ok=True)
    final = root / name
    token = f"{os.getpid()}-{uuid.uuid4().hex[:8]}"
    tmp = root / f".{name}.tmp-{token}"
    tmp.mkdir()
    try:
        write(tmp)
    except BaseException as err:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(err, WriteError):       # name the golden's file, not the temp folder's
            raise WriteError(final / Path(err.path).name, err.reason) from None
        raise
    old = root / f".{name}.old-{token}"
    if final.exists():
        os.rename(final, old)
    os.rename(tmp, final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def remove_leftovers(root: str | Path = "golden") -> list[Path]:
    """Delete temporary folders left by interrupted writes (``.NAME.tmp-*``) and restore a
    golden whose swap was interrupted between its two renames (``.NAME.old-*``). Call it only
    while holding :func:`golden_lock` (another run's folders would look like leftovers)."""
    root = resolve_root(root)
    removed = []
    if not root.is_dir():
        return removed
    for p in sorted(root.glob(".*.tmp-*")):
        shutil.rmtree(p, ignore_errors=True)
        removed.append(p)
    for p in sorted(root.glob(".*.old-*")):
        final = root / p.name[1:].rsplit(".old-", 1)[0]
        if final.exists():
            shutil.rmtree(p, ignore_errors=True)
        else:
            os.rename(p, final)
        removed.append(p)
    return removed


LOCK_NAME = ".golden-run.lock"


@contextmanager
def golden_lock(root: str | Path = "golden", exclusive: bool = True, say=None):
    """Hold ``root/.golden-run.lock`` (``fcntl.flock``) for a golden run: exclusive for a run
    that writes, shared for one that only reads (``--check``), so that two runs never clean up
    or swap each other's folders. A run that finds the lock held calls ``say(message)``
    ("another golden run (pid N) holds ROOT; waiting ...") and waits. The lock file holds the
    writer's pid; it is the one file not written atomically (a lock must keep its inode)."""
    root = resolve_root(root)
    root.mkdir(parents=True, exist_ok=True)
    fd = os.open(root / LOCK_NAME, os.O_RDWR | os.O_CREAT, 0o644)
    mode = fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH
    try:
        try:
            fcntl.flock(fd, mode | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            who = f"another golden run (pid {holder})" if holder.isdigit() else "another golden run"
            if say is not None:
                say(f"{who} holds {root}; waiting for it to finish ...")
            fcntl.flock(fd, mode)
        if exclusive:
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield root
    finally:
        os.close(fd)                    # releases the lock
