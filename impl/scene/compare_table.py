"""The ``[compare]`` table of a fixture: the golden harness's comparison policies, every default
in ONE place, and the validation of a fixture's overrides (run when the fixture is loaded).

A policy is a set of *gates* (``metric <= threshold`` or ``metric >= threshold``) and
*parameters* (per-pixel tolerances, the z-test's alpha). Every metric of a pass is computed
and stored whether or not it gates; the policy only says which ones decide pass/fail.

A fixture may override any of them::

    [compare]
    passes = ["gbuffer", "book"]      # which passes to check (default: all the scene has)
    [compare.book]
    ssim = 0.995                      # a gate's threshold (same units as the metric)
    tolerance = 0.004                 # a parameter
    max_abs_error_stable = false      # false = computed and shown, but not gating

Unknown keys, wrong types and out-of-range values raise :class:`CompareOptionsError` (a
:class:`SceneError`) naming the fixture, the key, what was expected and the closest valid key.
``reference.harness.options`` re-exports all of this for the harness.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field, replace
from typing import Literal

from .errors import SceneError

PASSES = ("gbuffer", "book", "pbr")


@dataclass(frozen=True)
class Gate:
    """``metric <= threshold`` (``bound="max"``) or ``metric >= threshold`` (``bound="min"``).

    ``best`` is the metric's value for a perfect match; ``headroom`` is the fraction of the
    distance from the threshold to ``best`` that the measured value still keeps (1 = perfect,
    0 = exactly at the threshold, < 0 = failing)."""
    metric: str
    bound: Literal["max", "min"]
    threshold: float | None          # None: disabled by the fixture (still computed and shown)
    best: float
    unit: str
    why: str

    def passes(self, value: float) -> bool:
        if self.threshold is None:
            return True
        if value is None or not math.isfinite(value):
            return False
        return value <= self.threshold if self.bound == "max" else value >= self.threshold

    def headroom(self, value: float) -> float:
        if self.threshold is None or value is None or not math.isfinite(value):
            return float("nan") if self.threshold is None else -math.inf
        span = self.threshold - self.best
        if span == 0:
            return 1.0 if value == self.best else -math.inf
        return (self.threshold - value) / span


@dataclass(frozen=True)
class Param:
    value: float
    lo: float                        # allowed range, inclusive
    hi: float
    unit: str
    why: str


@dataclass(frozen=True)
class Policy:
    """The resolved policy of one scene x pass."""
    pass_name: str
    gates: tuple[Gate, ...]
    params: dict[str, float] = field(default_factory=dict)
    overrides: dict[str, object] = field(default_factory=dict)   # what the fixture changed


# ---------------------------------------------------------------------------------------------
# Defaults. Thresholds were chosen from the measured impl-vs-golden agreement over the whole
# canonical scene set (tests/benchmarks/bench_harness_calibration.py; figures in
# tests/benchmarks/results/harness.md), with a margin of >= 2x where the set allows, while every
# negative control in tests/harness/test_negative_controls.py still fails by a wide margin.
# ---------------------------------------------------------------------------------------------

DEFAULT_PARAMS: dict[str, dict[str, Param]] = {
    "gbuffer": {
        "depth_tolerance": Param(
            1e-4, 0.0, 1.0, "relative",
            "float32 ray casting vs float64 rasterisation agree to ~1e-6 relative; 1e-4 leaves "
            "two orders of margin and is still far below a 1 px shift on sloped surfaces"),
        "normal_tolerance_deg": Param(
            0.5, 0.0, 180.0, "degrees",
            "interpolated normals agree to ~1e-3 deg; a 1 px shift on curved objects moves "
            "normals by about 1 deg per pixel"),
        "uv_tolerance": Param(
            1e-3, 0.0, 10.0, "uv units",
            "a quarter texel of a 256-texel texture; a flipped v moves uv by up to 1"),
        "albedo_tolerance": Param(
            2e-3, 0.0, 1.0, "linear RGB",
            "half an 8-bit step; a 2 % albedo change is >= 4e-3 on any albedo above 0.2"),
        "tie_edge_px": Param(
            1e-3, 0.0, 0.5, "pixels",
            "an edge, surface or subsample tie (reference/harness/ties.py) needs the pixel centre "
            "(or sample) this close to a triangle's edge: twice the 4.5e-4 px by which Mitsuba's "
            "float32 pixel-centre rays miss the exact centre; 0 turns them off"),
        "tie_texel": Param(
            1e-3, 0.0, 0.5, "texels",
            "a texel tie needs both renderers' texel coordinates this close to one texel edge "
            "(float32 uv of a 64-texel texture round at 4e-6 texel); 0 turns texel ties off"),
    },
    "book": {
        "tolerance": Param(
            2e-3, 0.0, 1.0, "linear RGB",
            "per-pixel, per-channel abs error counted by over_tolerance_fraction: half an 8-bit "
            "step; float32 shading differences are ~1e-5"),
    },
    "pbr": {
        "alpha": Param(
            0.01, 1e-12, 0.5, "probability",
            "family-wise false-positive rate of the per-pixel z-test (Sidak-corrected over "
            "pixels), as Mitsuba's own render tests"),
        "variance_floor": Param(
            1e-4, 0.0, 1.0, "variance of one sample",
            "floor on the golden's per-sample variance (Mitsuba's test_renders uses 1e-4), so "
            "zero-variance pixels do not turn float rounding into rejections"),
        "bias_alpha": Param(
            0.01, 1e-12, 0.5, "probability",
            "false-failure rate of the bias gate: the bias counts when |bias| exceeds the "
            "two-sided normal quantile at bias_alpha (2.58 at 0.01) times its standard error"),
        "tolerance": Param(
            2e-2, 0.0, 1.0, "linear RGB",
            "per-pixel tolerance of over_tolerance_fraction (informational for noisy goldens)"),
    },
}

DEFAULT_GATES: dict[str, tuple[Gate, ...]] = {
    "gbuffer": (
        Gate("id_mismatch_fraction", "max", 1e-3, 0.0, "fraction of pixels",
             "pixels whose object ids differ, ties excluded (tie_pixels, ties.py); measured "
             "worst 8e-5 (ch15_ssaa); a 1 px shift mismatches whole outlines"),
        Gate("depth_bad_fraction", "max", 1e-3, 0.0, "fraction of id-agreeing untied pixels",
             "pixels whose relative depth error exceeds depth_tolerance; measured worst 0 "
             "since the on-line ray walk (was 3.7e-4, ch15_alpha_test); a 1 px shift: 0.8"),
        Gate("normal_bad_fraction", "max", 1e-3, 0.0, "fraction of id-agreeing untied pixels",
             "pixels whose shading-normal angle error exceeds normal_tolerance_deg (flat-shading "
             "ties on shared edges); measured worst 0"),
        Gate("uv_bad_fraction", "max", 1e-3, 0.0, "fraction of id-agreeing untied pixels",
             "pixels whose uv error exceeds uv_tolerance (seams and edge ties); measured worst 0"),
        Gate("albedo_bad_fraction", "max", 1e-3, 0.0, "fraction of id-agreeing untied pixels",
             "pixels whose albedo error exceeds albedo_tolerance (nearest-texel ties); "
             "measured worst 0; a 2 % albedo change: 1.0"),
    ),
    "book": (
        Gate("max_abs_error_stable", "max", 2e-3, 0.0, "linear RGB",
             "max abs error over the stable pixels: object and triangle ids agree in both "
             "G-buffers and no texel tie (edge pixels are gated by over_tolerance_fraction); measured worst "
             "8.5e-4 (ch10_orientations, float32 specular); a 2 % albedo change: 1.9e-2"),
        Gate("mean_abs_error", "max", 2e-4, 0.0, "linear RGB",
             "mean over all pixels and channels, tie pixels taking the golden's value "
             "(mean_abs_error_all keeps them); measured worst 2.1e-5 (ch15_ssaa)"),
        Gate("over_tolerance_fraction", "max", 2e-3, 0.0, "fraction of pixels",
             "pixels with any channel off by more than `tolerance`, ties excluded (edge pixels "
             "only); measured worst 2.2e-4 (ch15_ssaa)"),
        Gate("ssim", "min", 0.999, 1.0, "SSIM",
             "mean SSIM, data_range 1, tie pixels taking the golden's value (ssim_all keeps "
             "them); measured worst 0.99997; a 1 px shift: 0.978"),
    ),
    "pbr": (
        Gate("z_pass_fraction", "min", 0.99, 1.0, "fraction of pixels",
             "pixels accepted by the Sidak-corrected z-test (Mitsuba requires 99.75 %; both "
             "sample the same NxN grid, but Mitsuba decides visibility by the facets where impl "
             "shades by interpolated normals, so the terminator and silhouette bands that "
             "impl.scene.pbr_smooth bounds to 0.5 % are rejected legitimately); measured worst "
             "0.9966; 2 % albedo: 0.83"),
        Gate("bias_relative_significant", "max", 5e-3, 0.0, "relative",
             "|mean(impl - golden)| / mean(golden) over the image (systematic error that noise "
             "could hide per pixel), counted only where it is significant against the golden's "
             "Monte Carlo noise (|bias_z| > the normal quantile at bias_alpha; else 0), so noise "
             "alone fails it at rate <= bias_alpha; measured worst 3.8e-4; a 2 % albedo change: 2e-2"),
        Gate("ssim", "min", 0.9, 1.0, "SSIM",
             "mean SSIM against the noisy 256-spp mean, data_range max(1, golden max); "
             "measured worst 0.957 (noise, not structure)"),
    ),
}


class CompareOptionsError(SceneError):
    """A fixture's ``[compare]`` table is malformed (a SceneError: file, key, expected, fix)."""


