"""The pbr pass: Mitsuba's stock integrators with emitters scaled by pi reproduce the book's
Lambert term (closed forms), the background fill, the variance image and the refusals."""
import numpy as np
import pytest

import refscenes as rs
from reference.passes.pbr import render_pbr, unsupported

KD = (0.8, 0.5, 0.2)


def wall_scene(lights=(), ambient=(0, 0, 0), integrator="direct", spp=64, background=(0, 0, 0), size=100):
    return rs.scene("pbr_wall", [rs.obj("w", rs.quad_xy(size, z=5.0), mat=rs.material(KD))], lights=lights,
                    ambient=ambient, cam=rs.camera((0, 0, 0), (0, 0, 1)), width=24, height=18,
                    background=background, pbr=rs.Pbr(integrator, spp, 2))


def test_lambert_wall_under_a_directional_light_matches_the_closed_form():
    """kd·E·max(n·l, 0) exactly: a delta light on a plane has no Monte Carlo noise (float32: 1e-6)."""
    light = rs.directional((0.3, -0.4, 1.0), color=(1.0, 0.9, 0.5))
    mean, var, settings = render_pbr(wall_scene([light], spp=16))
    n_dot_l = np.dot([0, 0, -1], -light.direction)
    np.testing.assert_allclose(mean, np.broadcast_to(np.array(KD) * light.color * n_dot_l, mean.shape), atol=1e-6)
    assert var.max() < 1e-10 and settings["spp"] >= 16


def test_point_light_falls_off_as_inverse_square_with_the_pi_factor():
    """A wall 5 units away lit by a point light at the eye: kd·I·cos/d^2 = kd·I·cos^3/25 at
    every pixel centre (the pass samples the fixture's grid positions; float32: 1e-5 relative),
    with zero variance (a delta light on a plane)."""
    light = rs.point((0, 0, 0), color=(2.0, 2.0, 2.0))
    mean, var, _ = render_pbr(wall_scene([light], spp=4))
    zoom = 1 / np.tan(np.radians(30))
    jj, ii = np.meshgrid(np.arange(18), np.arange(24), indexing="ij")
    x = (2 * (ii + 0.5) / 24 - 1) / zoom
    y = (1 - 2 * (jj + 0.5) / 18) / (zoom * 24 / 18)
    cos3 = (1 / np.sqrt(1 + x * x + y * y)) ** 3
    np.testing.assert_allclose(mean, np.array(KD) * 2.0 * cos3[..., None] / 25.0, rtol=1e-5)
    assert var.max() < 1e-12


def test_constant_ambient_gives_g_amb_times_m_diff_within_the_standard_error():
    amb = np.array([0.3, 0.2, 0.1])
    mean, var, settings = render_pbr(wall_scene(ambient=amb, integrator="path", spp=256))
    se = np.sqrt(var.mean(axis=(0, 1)) / settings["spp"] / mean[..., 0].size)
    np.testing.assert_allclose(mean.mean(axis=(0, 1)), amb * KD, atol=float(6 * se.max() + 1e-6))
    assert var.mean() > 0      # noisy per sample (hemisphere sampling), so the variance is not 0
    assert settings["spp"] == 256 and settings["samples_per_position"] == 256


def test_samples_that_hit_nothing_take_the_background_colour():
    mean, var, _ = render_pbr(wall_scene([rs.directional((0, 0, 1))], background=(0.2, 0.4, 0.6), size=2.0))
    np.testing.assert_allclose(mean[0, 0], [0.2, 0.4, 0.6], atol=1e-6)
    assert var[0, 0].max() < 1e-10
    lit = np.array(KD)
    assert np.allclose(mean[9, 12], lit, atol=1e-6)


def test_scenes_the_stock_integrators_cannot_render_are_refused_with_reasons():
    from impl.scene.model import Fog
    sc = rs.scene("bad", [rs.obj("w", rs.quad_xy(1), mat=rs.material(specular=(1, 1, 1)))],
                  lights=[rs.point((0, 0, -1), attenuation=("linear", 1.0, 5.0))],
                  fog=Fog(np.ones(3), 1.0, 2.0), pbr=rs.Pbr())
    reasons = " ".join(unsupported(sc))
    assert "fog" in reasons and "specular" in reasons and "linear" in reasons
    with pytest.raises(ValueError, match="cannot be rendered by Mitsuba"):
        render_pbr(sc)


def test_pbr_samples_the_same_grid_positions_as_the_book_pass():
    """A sharply textured, tilted plane under a point light with 2x2 supersampling: with delta
    lights the pbr mean equals the book pass sample for sample (float32: 2e-5), edges included."""
    from reference.passes.book import render_book
    from reference.scene_builder import build_scene
    checker = np.indices((8, 8)).sum(axis=0) % 2 * 0.8 + 0.1
    tex = rs.texture(np.repeat(checker[..., None], 3, axis=-1), "nearest")
    sc = rs.scene("pbr_checker", [rs.obj("p", rs.plane_xz(3.0), orientation=(20, 0, 0),
                                         mat=rs.material((1.0, 0.9, 0.7), texture=tex))],
                  lights=[rs.point((0.5, 2.0, -0.5), (3, 3, 3))], cam=rs.camera((0, 2, -3), (0, 0, 0.3)),
                  width=40, height=30, ssaa=2, background=(0.1, 0.2, 0.3), pbr=rs.Pbr("direct", 8, 2),
                  lighting=rs.Lighting(clamp=False))
    mean, var, settings = render_pbr(sc)
    book = render_book(sc, build_scene(sc))
    assert settings["spp"] == 8
    np.testing.assert_allclose(mean, book, atol=2e-5)
    assert var.max() < 1e-10
