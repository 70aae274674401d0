"""15.4 lighting and fog: the book's worked examples, the regrouping of eq. 15.16, attenuation and
spot cones, term switches, clamping; rendered checks: attenuation rings at the radii the formula
gives, fog at known depths, flat / Gouraud / Phong, lighting components summing to the whole.
Tolerances: 1e-4 on 4-decimal book values, 1e-9 for algebraic identities in float64, one 8-bit
step (1/255 ~ 0.004) where an image position is measured."""
from __future__ import annotations

import math

import numpy as np
import pytest

from impl.render import render
from impl.render.shading import (clamp_color, fog_density, linear_ramp, pack_frame, pack_lights,
                                 scale_color_to_max, shade_points, spot_cone)
from impl.scene.model import Attenuation, Fog, Light, Lighting
from builders import make_material, make_object, make_scene, quad_object


def frame_for(eye=(0, 0, 0), forward=(0, 0, 1), ambient=(0, 0, 0), fog=None, lighting=None):
    return pack_frame(make_scene([], ambient=ambient, fog=fog, lighting=lighting), np.asarray(eye, float),
                      np.asarray(forward, float))


def directional(direction, color=(1, 1, 1)):
    d = np.asarray(direction, float)
    return Light("directional", np.asarray(color, float), np.asarray(color, float), None, d / np.linalg.norm(d))


def test_book_specular_example_phong_and_blinn():
    # n = (0,0,-1), l = normalize(0,1,-1), v = (0,0,-1): Phong^8 = 0.0625, Blinn^8 = 0.5308
    n = np.array([[0.0, 0.0, -1.0]])
    p = np.array([[0.0, 0.0, 0.0]])
    light = [directional(-np.array([0, 1, -1]) / math.sqrt(2))]    # travels opposite to l
    eye = (0.0, 0.0, -5.0)
    for model, expect in [("phong", 0.0625), ("blinn", 0.5308)]:
        f = frame_for(eye=eye, lighting=Lighting(specular_model=model))
        d, s, _ = shade_points(p, n, 8.0, pack_lights(light), f)
        assert s[0, 0] == pytest.approx(expect, abs=1e-4)
        assert d[0, 0] == pytest.approx(math.cos(math.pi / 4), abs=1e-12)   # Lambert = cos theta


def test_colour_clamp_versus_scaling_by_the_largest_component():
    assert np.allclose(clamp_color([1, 2, 1]), [1, 1, 1])              # hue shifts to white
    assert np.allclose(scale_color_to_max([1, 2, 1]), [0.5, 1, 0.5])    # hue kept
    assert np.allclose(scale_color_to_max([[0.2, 0.5, 0.1]]), [[0.2, 0.5, 0.1]])
    # colour modulation (*) is component-wise: ambient (0.5, 1, 0.2) on m_diff (0.5, 0.2, 1)
    quad = quad_object(-1, -1, 1, 1, 3.0, material=make_material((0.5, 0.2, 1.0)))
    lit = render(make_scene([quad], ambient=(0.5, 1.0, 0.2))).color[24, 32]
    assert np.allclose(lit, [0.25, 0.2, 0.2], atol=1e-6)


