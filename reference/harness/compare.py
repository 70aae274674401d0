"""Metrics and policy decisions of the golden harness (one comparison = one scene x pass).

Every metric of a pass is computed and stored, whether or not the policy gates on it:
max/mean abs error, RMSE, PSNR, fraction of pixels over a tolerance, SSIM (scikit-image,
explicit ``data_range``, with its map), FLIP (flip-evaluator, guarded so it can never end the
process), plus the G-buffer metrics (object-id mismatches, depth / normal / uv / albedo errors
on id-agreeing pixels) and the statistical z-test of the ``pbr`` pass.

Ties (:mod:`.ties`: pixel centres exactly on a boundary, where impl's tie rule and Mitsuba's may
both be right) are classified from the two G-buffers and excluded from every gate they can
flip: the id mismatch and the depth / normal / uv / albedo fractions of the ``gbuffer`` pass,
and ``max_abs_error_stable``, ``mean_abs_error``, ``over_tolerance_fraction`` and ``ssim`` of
the ``book`` pass (metrics with ties kept are stored as ``*_all``). ``tie_pixels`` counts them.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from impl.scene.results import GBUFFER_CHANNELS

from . import options
from .options import NEAR_THRESHOLD_HEADROOM, Policy
from .ties import Ties, find_ties, subsample_ties

GBUFFER_KEYS = tuple(GBUFFER_CHANNELS)      # impl.scene.results: the channels both sides give


class ComparisonError(ValueError):
    """Images that cannot be compared (shape mismatch, missing channels)."""


@dataclass
class Comparison:
    """The outcome of one scene x pass: status ``"pass"`` or ``"fail"``, every metric, the
    evaluated gates, and the arrays the report shows (``images``: impl/golden display RGB in
    linear [0, 1]; ``maps``: diagnostic maps)."""
    status: str
    metrics: dict[str, float]
    gates: list[dict]
    images: dict[str, np.ndarray] = field(default_factory=dict)
    maps: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def near_threshold(self) -> bool:
        heads = [g["headroom"] for g in self.gates if g["threshold"] is not None]
        return self.status == "pass" and any(h < NEAR_THRESHOLD_HEADROOM for h in heads)

    def failure_lines(self) -> list[str]:
        out = []
        for g in self.gates:
            if not g["passed"]:
                op = "<=" if g["bound"] == "max" else ">="
                out.append(f"{g['metric']} = {g['value']:.6g} (needs {op} {g['threshold']:.6g})")
        return out


# --------------------------------------------------------------------------- image metrics

def _check_pair(test: np.ndarray, ref: np.ndarray, what: str) -> tuple[np.ndarray, np.ndarray]:
    test = np.asarray(test, np.float64)
    ref = np.asarray(ref, np.float64)
    if test.shape != ref.shape:
        raise ComparisonError(f"{what}: impl image has shape {test.shape}, golden {ref.shape}; "
                              f"the fixture's [image] size and the golden disagree (re-render "
                              f"the golden if the size changed on purpose)")
    return test, ref


def flip_error(test: np.ndarray, ref: np.ndarray) -> tuple[np.ndarray | None, dict]:
    """FLIP (LDR, linear inputs clipped to [0, 1], default 67 pixels per degree).

    flip-evaluator calls ``sys.exit`` on bad arguments and is C++ underneath, so the inputs
    are checked here first (shape (H, W, 3), finite) and any exception, ``SystemExit``
    included, becomes ``{"flip_error": message}`` instead of ending the session."""
    try:
        if test.ndim != 3 or test.shape[2] != 3 or test.shape != ref.shape:
            raise ValueError(f"FLIP needs two (H, W, 3) images of one shape, got {test.shape}, {ref.shape}")
        a = np.ascontiguousarray(np.clip(np.nan_to_num(ref), 0.0, 1.0), np.float32)
        b = np.ascontiguousarray(np.clip(np.nan_to_num(test), 0.0, 1.0), np.float32)
        import flip_evaluator
        fmap, mean, _ = flip_evaluator.evaluate(a, b, "LDR", inputsRGB=False, applyMagma=False,
                                                computeMeanError=True)
        fmap = np.asarray(fmap, np.float32).reshape(a.shape[:2])
        return fmap, {"flip_mean": float(mean), "flip_median": float(np.median(fmap)),
                      "flip_p95": float(np.percentile(fmap, 95)),
                      "flip_p99": float(np.percentile(fmap, 99)), "flip_max": float(fmap.max())}
    except BaseException as exc:            # noqa: BLE001 - SystemExit from flip must not escape
        if isinstance(exc, KeyboardInterrupt):
            raise
        return None, {"flip_error": f"{type(exc).__name__}: {exc}"}


def image_metrics(test: np.ndarray, ref: np.ndarray, *, tolerance: float,
                  data_range: float = 1.0, flip: bool = True) -> tuple[dict, dict]:
    """The image metric panel of ``test`` against ``ref`` ((H, W, C) linear floats).

    PSNR and SSIM use the explicit ``data_range`` (the peak of the value range).
    ``over_tolerance_fraction`` is the fraction of pixels with any channel off by more than
    ``tolerance``. Returns (metrics, maps) with maps ``signed_diff`` (impl - golden, mean over
    channels), ``ssim`` and ``flip``."""
    from skimage.metrics import structural_similarity

    test, ref = _check_pair(test, ref, "image")
    finite = np.isfinite(test) & np.isfinite(ref)
    diff = np.where(finite, test - ref, np.inf)
    absd = np.abs(diff)
    mse = float(np.mean(np.where(finite, diff, 0.0) ** 2)) if finite.all() else math.inf
    m = {
        "max_abs_error": float(absd.max()),
        "mean_abs_error": float(absd.mean()),
        "rmse": math.sqrt(mse),
        "psnr": (math.inf if mse == 0 else -math.inf if not math.isfinite(mse)   # NaN/inf pixels
                 else 10 * math.log10(data_range ** 2 / mse)),
        "over_tolerance_fraction": float(np.mean(np.any(absd > tolerance, axis=-1))),
        "nonfinite_pixels": int(np.sum(~np.all(finite, axis=-1))),
        "data_range": float(data_range),
        "tolerance": float(tolerance),
    }
    maps = {"signed_diff": np.where(np.all(finite, -1), np.mean(np.where(finite, diff, 0), -1), np.nan)}
    t0, r0 = np.nan_to_num(test, posinf=0, neginf=0), np.nan_to_num(ref, posinf=0, neginf=0)
    win = min(7, *[s if s % 2 else s - 1 for s in test.shape[:2]])
    if win >= 3:
        s, smap = structural_similarity(t0, r0, data_range=data_range, channel_axis=-1,
                                        full=True, win_size=win)
        m["ssim"] = float(s)
        maps["ssim"] = np.mean(smap, axis=-1)
    else:
        m["ssim"] = math.nan
    if flip:
        fmap, fm = flip_error(t0, r0)
        m.update(fm)
        if fmap is not None:
            maps["flip"] = fmap
    return m, maps


# --------------------------------------------------------------------------- G-buffer

def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle between vectors in degrees, accurate for small angles (atan2 of |a x b|, a.b)."""
    cross = np.linalg.norm(np.cross(a, b), axis=-1)
    dot = np.sum(a * b, axis=-1)
    return np.degrees(np.arctan2(cross, dot))


