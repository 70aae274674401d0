"""[pbr] rule for smooth shading on coarse curved meshes (impl/scene/pbr_smooth.py).

Mitsuba shadows by the facets and shades by the interpolated normal; the loader predicts the
image fraction where the two must differ (terminator and silhouette bands) and the bias they
and the ambient sliver add, and refuses a [pbr] object above MAX_BAND_FRACTION / MAX_BIAS.
The predictor is checked on closed forms; the bounds on spheres just inside and just outside.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import impl.scene.loader as loader
from impl.scene import SceneError, load_scene
from impl.scene.pbr_smooth import MAX_BAND_FRACTION, MAX_BIAS, predict

HEAD = ('[scene]\nchapter = 15\n[image]\nwidth = 64\nheight = 48\n[lighting]\nclamp = false\n'
        '[pbr]\nintegrator = "path"\n')
CAMERA = '[camera]\nposition = [0, 0.5, -4]\ntarget = [0, 0, 0]\nfov_x = 40\n'
SIDE = '[[lights]]\ntype = "directional"\ndirection = [0.6, -0.5, 0.6]\n'
AMBIENT = '[ambient]\ncolor = [0.6, 0.6, 0.6]\n'


def sphere(rings: int, extra: str = "") -> str:
    return (f'[[objects]]\nname = "ball"\nmesh = "sphere"\nparams = {{ radius = 1.0, rings = {rings}, '
            f'segments = {2 * rings} }}\nshading = "phong"\n{extra}')


def load(tmp_path, *parts):
    path = tmp_path / "smooth.toml"
    path.write_text(HEAD + CAMERA + "".join(parts))
    return load_scene(path)


# ---------------------------------------------------------------- the predictor, closed forms

def tilted_quad(theta_deg: float, light_y: float = 1.0, light_z: float = 0.05) -> str:
    """A 1 x 1 quad in z = 0 facing the eye (normal -z), every vertex normal tilted by theta
    towards +y; the light comes from l = (0, light_y, light_z) (towards the light)."""
    t = math.radians(theta_deg)
    n = [0.0, math.sin(t), -math.cos(t)]
    return ('[[objects]]\nname = "tilted"\nmesh = "triangles"\n'
            'vertices = [[-0.5, -0.5, 0], [-0.5, 0.5, 0], [0.5, 0.5, 0], [0.5, -0.5, 0]]\n'
            'indices = [[0, 1, 2], [0, 2, 3]]\n'
            f'vertex_normals = [{n}, {n}, {n}, {n}]\nshading = "phong"\n'
            '[[lights]]\ntype = "directional"\n'
            f'direction = [0, {-light_y}, {-light_z}]\n')


QUAD_CAMERA = '[camera]\nposition = [0, 0, -4]\ntarget = [0, 0, 0]\nfov_x = 40\n'


@pytest.fixture
def unchecked(tmp_path, monkeypatch):
    """Load a fixture without the smooth-normal rule (for predictions far outside it)."""
    monkeypatch.setattr(loader, "check_smooth_normals", lambda ck, scene: None)

    def make(body: str, camera: str = QUAD_CAMERA):
        path = tmp_path / "unchecked.toml"
        path.write_text(HEAD + camera + body)
        return load_scene(path)
    return make


def quad_pixels() -> float:
    """The quad's exact area in pixels: 1 unit at distance 4, 64 px across 2·4·tan(20°)."""
    return (64 / (2 * 4 * math.tan(math.radians(20)))) ** 2


def test_light_between_facet_and_shading_plane_puts_the_whole_quad_in_the_band(unchecked):
    """n_f·l = -0.05 < 0 < n_s·l: Mitsuba shadows every point (the light is behind the facet),
    the book lights it: the band is the quad's projected area, exactly."""
    pred = predict(unchecked(tilted_quad(10.0)))
    assert pred.band_fraction == pytest.approx(quad_pixels() / (64 * 48), rel=1e-9)
    assert pred.max_angle_deg == pytest.approx(10.0, rel=1e-9)


def test_light_above_the_facet_makes_no_band(unchecked):
    pred = predict(unchecked(tilted_quad(10.0, light_z=-0.05)))
    assert pred.band_fraction == 0.0 and pred.bias == 0.0


