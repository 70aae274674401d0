"""15.6 texture mapping: texel addressing (origin top-left, centres at (i + 0.5)/W), nearest and
bilinear filtering, repeat / clamp / mirror wrapping, and a rendered quad showing its top-left
texels at the top-left of the image. Exact comparisons: texels are float32 and the filters are
convex combinations computed in float64 (tolerance 1e-6)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from impl.render import render
from impl.render.texture import pack_textures, sample_texture
from impl.scene.model import Texture
from builders import make_material, make_scene, quad_object


def tex(texels, filt="bilinear", wrap="repeat"):
    return Texture(Path("t.png"), np.asarray(texels, np.float32), filt, wrap)


RAMP = np.arange(4 * 2 * 3, dtype=np.float32).reshape(2, 4, 3)     # H = 2, W = 4


def test_nearest_is_floor_of_uv_times_resolution():
    t = tex(RAMP, "nearest")
    uv = np.array([[0.0, 0.0], [0.249, 0.49], [0.25, 0.5], [0.99, 0.99]])
    got = sample_texture(t, uv)[:, :3]
    expect = RAMP[[0, 0, 1, 1], [0, 0, 1, 3]]
    assert np.allclose(got, expect)
    assert np.allclose(sample_texture(t, [0.5, 0.5])[3], 1.0)       # RGB textures get alpha 1


def test_bilinear_hits_texels_at_their_centres_and_blends_between():
    t = tex(RAMP, "bilinear", "clamp")
    centres = np.array([[(i + 0.5) / 4, (j + 0.5) / 2] for j in range(2) for i in range(4)])
    assert np.allclose(sample_texture(t, centres)[:, :3], RAMP.reshape(-1, 3), atol=1e-6)
    mid = sample_texture(t, [[0.25, 0.25], [0.25, 0.5]])[:, :3]
    assert np.allclose(mid[0], (RAMP[0, 0] + RAMP[0, 1]) / 2, atol=1e-6)
    assert np.allclose(mid[1], RAMP[:, :2].reshape(-1, 3).mean(axis=0), atol=1e-6)


@pytest.mark.parametrize("wrap, expect_col", [("repeat", [3, 0, 1, 3, 0]), ("clamp", [0, 0, 1, 3, 3]),
                                              ("mirror", [0, 0, 1, 3, 3])])
def test_wrap_modes_nearest(wrap, expect_col):
    t = tex(RAMP, "nearest", wrap)
    u = np.array([-0.2, 0.1, 0.3, 0.9, 1.1])
    got = sample_texture(t, np.stack([u, np.full(5, 0.2)], 1))[:, :3]
    assert np.allclose(got, RAMP[0, expect_col])
    # mirror beyond one period: u in [1, 2) reads the texture backwards
    if wrap == "mirror":
        back = sample_texture(t, np.stack([np.array([1.1, 1.4, 1.6, 1.9]), np.full(4, 0.2)], 1))[:, :3]
        assert np.allclose(back, RAMP[0, [3, 2, 1, 0]])


def test_bilinear_repeat_blends_across_the_seam():
    t = tex(RAMP, "bilinear", "repeat")
    got = sample_texture(t, [0.0, 0.25])[:3]          # halfway between texel 3 and texel 0, row 0
    assert np.allclose(got, (RAMP[0, 3] + RAMP[0, 0]) / 2, atol=1e-6)


def test_pack_textures_rejects_bad_shapes_and_nonfinite_uv_reads_black():
    with pytest.raises(ValueError, match="texels"):
        pack_textures([tex(np.zeros((4, 4)))])
    assert np.all(sample_texture(tex(RAMP), [np.nan, 0.5]) == 0)


def test_textured_quad_shows_its_top_left_texels_top_left():
    quad_tex = np.zeros((2, 2, 3), np.float32)
    quad_tex[0, 0], quad_tex[0, 1], quad_tex[1, 0], quad_tex[1, 1] = [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0]
    mat = make_material((1, 1, 1), texture=tex(quad_tex, "nearest", "clamp"))
    res = render(make_scene([quad_object(-1, -1, 1, 1, 2.0, material=mat)], ambient=(1, 1, 1)))
    # quad spans x 16..48, y 8..40 (zoom_y 4/3)
    assert np.allclose(res.color[12, 20], [1, 0, 0]) and np.allclose(res.color[12, 44], [0, 1, 0])
    assert np.allclose(res.color[36, 20], [0, 0, 1]) and np.allclose(res.color[36, 44], [1, 1, 0])
    assert np.allclose(res.gbuffer["albedo"][12, 20], [1, 0, 0])
    uv = res.gbuffer["uv"]
    assert uv[8, 16, 0] < 0.05 and uv[8, 16, 1] < 0.05 and uv[39, 47, 0] > 0.95 and uv[39, 47, 1] > 0.95
