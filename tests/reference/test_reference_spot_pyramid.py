"""reference's own rectangular (pyramid) spot (15.4.2; the formula of tests/scenes/README.md)
at closed-form points, and the pbr pass refusing it (Mitsuba's spot emitter is a cone).

Tolerance 1e-12: float64 on both sides, only the rounding of arctan and of the frame's products."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from impl.scene import Attenuation, Image, Light, Lighting, Pbr, Scene, SpotPyramid, load_scene
from reference.book_shading import light_sums, spot_pyramid
from reference.passes.pbr import emitters, render_pbr, unsupported

REPO = Path(__file__).resolve().parents[2]


def pyramid_light(position=(0.0, 4.0, 0.0), direction=(0.0, -1.0, 0.0), up=(0.0, 0.0, 1.0),
                  hot=(20.0, 5.0), fall=(40.0, 25.0), attenuation=Attenuation()):
    return Light("spot", np.ones(3), np.ones(3), np.array(position), np.array(direction), attenuation,
                 pyramid=SpotPyramid(np.array(up), hot[0], fall[0], hot[1], fall[1]))


def test_pyramid_factor_at_closed_form_floor_points():
    """Straight down from 4 above the floor with up = +z: the light's x is east, its y north, so
    the floor point (px, 0, pz) has the angles atan(|px|/4) and atan(|pz|/4)."""
    light = pyramid_light()
    off = lambda deg: 4.0 * math.tan(math.radians(deg))   # noqa: E731
    cases = [((0, 0), 1.0), ((off(20), off(5)), 1.0), ((off(30), 0), 0.5), ((0, -off(15)), 0.5),
             ((off(35), off(10)), 0.25), ((off(40), 0), 0.0), ((0, off(25)), 0.0),
             ((off(39), off(24)), 0.05), ((-off(45), 0), 0.0)]
    points = np.array([[px, 0.0, pz] for (px, pz), _ in cases])
    got = spot_pyramid(light, points - light.position)
    np.testing.assert_allclose(got, [f for _, f in cases], atol=1e-12, rtol=0)


def test_pyramid_is_dark_behind_the_light_and_turns_with_up():
    light = pyramid_light(up=(1.0, 0.0, 0.0))             # now the 25-degree axis runs east
    off = 4.0 * math.tan(math.radians(30))
    to_point = np.array([[off, -4.0, 0.0], [0.0, -4.0, off], [0.0, 4.0, 0.0], [off, 1.0, 0.0]])
    np.testing.assert_allclose(spot_pyramid(light, to_point), [0.0, 0.5, 0.0, 0.0], atol=1e-12)


def _scene(light, pbr=None):
    cam = load_scene(REPO / "tests/scenes/ch15_spot_pyramid.toml").camera
    return Scene("pyr", 15, "", Path("/nonexistent/pyr.toml"), "0" * 64, Image(8, 6, np.zeros(3)), cam,
                 (), (light,), np.zeros(3), None, Lighting(clamp=pbr is None), pbr, {}, {})


def test_light_sums_apply_the_pyramid_to_diffuse_and_specular():
    light = pyramid_light(attenuation=Attenuation("linear", 2.0, 10.0))
    p = np.array([[4.0 * math.tan(math.radians(30)), 0.0, 0.0], [4.0 * math.tan(math.radians(41)), 0.0, 0.0]])
    diff, spec = light_sums(_scene(light), p, np.array([[0.0, 1.0, 0.0]] * 2), 8.0)
    d = np.linalg.norm(p[0] - light.position)
    np.testing.assert_allclose(diff[0], (10 - d) / 8 * 0.5 * 4.0 / d, atol=1e-12)
    assert np.all(spec[0] > 0)
    np.testing.assert_array_equal(diff[1], 0.0)
    np.testing.assert_array_equal(spec[1], 0.0)


def test_pbr_pass_refuses_a_pyramid_spot():
    """The loader already refuses [pbr] with a pyramid spot; the pass says why on its own too
    and never hands Mitsuba a cone in its place."""
    scene = _scene(pyramid_light(attenuation=Attenuation("inverse_square")), Pbr())
    assert any("pyramid" in why for why in unsupported(scene))
    with pytest.raises(ValueError, match="pyramid"):
        render_pbr(scene)
    with pytest.raises(ValueError, match="pyramid"):
        emitters(scene)


def test_content_hash_ignores_an_unset_pyramid_and_sees_a_set_one():
    """Light.pyramid came after the goldens: unset, it is left out of the content hash, so the
    cone spot's golden (recorded before the field existed) is still up to date; set, any change
    of it makes a golden stale."""
    import dataclasses
    import json

    from reference.goldens import scene_content_sha256
    scene = load_scene(REPO / "tests/scenes/ch15_pbr_plane_spot.toml")
    meta = json.loads((REPO / "golden/ch15_pbr_plane_spot/meta.json").read_text())
    assert scene.lights[0].pyramid is None
    assert scene_content_sha256(scene) == meta["scene_content_sha256"]
    base = load_scene(REPO / "tests/scenes/ch15_spot_pyramid.toml")
    light = base.lights[0]
    wider = dataclasses.replace(light, pyramid=dataclasses.replace(light.pyramid, falloff_x=36.0))
    assert scene_content_sha256(base) != scene_content_sha256(dataclasses.replace(base, lights=(wider,)))
