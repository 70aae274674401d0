"""Strict-JSON values for the harness's files (results.json, shard parts, history.json): non-finite
floats as the strings "inf", "-inf", "nan" and back. A module of its own so that the report and the
run history both use it without importing each other."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["json_restore", "json_safe"]


def json_safe(value):
    """Non-finite floats become the strings "inf", "-inf", "nan" (strict JSON has none)."""
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else ("nan" if math.isnan(v) else ("inf" if v > 0 else "-inf"))
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, Path):
        return str(value)
    return value


def json_restore(value):
    """Inverse of :func:`json_safe` for what was read back: "inf", "-inf", "nan" -> floats."""
    if isinstance(value, dict):
        return {k: json_restore(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_restore(v) for v in value]
    if value in ("inf", "-inf", "nan"):
        return float(value)
    return value