def test_reflection_vector_is_unit_and_mirrors_l_about_n():
    """Eq. 15.8's r = 2(n.l)n - l in the kernel: for random n and l, an eye placed along the
    mirror image of l about n (computed independently: -l reflected by eq. 8.12's plane
    reflection, impl.math.transform.reflect) gets the full Phong highlight (v.r)^m = 1, and an
    eye 10 deg off r gets cos(10 deg)^m. Tolerance 1e-9 (float64 kernel)."""
    from impl.math import transform as T
    rng = np.random.default_rng(5)
    p, gls = np.zeros((1, 3)), 50.0
    for _ in range(20):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        l = rng.normal(size=3)
        l /= np.linalg.norm(l)
        r = -(l @ T.reflect(n))                               # the mirror direction of l about n
        assert np.linalg.norm(r) == pytest.approx(1.0, abs=1e-12)
        light = directional(-l)                                # travels opposite to l
        f = frame_for(eye=tuple(3.0 * r), lighting=Lighting(specular_model="phong"))
        assert shade_points(p, [n], gls, pack_lights([light]), f)[1][0, 0] == pytest.approx(1.0, abs=1e-9)
        off = r @ T.rotate_axis(np.cross(r, n) / np.linalg.norm(np.cross(r, n)), math.radians(10))
        f = frame_for(eye=tuple(3.0 * off), lighting=Lighting(specular_model="phong"))
        expected = math.cos(math.radians(10)) ** gls
        assert shade_points(p, [n], gls, pack_lights([light]), f)[1][0, 0] == pytest.approx(expected, abs=1e-9)


def test_lambert_is_zero_from_behind_and_no_specular_straight_behind():
    f = frame_for(eye=(0, 0, -5))
    d, s, _ = shade_points([[0, 0, 0]], [[0, 0, -1]], 1.0, pack_lights([directional([0, 0, -1])]), f)
    assert np.all(d == 0) and np.all(s == 0)


@pytest.mark.parametrize("model", ["blinn", "phong"])
def test_specular_from_behind_follows_eq_15_14_without_an_n_dot_l_gate(model):
    """Eq. 15.13-15.14 clamp only the diffuse cosine: light a = 3 deg below the surface (from
    beyond), eye b = 10 deg above it (in front): diffuse 0, but Phong (v.r)^m = cos(a + b)^m and
    Blinn (n.h)^m with h = normalise(v + l) as written. Tolerance 1e-12 (float64 algebra)."""
    a, b, gls = math.radians(3), math.radians(10), 16.0
    l = np.array([0.0, -math.sin(a), math.cos(a)])               # towards the light
    v = np.array([0.0, math.sin(b), -math.cos(b)])               # towards the eye
    f = frame_for(eye=tuple(5 * v), lighting=Lighting(specular_model=model))
    d, s, _ = shade_points([[0, 0, 0]], [[0, 1, 0]], gls, pack_lights([directional(-l)]), f)
    h = (v + l) / np.linalg.norm(v + l)
    expected = math.cos(a + b) ** gls if model == "phong" else h[1] ** gls
    assert d[0, 0] == 0.0
    assert s[0, 0] == pytest.approx(expected, abs=1e-12) and s[0, 0] > 0.3


def test_attenuation_piecewise_and_continuous():
    assert linear_ramp(6.0, 2.0, 10.0) == pytest.approx(0.5)
    assert linear_ramp(2.0, 2.0, 10.0) == 1.0 and linear_ramp(10.0, 2.0, 10.0) == 0.0
    assert linear_ramp(2.0 + 1e-9, 2.0, 10.0) == pytest.approx(1.0, abs=1e-9)
    assert linear_ramp(10.0 - 1e-9, 2.0, 10.0) == pytest.approx(0.0, abs=1e-9)


def test_attenuation_never_touches_ambient_and_sums_linearly():
    point = Light("point", np.ones(3), np.ones(3), np.array([0.0, 0.0, -6.0]), None, Attenuation("linear", 2.0, 10.0))
    f = frame_for(eye=(0, 0, -5), ambient=(0.1, 0.2, 0.3))
    d1, _, _ = shade_points([[0, 0, 0]], [[0, 0, -1]], 1.0, pack_lights([point]), f)
    assert np.allclose(d1[0], np.array([0.1, 0.2, 0.3]) + 0.5)        # d = 6 -> 0.5
    d2, _, _ = shade_points([[0, 0, 0]], [[0, 0, -1]], 1.0, pack_lights([point, point]), f)
    assert np.allclose(d2[0] - 0.5, d1[0], atol=1e-12)                # two lights = double diffuse
    inv = Light("point", np.ones(3), np.ones(3), np.array([0.0, 0.0, -4.0]), None, Attenuation("inverse_square"))
    d3, _, _ = shade_points([[0, 0, 0]], [[0, 0, -1]], 1.0, pack_lights([inv]), frame_for(eye=(0, 0, -5)))
    assert d3[0, 0] == pytest.approx(1 / 16)


