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


def test_content_hash_ignores_cpu_ulps_but_sees_real_changes(scenes_dir):
    """numpy's SIMD sin/cos/arctan2 differ in the last bits between CPUs (AVX-512 or not), so
    the same fixture tessellates to arrays a few ulps apart: the content hash must not change
    (else every golden with a sphere is "stale" on another machine), while a real change of
    1e-5 relative in one vertex must change it."""
    import dataclasses

    import numpy as np

    scene = load_scene(scenes_dir / "ch15_sphere_lit.toml")
    base = scene_content_sha256(scene)

    def with_positions(scene, fn):
        obj = dataclasses.replace(scene.objects[0], positions=fn(scene.objects[0].positions.copy()))
        return dataclasses.replace(scene, objects=(obj,) + tuple(scene.objects[1:]))

    def ulps(p):
        k = np.arange(p.size).reshape(p.shape) % 7 - 3                # -3 .. +3 ulps, every value
        return p + k * np.spacing(p)

    def real_change(p):
        p[5, 1] *= 1 + 1e-5
        return p

    assert scene_content_sha256(with_positions(scene, ulps)) == base
    assert scene_content_sha256(with_positions(scene, real_change)) != base


def test_a_field_hashed_unless_default_keeps_old_goldens_fresh(scenes_dir):
    """A field added with HASHED_UNLESS_DEFAULT (material.blend) is left out of the content
    hash at its default, so a dataclass that gained it hashes as before; a value other than the
    default changes the hash (a golden rendered with blend = "add" is stale after "multiply")."""
    import dataclasses

    from impl.scene.model import HASHED_UNLESS_DEFAULT

    @dataclasses.dataclass
    class Before:
        opacity: float

    @dataclasses.dataclass
    class After:
        opacity: float
        blend: str = dataclasses.field(default="alpha", metadata=HASHED_UNLESS_DEFAULT)

    assert scene_content_sha256(After(0.5)) == scene_content_sha256(Before(0.5))
    assert scene_content_sha256(After(0.5, "add")) != scene_content_sha256(Before(0.5))
    scene = load_scene(scenes_dir / "ch15_blend_modes.toml")
    k = next(i for i, o in enumerate(scene.objects) if o.material.blend == "add")
    obj = scene.objects[k]
    other = dataclasses.replace(obj, material=dataclasses.replace(obj.material, blend="multiply"))
    changed = dataclasses.replace(scene, objects=scene.objects[:k] + (other,) + scene.objects[k + 1:])
    assert scene_content_sha256(changed) != scene_content_sha256(scene)