def _closest(key: str, valid) -> str:
    match = difflib.get_close_matches(key, list(valid), n=1)
    return f" Did you mean {match[0]!r}?" if match else ""


def _number(source, key, value, lo, hi, allow_false=False):
    if allow_false and value is False:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        extra = " or false (to stop gating)" if allow_false else ""
        raise CompareOptionsError(source, f"compare.{key}", f"a finite number{extra}", repr(value),
                                  f"Write a plain number, e.g. {key.rsplit('.', 1)[-1]} = {lo if lo > 0 else 0.001}.")
    if not lo <= value <= hi:
        raise CompareOptionsError(source, f"compare.{key}", f"a value in [{lo}, {hi}]", repr(value),
                                  "Choose a value inside that range.")
    return float(value)


def available_passes(has_pbr: bool) -> list[str]:
    """Every pass a scene has: gbuffer and book, and pbr where the fixture has [pbr]."""
    return [p for p in PASSES if p != "pbr" or has_pbr]


def active_passes(compare: dict, has_pbr: bool, source: str = "<fixture>") -> list[str]:
    """The passes to check: ``[compare].passes`` or every pass the scene has."""
    validate(compare, has_pbr, source)
    if "passes" not in compare:
        return available_passes(has_pbr)
    return [p for p in PASSES if p in compare["passes"]]