#: G-buffer error classes of the report's map (images.GBUFFER_CLASSES has their colours).
CLASS_AGREE, CLASS_ID, CLASS_DEPTH, CLASS_NORMAL, CLASS_UV, CLASS_ALBEDO, CLASS_TIE = range(7)


def gbuffer_metrics(test: dict, ref: dict, params: dict, ties: Ties | None = None) -> tuple[dict, dict]:
    """Object-id mismatch fraction over all pixels and, on pixels where both hit the same
    object, the relative depth error, shading/geometric normal angle error (degrees), uv
    error (Euclidean) and albedo error (max over channels), each as max, mean and the
    fraction above its tolerance. Tie pixels (``ties``) are left out of all of them
    (``id_mismatch_fraction_all`` keeps them) and get their own class in the error map."""
    for name, gb in (("impl", test), ("golden", ref)):
        missing = [k for k in GBUFFER_KEYS if k not in gb]
        if missing:
            raise ComparisonError(f"{name} G-buffer: expected keys {list(GBUFFER_KEYS)}, missing {missing}")
    ids_t, ids_r = np.asarray(test["object_id"]), np.asarray(ref["object_id"])
    if ids_t.shape != ids_r.shape:
        raise ComparisonError(f"G-buffer: impl has shape {ids_t.shape}, golden {ids_r.shape}")
    tie = Ties.none(ids_r.shape).mask if ties is None else ties.mask
    agree = (ids_t == ids_r) & (ids_r > 0)
    n_agree = int(agree.sum())
    m = {"id_mismatch_fraction": float(np.mean((ids_t != ids_r) & ~tie)),
         "id_mismatch_fraction_all": float(np.mean(ids_t != ids_r)),
         **(ties.counts() if ties is not None else Ties.none(ids_r.shape).counts()),
         "foreground_fraction": float(np.mean(ids_r > 0)),
         "triangle_mismatch_fraction": float(np.mean(
             np.asarray(test["triangle_id"])[agree] != np.asarray(ref["triangle_id"])[agree]))
         if n_agree else 0.0}

    agree &= ~tie
    t, r = ({k: np.asarray(gb[k], np.float64)[agree] for k in ("depth", "normal", "geo_normal", "uv", "albedo")}
            for gb in (test, ref))
    errors = {
        "depth": np.abs(t["depth"] - r["depth"]) / np.maximum(np.abs(r["depth"]), 1e-30),
        "normal": _angle_deg(t["normal"], r["normal"]),
        "geo_normal": _angle_deg(t["geo_normal"], r["geo_normal"]),
        "uv": np.linalg.norm(t["uv"] - r["uv"], axis=-1),
        "albedo": np.max(np.abs(t["albedo"] - r["albedo"]), axis=-1),
    }
    tol = {"depth": params["depth_tolerance"], "normal": params["normal_tolerance_deg"],
           "geo_normal": params["normal_tolerance_deg"], "uv": params["uv_tolerance"],
           "albedo": params["albedo_tolerance"]}
    names = {"depth": "depth_rel_error", "normal": "normal_angle_deg",
             "geo_normal": "geo_normal_angle_deg", "uv": "uv_error", "albedo": "albedo_error"}
    for key, e in errors.items():
        e = np.where(np.isfinite(e), e, np.inf)
        m[f"{names[key]}_max"] = float(e.max()) if e.size else 0.0
        m[f"{names[key]}_mean"] = float(e.mean()) if e.size else 0.0
        m[f"{key}_bad_fraction"] = float(np.mean(e > tol[key])) if e.size else 0.0

    # An error-class map: which test each pixel fails (for the report).
    classes = np.full(ids_r.shape, CLASS_AGREE, np.int8)
    classes[ids_t != ids_r] = CLASS_ID
    for code, key in ((CLASS_DEPTH, "depth"), (CLASS_NORMAL, "normal"), (CLASS_UV, "uv"),
                      (CLASS_ALBEDO, "albedo")):
        full = np.zeros(ids_r.shape, bool)
        full[agree] = errors[key] > tol[key]
        classes[full & (classes == CLASS_AGREE)] = code
    classes[tie] = CLASS_TIE
    return m, {"gbuffer_errors": classes}


