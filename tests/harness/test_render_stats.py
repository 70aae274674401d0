"""The rendering / culling statistics of a real chapter 16 scene (issue 7): the real plugin,
loader and renderer run on a copy of ``tests/scenes/ch16_apartment_portals.toml`` and its
golden inside pytester; results.json, the scene page and the index must show what
``impl.visibility.select_objects`` selected (rooms rendered, objects culled), computed here
independently of the harness."""
import json
import shutil
import textwrap
from pathlib import Path

import pytest

# pytester's in-process runs drop modules first imported inside them; re-importing a
# nanobind extension (OpenImageIO) or a numba module in one process breaks it, so import
# (and, for numba's lazy imports, run) everything the real plugin run needs first.
import flip_evaluator  # noqa: F401
import jinja2  # noqa: F401
import OpenImageIO  # noqa: F401
import scipy.special  # noqa: F401
import skimage.metrics  # noqa: F401
import impl.render  # noqa: F401
import reference.goldens  # noqa: F401
from impl.scene import load_scene
from impl.visibility import select_objects

pytest_plugins = ["pytester"]

REPO = Path(__file__).resolve().parents[2]
NAME = "ch16_apartment_portals"


def test_real_ch16_portal_scene_page_shows_the_rooms_rendered(pytester):
    fixture = REPO / "tests" / "scenes" / f"{NAME}.toml"
    if not (REPO / "golden" / NAME / "meta.json").is_file():
        pytest.fail(f"golden/{NAME} is missing: run python -m reference render {NAME}")
    pytester.makefile(".ini", pytest=textwrap.dedent("""
        [pytest]
        harness_scenes_dir = scenes
        harness_golden_dir = golden
    """))
    pytester.makepyfile(conftest='pytest_plugins = ["reference.harness.plugin"]')
    (pytester.path / "scenes").mkdir()
    shutil.copy(fixture, pytester.path / "scenes")             # self-contained (inline boxes)
    shutil.copytree(REPO / "golden" / NAME, pytester.path / "golden" / NAME)

    scene = load_scene(fixture, root=fixture.parent)
    expected = select_objects(scene).stats
    impl.render.render(scene)      # first use here: numba's lazily imported modules stay loaded

    pytester.runpytest_inprocess("-k", NAME)                   # pass or fail: both render
    data = json.loads((pytester.path / "reports" / "results.json").read_text())
    assert {r["pass"] for r in data["comparisons"]} == {"gbuffer", "book"}
    assert expected["rooms_rendered"][0] == "bedroom1" and "hallway" in expected["rooms_rendered"]
    assert "kitchen" not in expected["rooms_rendered"]         # behind walls, two portals away
    render = data["scenes"][NAME]["render"]
    vis = render["visibility"]
    assert vis["method"] == "portals"
    for key in ("viewer_room", "rooms_rendered", "rooms_considered", "rooms_untouched",
                "objects_selected", "triangles_selected", "objects_total", "triangles_total"):
        assert vis[key] == expected[key], key
    assert render["objects_submitted"] == expected["objects_selected"] < len(scene.objects)
    assert render["objects_total"] == len(scene.objects)
    assert render["triangles_total"] == sum(len(o.indices) for o in scene.objects)
    assert 0 < render["triangles_drawn"] <= render["triangles_submitted"]

    page = (pytester.path / "reports" / "scenes" / f"{NAME}.html").read_text()
    section = page[page.index('id="rendering"'):page.index("Golden provenance")]
    assert f"<td>rooms_rendered</td><td>{', '.join(expected['rooms_rendered'])}</td>" in section
    assert f"<td>rooms_untouched</td><td>{', '.join(expected['rooms_untouched'])}</td>" in section
    assert f"{expected['objects_selected']} / {len(scene.objects)}" in section
    culled = len(scene.objects) - expected["objects_selected"]
    index = (pytester.path / "reports" / "index.html").read_text()
    assert index.count(f">culled {culled}/{len(scene.objects)} objects</a>") == 2
