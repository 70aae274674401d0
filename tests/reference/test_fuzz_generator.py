"""The fuzzer's fixture generator and shrinker (reference/fuzz): no rendering here."""
from __future__ import annotations

import tomllib
from collections import Counter
from pathlib import Path

import pytest

from impl.scene import load_scene
from reference.fuzz.random_fixtures import FEATURES, Options, draw_fixture, fixture_name, to_toml
from reference.fuzz.run import write_assets
from reference.fuzz.shrink import candidates, shrink

SEEDS = range(300)


@pytest.fixture(scope="module")
def assets(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("fuzz-assets")
    write_assets(folder)
    return folder


def _load(doc: dict, folder: Path, name: str):
    path = folder / f"{name}.toml"
    path.write_text(to_toml(doc), encoding="utf-8")
    return load_scene(path, root=folder)


def test_same_seed_same_scenes():
    first = [to_toml(draw_fixture(7, k)) for k in range(20)]
    assert first == [to_toml(draw_fixture(7, k)) for k in range(20)]
    # scene k does not depend on where the run starts or how many scenes it draws
    assert to_toml(draw_fixture(7, 13)) == first[13]
    assert first != [to_toml(draw_fixture(8, k)) for k in range(20)]
    assert len(set(first)) == 20


def test_every_drawn_fixture_loads_and_the_schema_is_covered(assets):
    """300 scenes of seed 0 all load (SceneError would name the generator's mistake), and
    across them every mesh kind, light type, attenuation model, camera key and material
    feature of the fixture schema is drawn at least once."""
    seen = Counter()
    for k in SEEDS:
        doc = draw_fixture(0, k)
        scene = _load(doc, assets, fixture_name(0, k))
        assert scene.objects
        seen.update(f"table:{t}" for t in doc)
        seen.update(f"image:{key}" for key in doc["image"])
        seen.update(f"camera:{key}" for key in doc["camera"])
        seen[f"clip_style:{scene.camera.clip_style}"] += 1
        for obj in doc["objects"]:
            seen[f"mesh:{obj['mesh']}"] += 1
            seen.update(f"object:{key}" for key in obj)
            seen.update(f"material:{key}" for key in obj.get("material", {}))
            seen[f"texture:{obj.get('material', {}).get('texture', '').split(':')[0]}"] += 1
            if any(s < 0 for s in ([obj["scale"]] * 3 if isinstance(obj.get("scale"), float) else obj.get("scale", []))):
                seen["mirrored"] += 1
        for light in doc.get("lights", []):
            seen[f"light:{light['type']}"] += 1
            seen[f"attenuation:{light.get('attenuation', {}).get('model', 'none')}"] += 1
            seen.update(f"light:{key}" for key in light)
        if "fog" in doc:
            seen[f"fog:{doc['fog'].get('distance', 'radial')}"] += 1
    kinds = ("box", "plane", "quad", "sphere", "icosphere", "cylinder", "cone", "torus", "teapot",
             "file", "triangles", "strip", "fan")
    expected = ([f"mesh:{k}" for k in kinds]
                + [f"light:{t}" for t in ("directional", "point", "spot", "target", "direction",
                                          "hotspot", "falloff", "specular", "shape", "falloff_x",
                                          "falloff_y", "hotspot_x", "hotspot_y", "up")]
                + [f"attenuation:{m}" for m in ("none", "linear", "inverse_square")]
                + [f"camera:{k}" for k in ("target", "up", "orientation", "fov_x", "near", "far",
                                            "pixel_aspect", "clip_style")]
                + ["clip_style:opengl", "clip_style:directx", "image:ssaa", "image:background"]
                + [f"material:{k}" for k in ("diffuse", "specular", "shininess", "texture", "texture_filter",
                                              "texture_wrap", "opacity", "blend", "alpha_cutoff", "pattern")]
                + ["texture:builtin", "texture:textures/fuzz_noise.png", "texture:textures/fuzz_alpha.png"]
                + [f"object:{k}" for k in ("orientation", "quaternion", "scale", "array", "cull", "shading",
                                            "normals", "weld", "uvs", "vertex_normals",
                                            "uv_projection")]
                + [f"table:{t}" for t in ("fog", "lighting", "ambient", "pbr", "visibility")]
                + ["fog:radial", "fog:depth", "mirrored"])
    missing = [e for e in expected if not seen[e]]
    assert not missing, f"never drawn in {len(SEEDS)} scenes: {missing}"


def test_switched_off_features_are_not_drawn(assets):
    plain = Options(64, 48, frozenset())
    for k in range(60):
        doc = draw_fixture(3, k, plain)
        _load(doc, assets, f"plain_{k}")
        assert doc["image"] == {"width": 64, "height": 48} or set(doc["image"]) <= {"width", "height", "background"}
        assert not {"fog", "pbr", "lighting", "visibility"} & set(doc)
        for obj in doc["objects"]:
            assert obj["mesh"] not in ("file", "triangles", "strip", "fan")
            assert not {"orientation", "quaternion", "scale", "array", "normals", "weld"} & set(obj)
            assert set(obj["material"]) <= {"diffuse", "specular", "shininess"}
        assert all(light["type"] == "directional" for light in doc.get("lights", []))
        assert set(doc["camera"]) <= {"position", "target", "up", "fov_x", "near", "far"}


def test_only_pbr_rules_in_pbr_scenes(assets):
    """[pbr] scenes keep to what the loader accepts: one convex Phong object, no specular,
    inverse-square point/spot lights, clamp off (drawn often enough to exercise the rules)."""
    n = 0
    for k in range(200):
        doc = draw_fixture(11, k)
        if "pbr" not in doc:
            continue
        n += 1
        scene = _load(doc, assets, f"pbr_{k}")
        assert len(scene.objects) == 1 and scene.objects[0].shading == "phong"
        assert scene.objects[0].cull == "back" and not scene.lighting.clamp
        assert all(light.attenuation.model == "inverse_square" for light in scene.lights if light.type != "directional")
    assert n >= 10


def test_pbr_draws_keep_to_the_smooth_normal_rule(assets):
    """Every [pbr] draw passes the loader's smooth-normal rule (impl.scene.pbr_smooth): the
    curved meshes the generator keeps smooth are fine enough for their framing and lights."""
    from impl.scene.pbr_smooth import MAX_BAND_FRACTION, MAX_BIAS, predict
    smooth = 0
    for k in range(300):
        doc = draw_fixture(12, k)
        if "pbr" not in doc:
            continue
        scene = _load(doc, assets, f"pbr_smooth_{k}")        # refused draws raise SceneError here
        pred = predict(scene)
        if pred is not None and pred.max_angle_deg > 0.1:
            smooth += 1
            assert pred.band_fraction <= MAX_BAND_FRACTION and pred.bias <= MAX_BIAS
    assert smooth >= 10                                     # 13 of the 34 [pbr] draws


def test_to_toml_round_trips_through_tomllib():
    doc = {"scene": {"chapter": 15, "description": 'quote " and \\ backslash'},
           "camera": {"position": [0, 0.5, -4.25], "orientation": {"heading": 10.5, "pitch": -3.0}},
           "objects": [{"mesh": "fan", "indices": [0, 1, 2], "material": {"opacity": 0.5, "flag": True}},
                       {"mesh": "box", "vertices": [[1.0, 2.0, 3.0]]}]}
    assert tomllib.loads(to_toml(doc)) == doc
    with pytest.raises(ValueError, match="non-finite"):
        to_toml({"image": {"width": float("inf")}})


def test_shrink_keeps_exactly_what_the_failure_needs():
    """A fake failure that needs object o2's texture and the spot light: greedy shrinking
    removes every other object, light and feature, and no single removal is left to make."""
    doc = draw_fixture(5, 0)
    doc["objects"] = [dict(draw_fixture(5, k)["objects"][0], name=f"o{k}") for k in range(4)]
    doc["objects"][2]["material"]["texture"] = "builtin:checker"
    doc["objects"][2]["orientation"] = {"heading": 30.0}
    doc["lights"] = [{"type": "directional", "direction": [0, -1, 1]},
                     {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "falloff": 30.0,
                      "hotspot": 10.0, "attenuation": {"model": "inverse_square"}}]
    doc["fog"] = {"color": [1, 1, 1], "d_min": 1.0, "d_max": 9.0}

    def fails(d):
        objects = [o for o in d.get("objects", []) if o["name"] == "o2"]
        return bool(objects) and "texture" in objects[0].get("material", {}) \
            and any(light["type"] == "spot" for light in d.get("lights", []))
    small, removed, calls = shrink(doc, fails, budget=1000)
    assert fails(small)
    assert [o["name"] for o in small["objects"]] == ["o2"]
    assert [light["type"] for light in small["lights"]] == ["spot"]
    assert "fog" not in small and "orientation" not in small["objects"][0]
    assert set(small["lights"][0]) == {"type", "position", "direction", "falloff"}
    assert set(small["objects"][0]["material"]) == {"texture"}
    assert not any(fails(new) for _, new in candidates(small))
    assert removed and calls <= 1000
    # the budget bounds the work
    _, _, few = shrink(doc, fails, budget=3)
    assert few == 3
