"""Benchmark of the golden suite: per-pass times of every fixture with llvm_ad_rgb, the whole
`python -m reference render --all` regeneration, and the scalar_rgb fallback on a subset.

Timings on the shared 2-core machine are noisy, so every figure is also given as a ratio to an
anchor measured in the same run (a fixed numpy workload). Writes tests/benchmarks/results/reference.md.

    python tests/benchmarks/bench_reference.py [--scalar NAME ...]
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
RESULTS = REPO / "tests" / "benchmarks" / "results" / "reference.md"
SCALAR_DEFAULT = ["ch15_sphere_lit", "ch15_teapot_phong", "ch15_ssaa", "ch15_alpha_blend", "ch15_pbr_plane_point"]


def anchor_seconds() -> float:
    """Median of 5 runs of a fixed numpy workload (a 768x768 float64 matmul, 4 times)."""
    a = np.random.default_rng(0).random((768, 768))
    runs = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(4):
            a @ a
        runs.append(time.perf_counter() - t)
    return float(np.median(runs))


def cli(args: list[str]) -> tuple[float, str]:
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "reference", "render", *args], cwd=REPO, capture_output=True,
                         text=True, check=True)
    return time.perf_counter() - t, out.stdout


def parse_timings(stdout: str) -> dict[str, dict[str, float]]:
    rows = {}
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[1] in ("written", "ok"):
            rows[parts[0]] = {k: float(v) for k, v in re.findall(r"(\w+)=([\d.]+)s", line)}
    return rows


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--scalar", nargs="*", default=SCALAR_DEFAULT, help="fixtures to time in scalar_rgb")
    args = p.parse_args()
    anchor0 = anchor_seconds()
    with tempfile.TemporaryDirectory() as tmp:
        wall_llvm, out = cli(["--all", "--root", tmp, "--variant", "llvm_ad_rgb"])
        llvm = parse_timings(out)
        size = sum(f.stat().st_size for f in Path(tmp).rglob("*") if f.is_file())
    with tempfile.TemporaryDirectory() as tmp:
        wall_scalar, out = cli([*args.scalar, "--root", tmp, "--variant", "scalar_rgb"])
        scalar = parse_timings(out)
    anchor1 = anchor_seconds()
    anchor = (anchor0 + anchor1) / 2
    passes = ["build", "gbuffer", "book", "pbr"]
    sums = {k: sum(r.get(k, 0.0) for r in llvm.values()) for k in passes}
    lines = [
        "# Reference renderer (Mitsuba goldens) benchmark",
        "",
        f"Machine: {os.cpu_count()} cores; anchor = 4 numpy 768x768 float64 matmuls, median of 5, "
        f"{anchor * 1e3:.1f} ms (before {anchor0 * 1e3:.1f} ms, after {anchor1 * 1e3:.1f} ms).",
        "Figures in seconds and as multiples of the anchor (x anchor). Other helpers were using the "
        "machine at the same time, so expect 2x swings.",
        "",
        f"## `python -m reference render --all` (llvm_ad_rgb), {len(llvm)} fixtures",
        "",
        f"- wall time (process start to end, incl. Mitsuba import): **{wall_llvm:.1f} s** "
        f"({wall_llvm / anchor:.0f} x anchor); golden size written: {size / 2 ** 20:.1f} MiB",
        "- summed per pass: " + ", ".join(f"{k} {sums[k]:.1f} s ({sums[k] / anchor:.0f} x)" for k in passes),
        "",
        "| fixture | build | gbuffer | book | pbr |",
        "| --- | --- | --- | --- | --- |",
    ]
    for name, r in sorted(llvm.items(), key=lambda kv: -sum(kv[1].values()))[:12]:
        lines.append(f"| {name} | " + " | ".join(f"{r[k]:.2f}" if k in r else "-" for k in passes) + " |")
    lines += ["", "(the 12 slowest fixtures; seconds)", "",
              f"## scalar_rgb fallback on {len(scalar)} fixtures (per-ray Python loops)", "",
              f"- wall time: {wall_scalar:.1f} s ({wall_scalar / anchor:.0f} x anchor)", "",
              "| fixture | pass | scalar s | llvm s | scalar / llvm |", "| --- | --- | --- | --- | --- |"]
    for name, r in scalar.items():
        for k in passes[1:]:
            if k in r and k in llvm.get(name, {}):
                lines.append(f"| {name} | {k} | {r[k]:.2f} | {llvm[name][k]:.2f} | "
                             f"{r[k] / max(llvm[name][k], 1e-3):.0f} |")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
