"""How many pixels the tie rule excuses, per gate, over every fixture (not collected by pytest).

    python tests/benchmarks/tie_census.py [--golden-dir golden]

For each fixture with a fresh golden: impl renders it, reference.harness.ties finds the ties
exactly as the harness does (compare.pass_ties), and each gate gets the number of tie pixels
that would have counted against it without the rule. Prints a markdown table (fixtures with
no excused pixel are summed in the last rows only).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]

from impl.render import render  # noqa: E402
from impl.scene import list_fixtures, load_scene  # noqa: E402
from reference.goldens import read_golden  # noqa: E402
from reference.harness import options  # noqa: E402
from reference.harness.compare import _angle_deg, pass_ties, stable_mask  # noqa: E402
from reference.goldens import golden_state  # noqa: E402

COLUMNS = ("id_mismatch", "depth_bad", "normal_bad", "uv_bad", "albedo_bad",
           "book max_abs_error_stable", "book over_tolerance", "book mean/ssim")


def census(scene, golden, impl) -> dict[str, int]:
    gp = options.resolve(scene.compare, "gbuffer").params
    bp = options.resolve(scene.compare, "book").params
    t, r = impl.gbuffer, golden.gbuffer
    tie = pass_ties("gbuffer", impl, golden, scene, gbuffer_params=gp).mask
    same_obj = (t["object_id"] == r["object_id"]) & (r["object_id"] > 0)
    f = {k: (np.asarray(t[k], np.float64), np.asarray(r[k], np.float64)) for k in t}
    with np.errstate(invalid="ignore", divide="ignore"):
        bad = {"depth_bad": np.abs(f["depth"][0] - f["depth"][1]) > gp["depth_tolerance"] * np.abs(f["depth"][1]),
               "normal_bad": _angle_deg(*f["normal"]) > gp["normal_tolerance_deg"],
               "uv_bad": np.linalg.norm(f["uv"][0] - f["uv"][1], axis=-1) > gp["uv_tolerance"],
               "albedo_bad": np.max(np.abs(f["albedo"][0] - f["albedo"][1]), -1) > gp["albedo_tolerance"]}
    out = {"id_mismatch": int((tie & (t["object_id"] != r["object_id"])).sum())}
    out.update({k: int((tie & same_obj & v).sum()) for k, v in bad.items()})
    btie = pass_ties("book", impl, golden, scene, scene.image.ssaa).mask
    err = np.max(np.abs(np.asarray(impl.color, np.float64) - golden.book), axis=-1)
    old_stable = stable_mask(t, r, scene.image.ssaa)          # the stable mask without ties
    out["book max_abs_error_stable"] = int((btie & old_stable & (err > 0)).sum())
    out["book over_tolerance"] = int((btie & (err > bp["tolerance"])).sum())
    out["book mean/ssim"] = int((btie & (err > 0)).sum())
    out["pixels"] = int(err.size)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--golden-dir", default=str(ROOT / "golden"))
    args = ap.parse_args()
    rows, skipped = [], []
    for path in list_fixtures(ROOT / "tests" / "scenes"):
        scene = load_scene(path)
        golden = read_golden(scene.name, root=args.golden_dir)
        if golden_state(scene, golden).status != "ok" or golden.gbuffer is None:
            skipped.append(scene.name)
            continue
        rows.append((scene.name, census(scene, golden, render(scene))))
    print("| fixture | pixels | " + " | ".join(COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for name, c in rows:
        if any(c[k] for k in COLUMNS):
            print(f"| {name} | {c['pixels']} | " + " | ".join(str(c[k]) for k in COLUMNS) + " |")
    for label, sel in (("all other fixtures", [c for n, c in rows if not n.startswith("ch15_tie_")]),
                       ("all fixtures", [c for _, c in rows])):
        print(f"| **{label}** ({len(sel)}) | {sum(c['pixels'] for c in sel)} | "
              + " | ".join(str(sum(c[k] for c in sel)) for k in COLUMNS) + " |")
    if skipped:
        print(f"\n(no fresh golden, skipped: {', '.join(skipped)})", file=sys.stderr)


if __name__ == "__main__":
    main()
