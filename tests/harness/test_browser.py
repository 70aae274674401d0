"""Real-browser check of the report: headless Chromium (driven over the DevTools protocol,
tests/chromium.py) opens the index and a scene page from the file system (offline) at
a laptop's 1366 x 768. The pages' own self-check script reports whether every image loaded
(document.title); the index must fit the screen's width, show the failures first and in the
first screen, open a scene's passes on a click (their lazy thumbnails then load), and work
without JavaScript. The reports are synthetic (tests/synthetic_report.py), so this
test does not depend on test order; a screenshot goes into the session's report folder
(reports/browser-check.png)."""
import re
import shutil

import pytest

from chromium import BrowserError, Chromium
import synthetic_report

WIDTH, HEIGHT = 1366, 768
ROWS = """Array.from(document.querySelectorAll('details.scene')).map(d => {
  const r = d.getBoundingClientRect();
  return {scene: d.dataset.scene, group: +d.dataset.group, top: r.top, bottom: r.bottom,
          shown: getComputedStyle(d).display !== 'none', open: d.open,
          text: d.querySelector('summary').innerText}; })"""
ARROW = "getComputedStyle(document.querySelector('#scenes-head button'), '::after').content"
WIDTHS = "[document.documentElement.scrollWidth, document.documentElement.clientWidth]"


@pytest.fixture
def browser():
    try:
        b = Chromium(WIDTH, HEIGHT)
    except BrowserError as exc:
        pytest.fail(f"{exc} (the report's browser check needs it)")
    with b:
        yield b


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser") / "report"
    synthetic_report.build(out, 40)            # 4 failing scenes (2 new), 1 without a golden
    return out


def fits(browser) -> None:
    scroll, client = browser.js(WIDTHS)
    assert scroll <= WIDTH and scroll <= client, f"horizontal scrolling: {scroll} px wide in a {client} px view"


def open_row(browser, scene: str) -> None:
    """Click a scene's row (on its worst-gate cell, not on the link), as a user would."""
    box = browser.js(f"(() => {{ const r = document.querySelector('details.scene[data-scene=\"{scene}\"] "
                     f"summary .gate').getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()")
    browser.click(*box)
    browser.until(f"document.querySelector('details.scene[data-scene=\"{scene}\"]').open")
    browser.settle(0.2)


def test_the_index_answers_what_failed_how_badly_since_when_in_the_first_screen(browser, report_dir,
                                                                                 golden_report_dir, tmp_path):
    browser.load((report_dir / "index.html").as_uri())
    browser.settle(0.5)
    assert re.search(r"\[images-ok \d+ lazy-waiting \d+\]$", browser.js("document.title")), browser.js("document.title")
    fits(browser)
    rows = browser.js(ROWS)
    assert len(rows) == 40
    assert [r["group"] for r in rows] == sorted(r["group"] for r in rows)        # failures first
    failing = [r for r in rows if r["group"] == 0]
    assert [r["scene"] for r in failing] == ["scene_00007", "scene_00037", "scene_00017", "scene_00027"]
    assert all(r["bottom"] <= HEIGHT for r in failing), failing                   # the first screen
    worse, bad = failing[0]["text"], failing[2]["text"]                           # worst first
    assert re.search(r"book mean_abs_error 0\.2 / 0\.0002 \(1,000×\)", worse), worse
    assert "new failure" in worse and "failing since 2026-12-10 09:00:00" in failing[1]["text"]
    assert re.search(r"over_tolerance_fraction 1 / 0\.002 \(500×\)", bad), bad
    # the first screen's thumbnails load; the rest wait (lazy)
    browser.until("Array.from(document.querySelectorAll('img.mini')).filter(i => i.getBoundingClientRect().top < "
                  "innerHeight).every(i => i.complete && i.naturalWidth > 0)")
    loaded = browser.js("Array.from(document.images).filter(i => i.complete && i.naturalWidth).length")
    assert 8 <= loaded < browser.js("document.images.length") / 4

    # the details are one click away: the passes open, fit the width, and their thumbnails load
    open_row(browser, "scene_00007")
    state = browser.js("""(() => { const d = document.querySelector('details.scene[data-scene="scene_00007"]');
      const t = d.querySelector('table.passes').getBoundingClientRect();
      return {open: d.open, height: t.height, bottom: t.bottom,
              rows: Array.from(d.querySelectorAll('tr.row')).map(r => r.dataset.status + ' ' + r.innerText.replace(/\\s+/g, ' ')),
              pics: Array.from(d.querySelectorAll('img.thumb')).map(i => i.complete && i.naturalWidth > 0)}; })()""")
    assert state["open"] and state["height"] > 100 and state["bottom"] <= HEIGHT, state
    assert [r.split()[0] for r in state["rows"]] == ["pass", "fail"]
    assert "newly failing" in state["rows"][1] and "mean_abs_error: 0.2 ≤ 0.0002" in state["rows"][1]
    assert len(state["pics"]) == 6
    browser.until("Array.from(document.querySelectorAll('details.scene[data-scene=scene_00007] img.thumb'))"
                  ".every(i => i.complete && i.naturalWidth > 0)")
    fits(browser)
    assert "images-broken" not in browser.js("document.title")
    shot = tmp_path / "shot.png"
    browser.screenshot(shot)
    assert shot.stat().st_size > 10_000
    golden_report_dir.mkdir(parents=True, exist_ok=True)
    shutil.copy(shot, golden_report_dir / "browser-check.png")

    # sorting by a column header, and the failures-only view of index.html#failures
    assert browser.js(ARROW) != "none"
    browser.js("document.querySelector('#scenes-head button[data-key=scene]').click()")
    names = [r["scene"] for r in browser.js(ROWS)]
    assert names == sorted(names)
    browser.load("about:blank")
    browser.load((report_dir / "index.html").as_uri() + "#failures")
    rows = browser.js(ROWS)
    assert browser.js("document.getElementById('failures-only').checked")
    assert [r["scene"] for r in rows if r["shown"]] == [r["scene"] for r in rows if r["group"] < 2]


