"""Atomic file writes: the one way every file of the project is written (rendered images,
meshes, golden images and meta.json, report pages, images and results.json).

The new content goes to a temporary file in the destination's own folder
(``.NAME.tmp-PID-RANDOM.SUFFIX``), is flushed and fsync'ed (inside :func:`synced_once`, left
to one ``os.sync()`` at its end), and only then renamed over the destination (``os.replace``:
atomic on POSIX), so a reader sees the previous file or the new one, never a partial one. On
any failure (a full file system, a missing or read-only folder, an interrupted run) the
temporary file is removed, the previous file is left as it was, and :class:`WriteError` (an
``OSError``) names the destination, the reason and the fix.

OpenImageIO cannot be trusted to report a failed write: on a full file system a small PNG
"succeeds" (every call returns true, no error message) as a 0-byte file. :func:`write_image`
therefore reads every image back and compares it with what it meant to write before renaming it
into place.

Layering: this module imports nothing from ``impl`` (the standard library; numpy and
OpenImageIO lazily, for images only), so every layer of ``impl`` may use it, and it is the one
module besides ``impl.scene`` that ``reference`` may import.
"""
from __future__ import annotations

import os
import secrets
import stat
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Iterator

FIX = ("check that the folder exists, is writable and has free space; "
       "any previous file at that path is unchanged")


class WriteError(OSError):
    """A file that could not be written; ``str(err)`` reads
    ``cannot write PATH: REASON; <fix>`` (``path`` and ``reason`` are attributes)."""

    def __init__(self, path: str | Path, reason: str):
        self.path, self.reason = str(path), reason
        super().__init__(f"cannot write {path}: {reason}; {FIX}")

    def __reduce__(self):                       # picklable (xdist, multiprocessing)
        return type(self), (self.path, self.reason)


def temp_path(path: str | Path) -> Path:
    """A fresh temporary name next to ``path``, keeping its suffix (image writers choose the
    format by it) and naming this process (``.out.png.tmp-PID-RANDOM.png``)."""
    path = Path(path)
    return path.with_name(f".{path.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}{path.suffix}")


def _reason(err: OSError) -> str:
    text = err.strerror or str(err) or type(err).__name__
    return f"{text} (errno {err.errno})" if err.errno else text


#: True inside :func:`synced_once`: fsyncs are left to its one ``os.sync()``.
_DEFERRED: ContextVar[bool] = ContextVar("fsyncs_deferred", default=False)


@contextmanager
def synced_once() -> Iterator[None]:
    """``with synced_once():`` (or as a decorator) files written inside are still written to a
    temporary file and renamed into place, but not fsync'ed one by one: on leaving the block
    one ``os.sync()`` flushes them all (where the OS has no ``sync``, nothing is deferred). For
    a folder of many small files that is only published as a whole afterwards, such as a
    report's staging folder: a file-by-file fsync costs about 0.6 ms (10,000 scene pages:
    seconds) and buys nothing there, since no reader sees the folder before it is complete."""
    if _DEFERRED.get() or not hasattr(os, "sync"):  # nested (the outer block syncs), or Windows
        yield
        return
    token = _DEFERRED.set(True)
    try:
        yield
    finally:
        _DEFERRED.reset(token)
        os.sync()


def _fsync(path: Path, directory: bool = False) -> None:
    if _DEFERRED.get():
        return
    fd = os.open(path, os.O_RDONLY | (os.O_DIRECTORY if directory else 0))
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """``with atomic_path(p) as tmp:`` write the complete file at ``tmp``; on leaving the block
    it is fsync'ed and renamed to ``p`` (keeping an existing file's permission bits). If the
    block raises, ``tmp`` is removed and ``p`` is untouched; an ``OSError`` becomes a
    :class:`WriteError` naming ``p``, anything else (a ``ValueError``, Ctrl-C) propagates as is."""
    path = Path(path)
    tmp = temp_path(path)
    try:
        yield tmp
        if not tmp.is_file():
            raise WriteError(path, "the writer produced no file")
        _fsync(tmp)
        if path.exists():
            os.chmod(tmp, stat.S_IMODE(os.stat(path).st_mode))
        os.replace(tmp, path)
    except BaseException as err:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(err, OSError) and not isinstance(err, WriteError):
            raise WriteError(path, _reason(err)) from err
        raise
    try:
        _fsync(path.parent, directory=True)    # make the rename itself durable
    except OSError:
        pass                                   # not every file system syncs folders


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "xb") as file:
            file.write(data)
    return Path(path)


