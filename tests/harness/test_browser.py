"""Real-browser check of the report: headless Chromium opens index.html and a scene page from
the file system (offline), the pages' own self-check script reports whether every image
loaded (document.title, read via --dump-dom), and the table has the expected rows. The report
is built from synthetic comparisons so this test does not depend on test order; a screenshot
of it goes into the session's report folder (reports/browser-check.png)."""
import re
import shutil
import subprocess
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from reference.harness import options, report
from reference.harness.compare import compare_pass

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]


def chromium(tmp_path: Path, *args: str) -> str:
    if not Path(CHROMIUM).exists():
        pytest.fail(f"{CHROMIUM} not found: install Debian's chromium (see .ci/run) for the report check")
    profile = tmp_path / "profile"
    profile.mkdir(exist_ok=True)
    run = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    return run.stdout


def synthetic_report(out: Path) -> list[dict]:
    rng = np.random.default_rng(3)
    h, w = 48, 64
    y, x = np.mgrid[0:h, 0:w]
    obj = ((x - 32) ** 2 + (y - 24) ** 2 < 300).astype(np.int32)
    n = np.zeros((h, w, 3), np.float32); n[..., 2] = -obj
    gb = {"depth": np.where(obj > 0, 4.0, np.inf).astype(np.float32), "normal": n, "geo_normal": n,
          "uv": np.zeros((h, w, 2), np.float32), "object_id": obj,
          "triangle_id": obj - 1, "albedo": np.full((h, w, 3), 0.5, np.float32) * obj[..., None]}
    records = []
    for scene, shift in (("sphere_ok", 0.0), ("sphere_bad", 0.05)):
        golden_img = rng.uniform(0.1, 0.9, (h, w, 3))
        golden = SimpleNamespace(book=golden_img, gbuffer=gb)
        impl = SimpleNamespace(color=golden_img + shift, gbuffer=gb)
        for pass_name in ("gbuffer", "book"):
            comp = compare_pass(pass_name, options.resolve({}, pass_name), impl, golden)
            imgs, scale = report.write_comparison_images(comp, out, scene, pass_name)
            records.append({"scene": scene, "pass": pass_name, "status": comp.status, "chapter": 15,
                            "message": "", "metrics": comp.metrics, "gates": comp.gates,
                            "params": {}, "images": imgs, "diff_scale": scale,
                            "near_threshold": comp.near_threshold})
    scenes = {s: {"fixture": f"tests/scenes/{s}.toml", "fixture_text": "[image]\nwidth = 64\n",
                  "golden_meta": {"spp": 16}, "description": "synthetic", "chapter": 15}
              for s in ("sphere_ok", "sphere_bad")}
    report.write_report(out, records, [], {"finished": "now", "workers": 1, "timings": {}, "notes": []},
                        scenes)
    return records


def title(dom: str) -> str:
    return re.search(r"<title>(.*?)</title>", dom, re.S).group(1)


def test_report_opens_offline_in_chromium(tmp_path, golden_report_dir):
    out = tmp_path / "report"
    records = synthetic_report(out)
    index = chromium(tmp_path, "--virtual-time-budget=5000", "--dump-dom", (out / "index.html").as_uri())
    n_thumbs = 3 * len(records)
    assert f"[images-ok {n_thumbs}]" in title(index), title(index)
    assert index.count('class="row"') == len(records)
    assert 'data-status="fail"' in index and 'data-status="pass"' in index

    page = chromium(tmp_path, "--virtual-time-budget=5000", "--dump-dom",
                    (out / "scenes" / "sphere_bad.html").as_uri())
    assert "[images-ok " in title(page) and "book fail" in title(page)
    assert page.count('class="panel"') >= 2 * 6 and "flicker" in page

    # the failures-only view hides every passing row
    failures = chromium(tmp_path, "--virtual-time-budget=5000", "--dump-dom",
                        (out / "index.html").as_uri() + "#failures")
    rows = re.findall(r'<tr class="row" data-status="(\w+)"[^>]*?(style="display: none;")?>', failures)
    assert rows and all((st == "pass") == bool(hidden) for st, hidden in rows)

    shot = tmp_path / "shot.png"
    chromium(tmp_path, "--window-size=1400,1000", f"--screenshot={shot}", (out / "index.html").as_uri())
    assert shot.stat().st_size > 10_000
    golden_report_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy(shot, golden_report_dir / "browser-check.png")


def test_a_missing_image_is_reported_by_the_page(tmp_path):
    out = tmp_path / "report"
    synthetic_report(out)
    (out / "img" / "sphere_ok" / "book-diff.png").unlink()
    index = chromium(tmp_path, "--virtual-time-budget=5000", "--dump-dom", (out / "index.html").as_uri())
    assert "images-broken 1/" in title(index)
    assert "failed to load" in index
