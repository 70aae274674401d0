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
    """A wall 5 units away lit by a point light at the eye: kd·I·cos/d^2 = kd·I·cos^3/25 at each
    pixel centre. On the central 8x6 pixels a pixel's area average is 0.06 % below its centre
    value (cos^3 is concave there) and the noise of 1024 random positions per pixel < 0.03 %,
    so 1e-3 relative holds while a missing pi (or d instead of d^2) fails by far."""
    light = rs.point((0, 0, 0), color=(2.0, 2.0, 2.0))
    mean, _, _ = render_pbr(wall_scene([light], spp=1024))
    zoom = 1 / np.tan(np.radians(30))
    jj, ii = np.meshgrid(np.arange(18), np.arange(24), indexing="ij")
    x = (2 * (ii + 0.5) / 24 - 1) / zoom
    y = (1 - 2 * (jj + 0.5) / 18) / (zoom * 24 / 18)
    cos3 = (1 / np.sqrt(1 + x * x + y * y)) ** 3
    expected = np.array(KD) * 2.0 * cos3[..., None] / 25.0
    np.testing.assert_allclose(mean[6:12, 8:16], expected[6:12, 8:16], rtol=1e-3)


def test_constant_ambient_gives_g_amb_times_m_diff_within_the_standard_error():
    amb = np.array([0.3, 0.2, 0.1])
    mean, var, settings = render_pbr(wall_scene(ambient=amb, integrator="path", spp=256))
    se = np.sqrt(var.mean(axis=(0, 1)) / settings["spp"] / mean[..., 0].size)
    np.testing.assert_allclose(mean.mean(axis=(0, 1)), amb * KD, atol=float(6 * se.max() + 1e-6))
    assert var.mean() > 0      # noisy per sample (hemisphere sampling), so the variance is not 0


def test_background_fills_uncovered_samples_by_their_fraction():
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
