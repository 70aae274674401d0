"""Synthetic harness reports of any size, for the browser test and the index benchmark.

A few real comparisons (``compare_pass`` on small generated images: a passing and a failing
book pass, a passing G-buffer pass) are the prototypes; scene k gets a copy of one of them,
its own image files (hard links of the prototype's, so every thumbnail has its own URL, as in a
real report) and a run history in which some scenes failed before, so the index has new
failures, old failures and passes. ``build`` writes the report with ``report.write_report``,
the harness's own writer.
"""
from __future__ import annotations

import copy
import os
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from reference.harness import history, options, report
from reference.harness.compare import compare_pass
from reference.harness.records import GoldenRecord, SceneFacts

H, W = 48, 64


def _prototypes(out: Path) -> dict[str, list[GoldenRecord]]:
    """kind -> the records of one scene's gbuffer and book passes (images under img/_kind/)."""
    rng = np.random.default_rng(3)
    y, x = np.mgrid[0:H, 0:W]
    obj = ((x - 32) ** 2 + (y - 24) ** 2 < 300).astype(np.int32)
    n = np.zeros((H, W, 3), np.float32); n[..., 2] = -obj
    gb = {"depth": np.where(obj > 0, 4.0, np.inf).astype(np.float32), "normal": n, "geo_normal": n,
          "uv": np.zeros((H, W, 2), np.float32), "object_id": obj,
          "triangle_id": obj - 1, "albedo": np.full((H, W, 3), 0.5, np.float32) * obj[..., None]}
    protos = {}
    for kind, shift in (("ok", 0.0), ("bad", 0.05), ("worse", 0.2)):
        golden_img = rng.uniform(0.1, 0.9, (H, W, 3))
        golden = SimpleNamespace(book=golden_img, gbuffer=gb)
        impl = SimpleNamespace(color=golden_img + shift, gbuffer=gb)
        recs = []
        for pass_name in ("gbuffer", "book"):
            comp = compare_pass(pass_name, options.resolve({}, pass_name), impl, golden)
            imgs, scale = report.write_comparison_images(comp, out, f"_{kind}", pass_name)
            recs.append(GoldenRecord(scene=f"_{kind}", pass_name=pass_name, status=comp.status, chapter=15,
                                     metrics=comp.metrics, gates=comp.gates, images=imgs, diff_scale=scale,
                                     near_threshold=comp.near_threshold))
        protos[kind] = recs
    return protos


def _link(src: Path, dst: Path) -> None:
    try:
        os.link(src, dst)
    except OSError:
        shutil.copyfile(src, dst)


def scene_kind(k: int) -> str:
    """Scene k's prototype: every 10th scene fails (every 30th badly), every 37th has no golden."""
    if k % 37 == 36:
        return "missing"
    if k % 10 == 7:
        return "worse" if k % 30 == 7 else "bad"
    return "ok"


def build(out: Path, n_scenes: int, history_runs: int = 3) -> list[GoldenRecord]:
    """Write a report of ``n_scenes`` scenes (two passes each) into ``out``; returns the records.
    Scenes whose number is a multiple of 20 (among the failing ones) fail for the first time in
    this run; the other failing ones failed in every earlier run."""
    out.mkdir(parents=True, exist_ok=True)
    protos = _prototypes(out)
    records, scenes = [], {}
    for k in range(n_scenes):
        name, kind = f"scene_{k:05d}", scene_kind(k)
        if kind == "missing":
            records.append(GoldenRecord(scene=name, pass_name="book", status="missing", chapter=15,
                                        message=f"no golden for {name}: run python -m reference render {name}"))
        else:
            (out / "img" / name).mkdir(parents=True, exist_ok=True)
            for proto in protos[kind]:
                r = copy.deepcopy(proto)
                r.scene = name
                for img_kind, rel in proto.images.items():
                    r.images[img_kind] = rel.replace(f"img/_{kind}/", f"img/{name}/")
                    _link(out / rel, out / r.images[img_kind])
                records.append(r)
        scenes[name] = SceneFacts(name, fixture=f"tests/scenes/{name}.toml", fixture_text="[image]\nwidth = 64\n",
                                  golden_meta={"spp": 16}, description="synthetic", chapter=15)
    for kind in protos:
        shutil.rmtree(out / "img" / f"_{kind}")
    runs = []
    for t in range(history_runs):
        verdicts = {}
        for r in records:
            k = int(r.scene.split("_")[1])
            was = r.status if r.status != "fail" or k % 20 != 7 else "pass"
            verdicts[f"{r.scene}/{r.pass_name}"] = {"status": was, "gates": {}}
        runs.append({"time": f"2026-12-1{t} 09:00:00", "commit": None, "verdicts": verdicts})
    history.annotate(records, runs)
    report.write_report(out, records, [], {"finished": "now", "workers": 1, "timings": {}, "notes": [],
                                           "history": {"runs": len(runs), "note": "",
                                                       "previous": runs[-1]["time"] if runs else None}},
                        scenes)
    return records
