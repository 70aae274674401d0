"""Report index benchmark (not collected by pytest): ``python tests/benchmarks/bench_report_index.py``.

Builds synthetic harness reports of 30, 300 and 10,000 scenes (two passes each, one in ten
failing; tests/synthetic_report.py, written by the harness's own ``report.write_report``)
and measures, in the same run and the same headless Chromium (tests/chromium.py, at
1366 x 768), per size:
  * the size of ``index.html`` (the first page) and of all index pages, and the number of
    pictures on the first page;
  * the load time of ``index.html``: from ``Page.navigate`` to the load event (browser already
    running, cache off), and the page's own navigation timing (DOMContentLoaded, load event);
  * the size and load time of ``all-scenes.html`` (every scene by name, one page);
  * the wall of a whole ``chromium --headless --dump-dom index.html`` process (browser start
    included, as the issue measured it).
Every figure is also given as a ratio against the 30-scene anchor of the same run; median of
``--repeat`` loads. Writes tests/benchmarks/results/report_index.md (or ``--out``).

To measure another version of the report writer with the same synthetic reports, put its
checkout first on PYTHONPATH and give ``--out`` a file of your choice, e.g.
``PYTHONPATH=/path/to/old python tests/benchmarks/bench_report_index.py --out OLD_RESULTS``.
"""
from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))     # tests/chromium.py, tests/synthetic_report.py

import chromium  # noqa: E402
import synthetic_report  # noqa: E402

from reference.harness import report  # noqa: E402


def dump_dom_wall(index: Path, profile: Path) -> float:
    """Wall seconds of one whole headless Chromium process that loads the page and prints it."""
    start = time.perf_counter()
    subprocess.run([chromium.CHROMIUM, *chromium.FLAGS, f"--user-data-dir={profile}",
                    "--window-size=1366,768", "--dump-dom", index.as_uri()],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, timeout=900)
    return time.perf_counter() - start


def measure(out: Path, repeat: int, browser: chromium.Chromium, profile: Path) -> dict:
    index = out / "index.html"
    pages = [index] + sorted(out.glob("index-*.html"))
    loads, dcl, load_event = [], [], []
    for _ in range(repeat):
        browser.load("about:blank")
        loads.append(browser.load(index.as_uri()))
        dcl.append(browser.js("performance.getEntriesByType('navigation')[0].domContentLoadedEventEnd") / 1e3)
        load_event.append(browser.js("performance.getEntriesByType('navigation')[0].loadEventEnd") / 1e3)
    pictures = browser.js("document.images.length")
    loaded = browser.js("Array.from(document.images).filter(i => i.complete && i.naturalWidth > 0).length")
    widths = browser.js("[document.documentElement.scrollWidth, document.documentElement.clientWidth]")
    browser.load("about:blank")
    every = out / "all-scenes.html"      # absent in an older report writer's output
    az = statistics.median([browser.load(every.as_uri()) for _ in range(repeat)]) if every.exists() else None
    browser.load("about:blank")
    walls = [dump_dom_wall(index, profile) for _ in range(repeat)]
    return {"index_bytes": index.stat().st_size, "all_bytes": sum(p.stat().st_size for p in pages),
            "pages": len(pages), "pictures": pictures, "loaded": loaded, "scroll_width": widths[0],
            "load": statistics.median(loads), "dcl": statistics.median(dcl),
            "load_event": statistics.median(load_event), "process": statistics.median(walls),
            "az_bytes": every.stat().st_size if every.exists() else None, "az_load": az}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="30,300,10000", help="scene counts, the first is the anchor")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", type=Path, default=ROOT / "tests" / "benchmarks" / "results" / "report_index.md")
    args = ap.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    work = Path(tempfile.mkdtemp(prefix="bench-report-index-"))
    results, build = {}, {}
    try:
        with chromium.Chromium(1366, 768, timeout=900) as browser:
            browser.send("Network.enable")
            browser.send("Network.setCacheDisabled", cacheDisabled=True)
            for n in sizes:
                out = work / f"r{n}"
                t0 = time.perf_counter()
                synthetic_report.build(out, n)
                build[n] = time.perf_counter() - t0
                results[n] = measure(out, args.repeat, browser, work / "profile")
                print(n, {k: round(v, 3) if isinstance(v, float) else v for k, v in results[n].items()},
                      f"build {build[n]:.1f} s", flush=True)
                shutil.rmtree(out, ignore_errors=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    anchor = results[sizes[0]]
    load = os.getloadavg()[0]
    writer = Path(report.__file__).resolve().parent
    writer = (f"this checkout's `{writer.relative_to(ROOT)}`" if writer.is_relative_to(ROOT)
              else "another checkout (first on PYTHONPATH)")
    lines = [
        "# Report index: size and load time in headless Chromium (`bench_report_index.py`)",
        "",
        f"{time.strftime('%Y-%m-%d %H:%M')}, {platform.node()}, load average {load:.1f} at the end; "
        f"report writer: {writer}. Ratios are against the "
        f"{sizes[0]}-scene anchor of this run; times are medians of {args.repeat} loads.",
        "",
        "| scenes | index pages | first page KB (x anchor) | all pages KB | pictures on the first page (loaded at once) "
        "| load, browser running s (x anchor) | DOMContentLoaded s | load event s | whole `chromium --dump-dom` s (x anchor) "
        "| scrollWidth px at 1366 | all-scenes.html KB, load s | writing the report s |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for n in sizes:
        r = results[n]
        az = f"{r['az_bytes'] / 1e3:.0f}, {r['az_load']:.2f}" if r["az_load"] is not None else "-"
        lines.append(
            f"| {n} | {r['pages']} | {r['index_bytes'] / 1e3:.0f} ({r['index_bytes'] / anchor['index_bytes']:.2f}) "
            f"| {r['all_bytes'] / 1e3:.0f} | {r['pictures']} ({r['loaded']}) "
            f"| {r['load']:.2f} ({r['load'] / anchor['load']:.2f}) | {r['dcl']:.2f} | {r['load_event']:.2f} "
            f"| {r['process']:.2f} ({r['process'] / anchor['process']:.2f}) | {r['scroll_width']} "
            f"| {az} | {build[n]:.1f} |")
    lines += ["", "Writing the report includes the synthetic images (hard links), one page per scene and "
              "results.json, each written atomically (fsync'ed), so it is dominated by the file system.", ""]
    text = "\n".join(lines)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