def test_directional_lights_never_attenuate():
    """15.4.7: attenuation is for point and spot lights; a directional light at any distance has
    intensity 1, even if a fixture gave it an attenuation model (impl and reference)."""
    from reference.book_shading import light_sums
    sun = Light("directional", np.ones(3), np.ones(3), None, np.array([0.0, 0.0, 1.0]),
                Attenuation("linear", 1.0, 2.0))
    p = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1e3], [5e4, -3e4, 1e5]])
    n = np.tile([0.0, 0.0, -1.0], (3, 1))
    d, _, _ = shade_points(p, n, 1.0, pack_lights([sun]), frame_for(eye=(0, 0, -5)))
    np.testing.assert_array_equal(d, 1.0)
    scene = make_scene([], lights=[sun], ambient=(0, 0, 0), position=(0, 0, -5))
    diff, _ = light_sums(scene, p, n, 1.0)
    np.testing.assert_array_equal(diff, 1.0)
    point = Light("point", np.ones(3), np.ones(3), np.array([0.0, 0.0, -1.5]), None, Attenuation("linear", 1.0, 2.0))
    assert shade_points(p[:1], n[:1], 1.0, pack_lights([point]), frame_for(eye=(0, 0, -5)))[0][0, 0] == pytest.approx(0.5)


def test_spot_cone_linear_in_angle():
    hot, fall = math.radians(10), math.radians(30)
    assert spot_cone(math.cos(math.radians(5)), hot, fall) == 1.0
    assert spot_cone(math.cos(math.radians(20)), hot, fall) == pytest.approx(0.5)
    assert spot_cone(math.cos(math.radians(40)), hot, fall) == 0.0
    spot = Light("spot", np.ones(3), np.ones(3), np.array([0.0, 5.0, 0.0]), np.array([0.0, -1.0, 0.0]),
                 Attenuation(), 10.0, 30.0)
    x = 5 * math.tan(math.radians(20))
    d, _, _ = shade_points([[x, 0, 0]], [[0, 1, 0]], 1.0, pack_lights([spot]), frame_for(eye=(0, 5, -5)))
    assert d[0, 0] == pytest.approx(0.5 * math.cos(math.radians(20)), abs=1e-12)