def validate(compare: dict, has_pbr: bool, source: str = "<fixture>") -> None:
    """Check a whole ``[compare]`` table; raises :class:`CompareOptionsError`."""
    if not isinstance(compare, dict):
        raise CompareOptionsError(source, "compare", "a table", repr(compare),
                                  "Write it as [compare] with passes = [...] and [compare.<pass>] tables.")
    valid_top = ("passes",) + PASSES
    for key, value in compare.items():
        if key not in valid_top:
            raise CompareOptionsError(source, f"compare.{key}", f"one of the keys {list(valid_top)}",
                                      "an unknown key", f"Remove it.{_closest(key, valid_top)}")
        if key == "passes":
            available = available_passes(has_pbr)
            if (not isinstance(value, list) or not value
                    or any(not isinstance(p, str) or p not in available for p in value)):
                raise CompareOptionsError(
                    source, "compare.passes", f"a non-empty list drawn from {available}", repr(value),
                    "A pbr pass needs a [pbr] table in the fixture." if "pbr" in str(value) and not has_pbr
                    else "List the passes to check, e.g. [\"gbuffer\", \"book\"].")
        else:
            if key == "pbr" and not has_pbr:
                raise CompareOptionsError(source, "compare.pbr", "no [compare.pbr] without a pbr pass",
                                          "a table", "The fixture has no [pbr] table, so there is no pbr pass "
                                          "to configure. Add [pbr] or remove [compare.pbr].")
            resolve(compare, key, source)


def resolve(compare: dict, pass_name: str, source: str = "<fixture>") -> Policy:
    """The policy of ``pass_name`` with the fixture's ``[compare.<pass>]`` applied."""
    if pass_name not in PASSES:
        raise ValueError(f"pass: expected one of {PASSES}, got {pass_name!r}")
    table = compare.get(pass_name, {}) if isinstance(compare, dict) else {}
    if not isinstance(table, dict):
        raise CompareOptionsError(source, f"compare.{pass_name}", f"a table [compare.{pass_name}]", repr(table),
                                  f"Write the overrides as [compare.{pass_name}] with key = value lines.")
    gates = {g.metric: g for g in DEFAULT_GATES[pass_name]}
    params = {k: p.value for k, p in DEFAULT_PARAMS[pass_name].items()}
    valid = list(gates) + list(params)
    for key, value in table.items():
        dotted = f"{pass_name}.{key}"
        if key in gates:
            g = gates[key]
            hi = 1.0 if g.bound == "min" or "fraction" in key else math.inf
            gates[key] = replace(g, threshold=_number(source, dotted, value, 0.0, hi, allow_false=True))
        elif key in params:
            p = DEFAULT_PARAMS[pass_name][key]
            params[key] = _number(source, dotted, value, p.lo, p.hi)
        else:
            raise CompareOptionsError(source, f"compare.{dotted}", f"one of the keys {valid}", "an unknown key",
                                      f"Remove it.{_closest(key, valid)}")
    return Policy(pass_name, tuple(gates.values()), params, dict(table))
