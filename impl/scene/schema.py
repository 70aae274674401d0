"""Typed reading of fixture values: every accessor checks one key and raises a
:class:`SceneError` that names the file, the key path, the expectation and a fix.

The section parsers (:mod:`impl.scene.sections`, :mod:`impl.scene.objects`) are written with
these accessors only, so every rule of the format lives in one readable place.
"""
from __future__ import annotations

import difflib
import math
from pathlib import Path

import numpy as np

from .errors import SceneError, show
from .limits import MAX_MAGNITUDE

FINITE = f"finite, |x| <= {MAX_MAGNITUDE:g}"


def is_number(v) -> bool:
    """An int or float (not bool), finite and within MAX_MAGNITUDE (so that squares, products
    and norms of fixture values cannot overflow)."""
    return (not isinstance(v, bool) and isinstance(v, (int, float))
            and math.isfinite(v) and abs(v) <= MAX_MAGNITUDE)


class Checker:
    """Validation helpers bound to one fixture file (for the messages)."""

    def __init__(self, file: str | Path):
        self.file = str(file)

    def fail(self, key: str, expected: str, got, fix: str, *, described: bool = False):
        """Raise the SceneError; ``got`` is a value (shown) or, with ``described``, a phrase."""
        raise SceneError(self.file, key, expected, got if described else show(got), fix)

    # -- tables --------------------------------------------------------------------------
    def table(self, key: str, value, allowed) -> dict:
        """A TOML table whose keys are all in ``allowed`` (unknown keys get a suggestion)."""
        if not isinstance(value, dict):
            self.fail(key, "a table", value, f"Write it as [{key}] or {key} = {{...}}.")
        allowed = sorted(allowed)
        for name in value:
            if name not in allowed:
                close = difflib.get_close_matches(name, allowed, n=1, cutoff=0.5)
                hint = f'Did you mean "{close[0]}"?' if close else "Remove it."
                self.fail(join(key, name), f"one of the keys {', '.join(allowed)}",
                          f'the unknown key "{name}"', f"{hint} Valid keys: {', '.join(allowed)}.",
                          described=True)
        return value

    def table_list(self, key: str, value) -> list[dict]:
        """An array of tables (``[[key]]``)."""
        if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
            self.fail(key, "an array of tables", value, f"Write each entry as a [[{key}]] table.")
        return value

    def require(self, table: dict, key: str, name: str, what: str, fix: str):
        """``table[name]``, or an error saying it is missing."""
        if name not in table:
            self.fail(join(key, name), what, "nothing (the key is missing)", fix, described=True)
        return table[name]

    # -- scalars -------------------------------------------------------------------------
    def number(self, key: str, value, *, lo=None, hi=None, lo_open=False, hi_open=False,
               fix: str = "") -> float:
        """A finite number (int or float, not bool, |x| <= MAX_MAGNITUDE) inside the interval."""
        what = "a number" + interval(lo, hi, lo_open, hi_open)
        if not is_number(value):
            self.fail(key, f"{what} ({FINITE})", value,
                      " ".join(filter(None, (f"Write a plain number, {FINITE}.", fix))))
        if ((lo is not None and (value <= lo if lo_open else value < lo))
                or (hi is not None and (value >= hi if hi_open else value > hi))):
            self.fail(key, what, value, fix or f"Use a value{interval(lo, hi, lo_open, hi_open)}.")
        return float(value)

    def integer(self, key: str, value, *, lo=None, hi=None, fix: str = "") -> int:
        """An integer (not bool) inside the closed interval [lo, hi]."""
        what = "an integer" + interval(lo, hi, False, False)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, what, value, " ".join(filter(None, ("Write a whole number without a "
                                                               "decimal point.", fix))))
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            self.fail(key, what, value, fix or f"Use a value{interval(lo, hi, False, False)}.")
        return int(value)

    def boolean(self, key: str, value) -> bool:
        if not isinstance(value, bool):
            self.fail(key, "true or false", value, "Write true or false (lower case, no quotes).")
        return value

    def string(self, key: str, value) -> str:
        if not isinstance(value, str):
            self.fail(key, "a string", value, 'Put the value in double quotes, e.g. "name".')
        return value

    def choice(self, key: str, value, options) -> str:
        """One of the strings in ``options``."""
        options = list(options)
        listed = " | ".join(f'"{o}"' for o in options)
        if not isinstance(value, str) or value not in options:
            close = difflib.get_close_matches(str(value), options, n=1, cutoff=0.5)
            hint = f'Did you mean "{close[0]}"? ' if close else ""
            self.fail(key, f"one of {listed}", value, f"{hint}Use one of {listed}.")
        return value

    # -- arrays --------------------------------------------------------------------------
    def vector(self, key: str, value, n: int, *, lo=None, what: str = "", fix: str = "") -> np.ndarray:
        """A list of ``n`` finite numbers (each >= lo when given, |x| <= MAX_MAGNITUDE), as float64."""
        what = (what or f"a list of {n} numbers" + ("" if lo is None else f" >= {lo}")) + f" ({FINITE})"
        fix = fix or f"Write {n} numbers in brackets, e.g. [{', '.join(['0'] * n)}]."
        if (not isinstance(value, list) or len(value) != n or not all(is_number(v) for v in value)
                or (lo is not None and any(v < lo for v in value))):
            self.fail(key, what, value, fix)
        return np.array(value, dtype=np.float64)

    def color(self, key: str, value) -> np.ndarray:
        """A linear RGB colour: 3 numbers >= 0."""
        return self.vector(key, value, 3, lo=0, what="an RGB colour of 3 numbers >= 0",
                           fix="Write a linear colour such as [0.8, 0.5, 0.2].")

    def direction(self, key: str, value) -> np.ndarray:
        """A non-zero 3-vector, normalised."""
        v = self.vector(key, value, 3)
        norm = float(np.linalg.norm(v))
        if norm < 1e-12:
            self.fail(key, "a non-zero direction vector", value,
                      "Give the direction the light travels, e.g. [0, -1, 1].")
        return v / norm

    def rows(self, key: str, value, n: int, *, integer: bool = False, min_rows: int = 1) -> np.ndarray:
        """A list of rows of ``n`` numbers, e.g. vertices ``[[x,y,z], ...]`` -> (R, n) array."""
        kind = "integers" if integer else f"numbers ({FINITE})"
        what = f"a list of at least {min_rows} rows of {n} {kind}"
        fix = f"Write [[{', '.join(['0'] * n)}], ...] with {n} {kind} per row."
        ok = isinstance(value, list) and len(value) >= min_rows
        for row in value if ok else ():
            ok = ok and isinstance(row, list) and len(row) == n and all(
                (not isinstance(v, bool) and isinstance(v, int)) if integer else is_number(v) for v in row)
        if not ok:
            self.fail(key, what, value, fix)
        return np.array(value, dtype=np.int64 if integer else np.float64).reshape(-1, n)

    def index_list(self, key: str, value, *, min_len: int) -> np.ndarray:
        """A flat list of integers (strip and fan indices)."""
        if (not isinstance(value, list) or len(value) < min_len
                or any(isinstance(v, bool) or not isinstance(v, int) for v in value)):
            self.fail(key, f"a flat list of at least {min_len} integers", value,
                      "Write the vertex indices in order, e.g. [0, 1, 2, 3].")
        return np.array(value, dtype=np.int64)


def join(key: str, name: str) -> str:
    """The key path of ``name`` inside ``key``."""
    return f"{key}.{name}" if key else name


def interval(lo, hi, lo_open, hi_open) -> str:
    """' in [lo, hi)' style text for messages ('' when unbounded)."""
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f" {'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f" {'<' if hi_open else '<='} {hi:g}"
    return f" in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
