"""15.10 step 3, the frame-buffer write: alpha, add, subtract and multiply blending of layered
objects (``material.blend``), against closed-form colours.

Every scene is lit by the ambient term alone with g_amb = 1 (no lights), so a surface's colour
is exactly its m_diff (15.4.2): the opaque wall gives dst = D, a layer gives src = S.
Tolerance 1e-6 everywhere: the colour buffer is float32 (the kernel's float64 arithmetic is
rounded to it after every layer, 6e-8 relative per step), far below any wrong equation (the
cases differ by >= 0.05).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from impl.render import render
from impl.scene.model import Lighting, Texture
from builders import make_material, make_scene, quad_object

TOL = 1e-6
D = np.array([0.2, 0.5, 0.8])          # the opaque wall (dst)
S = np.array([0.3, 0.7, 0.1])          # the layer (src)
BACKGROUND = np.array([0.6, 0.4, 0.9])


def wall(colour=D):
    return quad_object(-6, -6, 6, 6, 6.0, material=make_material(colour), name="wall")


def layer(blend, colour=S, z=3.0, x0=-1.0, x1=1.0, **material):
    """A layer covering the image centre (pixel row 24, column 32 of the 64 x 48 image)."""
    return quad_object(x0, -1, x1, 1, z, material=make_material(colour, blend=blend, **material), name=blend)


def centre(objects, **scene):
    return render(make_scene(objects, background=BACKGROUND, **scene)).color[24, 32].astype(np.float64)


@pytest.mark.parametrize("blend, expected", [
    ("add", np.minimum(D + S, 1.0)),               # (0.5, 1.2 -> 1, 0.9): green saturates
    ("subtract", np.maximum(D - S, 0.0)),          # (-0.1 -> 0, -0.2 -> 0, 0.7)
    ("multiply", S * D),                           # (0.06, 0.35, 0.08)
])
def test_each_mode_over_an_opaque_surface(blend, expected):
    np.testing.assert_allclose(centre([wall(), layer(blend)]), expected, atol=TOL)


def test_alpha_mode_is_the_opacity_weighted_mix():
    np.testing.assert_allclose(centre([wall(), layer("alpha", opacity=0.25)]), 0.25 * S + 0.75 * D, atol=TOL)


@pytest.mark.parametrize("blend, expected", [
    ("add", np.minimum(BACKGROUND + S, 1.0)),
    ("subtract", np.maximum(BACKGROUND - S, 0.0)),
    ("multiply", S * BACKGROUND),
])
def test_over_the_background_dst_is_the_background_colour(blend, expected):
    np.testing.assert_allclose(centre([layer(blend)]), expected, atol=TOL)


@pytest.mark.parametrize("blend, expected", [
    ("add", D + S),                                # 1.2 kept: a float frame buffer
    ("subtract", D - S),                           # -0.1, -0.2 kept
])
def test_without_clamping_the_frame_buffer_does_not_saturate(blend, expected):
    np.testing.assert_allclose(centre([wall(), layer(blend)], lighting=Lighting(clamp=False)), expected, atol=TOL)


def test_layers_compose_in_fixture_order_not_depth_order():
    """add then subtract saturates first: min(1, D + A) - B; subtract then add: max(0, D - B) + A.
    The later-listed layer is written over the earlier one even when it lies behind it (layers
    write no depth), so the order is the fixture's."""
    a, b = np.array([0.9, 0.9, 0.9]), np.array([0.4, 0.6, 0.2])
    add, sub_behind = layer("add", a, z=2.0), layer("subtract", b, z=4.0)
    add_first = centre([wall(), add, sub_behind])
    sub_first = centre([wall(), sub_behind, add])
    np.testing.assert_allclose(add_first, np.maximum(np.minimum(D + a, 1.0) - b, 0.0), atol=TOL)
    np.testing.assert_allclose(sub_first, np.minimum(np.maximum(D - b, 0.0) + a, 1.0), atol=TOL)
    assert np.abs(add_first - sub_first).max() > 0.3
    # alpha over alpha: the later layer is on top
    red, green = layer("alpha", (1, 0, 0), opacity=0.5), layer("alpha", (0, 1, 0), z=2.0, opacity=0.5)
    np.testing.assert_allclose(centre([wall(), red, green]), 0.5 * np.array([0, 1, 0]) + 0.25 * np.array([1, 0, 0])
                               + 0.25 * D, atol=TOL)


