"""Ties are not errors (reference/harness/ties.py): pixel centres exactly on a boundary, where
impl's tie rule and Mitsuba's may both be right, are told apart from mistakes and excluded
from the gates they can flip -- and nothing else is.

The tie fixtures (tests/scenes/ch15_tie_*.toml) fail several gates without the rule (checked
here by comparing without the scene, which turns tie detection off) and pass with it, under
the default thresholds. The synthetic cases check that equal depths, a near miss of an edge or
a uv off a texel edge are not excused."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from impl.render import render
from impl.scene import load_scene
from reference.goldens import golden_state, read_golden
from reference.harness import images, options
from reference.harness.compare import CLASS_TIE, compare_pass, gbuffer_metrics
from reference.harness.ties import edge_distances_px, find_ties, subsample_ties

TIE_FIXTURES = {
    # fixture: (tie kind the fixture is about, gates that fail without the tie rule)
    "ch15_tie_room_corner": ("surface", {"gbuffer": {"id_mismatch_fraction"},
                                         "book": {"mean_abs_error", "over_tolerance_fraction", "ssim"}}),
    "ch15_tie_floor_edge": ("edge", {"gbuffer": {"id_mismatch_fraction"},
                                     "book": {"mean_abs_error", "over_tolerance_fraction", "ssim"}}),
    "ch15_tie_texel_edge": ("texel", {"gbuffer": {"albedo_bad_fraction"},
                                      "book": {"max_abs_error_stable", "mean_abs_error",
                                               "over_tolerance_fraction", "ssim"}}),
    "ch15_tie_ssaa_edge": ("subsample", {"gbuffer": set(),
                                         "book": {"mean_abs_error", "over_tolerance_fraction", "ssim"}}),
}
GPARAMS = options.resolve({}, "gbuffer").params


@pytest.fixture(scope="module")
def loaded(request):
    harness = request.config.pluginmanager.get_plugin("golden-harness")
    out = {}
    for name in list(TIE_FIXTURES) + ["ch15_tie_depth_order"]:
        scene = load_scene(harness.scenes_dir / f"{name}.toml")
        golden = read_golden(name, root=harness.golden_dir)
        if golden_state(scene, golden).status != "ok":
            pytest.fail(f"tie tests need a fresh golden of {name}: run  python -m reference render {name}")
        out[name] = (scene, golden, render(scene))
    return out


def failing(comp):
    return {g["metric"] for g in comp.gates if not g["passed"]}


# --------------------------------------------------------------------------- geometry

def flat_scene(width=64, height=64, pixel_aspect=1.0, vertices=((0, -1, 2), (0, 1, 2), (1, 0, 2))):
    """Camera at the origin looking along +z, fov 90; one triangle (x = 0 edge on the centre line)."""
    cam = SimpleNamespace(position=np.zeros(3), target=np.array([0.0, 0, 1]), up=None, orientation=None,
                          fov_x=90.0, near=0.1, far=100.0, pixel_aspect=pixel_aspect)
    obj = SimpleNamespace(name="t", positions=np.array(vertices, float), indices=np.array([[0, 1, 2]]),
                          quaternion=None, orientation=None, scale=np.ones(3), position=np.zeros(3),
                          material=SimpleNamespace(texture=None))
    return SimpleNamespace(camera=cam, objects=(obj,), image=SimpleNamespace(width=width, height=height),
                           compare={})


def test_edge_distance_is_in_pixels_and_signed():
    """The edge x = 0 projects to the column boundary x = 32 px: the centres of columns 31 and
    32 lie 0.5 px outside and inside; the edge from (0, 1, 2) to (1, 0, 2) (x + y = 1 at z = 2,
    the image line (px - 32) - (32 - py) = 16) is |.| / sqrt(2) px away."""
    scene = flat_scene()
    pix = np.array([[31.5, 32.5], [32.5, 32.5], [40.5, 20.5]])          # (x, y) pixel centres
    d = edge_distances_px(scene, pix, np.zeros(3, int), np.zeros(3, int))
    assert d[0, 0] == pytest.approx(-0.5, abs=1e-12) and d[1, 0] == pytest.approx(0.5, abs=1e-12)
    # pixel (row 20, col 40): centre (40.5, 20.5), line x' + y' = 16 with x' = px - 32, y' = 32 - py
    assert d[2, 1] == pytest.approx((16 - (8.5 + 11.5)) / math.sqrt(2), abs=1e-9)
    # pixel_aspect 2: zoom_y doubles, the vertical distances (in pixels) double; x = 0 stays put
    wide = edge_distances_px(flat_scene(pixel_aspect=2.0), pix, np.zeros(3, int), np.zeros(3, int))
    assert wide[0, 0] == pytest.approx(-0.5, abs=1e-12)


def synthetic(scene, h=64, w=64):
    """Two G-buffers of 'the triangle at depth 2' where it covers the pixel centre."""
    rows, cols = np.mgrid[0:h, 0:w]
    d = edge_distances_px(scene, np.stack([cols.ravel() + 0.5, rows.ravel() + 0.5], 1),
                          np.zeros(h * w, int), np.zeros(h * w, int)).min(1).reshape(h, w)
    cover = d > 0
    gb = {"depth": np.where(cover, 2.0, np.inf).astype(np.float32),
          "normal": np.zeros((h, w, 3), np.float32), "geo_normal": np.zeros((h, w, 3), np.float32),
          "uv": np.zeros((h, w, 2), np.float32), "object_id": cover.astype(np.int32),
          "triangle_id": np.where(cover, 0, -1).astype(np.int32), "albedo": np.zeros((h, w, 3), np.float32)}
    return gb, {k: v.copy() for k, v in gb.items()}, d


def test_edge_ties_need_the_centre_on_the_edge():
    scene = flat_scene()
    ref, test, _ = synthetic(scene)
    # a renderer that misses the triangle at pixel (row 32, col 40), 8.5 px inside, is wrong ...
    inside = (32, 40)
    test["object_id"][inside], test["depth"][inside], test["triangle_id"][inside] = 0, np.inf, -1
    # ... and so is one that covers a pixel whose centre is 0.5 px outside (col 31)
    outside = (32, 31)
    test["object_id"][outside], test["depth"][outside], test["triangle_id"][outside] = 1, 2.0, 0
    ties = find_ties(test, ref, GPARAMS, scene)
    assert not ties.mask.any()
    # an edge exactly through the centres of column 32: x = 1/64 at z = 1 is 32 (1 + 1/64) = 32.5 px
    shifted = flat_scene(vertices=((1 / 64, -1, 1), (1 / 64, 1, 1), (1, 0, 1)))
    ref, test, d = synthetic(shifted)
    on_edge = np.isclose(d, 0.0, atol=1e-9)
    assert on_edge[:, 32].sum() > 10               # column 32's centres lie on the edge
    test["object_id"][on_edge] = 1 - test["object_id"][on_edge]      # the other side of the tie
    test["triangle_id"][on_edge] = np.where(test["object_id"][on_edge] > 0, 0, -1)
    test["depth"][on_edge] = np.where(test["object_id"][on_edge] > 0, 2.0, np.inf)
    ties = find_ties(test, ref, GPARAMS, shifted)
    assert ties.edge[on_edge].all() and ties.mask.sum() == on_edge.sum()
    assert not find_ties(test, ref, {**GPARAMS, "tie_edge_px": 0.0}, shifted).mask.any()
    assert not find_ties(test, ref, GPARAMS, None).mask.any()      # no scene: no ties at all


def test_subsample_ties_need_a_sample_on_the_edge():
    """An edge at x = 32.25 px (x = 1/128 at z = 1): the 2x2 samples of column 32 sit at 32.25
    and 32.75, so one is on the edge; those of column 31 are 0.5 px away; with 3x3 samples
    (32 + 1/6, 1/2, 5/6) none is on it; without supersampling there is nothing to tell."""
    scene = flat_scene(vertices=((1 / 128, -1, 1), (1 / 128, 1, 1), (1, 0, 1)))
    ref, test, _ = synthetic(scene)
    mid = np.s_[16:48, 16:48]    # far from the slanted edges (which pass near a sample by chance)
    two = subsample_ties(test, ref, GPARAMS, scene, 2)[mid]
    assert two[:, 32 - 16].all() and two.sum() == two.shape[0]
    assert not subsample_ties(test, ref, GPARAMS, scene, 3)[mid].any()
    assert not subsample_ties(test, ref, GPARAMS, scene, 1).any()


def test_equal_depths_alone_are_no_tie(loaded):
    """The other wall's id at the same depth inside a wall (as a mirrored or re-tessellated mesh
    would report) is an error, and so is the right id at a depth 2 depth-tolerances off."""
    scene, golden, impl = loaded["ch15_tie_room_corner"]
    test = {k: v.copy() for k, v in impl.gbuffer.items()}
    ref = golden.gbuffer
    ties0 = find_ties(test, ref, GPARAMS, scene).mask
    right_wall = (ref["object_id"] == 1) & (test["object_id"] == 1) & ~ties0
    test["object_id"][right_wall] = 2                        # left wall's id, same depth
    t = find_ties(test, ref, GPARAMS, scene)
    assert not t.mask[right_wall].any()
    m, _ = gbuffer_metrics(test, ref, GPARAMS, t)
    assert m["id_mismatch_fraction"] >= right_wall.mean() > 0.1


def test_texel_ties_need_both_uvs_at_one_texel_edge(loaded):
    scene, golden, impl = loaded["ch15_tie_texel_edge"]
    base = find_ties(impl.gbuffer, golden.gbuffer, GPARAMS, scene)
    assert base.texel.sum() > 0 and not (base.surface | base.edge).any()
    test = {k: v.copy() for k, v in impl.gbuffer.items()}
    test["uv"][..., 0] += np.float32(0.3 / 64)              # 0.3 texel: under uv_tolerance, off the edge
    moved = find_ties(test, golden.gbuffer, GPARAMS, scene)
    assert not moved.texel.any()
    bilinear = dict(GPARAMS, tie_texel=0.0)
    assert not find_ties(impl.gbuffer, golden.gbuffer, bilinear, scene).texel.any()


# --------------------------------------------------------------------------- the fixtures

@pytest.mark.parametrize("name", sorted(TIE_FIXTURES))
def test_tie_fixture_passes_only_by_its_ties(loaded, name):
    scene, golden, impl = loaded[name]
    kind, fail_without = TIE_FIXTURES[name]
    for p in ("gbuffer", "book"):
        policy = options.resolve(scene.compare, p)
        with_ties = compare_pass(p, policy, impl, golden, ssaa=scene.image.ssaa, flip=False, scene=scene)
        assert with_ties.status == "pass", (name, p, with_ties.failure_lines())
        assert (with_ties.metrics["tie_pixels"] > 0) == bool(fail_without[p])
        without = compare_pass(p, policy, impl, golden, ssaa=scene.image.ssaa, flip=False)
        assert without.metrics["tie_pixels"] == 0
        assert fail_without[p] <= failing(without), (name, p, without.failure_lines())
    if kind == "subsample":         # G-buffer centres are 0.25 px off the edge: no G-buffer tie
        return
    gb = compare_pass("gbuffer", options.resolve({}, "gbuffer"), impl, golden, flip=False, scene=scene)
    assert gb.metrics[f"tie_{kind}_pixels"] > 0
    classes = gb.maps["gbuffer_errors"]
    assert (classes == CLASS_TIE).sum() == gb.metrics["tie_pixels"]
    assert images.GBUFFER_CLASSES[CLASS_TIE][0].startswith("tie")
    # every excused pixel is one the two renderers disagree on, and a handful of the image
    assert gb.metrics["tie_pixels"] < 0.03 * classes.size


def test_book_all_pixel_metrics_keep_the_ties(loaded):
    scene, golden, impl = loaded["ch15_tie_room_corner"]
    comp = compare_pass("book", options.resolve({}, "book"), impl, golden, flip=False, scene=scene)
    m = comp.metrics
    assert m["mean_abs_error_all"] > 10 * m["mean_abs_error"] and m["ssim_all"] < m["ssim"]
    assert m["over_tolerance_fraction"] == 0 < m["over_tolerance_fraction_all"]


def test_depth_order_swap_is_no_tie(loaded):
    """impl's render with the front quad moved behind the back one by 0.01 (5e-3 relative,
    25 depth tolerances): the whole overlap shows the wrong quad and not one pixel of it is a tie."""
    from builders import depth_order_swapped

    scene, golden, _ = loaded["ch15_tie_depth_order"]
    wrong = render(depth_order_swapped(scene))
    ties = find_ties(wrong.gbuffer, golden.gbuffer, GPARAMS, scene)
    swapped = wrong.gbuffer["object_id"] != golden.gbuffer["object_id"]
    assert swapped.mean() > 0.05 and not ties.mask[swapped].any()


def test_report_page_shows_the_tie_class_and_count(loaded, tmp_path):
    """The scene page's G-buffer error map draws ties in their own colour, its legend names
    the class and the panel title gives the count."""
    import OpenImageIO as oiio
    from reference.harness import report
    from reference.harness.records import GoldenRecord

    scene, golden, impl = loaded["ch15_tie_floor_edge"]
    comp = compare_pass("gbuffer", options.resolve({}, "gbuffer"), impl, golden, flip=False, scene=scene)
    imgs, scale = report.write_comparison_images(comp, tmp_path, scene.name, "gbuffer")
    record = GoldenRecord(scene=scene.name, pass_name="gbuffer", status=comp.status, metrics=comp.metrics,
                          gates=comp.gates, images=imgs, diff_scale=scale, nodeid="n", fixture="f", chapter=15)
    report.write_report(tmp_path, [record], [], {"timings": {}, "workers": 1, "finished": "now", "notes": []}, {})
    html = (tmp_path / "scenes" / f"{scene.name}.html").read_text()
    assert f"({comp.metrics['tie_pixels']} tie pixels excused)" in html and "tie (excused)" in html
    png = oiio.ImageBuf(str(tmp_path / imgs["gbuffer_errors"])).get_pixels(oiio.UINT8)[..., :3].astype(int)
    tie_rgb = np.round(np.array(images.GBUFFER_CLASSES[CLASS_TIE][1]) * 255).astype(int)
    assert np.all(png == tie_rgb, axis=-1).sum() == comp.metrics["tie_pixels"] > 0


@pytest.mark.parametrize("name", ["ch15_tie_room_corner", "ch15_tie_texel_edge"])
def test_the_fuzzer_judges_ties_as_the_harness_does(request, name):
    """reference.fuzz.judge renders a fixture with both renderers and compares it with the
    harness's gates: with the scene passed on, a tie scene is no fuzzer finding."""
    from reference.fuzz.judge import judge

    harness = request.config.pluginmanager.get_plugin("golden-harness")
    verdict = judge(harness.scenes_dir / f"{name}.toml", harness.scenes_dir)
    assert verdict.status == "pass", verdict.summary()
    assert all(c.metrics["tie_pixels"] > 0 for c in verdict.comparisons.values())
