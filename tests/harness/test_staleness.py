"""A stale golden names its reason: the fixture bytes changed (scene_sha256), or the unchanged
fixture now loads to different arrays (scene_content_sha256, e.g. new tessellation code).
``reference.goldens.golden_state`` is the one rule, for the harness (one pass) and for
``python -m reference render --missing / --stale`` (``golden_status``)."""
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from impl.scene import load_scene
from impl.scene.results import GBUFFER_CHANNELS
from reference.goldens import (Golden, GoldenState, golden_state, golden_status, scene_content_sha256,
                              write_golden_folder)
from reference.harness.plugin import pbr_sampling


def golden(meta, **images):
    """A golden of ch15_sphere_lit with ``meta`` and its gbuffer and book images (or ``images``)."""
    images = {"gbuffer": {"depth": np.ones((2, 2), np.float32)}, "book": np.zeros((2, 2, 3), np.float32)} | images
    return Golden(name="x", path=Path("golden/x"), meta=meta, **images)


def reason(scene, g):
    state = golden_state(scene, g)
    return "" if state.status in ("ok", "unhashed") else state.reason


def test_stale_reasons(scenes_dir):
    scene = load_scene(scenes_dir / "ch15_sphere_lit.toml")
    content = scene_content_sha256(scene)
    assert reason(scene, golden({"scene_sha256": scene.sha256, "scene_content_sha256": content})) == ""
    assert reason(scene, golden({"scene_sha256": scene.sha256})) == ""     # older goldens
    assert "fixture or a mesh/texture" in reason(scene, golden({"scene_sha256": "0" * 64}))
    stale = reason(scene, golden({"scene_sha256": scene.sha256, "scene_content_sha256": "f" * 64}))
    assert "fixture is unchanged but loads to different arrays" in stale


def test_golden_state_checks_in_order_and_golden_status_maps_it(scenes_dir, tmp_path):
    """missing (no meta.json) before incomplete (an image of a checked pass absent) before stale
    before unhashed (a golden older than the content hash); the harness checks one pass, the
    CLI every pass of the scene and re-renders all but ok and missing."""
    scene = load_scene(scenes_dir / "ch15_sphere_lit.toml")
    fresh = {"scene_sha256": scene.sha256, "scene_content_sha256": scene_content_sha256(scene)}
    assert golden_state(scene, golden({}, book=None)) == GoldenState("missing", "golden/x/meta.json not found")
    assert golden_state(scene, golden({"scene_sha256": "0" * 64}, book=None)) == \
        GoldenState("incomplete", "golden/x: no book.exr")
    assert golden_state(scene, golden(fresh, book=None), ["gbuffer"]).status == "ok"   # one pass checked
    assert golden_state(scene, golden({"scene_sha256": "0" * 64})).status == "stale"
    assert golden_state(scene, golden({"scene_sha256": scene.sha256})).status == "unhashed"
    assert golden_state(scene, golden(fresh)) == GoldenState("ok")
    pbr = SimpleNamespace(**{**scene.__dict__, "pbr": object()})       # a [pbr] scene needs pbr.exr too
    assert golden_state(pbr, golden(fresh)).reason == "golden/x: no pbr.exr, pbr_variance.exr"
    assert [GoldenState(s).needs_render for s in ("ok", "missing", "incomplete", "stale", "unhashed")] == \
        [False, False, True, True, True]
    # golden_status reads the folder: missing, ok, then stale for an absent or unreadable image
    assert golden_status(scene, tmp_path) == "missing"
    gbuffer = {name: np.zeros((2, 2, len(ch.components)) if ch.components else (2, 2), ch.dtype)
               for name, ch in GBUFFER_CHANNELS.items()}
    (tmp_path / scene.name).mkdir()
    write_golden_folder(tmp_path / scene.name, gbuffer=gbuffer, book=np.zeros((2, 2, 3), np.float32),
                        meta=fresh, preview=np.zeros((2, 2, 3), np.uint8))
    assert golden_status(scene, tmp_path) == "ok"
    (tmp_path / scene.name / "book.exr").write_bytes(b"not an EXR")
    assert golden_status(scene, tmp_path) == "stale"
    (tmp_path / scene.name / "book.exr").unlink()
    assert golden_status(scene, tmp_path) == "stale"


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
