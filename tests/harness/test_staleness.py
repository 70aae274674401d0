"""A stale golden names its reason: the fixture bytes changed (scene_sha256), or the unchanged
fixture now loads to different arrays (scene_content_sha256, e.g. new tessellation code)."""
from types import SimpleNamespace

from impl.scene import load_scene
from reference.goldens import scene_content_sha256
from reference.harness.plugin import pbr_sampling, stale_reason


def golden(meta):
    return SimpleNamespace(meta=meta, path="golden/x")


def test_stale_reasons(scenes_dir):
    scene = load_scene(scenes_dir / "ch15_sphere_lit.toml")
    content = scene_content_sha256(scene)
    assert stale_reason(scene, golden({"scene_sha256": scene.sha256, "scene_content_sha256": content})) == ""
    assert stale_reason(scene, golden({"scene_sha256": scene.sha256})) == ""     # older goldens
    assert "fixture or a mesh/texture" in stale_reason(scene, golden({"scene_sha256": "0" * 64}))
    reason = stale_reason(scene, golden({"scene_sha256": scene.sha256, "scene_content_sha256": "f" * 64}))
    assert "fixture is unchanged but loads to different arrays" in reason


def test_pbr_sampling_from_meta():
    assert pbr_sampling({"spp": 1, "pbr": {"spp": 256, "images": 16}}) == (256, 15)
    assert pbr_sampling({"spp": 64}) == (64, None)
