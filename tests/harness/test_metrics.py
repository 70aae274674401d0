"""Metric self-tests on tiny synthetic images: the harness's metrics must mean what they say
before any renderer is judged by them."""
import math
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from reference.harness import compare, options
from reference.harness.compare import (compare_pass, flip_error, gbuffer_metrics, image_metrics,
                                       stable_mask, ztest_metrics)

RNG = np.random.default_rng(1234)


def image(h=24, w=32):
    return RNG.uniform(0.2, 0.8, (h, w, 3))


def gbuffer(h=24, w=32, obj=1):
    n = np.zeros((h, w, 3)); n[..., 2] = -1.0
    return {"depth": np.full((h, w), 5.0, np.float32), "normal": n.astype(np.float32),
            "geo_normal": n.astype(np.float32), "uv": RNG.uniform(0, 1, (h, w, 2)).astype(np.float32),
            "object_id": np.full((h, w), obj, np.int32), "triangle_id": np.zeros((h, w), np.int32),
            "albedo": np.full((h, w, 3), 0.5, np.float32)}


def test_identical_images_are_perfect():
    a = image()
    m, maps = image_metrics(a, a.copy(), tolerance=1e-3)
    assert m["ssim"] == pytest.approx(1.0, abs=1e-12)      # SSIM of identical images is exactly 1
    assert m["max_abs_error"] == 0 and m["rmse"] == 0 and m["psnr"] == math.inf
    assert m["over_tolerance_fraction"] == 0
    assert m["flip_mean"] == pytest.approx(0.0, abs=1e-7) and "flip" in maps
    assert np.all(maps["ssim"] > 1 - 1e-12)


def test_psnr_and_errors_of_a_known_offset():
    a = image()
    m, maps = image_metrics(a + 0.1, a, tolerance=0.05)
    # MSE = 0.01 exactly, so PSNR = 10 log10(1 / 0.01) = 20 dB (to float rounding)
    assert m["psnr"] == pytest.approx(20.0, abs=1e-9)
    assert m["mean_abs_error"] == pytest.approx(0.1, abs=1e-12)
    assert m["rmse"] == pytest.approx(0.1, abs=1e-12)
    assert m["over_tolerance_fraction"] == 1.0
    assert np.allclose(maps["signed_diff"], 0.1)           # impl brighter -> positive
    m2, _ = image_metrics(a + 0.1, a, tolerance=0.05, data_range=2.0, flip=False)
    assert m2["psnr"] == pytest.approx(20.0 + 20 * math.log10(2.0), abs=1e-9)


def test_over_tolerance_counts_pixels_not_channels():
    a = image()
    b = a.copy()
    b[0, 0, 1] += 0.5         # one channel of one pixel
    b[3, 4] += 0.5            # all channels of another
    m, _ = image_metrics(b, a, tolerance=0.01, flip=False)
    assert m["over_tolerance_fraction"] == pytest.approx(2 / (24 * 32))
    assert m["max_abs_error"] == pytest.approx(0.5)


def test_ssim_sees_structure_that_means_do_not():
    a = image()
    shuffled = a[::-1, ::-1].copy()             # same histogram, different picture
    m, _ = image_metrics(shuffled, a, tolerance=0.01, flip=False)
    assert m["ssim"] < 0.5


def test_shape_mismatch_is_a_clear_error():
    with pytest.raises(compare.ComparisonError, match="shape"):
        image_metrics(image(24, 32), image(24, 30), tolerance=0.01)


def test_flip_cannot_end_the_process(monkeypatch):
    import flip_evaluator
    fmap, m = flip_error(np.zeros((4, 4, 1)), np.zeros((4, 4, 1)))
    assert fmap is None and "(H, W, 3)" in m["flip_error"]
    monkeypatch.setattr(flip_evaluator, "evaluate", lambda *a, **k: sys.exit(1))
    fmap, m = flip_error(image(), image())
    assert fmap is None and m["flip_error"].startswith("SystemExit")
    metrics, maps = image_metrics(image(), image(), tolerance=0.01)
    assert "flip_error" in metrics and "flip" not in maps and "ssim" in metrics


def test_gbuffer_identical_and_known_errors():
    ref = gbuffer()
    m, _ = gbuffer_metrics(ref, {k: v.copy() for k, v in ref.items()}, options.resolve({}, "gbuffer").params)
    assert m["id_mismatch_fraction"] == 0 and m["depth_rel_error_max"] == 0
    assert m["normal_angle_deg_max"] == 0 and m["uv_error_max"] == 0

    test = {k: v.copy() for k, v in ref.items()}
    test["object_id"][0, :4] = 2                                   # 4 pixels see another object
    test["depth"][5, 5] = 5.0 * (1 + 1e-3)                          # 1e-3 relative
    a = math.radians(1.0)
    test["normal"][6, 6] = [0.0, math.sin(a), -math.cos(a)]         # 1 degree off
    test["uv"][7, 7] += [0.0, 0.5]
    test["albedo"][8, 8] += 0.1
    p = options.resolve({}, "gbuffer").params
    m, maps = gbuffer_metrics(test, ref, p)
    n = 24 * 32
    assert m["id_mismatch_fraction"] == pytest.approx(4 / n)
    assert m["depth_rel_error_max"] == pytest.approx(1e-3, rel=1e-4)   # float32 depth storage
    assert m["normal_angle_deg_max"] == pytest.approx(1.0, rel=1e-4)
    assert m["uv_error_max"] == pytest.approx(0.5, rel=1e-6)
    assert m["albedo_error_max"] == pytest.approx(0.1, rel=1e-5)
    for key in ("depth", "normal", "uv", "albedo"):
        assert m[f"{key}_bad_fraction"] == pytest.approx(1 / (n - 4))
    assert (maps["gbuffer_errors"] == 1).sum() == 4 and (maps["gbuffer_errors"] == 2).sum() == 1