@pytest.mark.parametrize("blend", ["add", "multiply", "subtract"])
def test_same_mode_layers_commute(blend):
    """dst + s1 + s2, s1 s2 dst and max(0, dst - s1 - s2) (saturating at 1 and 0 with
    non-negative colours) do not depend on the order."""
    s1, s2 = np.array([0.5, 0.1, 0.3]), np.array([0.4, 0.2, 0.6])
    one, two = layer(blend, s1, z=2.0), layer(blend, s2, z=4.0)
    forward, backward = centre([wall(), one, two]), centre([wall(), two, one])
    np.testing.assert_allclose(forward, backward, atol=TOL)
    expected = {"add": np.minimum(D + s1 + s2, 1), "multiply": D * s1 * s2,
                "subtract": np.maximum(D - s1 - s2, 0)}[blend]
    np.testing.assert_allclose(forward, expected, atol=TOL)


def test_layers_are_depth_tested_write_no_depth_and_stay_out_of_the_gbuffer():
    # an add layer behind the opaque wall is hidden
    hidden = layer("add", z=8.0)
    np.testing.assert_allclose(centre([wall(), hidden]), D, atol=TOL)
    # an opaque (blend = "alpha", opacity 1) object is written, not blended
    np.testing.assert_allclose(centre([wall(), layer("alpha")]), S, atol=TOL)
    res = render(make_scene([wall(), layer("multiply")]))
    assert res.gbuffer["object_id"][24, 32] == 1                  # the wall, not the layer
    np.testing.assert_allclose(res.gbuffer["depth"][24, 32], 6.0, rtol=1e-6)


def test_texture_alpha_serves_only_the_alpha_test_in_the_non_alpha_modes():
    texels = np.full((2, 2, 4), [1.0, 1.0, 1.0, 0.3], np.float32)   # white, alpha 0.3
    tex = Texture("t", texels, "nearest", "clamp")
    np.testing.assert_allclose(centre([wall(), layer("add", texture=tex)]), np.minimum(D + S, 1.0), atol=TOL)
    np.testing.assert_allclose(centre([wall(), layer("add", texture=tex, alpha_cutoff=0.5)]), D, atol=TOL)


def test_supersampled_layers_are_blended_per_sample():
    """A subtract layer whose edge crosses pixel 32 at 30 % (1 of 4 sample columns at ssaa 4):
    the pixel is the box average of the per-sample results."""
    edge = (-1 + 2 * 32.3 / 64) * 3.0       # camera-space x of the edge at z = 3 (zoom 1)
    sub = layer("subtract", x0=-5.0, x1=edge)
    colour = render(make_scene([wall(), sub], ssaa=4)).color[24, 32].astype(np.float64)
    np.testing.assert_allclose(colour, 0.25 * np.maximum(D - S, 0) + 0.75 * D, atol=TOL)


def test_blend_defaults_to_alpha_and_layered_means_blended_after_the_opaque_pass():
    """An unset material is the old opaque / alpha material (bit-identity of every fixture is
    checked by tests/benchmarks/render_hashes.py); opacity < 1 or any other mode is layered."""
    assert make_material().blend == "alpha" and not make_material().layered
    assert make_material(opacity=0.5).layered
    assert all(make_material(blend=mode).layered for mode in ("add", "subtract", "multiply"))


def test_layered_objects_are_in_every_potentially_visible_set():
    """They never enter the ID buffer PVS sampling reads (16.6.1), so every cell keeps them;
    an opaque object of another room seen from nowhere is dropped."""
    from impl.visibility.pvs import compute_pvs

    def in_room(obj, room):
        return dataclasses.replace(obj, group=room)
    objects = [in_room(wall(), "a"), in_room(layer("add"), "b"), in_room(layer("alpha", x0=2, x1=3), "b"),
               in_room(layer("alpha", x0=4, x1=5, opacity=0.5), "b")]
    pvs = compute_pvs(make_scene(objects), {"a": [(0, 0, 0)]}, lambda scene: np.zeros((4, 4), np.int32),
                      resolution=4)
    assert pvs["a"].tolist() == [0, 1, 3]
