"""Issue 11 (6): a fixture nested 5000 deep used to raise RecursionError while the harness
collected it, which stopped the whole session ("comparisons: none"). Now it is one scene with a
clear error and every other scene is still compared."""
import json
import textwrap

# pytester's in-process runs drop modules first imported inside them; re-importing a
# nanobind extension (OpenImageIO) in one process aborts it, so import them here, once.
import flip_evaluator  # noqa: F401
import jinja2  # noqa: F401
import OpenImageIO  # noqa: F401
import scipy.special  # noqa: F401
import skimage.metrics  # noqa: F401

from builders import fixture_toml

pytest_plugins = ["pytester"]

GOOD = fixture_toml(image={"width": 16, "height": 12}, camera={"position": [0, 0, -5], "target": [0, 0, 0]},
                   objects=[{"mesh": "box"}])


def test_a_deeply_nested_fixture_is_one_error_not_a_stopped_session(pytester):
    pytester.makefile(".ini", pytest=textwrap.dedent("""
        [pytest]
        harness_scenes_dir = scenes
    """))
    pytester.makepyfile(conftest='pytest_plugins = ["reference.harness.plugin"]')
    scenes = pytester.path / "scenes"
    scenes.mkdir()
    (scenes / "good.toml").write_text(GOOD)
    (scenes / "deep.toml").write_text(GOOD + "params = {size = " + "[" * 5000 + "]" * 5000 + "}\n")
    res = pytester.runpytest_inprocess("-p", "no:cacheprovider")
    assert "RecursionError" not in res.stdout.str()
    data = json.loads((pytester.path / "reports" / "results.json").read_text())
    by_scene = {}
    for row in data["comparisons"]:
        by_scene.setdefault(row["scene"], []).append(row)
    assert set(by_scene) == {"good", "deep"}, by_scene.keys()
    deep = " ".join(str(r.get("message", "")) for r in by_scene["deep"])
    assert "nested at most 64 deep" in deep, by_scene["deep"]
    assert all(r["status"] != "error" for r in by_scene["good"]), by_scene["good"]
