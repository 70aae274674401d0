"""Report pictures: linear images and metric maps as 8-bit PNG (written by OpenImageIO).

Colour maps are piecewise linear between a few stops; the HTML colour bars are CSS
gradients over the very same stops (``css_gradient``), so bar and picture always agree.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from reference.exr import linear_to_srgb8, write_png

#: Signed differences: blue (impl darker) - white (equal) - red (impl brighter).
DIVERGING = ((0.0, (0.13, 0.30, 0.75)), (0.5, (1.0, 1.0, 1.0)), (1.0, (0.75, 0.10, 0.10)))
#: Matplotlib's "magma" sampled at 9 points (the colour map FLIP maps are shown in).
MAGMA = tuple(zip(np.linspace(0, 1, 9), (
    (0.0015, 0.0005, 0.0139), (0.1131, 0.0655, 0.2768), (0.3167, 0.0717, 0.4854),
    (0.5128, 0.1482, 0.5076), (0.7164, 0.2150, 0.4753), (0.9043, 0.3196, 0.3881),
    (0.9867, 0.5356, 0.3822), (0.9969, 0.7696, 0.5349), (0.9871, 0.9914, 0.7495))))
GRAY = ((0.0, (0.0, 0.0, 0.0)), (1.0, (1.0, 1.0, 1.0)))
#: G-buffer error classes (compare.gbuffer_metrics, codes compare.CLASS_*): none, id, depth,
#: normal, uv, albedo, and tie (a disagreement both renderers' tie rules allow, ties.py).
GBUFFER_CLASSES = (("agree", (0.12, 0.12, 0.12)), ("object id", (1.0, 0.15, 0.15)),
                   ("depth", (1.0, 0.85, 0.1)), ("normal", (0.9, 0.2, 0.9)),
                   ("uv", (0.1, 0.85, 0.95)), ("albedo", (0.2, 0.85, 0.25)),
                   ("tie (excused)", (0.55, 0.55, 0.75)))


def apply_colormap(t: np.ndarray, stops) -> np.ndarray:
    """Map values ``t`` in [0, 1] (NaN -> 0) through a piecewise-linear colour map."""
    t = np.clip(np.nan_to_num(np.asarray(t, np.float64), nan=0.0), 0.0, 1.0)
    xs = np.array([s[0] for s in stops])
    cols = np.array([s[1] for s in stops])
    return np.stack([np.interp(t, xs, cols[:, c]) for c in range(3)], axis=-1)


def css_gradient(stops) -> str:
    parts = ", ".join(f"rgb({int(round(r*255))},{int(round(g*255))},{int(round(b*255))}) {x*100:.1f}%"
                      for x, (r, g, b) in stops)
    return f"linear-gradient(to right, {parts})"


def to8(rgb01: np.ndarray) -> np.ndarray:
    """Display colours already in [0, 1] (colour maps) to uint8."""
    return np.round(np.clip(rgb01, 0.0, 1.0) * 255.0).astype(np.uint8)


def write_linear(path: Path, rgb: np.ndarray) -> None:
    """A linear RGB image, clamped to [0, 1] and sRGB-encoded."""
    write_png(path, linear_to_srgb8(np.asarray(rgb)[..., :3]))


def write_signed(path: Path, signed: np.ndarray) -> float:
    """Signed difference heatmap, symmetric scale +-s with s = max |value|; returns s."""
    s = float(np.nanmax(np.abs(signed))) if np.isfinite(signed).any() else 0.0
    scale = s if s > 0 else 1.0
    write_png(path, to8(apply_colormap(0.5 + 0.5 * np.asarray(signed) / scale, DIVERGING)))
    return s


def write_map(path: Path, values: np.ndarray, lo: float, hi: float, stops=MAGMA) -> None:
    write_png(path, to8(apply_colormap((np.asarray(values) - lo) / (hi - lo), stops)))


def write_classes(path: Path, classes: np.ndarray) -> None:
    lut = np.array([c for _, c in GBUFFER_CLASSES])
    write_png(path, to8(lut[np.clip(classes, 0, len(lut) - 1)]))