def write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically (UTF-8 by default, newlines as given)."""
    return write_bytes(path, text.encode(encoding))


def write_image(path: str | Path, pixels, channel_names=None, attributes: dict | None = None) -> Path:
    """Write an ``(H, W, C)`` uint8 or float32 array with OpenImageIO (format by suffix)
    atomically, read it back and compare before renaming it into place. ``attributes`` are
    ImageSpec attributes (e.g. ``{"compression": "zip"}``). Values are stored exactly as given,
    also with an alpha channel (OpenImageIO would otherwise divide a PNG's colours by alpha)."""
    import numpy as np
    import OpenImageIO as oiio

    path = Path(path)
    pixels = np.ascontiguousarray(pixels)
    kinds = {np.dtype(np.uint8): "uint8", np.dtype(np.float32): "float"}
    if pixels.ndim != 3 or pixels.dtype not in kinds:
        raise ValueError(f"write_image({path}): expected an (H, W, C) uint8 or float32 array, "
                         f"got {pixels.dtype} of shape {pixels.shape}")
    height, width, nchannels = pixels.shape
    spec = oiio.ImageSpec(width, height, nchannels, kinds[pixels.dtype])
    if channel_names is not None:
        spec.channelnames = tuple(channel_names)
    spec.attribute("oiio:UnassociatedAlpha", 1)   # store alpha images' colours as given (straight)
    for key, value in (attributes or {}).items():
        spec.attribute(key, value)
    with atomic_path(path) as tmp:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None:
            raise WriteError(path, f"OpenImageIO cannot write {path.suffix!r} files ({oiio.geterror()})")
        ok = out.open(str(tmp), spec) and out.write_image(pixels)
        errors = out.geterror()
        ok = out.close() and ok
        errors = " ".join(filter(None, (errors, out.geterror()))).strip()
        if not ok or errors:
            raise WriteError(path, _full_disk_hint(tmp, f"OpenImageIO: {_first_line(errors) or 'the write failed'}"))
        _check_read_back(path, tmp, pixels, kinds[pixels.dtype], channel_names)
    return path


def _check_read_back(path: Path, tmp: Path, pixels, fmt: str, channel_names) -> None:
    import numpy as np
    import OpenImageIO as oiio

    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)   # as written: no premultiplication on reading
    inp = oiio.ImageInput.open(str(tmp), config)
    if inp is None:
        raise WriteError(path, _full_disk_hint(tmp, "the written file cannot be read back "
                                                    f"({_first_line(oiio.geterror()) or 'truncated'})"))
    try:
        names = list(inp.spec().channelnames)
        back = inp.read_image(0, 0, 0, pixels.shape[2], fmt)
        errors = inp.geterror()
    finally:
        inp.close()
    if back is not None and channel_names is not None and sorted(names) == sorted(channel_names):
        back = np.asarray(back)[..., [names.index(n) for n in channel_names]]   # EXR sorts channels
    if back is None or errors or np.shape(back) != pixels.shape or not np.array_equal(
            back, pixels, equal_nan=pixels.dtype.kind == "f"):
        raise WriteError(path, _full_disk_hint(tmp, "the written file reads back incomplete or "
                                                    f"different ({_first_line(errors) or 'truncated'})"))


def _first_line(text: str) -> str:
    return next((line.strip() for line in (text or "").splitlines() if line.strip()), "")


def _full_disk_hint(tmp: Path, reason: str) -> str:
    """OpenImageIO hides ENOSPC; say so when the file system has no space left."""
    try:
        full = os.statvfs(tmp.parent).f_bavail == 0
    except OSError:
        full = False
    return f"No space left on device: {reason}" if full else reason
