"""The pbr pass's noise-aware bias gate (reference/harness/compare.py: bias_metrics).

``bias_relative`` alone fails a correct impl whenever the golden's Monte Carlo noise moves its
image mean by more than 5e-3 (measured: 8.6e-3 at 256 spp, 2.3e-4 at 4096 on one fuzz scene).
The gate ``bias_relative_significant`` counts the bias only where it is significant against
the standard error of the golden's mean, so noise alone fails at rate <= bias_alpha, while a
real bias still fails, and nothing passes that ``bias_relative <= 5e-3`` would fail unless
noise explains it.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from reference.harness import options
from reference.harness.compare import bias_metrics, ztest_metrics

PARAMS = options.resolve({}, "pbr", "x").params
GATE = next(g for g in options.resolve({}, "pbr", "x").gates if g.metric == "bias_relative_significant")


def noisy_golden(rng, truth, sigma, spp):
    """The mean of ``spp`` samples per pixel whose three channels share one noise draw (the
    same paths give all three: fully correlated, the worst case for the standard error)."""
    noise = rng.normal(0.0, sigma / math.sqrt(spp), truth.shape[:2])[..., None]
    return truth * (1 + noise), np.broadcast_to((truth * sigma) ** 2, truth.shape)


def trial(rng, spp, gain=1.0, h=24, w=32, sigma=2.0):
    """A small, very noisy scene (relative per-sample sigma 2, as one of two lights picked per
    sample on little coverage): impl is ``gain`` x the truth."""
    truth = rng.uniform(0.1, 0.3, (h, w, 3))
    golden, variance = noisy_golden(rng, truth, sigma, spp)
    return ztest_metrics(truth * gain, golden, variance, spp, PARAMS)[0]


def test_noise_alone_fails_the_gate_at_most_at_rate_bias_alpha():
    """Unbiased impl, 400 noisy goldens at 256 spp: the old gate (bias_relative <= 5e-3) fails
    about 27 % of them (se of the mean 4.5e-3), the new one at the nominal rate (0.01: 4
    expected; <= 12 is 4 sigma)."""
    rng = np.random.default_rng(1)
    runs = [trial(rng, 256) for _ in range(400)]
    old = sum(m["bias_relative"] > 5e-3 for m in runs)
    new = sum(not GATE.passes(m["bias_relative_significant"]) for m in runs)
    assert old > 80, old
    assert new <= 12, new


@pytest.mark.parametrize("spp", [256, 4096])
def test_a_two_percent_brighter_impl_still_fails_at_both_spp(spp):
    rng = np.random.default_rng(2)
    for _ in range(20):
        m = trial(rng, spp, gain=1.02, h=48, w=64)
        assert m["bias_relative"] > 5e-3
        assert not GATE.passes(m["bias_relative_significant"]), m


def test_the_gate_is_never_looser_than_bias_relative():
    """bias_relative_significant is bias_relative or 0, so it exceeds 5e-3 only where
    bias_relative does; it is 0 only where |bias| <= z * se (noise explains it)."""
    rng = np.random.default_rng(3)
    for gain in np.linspace(0.97, 1.03, 25):
        m = trial(rng, 256, gain=gain)
        assert m["bias_relative_significant"] in (0.0, m["bias_relative"])
        explained = abs(m["bias_z"]) <= m["bias_z_critical"]
        assert (m["bias_relative_significant"] == 0.0) == (explained or m["bias_relative"] == 0.0)


def test_zero_variance_goldens_keep_todays_gate():
    """Delta lights on a convex object: variance 0, so any bias is significant and the gate is
    exactly bias_relative <= 5e-3 (every committed direct-lit fixture)."""
    mean = np.full((8, 8, 3), 0.5)
    m = bias_metrics(float(np.mean(mean * 1.006 - mean)), 0.5, np.zeros_like(mean), 256, 0.01)
    assert m["bias_z"] == math.inf and m["bias_relative_significant"] == pytest.approx(6e-3)
    assert bias_metrics(0.0, 0.5, np.zeros_like(mean), 256, 0.01)["bias_relative_significant"] == 0.0


def test_standard_error_bounds_correlated_channels():
    """se = sqrt(sum_px (sum_c sigma_c)^2 / spp) / n: for equal sigma in 3 channels of P
    pixels that is 3 sigma sqrt(P / spp) / (3 P) = sigma / sqrt(P spp)."""
    var = np.full((10, 10, 3), 0.04)
    m = bias_metrics(1e-3, 1.0, var, 64, 0.01)
    assert m["bias_se_relative"] == pytest.approx(0.2 / math.sqrt(100 * 64), rel=1e-12)
    assert m["bias_z_critical"] == pytest.approx(2.5758293, rel=1e-6)