def test_ambient_sliver_is_the_cosine_weighted_lune(unchecked):
    """Ambient only: Mitsuba's sky is the hemisphere around n_s less the lune below the facet,
    cosine-weighted share (1 - cos theta) / 2 (checked against Mitsuba in RESULTS.md)."""
    body = tilted_quad(12.0).split("[[lights]]")[0] + AMBIENT
    pred = predict(unchecked(body))
    lune = (1 - math.cos(math.radians(12.0))) / 2
    assert pred.ambient_loss == pytest.approx(lune, rel=1e-9)
    assert pred.bias == pytest.approx(lune / (1 - lune), rel=1e-9)   # relative to Mitsuba's mean
    assert pred.band_fraction == 0.0


def test_eye_below_the_shading_plane_is_the_silhouette_band(unchecked):
    """Vertex normals tilted by 100 degrees: the facet faces the eye, the shading normal does
    not (n_s·(e - p) = -0.985 y - 0.69 < 0 on the whole quad), so Mitsuba's one-sided diffuse
    is black over all of it."""
    body = tilted_quad(100.0).split("[[lights]]")[0] + AMBIENT
    pred = predict(unchecked(body))
    assert pred.band_fraction == pytest.approx(quad_pixels() / (64 * 48), rel=1e-9)


def test_facet_normals_and_flat_shading_predict_nothing(tmp_path):
    assert predict(load(tmp_path, sphere(8, 'normals = "none"\n'), SIDE)) is None
    scene = load(tmp_path, sphere(8).replace('"phong"', '"flat"'), AMBIENT)
    assert predict(scene) is None


# ---------------------------------------------------------------- the rule, at its bounds

@pytest.mark.parametrize("light, inside, outside", [(SIDE, 17, 16), (AMBIENT, 19, 18)],
                         ids=["directional", "ambient"])
def test_spheres_just_inside_are_accepted_and_just_outside_refused(tmp_path, light, inside, outside):
    scene = load(tmp_path, sphere(inside), light)
    pred = predict(scene)
    assert pred.band_fraction <= MAX_BAND_FRACTION and pred.bias <= MAX_BIAS
    with pytest.raises(SceneError) as info:
        load(tmp_path, sphere(outside), light)
    message = str(info.value)
    assert info.value.key == "objects[0].shading", message
    for fragment in ('"ball"', "Tessellate", 'normals = "none"', "degrees off their facet"):
        assert fragment in message, message


def test_the_refused_sphere_is_accepted_with_facet_normals(tmp_path):
    scene = load(tmp_path, sphere(8, 'normals = "none"\n'), SIDE)
    assert scene.objects[0].normals is None


def test_lights_with_the_diffuse_term_off_are_not_counted(tmp_path):
    """terms = ["ambient"]: only the ambient sliver counts (no terminator band)."""
    path = tmp_path / "terms.toml"
    path.write_text(HEAD.replace("clamp = false\n", 'clamp = false\nterms = ["ambient"]\n') + CAMERA
                    + sphere(19) + SIDE + AMBIENT)
    with_light = predict(load_scene(path))
    alone = predict(load(tmp_path, sphere(19), AMBIENT))
    assert with_light.band_fraction == alone.band_fraction
    assert with_light.bias == pytest.approx(alone.bias, rel=1e-12)


def test_a_part_outside_the_image_does_not_count(unchecked):
    """The band of a sphere mostly outside the frame counts only where it is on screen."""
    near = predict(unchecked(sphere(13) + SIDE, CAMERA))
    aside = predict(unchecked(sphere(13, "position = [1.9, 0, 0]\n") + SIDE, CAMERA))
    assert 0 < aside.band_fraction < near.band_fraction
    assert np.isfinite(aside.bias)


def test_convexity_is_checked_in_batches_over_every_face(monkeypatch):
    """The loader's is_convex holds V x batch heights at a time (a 128 x 256 sphere's V x F
    would be 17 GB): with one face per batch, a dent in the last face is still found."""
    from impl.mesh import GENERATORS
    mesh = GENERATORS["sphere"](radius=1.0, rings=6, segments=12)
    monkeypatch.setattr(loader, "CONVEX_BATCH", len(mesh.positions))       # one face per batch
    assert loader.is_convex(mesh.positions, mesh.indices)
    v = mesh.indices[-1, 0]
    dented = mesh.positions.copy()
    dented[v] *= 0.7                            # pulled inwards: only its own faces see it
    has_v = (mesh.indices == v).any(axis=1)
    last = np.concatenate([mesh.indices[~has_v], mesh.indices[has_v]])     # ... in the last batches
    assert not loader.is_convex(dented, last)
    assert loader.is_convex(dented, mesh.indices[~has_v])