def test_shininess_per_point_equals_one_call_per_material():
    """Many materials in one call (m_gls per point, as the pipeline lights all objects at once)
    gives exactly what one call per material gives; a wrong length is a clear error."""
    rng = np.random.default_rng(4)
    p, n = rng.normal(size=(40, 3)), rng.normal(size=(40, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    gls = np.repeat([2.0, 30.0], 20)
    lights, f = pack_lights([directional([0.3, -1.0, 0.5])]), frame_for(eye=(0, 0, -5))
    _, joint, _ = shade_points(p, n, gls, lights, f)
    _, first, _ = shade_points(p[:20], n[:20], 2.0, lights, f)
    _, second, _ = shade_points(p[20:], n[20:], 30.0, lights, f)
    np.testing.assert_array_equal(joint, np.concatenate([first, second]))
    assert np.any(first != shade_points(p[:20], n[:20], 30.0, lights, f)[1])   # m_gls matters here
    with pytest.raises(ValueError, match="one shininess or one per point"):
        shade_points(p, n, gls[:3], lights, f)


def test_eq_15_16_regrouping_equals_eq_15_14():
    rng = np.random.default_rng(3)
    lights = [Light("point", rng.uniform(0, 1, 3), rng.uniform(0, 1, 3), rng.normal(0, 3, 3), None,
                    Attenuation("linear", 1.0, 8.0)),
              directional(rng.normal(size=3), rng.uniform(0, 1, 3))]
    p = rng.normal(size=(50, 3))
    n = rng.normal(size=(50, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    eye, amb = np.array([0.5, 1.0, -6.0]), rng.uniform(0, 0.3, 3)
    m_diff, m_spec, gls = rng.uniform(0, 1, 3), rng.uniform(0, 1, 3), 12.0
    d, s, _ = shade_points(p, n, gls, pack_lights(lights), frame_for(eye=eye, ambient=amb))
    c = d * m_diff + s * m_spec
    # eq. 15.14 evaluated directly in numpy
    direct = np.tile(amb * m_diff, (50, 1))
    for light in lights:
        if light.type == "directional":
            l, i = np.tile(-light.direction, (50, 1)), np.ones(50)
        else:
            to = light.position - p
            dist = np.linalg.norm(to, axis=1)
            l, i = to / dist[:, None], np.clip((8.0 - dist) / 7.0, 0, 1)
        v = (eye - p) / np.linalg.norm(eye - p, axis=1, keepdims=True)
        h = (v + l) / np.linalg.norm(v + l, axis=1, keepdims=True)
        ndl = np.einsum("ij,ij->i", n, l)
        spec = np.maximum(np.einsum("ij,ij->i", n, h), 0) ** gls     # no n.l condition (15.14)
        direct += i[:, None] * (spec[:, None] * light.specular * m_spec
                                + np.maximum(ndl, 0)[:, None] * light.color * m_diff)
    assert np.allclose(c, direct, atol=1e-12)


def test_fog_density_and_blend_example():
    assert fog_density(20.0, 10.0, 50.0) == pytest.approx(0.25)
    assert fog_density(5.0, 10.0, 50.0) == 0.0 and fog_density(60.0, 10.0, 50.0) == 1.0
    # c + f (g_fog - c) with f = 0.25 (camera z 20 in 10..50) on red, grey fog
    fog = Fog(np.array([0.5, 0.5, 0.5]), 10.0, 50.0, "depth")
    quad = quad_object(-5, -5, 5, 5, 20.0, material=make_material((1.0, 0.0, 0.0)))
    fogged = render(make_scene([quad], fog=fog)).color[24, 32]
    assert np.allclose(fogged, [0.875, 0.125, 0.125], atol=1e-6)


def test_linear_fog_changes_under_camera_yaw_spherical_does_not():
    p = [[3.0, 0.0, 4.0]]
    for mode, changes in [("depth", True), ("radial", False)]:
        fog = Fog(np.zeros(3), 0.0, 10.0, mode)
        f0 = shade_points(p, [[0, 1, 0]], 1.0, np.zeros((0, 18)), frame_for(forward=(0, 0, 1), fog=fog))[2]
        f1 = shade_points(p, [[0, 1, 0]], 1.0, np.zeros((0, 18)), frame_for(forward=(0.6, 0, 0.8), fog=fog))[2]
        assert (abs(f0[0] - f1[0]) > 0.05) == changes
        if mode == "radial":
            assert f0[0] == pytest.approx(0.5)


def test_rendered_fog_at_known_depths():
    # quads at depths 2, 6, 10 with fog (depth) 2..10 toward grey: f = 0, 0.5, 1
    fog = Fog(np.array([0.5, 0.5, 0.5]), 2.0, 10.0, "depth")
    objs = [quad_object(-0.2 * z - 0.1 * z, -0.05 * z, -0.2 * z + 0.1 * z, 0.05 * z, z, name=f"q{z}",
                        material=make_material((1.0, 0.0, 0.0)), shading=mode)
            for z, mode in [(2.0, "phong"), (6.0, "gouraud"), (10.0, "flat")]]
    res = render(make_scene(objs, fog=fog, far=50.0))
    # each quad is centred at screen x = 32 - 0.2*32 = 25.6, y = 24
    c = res.color[24, 25]
    ids = res.gbuffer["object_id"][24, 25]
    assert ids == 1 and np.allclose(c, [1, 0, 0], atol=1e-6)
    only = lambda k: render(make_scene(objs, fog=fog, far=50.0), objects=[k]).color[24, 25]
    assert np.allclose(only(1), [0.75, 0.25, 0.25], atol=1e-6)
    assert np.allclose(only(2), [0.5, 0.5, 0.5], atol=1e-6)
    assert np.all(res.color[0, 0] == 0)   # background is not fogged


def test_flat_shading_fogs_per_fragment_not_per_polygon():
    """The documented choice: a flat-shaded triangle gets one lighting value but fog per pixel
    (15.10: lighting, then fog, per pixel). A receding flat floor made of 2 triangles, lit by
    ambient only (colour = m_diff), shows the fog ramp of eq. 15.15 inside each triangle.
    Tolerance 1e-5 (float32 colour buffer)."""
    fog = Fog(np.array([0.0, 0.0, 1.0]), 2.0, 10.0, "depth")
    floor = make_object([[-20, -1, 1], [-20, -1, 21], [20, -1, 21], [20, -1, 1]], [[0, 1, 2], [0, 2, 3]],
                        normals=[[0, 1, 0]] * 4, shading="flat", material=make_material((1.0, 0.0, 0.0)))
    res = render(make_scene([floor], fog=fog, far=50.0))
    g = res.gbuffer
    column = g["object_id"][:, 32] == 1
    z = g["depth"][column, 32].astype(float)
    tri = g["triangle_id"][column, 32]
    f = np.clip((z - 2.0) / 8.0, 0, 1)
    np.testing.assert_allclose(res.color[column, 32], np.stack([1 - f, 0 * f, f], -1), atol=1e-5)
    near = tri[np.argmin(z)]               # within the nearest triangle the fog takes many values
    assert np.sum(tri == near) > 10 and np.ptp(f[tri == near]) > 0.5


def test_attenuation_rings_at_the_formula_radii():
    # a point light 1 unit above a floor, linear d_min = 2, d_max = 4, viewed from straight above:
    # the floor is lit fully where sqrt(r^2 + 1) <= 2 and black where >= 4.
    floor = make_object([[-8, 0, 8], [8, 0, 8], [8, 0, -8], [-8, 0, -8]], [[0, 1, 2], [0, 2, 3]],
                        normals=[[0, 1, 0]] * 4, shading="phong")
    light = Light("point", np.ones(3), np.ones(3), np.array([0.0, 1.0, 0.0]), None, Attenuation("linear", 2.0, 4.0))
    w = 201
    res = render(make_scene([floor], width=w, height=w, fov_x=90.0, position=(0, 10, 0), orientation=(0, 90, 0),
                            lights=[light], ambient=(0, 0, 0), far=50))
    row = res.color[w // 2, :, 0].astype(float)
    # pixel centre x -> floor x: 10 * ((i + 0.5) - w/2) / (w/2)
    x = 10 * ((np.arange(w) + 0.5) - w / 2) / (w / 2)
    d = np.sqrt(x ** 2 + 1)
    expect = np.clip((4 - d) / 2, 0, 1) * (1 / d)     # i(d) * max(n.l, 0), n.l = 1/d
    assert np.max(np.abs(row - expect)) < 1e-5
    assert np.all(row[d >= 4] == 0) and np.all(row[d < 3.9] > 0)
    # the kink of the ramp at d_min = 2 (r = sqrt 3): inside, the colour is exactly 1/d
    inner = d <= 2
    assert inner.sum() > 10 and np.allclose(row[inner], 1 / d[inner], atol=1e-5)


def _sphere(shading, material=None):
    from impl.mesh.generators import uv_sphere
    m = uv_sphere(1.0, 24, 48)
    return make_object(m.positions, m.indices, normals=m.normals, position=(0, 0, 4), shading=shading,
                       material=material or make_material((0.8, 0.4, 0.2), (1, 1, 1), 30.0))


def test_lighting_components_sum_to_the_combined_image():
    light = [directional([1, -1, 1])]
    parts = []
    for terms in [(True, False, False), (False, True, False), (False, False, True), (True, True, True)]:
        lit = Lighting("blinn", *terms, clamp=False)
        parts.append(render(make_scene([_sphere("phong")], lights=light, ambient=(0.2, 0.2, 0.2),
                                       lighting=lit)).color)
    assert np.allclose(parts[0] + parts[1] + parts[2], parts[3], atol=1e-6)
    hit = parts[0].sum(axis=2) > 0
    assert np.allclose(parts[0][hit], np.array([0.8, 0.4, 0.2]) * 0.2, atol=1e-6)   # flat silhouette


def test_clamp_applies_after_fog_and_can_be_off():
    bright = make_material((1.0, 1.0, 1.0))
    light = [directional([0, 0, 1], color=(3, 3, 3))]
    q = quad_object(-1, -1, 1, 1, 3.0, material=bright)
    assert render(make_scene([q], lights=light, ambient=(0, 0, 0))).color.max() == pytest.approx(1.0)
    off = render(make_scene([q], lights=light, ambient=(0, 0, 0), lighting=Lighting(clamp=False)))
    assert off.color.max() == pytest.approx(3.0)


def test_flat_gouraud_phong_differ_as_the_book_says():
    light = [directional([1, -1, 1])]
    imgs = {s: render(make_scene([_sphere(s)], lights=light, width=96, height=96, fov_x=40)).color
            for s in ("flat", "gouraud", "phong")}
    ids = render(make_scene([_sphere("flat")], width=96, height=96, fov_x=40)).gbuffer["triangle_id"]
    # flat: constant colour per triangle
    for t in np.unique(ids[ids >= 0])[::17]:
        px = imgs["flat"][ids == t]
        assert np.ptp(px, axis=0).max() < 1e-6
    # phong highlight is at least as bright as gouraud's (interpolation cannot exceed vertices)
    assert imgs["phong"].max() >= imgs["gouraud"].max() - 1e-6
    assert not np.allclose(imgs["phong"], imgs["gouraud"], atol=1e-3)


def test_gouraud_is_the_perspective_correct_blend_of_vertex_lighting():
    from impl.render.shading import pack_lights as pl
    light = [Light("point", np.ones(3), np.ones(3), np.array([0.0, 2.0, 1.0]), None, Attenuation())]
    verts = np.array([[-2.0, 1.5, 4.0], [2.0, 1.5, 4.0], [0.0, -1.5, 4.0]])
    normals = np.array([[-0.5, 0.3, -1], [0.5, 0.3, -1], [0.0, -0.6, -1]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    mat = make_material((1, 1, 1), (0, 0, 0), 1.0)
    g = render(make_scene([make_object(verts, [[0, 1, 2]], normals=normals, shading="gouraud", material=mat)],
                          lights=light, ambient=(0, 0, 0), width=128, height=128, lighting=Lighting(clamp=False)))
    d, _, _ = shade_points(verts, normals, 1.0, pl(light), frame_for())
    # the rendered colour is the perspective-correct blend of the vertex values
    hit = g.gbuffer["object_id"] > 0
    uv = g.gbuffer["uv"][hit].astype(float)        # no mesh uvs: uv = (b1, b2)
    expect = (1 - uv[:, 0] - uv[:, 1])[:, None] * d[0] + uv[:, :1] * d[1] + uv[:, 1:] * d[2]
    assert hit.sum() > 1000 and np.allclose(g.color[hit], expect, atol=1e-5)