def test_stable_mask_excludes_edge_ties():
    ref, test = gbuffer(), gbuffer()
    test["triangle_id"][2, 2] = 7
    test["object_id"][10, 10] = 0
    mask = stable_mask(test, ref)
    assert not mask[2, 2] and not mask[10, 10] and mask.sum() == 24 * 32 - 2
    ref["object_id"][:, 16:] = 2
    test["object_id"][:, 16:] = 2
    wide = stable_mask(test, ref, ssaa=4)        # columns 15, 16 border the silhouette
    assert not wide[:, 15].any() and not wide[:, 16].any() and wide[:, 12].all()


def ztest_trial(rng, h, w, spp, var, shift_se=0.0, alpha=0.05):
    truth = rng.uniform(0.2, 0.8, (h, w, 3))
    se = np.sqrt(var / spp)
    golden_mean = truth + rng.normal(0.0, se, truth.shape)
    params = {"alpha": alpha, "variance_floor": 0.0, "bias_alpha": 0.01}
    return ztest_metrics(truth + shift_se * se, golden_mean, np.full(truth.shape, var), spp, params)[0]


def test_ztest_false_positive_rate_is_nominal():
    """An unbiased impl against a noisy golden: the Sidak-corrected whole-image test must
    reject at the nominal family-wise rate alpha (here 0.2 over 400 trials: 80 +- 8)."""
    rng = np.random.default_rng(7)
    rejections = sum(ztest_trial(rng, 8, 8, 64, 0.04, alpha=0.2)["z_pass_fraction"] < 1.0
                     for _ in range(400))
    assert 80 - 4 * 8 <= rejections <= 80 + 4 * 8


def test_ztest_rejects_bias_and_reports_it():
    rng = np.random.default_rng(8)
    m = ztest_trial(rng, 16, 16, 64, 0.04, shift_se=8.0, alpha=0.01)
    assert m["z_pass_fraction"] < 0.05 and m["bh_rejections"] > 0.9 * 16 * 16 * 3
    assert m["bias"] > 0 and m["bias_z"] > 50


def test_ztest_variance_floor_and_spp():
    mean = np.full((4, 4, 3), 0.5)
    params = {"alpha": 0.01, "variance_floor": 1e-4, "bias_alpha": 0.01}
    # zero golden variance: the floor makes a 1e-6 difference harmless (z = 1e-6 / sqrt(1e-4/16))
    m, _ = ztest_metrics(mean + 1e-6, mean, np.zeros_like(mean), 16, params)
    assert m["z_pass_fraction"] == 1.0 and m["z_max"] == pytest.approx(1e-6 / math.sqrt(1e-4 / 16))
    with pytest.raises(compare.ComparisonError, match="spp"):
        ztest_metrics(mean, mean, np.zeros_like(mean), 0, params)


def test_gates_headroom_and_nan():
    g = options.Gate("x", "max", 0.1, 0.0, "u", "why")
    assert g.passes(0.05) and g.headroom(0.05) == pytest.approx(0.5)
    assert not g.passes(0.2) and g.headroom(0.2) < 0
    assert not g.passes(math.nan)
    s = options.Gate("ssim", "min", 0.99, 1.0, "u", "why")
    assert s.passes(0.995) and s.headroom(0.995) == pytest.approx(0.5)
    assert not s.passes(0.98)


def test_compare_pass_book_status_and_near_threshold():
    ref = image()
    golden = SimpleNamespace(book=ref, gbuffer=gbuffer())
    impl = SimpleNamespace(color=ref.copy(), gbuffer=gbuffer())
    policy = options.resolve({}, "book")
    comp = compare_pass("book", policy, impl, golden)
    assert comp.status == "pass" and not comp.near_threshold
    impl.color = ref + 0.0019            # just under max_abs_error_stable's 2e-3: near threshold
    comp = compare_pass("book", policy, impl, golden, flip=False)
    assert comp.status == "fail"         # mean_abs_error 1.9e-3 > its 2e-4 gate
    loose = options.resolve({"book": {"mean_abs_error": 0.002}}, "book")
    comp = compare_pass("book", loose, impl, golden, flip=False)
    assert comp.status == "pass" and comp.near_threshold
    impl.color = ref * 1.02               # a 2 % albedo-like change
    comp = compare_pass("book", policy, impl, golden, flip=False)
    assert comp.status == "fail" and any("max_abs_error_stable" in line for line in comp.failure_lines())