def normal_display(gb: dict) -> np.ndarray:
    """Shading normals as colours ``n * 0.5 + 0.5`` (background black), the G-buffer's picture."""
    n = np.asarray(gb["normal"], np.float64)
    return np.where((np.asarray(gb["object_id"]) > 0)[..., None], n * 0.5 + 0.5, 0.0)


def stable_mask(test_gb: dict, ref_gb: dict, ssaa: int = 1, ties: Ties | None = None) -> np.ndarray:
    """Pixels whose object and triangle ids agree in both G-buffers (no edge tie) and that are
    no tie of another kind (``ties``: texel ties keep their ids). With supersampling,
    sub-samples see up to half a pixel around the centre, so pixels next to a silhouette
    (object id change in the 3x3 neighbourhood) are excluded as well."""
    ids_t, ids_r = np.asarray(test_gb["object_id"]), np.asarray(ref_gb["object_id"])
    mask = (ids_t == ids_r) & (np.asarray(test_gb["triangle_id"]) == np.asarray(ref_gb["triangle_id"]))
    if ties is not None:
        mask &= ~ties.mask
    if ssaa > 1:
        pad = np.pad(ids_r, 1, mode="edge")
        h, w = ids_r.shape
        for dy in range(3):
            for dx in range(3):
                mask &= pad[dy:dy + h, dx:dx + w] == ids_r
    return mask


# --------------------------------------------------------------------------- statistics (pbr)