def test_the_index_works_without_javascript(browser, report_dir):
    browser.scripts(False)
    browser.load((report_dir / "index.html").as_uri())
    fits(browser)
    assert browser.js(ARROW) == "none"                   # no sort arrows where sorting cannot work
    rows = browser.js(ROWS)
    assert [r["group"] for r in rows] == sorted(r["group"] for r in rows) and rows[0]["bottom"] <= HEIGHT
    open_row(browser, "scene_00017")
    assert browser.js("document.querySelector('details.scene[data-scene=scene_00017]').open")
    box = browser.js("(() => { const r = document.getElementById('failures-only').getBoundingClientRect(); "
                     "return [r.x + r.width / 2, r.y + r.height / 2]; })()")
    browser.click(*box)                                  # the filter is CSS: no script needed
    browser.settle(0.2)
    rows = browser.js(ROWS)
    assert [r["scene"] for r in rows if r["shown"]] == [r["scene"] for r in rows if r["group"] < 2]
    browser.load("about:blank")
    browser.load((report_dir / "index.html").as_uri() + "#failures")     # the link, too
    rows = browser.js(ROWS)
    assert [r["scene"] for r in rows if r["shown"]] == [r["scene"] for r in rows if r["group"] < 2]


def test_a_scene_page_opens_with_every_panel(browser, report_dir):
    browser.load((report_dir / "scenes" / "scene_00007.html").as_uri())
    title = browser.js("document.title")
    assert "book fail" in title and re.search(r"\[images-ok \d+\]$", title), title
    assert browser.js("document.querySelectorAll('.panel').length") >= 2 * 6
    assert browser.js("document.body.innerText").count("flicker") == 2


def test_a_missing_image_is_reported_by_the_page(browser, tmp_path):
    out = tmp_path / "report"
    synthetic_report.build(out, 12)
    (out / "img" / "scene_00007" / "book-impl.png").unlink()     # the first row's thumbnail
    (out / "img" / "scene_00000" / "gbuffer-diff.png").unlink()  # inside a closed row: lazy
    browser.load((out / "index.html").as_uri())
    browser.until("document.title.includes('[images-broken 1/')")
    banner = browser.js("document.getElementById('broken-banner').innerText")
    assert "failed to load" in banner and "scene_00007/book-impl.png" in banner
    open_row(browser, "scene_00000")                               # its lazy pictures load now
    browser.until("document.title.includes('[images-broken 2/')")
    assert "scene_00000/gbuffer-diff.png" in browser.js("document.getElementById('broken-banner').innerText")
