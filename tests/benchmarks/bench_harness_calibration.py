"""Threshold calibration of the harness policies (not collected by pytest).

    python tests/benchmarks/bench_harness_calibration.py [--golden-dir golden]

1. Every fixture in tests/scenes against its golden: for each gate, the worst value over the
   canonical set (what the defaults must accept, with margin).
2. The negative controls of tests/harness/test_negative_controls.py: for each control and
   pass, the gate that rejects it most clearly and by how much (what the defaults must reject).
Prints markdown tables for tests/benchmarks/results/harness.md.
"""
from __future__ import annotations

import argparse
import math
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))        # a script: tests/builders.py

from impl.render import render  # noqa: E402
from impl.scene import list_fixtures, load_scene  # noqa: E402
from reference.goldens import read_golden  # noqa: E402
from reference.harness import options  # noqa: E402
from reference.harness.compare import compare_pass  # noqa: E402
from reference.goldens import golden_state  # noqa: E402
from reference.harness.plugin import pbr_sampling  # noqa: E402
from builders import CASES, CONTROLS  # noqa: E402


def compare_all(scene, golden, impl, passes):
    spp, dof = pbr_sampling(golden.meta)
    return {p: compare_pass(p, options.resolve(scene.compare, p), impl, golden, ssaa=scene.image.ssaa,
                            spp=spp, dof=dof, flip=False, scene=scene) for p in passes}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--golden-dir", default=str(ROOT / "golden"))
    args = ap.parse_args()
    worst = defaultdict(lambda: (None, ""))
    for path in list_fixtures(ROOT / "tests" / "scenes"):
        scene = load_scene(path)
        golden = read_golden(scene.name, root=args.golden_dir)
        if golden_state(scene, golden).status != "ok":
            print(f"(no fresh golden for {scene.name}: skipped)")
            continue
        passes = options.active_passes(scene.compare, scene.pbr is not None)
        for p, comp in compare_all(scene, golden, render(scene), passes).items():
            for g in comp.gates:
                key = (p, g["metric"], g["bound"], g["threshold"])
                v, _ = worst[key]
                if v is None or (g["value"] > v if g["bound"] == "max" else g["value"] < v):
                    worst[key] = (g["value"], scene.name)
    print("\n| pass | gate | threshold | worst on the canonical set | scene | headroom |")
    print("|---|---|---|---|---|---|")
    for (p, metric, bound, thr), (v, name) in sorted(worst.items()):
        gate = next(g for g in options.resolve({}, p).gates if g.metric == metric)
        op = "<=" if bound == "max" else ">="
        print(f"| {p} | {metric} | {op} {thr:.3g} | {v:.3g} | {name} | {gate.headroom(v):.2f} |")

    print("\n| fixture | control | pass | strongest rejecting gate: value vs threshold |")
    print("|---|---|---|---|")
    for name, controls in CASES.items():
        scene = load_scene(ROOT / "tests" / "scenes" / f"{name}.toml")
        golden = read_golden(name, root=args.golden_dir)
        for control, passes in controls.items():
            for p, comp in compare_all(scene, golden, render(CONTROLS[control](scene)), passes).items():
                failing = [g for g in comp.gates if not g["passed"]]
                if not failing:
                    print(f"| {name} | {control} | {p} | **ACCEPTED** |")
                    continue
                g = min(failing, key=lambda g: g["headroom"])
                ratio = g["value"] / g["threshold"] if g["threshold"] else math.inf
                print(f"| {name} | {control} | {p} | {g['metric']} = {g['value']:.3g} vs "
                      f"{g['threshold']:.3g} ({ratio:.3g}x; {len(failing)} gates fail) |")


if __name__ == "__main__":
    main()