def ztest_metrics(test: np.ndarray, mean: np.ndarray, variance: np.ndarray, spp: int,
                  params: dict, dof: int | None = None) -> tuple[dict, dict]:
    """Per-pixel two-sided z-test of ``test`` against the golden mean, with the golden's
    standard error ``sqrt(max(var, variance_floor) / spp)``; Sidak correction over all
    pixel-channels (family-wise false-positive rate ``alpha``), as Mitsuba's test_renders.
    A pixel passes when all of its channels pass. When the variance was *estimated* from
    ``dof + 1`` independent images (meta.json ``pbr.images``), the statistic follows Student's
    t with ``dof`` degrees of freedom, whose heavier tails set the critical value instead of
    the normal's. Also the bias of the mean error (relative to the golden's mean) and the
    Benjamini-Hochberg rejection count (info)."""
    from scipy import stats

    test, mean = _check_pair(test, mean, "pbr")
    variance = np.asarray(variance, np.float64)
    if variance.shape != mean.shape:
        raise ComparisonError(f"pbr: variance has shape {variance.shape}, mean {mean.shape}")
    if spp < 1:
        raise ComparisonError(f"pbr: expected the golden's spp >= 1 in meta.json, got {spp}")
    alpha = params["alpha"]
    se = np.sqrt(np.maximum(variance, params["variance_floor"]) / spp)
    z = np.abs(test - mean) / se
    z = np.where(np.isfinite(z), z, np.inf)
    n = z.size
    alpha_pixel = -math.expm1(math.log1p(-alpha) / n)       # Sidak: 1 - (1 - alpha)^(1/n)
    dist = stats.norm if dof is None else stats.t(dof)
    z_crit = float(dist.isf(alpha_pixel / 2))
    accept = np.all(z <= z_crit, axis=-1)
    p = (2 * dist.sf(z)).ravel()
    ranked = np.sort(p)
    below = ranked <= alpha * np.arange(1, n + 1) / n
    bh = int(np.nonzero(below)[0].max() + 1) if below.any() else 0
    diff = test - mean
    gmean = float(np.mean(mean))
    m = {"z_pass_fraction": float(accept.mean()), "z_max": float(z.max()),
         "z_mean": float(z.mean()), "z_critical": z_crit, "alpha_pixel": alpha_pixel,
         "bh_rejections": bh, "spp": int(spp), "dof": math.inf if dof is None else int(dof),
         **bias_metrics(float(np.mean(diff)), gmean, variance, spp, params["bias_alpha"])}
    return m, {"z": np.max(z, axis=-1) / z_crit}


def bias_metrics(bias: float, golden_mean: float, variance: np.ndarray, spp: int, alpha: float) -> dict:
    """The image-wide bias ``mean(impl - golden)`` against the Monte Carlo noise of the golden's
    mean. Pixels are independent; the three channels of a pixel come from the same paths, so
    the variance of their sum is bounded by ``(sum_c sigma_c)^2`` (Cauchy-Schwarz) and the
    standard error of the mean over all n pixel-channels is ``sqrt(sum_px (sum_c sigma_c)^2 /
    spp) / n`` (raw variance: the z-test's floor is for rounding, not noise). The bias is
    *significant* when ``|bias| / se`` exceeds the two-sided normal quantile at ``alpha``;
    ``bias_relative_significant`` is ``bias_relative`` then, else 0: a correct impl fails the
    bias gate with probability <= alpha at any spp, and a scene fails it only where today's
    ``bias_relative`` gate fails too (never looser)."""
    from scipy import stats

    sigma = np.sqrt(np.maximum(np.asarray(variance, np.float64), 0.0))
    n = sigma.size
    se = math.sqrt(float(np.sum(np.sum(sigma.reshape(-1, sigma.shape[-1]), axis=-1) ** 2)) / spp) / n
    z = 0.0 if bias == 0.0 else (math.copysign(math.inf, bias) if se == 0.0 else bias / se)
    z_crit = float(stats.norm.isf(alpha / 2))
    relative = abs(bias) / max(abs(golden_mean), 1e-12)
    return {"bias": bias, "bias_relative": relative, "bias_se_relative": se / max(abs(golden_mean), 1e-12),
            "bias_z": z, "bias_z_critical": z_crit,
            "bias_relative_significant": relative if abs(z) > z_crit else 0.0}


# --------------------------------------------------------------------------- decisions

def evaluate_gates(policy: Policy, metrics: dict) -> list[dict]:
    out = []
    for g in policy.gates:
        value = metrics.get(g.metric, math.nan)
        out.append({"metric": g.metric, "bound": g.bound, "threshold": g.threshold,
                    "value": value, "passed": g.passes(value), "headroom": g.headroom(value),
                    "unit": g.unit, "why": g.why, "overridden": g.metric in policy.overrides})
    return out


UNTIED_BOOK_METRICS = ("mean_abs_error", "over_tolerance_fraction", "ssim")


def pass_ties(pass_name: str, impl, golden, scene=None, ssaa: int = 1,
              gbuffer_params: dict | None = None) -> Ties | None:
    """The ties a pass excuses (:func:`.ties.find_ties`; ``None`` without both G-buffers).
    The G-buffer parameters are the scene's ``[compare.gbuffer]`` ones. The book pass
    samples the pixel centre only for an odd ssaa N, so for an even N no centre tie can
    change its colour; with N > 1 it adds the sub-sample ties (:func:`.ties.subsample_ties`)."""
    gb_t, gb_r = getattr(impl, "gbuffer", None), getattr(golden, "gbuffer", None)
    if gb_t is None or gb_r is None:
        return None
    if gbuffer_params is None:
        gbuffer_params = options.resolve(getattr(scene, "compare", None) or {}, "gbuffer").params
    if pass_name != "book" or ssaa <= 1:
        return find_ties(gb_t, gb_r, gbuffer_params, scene)
    centre = (find_ties(gb_t, gb_r, gbuffer_params, scene) if ssaa % 2
              else Ties.none(np.shape(gb_r["object_id"])))
    sub = subsample_ties(gb_t, gb_r, gbuffer_params, scene, ssaa)
    return dataclasses.replace(centre, subsample=sub)


def compare_pass(pass_name: str, policy: Policy, impl, golden, *, ssaa: int = 1,
                 spp: int | None = None, dof: int | None = None, flip: bool = True,
                 scene=None) -> Comparison:
    """Compare one pass. ``impl`` has ``color`` and ``gbuffer`` (:mod:`impl.scene.results`);
    ``golden`` has ``gbuffer``, ``book``, ``pbr``, ``pbr_variance`` (:mod:`reference.goldens`).
    With the loaded ``scene`` edge and texel ties are told as well as surface ties (:mod:`.ties`)."""
    p = policy.params
    if pass_name == "gbuffer":
        ties = pass_ties("gbuffer", impl, golden, scene, gbuffer_params=p)
        gm, gmaps = gbuffer_metrics(impl.gbuffer, golden.gbuffer, p, ties)
        test_img, ref_img = normal_display(impl.gbuffer), normal_display(golden.gbuffer)
        im, imaps = image_metrics(test_img, ref_img, tolerance=p["albedo_tolerance"], flip=flip)
        metrics, maps = {**im, **gm}, {**imaps, **gmaps}
    elif pass_name == "book":
        test_img, ref_img = impl.color, golden.book
        metrics, maps = image_metrics(test_img, ref_img, tolerance=p["tolerance"], flip=flip)
        ties = pass_ties("book", impl, golden, scene, ssaa)
        tie = ties.mask if ties is not None else np.zeros(np.shape(ref_img)[:2], bool)
        untied = metrics
        if tie.any():       # tie pixels take the golden's value: out of means, counts and SSIM
            patched = np.where(tie[..., None], np.asarray(ref_img, np.float64), test_img)
            untied, _ = image_metrics(patched, ref_img, tolerance=p["tolerance"], flip=False)
        for key in UNTIED_BOOK_METRICS:
            metrics[f"{key}_all"], metrics[key] = metrics[key], untied[key]
        metrics["tie_pixels"] = int(tie.sum())
        mask = stable_mask(impl.gbuffer, golden.gbuffer, ssaa, ties) if golden.gbuffer is not None \
            else np.ones(np.shape(ref_img)[:2], bool)
        err = np.max(np.abs(np.asarray(test_img, np.float64) - ref_img), axis=-1)[mask]
        metrics["max_abs_error_stable"] = float(np.nan_to_num(err, nan=np.inf).max()) if err.size else 0.0
        metrics["stable_fraction"] = float(mask.mean())
    elif pass_name == "pbr":
        test_img, ref_img = impl.color, golden.pbr
        data_range = max(1.0, float(np.nanmax(ref_img)))
        metrics, maps = image_metrics(test_img, ref_img, tolerance=p["tolerance"],
                                      data_range=data_range, flip=flip)
        zm, zmaps = ztest_metrics(test_img, ref_img, golden.pbr_variance, spp or 0, p, dof)
        metrics.update(zm)
        maps.update(zmaps)
    else:
        raise ValueError(f"pass: expected one of gbuffer, book, pbr, got {pass_name!r}")
    gates = evaluate_gates(policy, metrics)
    status = "pass" if all(g["passed"] for g in gates) else "fail"
    return Comparison(status, metrics, gates, {"impl": np.asarray(test_img), "golden": np.asarray(ref_img)}, maps)
