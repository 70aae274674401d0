"""15.4.2: rectangular (pyramid) spot lights.

The book names the rectangular spot ("a pyramid rather than a cone", used to project images) but
gives no angular falloff formula for either spot shape; the fixture key reference
(tests/scenes/README.md) and impl.scene.SpotPyramid define it: in the light's frame (z = the
direction, y = up made perpendicular to z, x = y x z: left-handed, as the camera's right), the
horizontal angle atan(|u_x| / u_z) and the vertical angle atan(|u_y| / u_z) of the direction u
from the light to the point each ramp linearly from 1 at that axis's hotspot to 0 at its
falloff, and the smaller ramp is the factor; it multiplies the 15.4.7 attenuation i(d) on the
diffuse and specular terms of eq. 15.14 (never ambient).

The expected values are computed here by numpy alone (Gram-Schmidt frame, ``np.interp`` ramp),
not by impl's code. Everything is float64 on both sides, so the tolerance 1e-12 is rounding
only (a few ulps of atan / the frame's products, magnified at most by 1/(falloff - hotspot) in
radians, about 6 for the narrowest ramp here).
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from impl.render.shading import pack_frame, pack_lights, shade_points
from impl.scene import SceneError, load_scene

TOL = 1e-12
FIXTURE = Path(__file__).resolve().parents[1] / "scenes" / "ch15_spot_pyramid.toml"

SCENE = """[scene]
chapter = 15
[image]
width = 32
height = 24
[camera]
position = [0, 6, -6]
target = [0, 0, 0]
[ambient]
color = [0.0, 0.0, 0.0]
[[objects]]
mesh = "plane"
params = {{ size = [8.0, 8.0] }}
{extra}
[[lights]]
type = "spot"
shape = "pyramid"
position = {position}
direction = {direction}
{keys}
"""


def scene_with(tmp_path, *, position="[0, 4, 0]", direction="[0, -1, 0]", keys="", extra="",
               name="pyramid"):
    path = tmp_path / f"{name}.toml"
    path.write_text(SCENE.format(position=position, direction=direction, keys=keys, extra=extra))
    return load_scene(path)


def expected_factor(position, direction, up, hot, fall, points):
    """The pyramid factor by numpy alone: Gram-Schmidt frame, angles by arctan2, np.interp ramps."""
    z = np.asarray(direction, float) / np.linalg.norm(direction)
    y = np.asarray(up, float) - np.dot(up, z) * z
    y /= np.linalg.norm(y)
    x = np.cross(y, z)                       # left-handed: x = y x z (the camera's right)
    u = np.asarray(points, float) - position
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    forward = u @ z
    ramps = [np.interp(np.degrees(np.arctan2(np.abs(u @ axis), forward)), [h, f], [1.0, 0.0])
             for axis, h, f in ((x, hot[0], fall[0]), (y, hot[1], fall[1]))]
    return np.minimum(*ramps)


def diffuse_factor(scene, points, normals):
    """impl's v_diff (red) at the points, with ambient 0 and s_diff = 1: i(d) cone max(n.l, 0)."""
    frame = pack_frame(scene, np.asarray(scene.camera.position, float), np.array([0.0, 0.0, 1.0]))
    v_diff, _, _ = shade_points(points, normals, 1.0, pack_lights(scene.lights), frame)
    return v_diff[:, 0]


def test_footprint_on_the_floor_closed_form(tmp_path):
    """A spot 4 above the floor pointing down with up = +z: x is east, y north, so a floor point
    (px, 0, pz) has angles atan(|px|/4), atan(|pz|/4). Inside the hotspot rectangle the factor is
    1, at the falloff edges 0, half-way in angle 0.5; n.l = 4/r on the floor."""
    h = 4.0
    scene = scene_with(tmp_path, keys="up = [0, 0, 1]\nfalloff_x = 40\nhotspot_x = 20\n"
                                      "falloff_y = 25\nhotspot_y = 5\n")
    tan = lambda deg: h * math.tan(math.radians(deg))   # noqa: E731 - floor offset of an angle
    cases = [  # (px, pz, factor)
        (0.0, 0.0, 1.0),                    # the axis
        (tan(20), tan(5), 1.0),             # the hotspot rectangle's corner
        (-tan(19.9), -tan(4.9), 1.0),       # inside it, other quadrant
        (tan(30), 0.0, 0.5),                # half-way across in x
        (0.0, -tan(15), 0.5),               # half-way in y (south side: |b|)
        (tan(30), tan(15), 0.5),            # both half-way: min(0.5, 0.5)
        (tan(35), tan(10), 0.25),           # x ramp 0.25, y ramp 0.75: the smaller wins
        (tan(40), 0.0, 0.0),                # on the x falloff plane
        (0.0, tan(25), 0.0),                # on the y falloff plane
        (tan(40) + 1e-3, 0.0, 0.0),         # just outside
        (tan(39), tan(24), 0.05),           # near the falloff corner: min(1/20, 1/20)
        (tan(45), 0.0, 0.0),                # outside in x only: dark even on the axis row
    ]
    p = np.array([[px, 0.0, pz] for px, pz, _ in cases])
    n = np.tile([0.0, 1.0, 0.0], (len(p), 1))
    r = np.linalg.norm(p - [0.0, h, 0.0], axis=1)
    want = np.array([f for _, _, f in cases]) * (h / r)
    np.testing.assert_allclose(diffuse_factor(scene, p, n), want, atol=TOL, rtol=0)


def test_random_frames_match_an_independent_formula(tmp_path):
    """Tilted spots with an up not perpendicular to the direction, points all around the light
    (in front, beside, behind): impl equals the numpy formula everywhere, and some points land
    in each region (full, ramp, dark)."""
    rng = np.random.default_rng(15042)
    regions = np.zeros(3, int)
    for k in range(6):
        direction = rng.normal(size=3)
        up = rng.normal(size=3)
        fall = rng.uniform(15, 70, size=2)
        hot = fall * rng.uniform(0.0, 0.8, size=2)
        position = rng.normal(size=3)
        keys = (f"up = {up.tolist()}\nfalloff_x = {float(fall[0])!r}\nhotspot_x = {float(hot[0])!r}\n"
                f"falloff_y = {float(fall[1])!r}\nhotspot_y = {float(hot[1])!r}\n")
        scene = scene_with(tmp_path, position=str(position.tolist()), direction=str(direction.tolist()),
                           keys=keys, name=f"random{k}")
        p = position + rng.normal(size=(4000, 3)) * 3 + 2 * direction / np.linalg.norm(direction)
        to_light = position - p
        n = to_light / np.linalg.norm(to_light, axis=1, keepdims=True)   # n.l = 1: the factor alone
        want = expected_factor(position, direction, up, hot, fall, p)
        np.testing.assert_allclose(diffuse_factor(scene, p, n), want, atol=TOL, rtol=0)
        regions += [np.sum(want == 1.0), np.sum((want > 0) & (want < 1)), np.sum(want == 0.0)]
    assert np.all(regions > 100), regions


def test_pyramid_is_not_a_cone(tmp_path):
    """A point 33 degrees off in both axes is 42.6 degrees off the axis: outside a 40-degree cone,
    yet inside the hotspot (35 x 35 degrees) of a 40 x 40 degree pyramid, so fully lit."""
    scene = scene_with(tmp_path, keys="up = [0, 0, 1]\nfalloff_x = 40\nhotspot_x = 35\n"
                                      "falloff_y = 40\nhotspot_y = 35\n")
    t = 4.0 * math.tan(math.radians(33))
    p = np.array([[t, 0.0, t]])
    off_axis = math.degrees(math.acos(4.0 / np.linalg.norm([t, 4.0, t])))
    assert off_axis > 40                                  # outside a 40-degree cone
    np.testing.assert_allclose(diffuse_factor(scene, p, np.array([[0.0, 1.0, 0.0]])),
                               4.0 / np.linalg.norm([t, 4.0, t]), atol=TOL)


def test_attenuation_and_specular_use_the_factor(tmp_path):
    """The factor multiplies i(d) (15.4.7) on both diffuse and specular (eq. 15.14), never the
    ambient term: with linear attenuation and a point in the ramp, v_diff = g_amb + i cone n.l
    and v_spec = i cone max(n.h, 0)^m_gls."""
    scene = scene_with(tmp_path, keys="up = [0, 0, 1]\nfalloff_x = 40\nhotspot_x = 20\nfalloff_y = 30\n"
                                      'attenuation = { model = "linear", d_min = 2.0, d_max = 10.0 }',
                       extra="[lighting]\nspecular = \"blinn\"")
    scene = dataclasses.replace(scene, ambient=np.array([0.1, 0.1, 0.1]))
    p = np.array([[4.0 * math.tan(math.radians(30)), 0.0, 0.0]])
    n = np.array([[0.0, 1.0, 0.0]])
    eye = np.asarray(scene.camera.position, float)
    frame = pack_frame(scene, eye, np.array([0.0, 0.0, 1.0]))
    v_diff, v_spec, _ = shade_points(p, n, 8.0, pack_lights(scene.lights), frame)
    d = np.linalg.norm(p[0] - [0, 4, 0])
    i = (10.0 - d) / 8.0
    cone = expected_factor([0, 4, 0], [0, -1, 0], [0, 0, 1], (20, 0), (40, 30), p)[0]
    assert 0.4 < cone < 0.6
    l = ([0, 4, 0] - p[0]) / d
    v = (eye - p[0]) / np.linalg.norm(eye - p[0])
    h = (l + v) / np.linalg.norm(l + v)
    np.testing.assert_allclose(v_diff[0], 0.1 + i * cone * l[1], atol=TOL)
    np.testing.assert_allclose(v_spec[0], i * cone * max(h[1], 0.0) ** 8, atol=TOL)


def test_fixture_footprint_is_the_turned_rectangle():
    """ch15_spot_pyramid: impl's render lights the floor exactly where the independent formula
    says (pixels of the floor with factor 0 are ambient-only, the rest brighter), so the golden
    shows the pyramid's rectangle and not a cone."""
    from impl.render import render

    scene = load_scene(FIXTURE)
    light = scene.lights[0]
    assert light.pyramid is not None and light.falloff == 0.0
    result = render(scene)
    floor = result.gbuffer["object_id"] == 1
    depth = result.gbuffer["depth"]
    assert floor.sum() > 10000
    # world points of the floor's pixels from the G-buffer: the floor is the plane y = 0, so
    # intersect each pixel-centre ray of the camera with it (independent of impl's raster)
    cam = scene.camera
    fwd = (cam.target - cam.position) / np.linalg.norm(cam.target - cam.position)
    right = np.cross([0.0, 1.0, 0.0], fwd)
    right /= np.linalg.norm(right)
    up = np.cross(fwd, right)
    h, w = depth.shape
    zoom = 1.0 / math.tan(math.radians(cam.fov_x) / 2)
    xs = (np.arange(w) + 0.5) / w * 2 - 1
    ys = 1 - (np.arange(h) + 0.5) / h * 2
    rays = (fwd + xs[None, :, None] / zoom * right + ys[:, None, None] * (h / w) / zoom * up)
    t = -cam.position[1] / rays[..., 1]
    points = cam.position + t[..., None] * rays
    factor = expected_factor(light.position, light.direction, light.pyramid.up,
                             (light.pyramid.hotspot_x, light.pyramid.hotspot_y),
                             (light.pyramid.falloff_x, light.pyramid.falloff_y), points)
    ambient_only = np.abs(result.color - scene.ambient * 0.8).max(axis=-1) < 1e-5
    dark, lit = floor & (factor == 0.0), floor & (factor > 0.02)
    assert dark.sum() > 5000 and lit.sum() > 3000
    assert np.all(ambient_only[dark]) and not np.any(ambient_only[lit])


# ---------------------------------------------------------------------------- validation

BAD = [  # (id, keys, key in the message, a fragment of the fix)
    ("no_falloff_x", "falloff_y = 20\n", "lights[0].falloff_x", "along the light's x axis"),
    ("no_falloff_y", "falloff_x = 20\n", "lights[0].falloff_y", "along the light's y axis"),
    ("falloff_x_90", "falloff_x = 90\nfalloff_y = 20\n", "lights[0].falloff_x", "(0, 90)"),
    ("falloff_y_zero", "falloff_x = 30\nfalloff_y = 0\n", "lights[0].falloff_y", "(0, 90)"),
    ("falloff_y_string", 'falloff_x = 30\nfalloff_y = "20"\n', "lights[0].falloff_y", "plain number"),
    ("hotspot_x_ge_falloff", "falloff_x = 30\nhotspot_x = 30\nfalloff_y = 20\n", "lights[0].hotspot_x",
     "narrower than the falloff pyramid along the light's x axis"),
    ("hotspot_y_negative", "falloff_x = 30\nfalloff_y = 20\nhotspot_y = -1\n", "lights[0].hotspot_y",
     "Use a value"),
    ("cone_keys_on_pyramid", "falloff_x = 30\nfalloff_y = 20\nfalloff = 30\n", "lights[0].falloff",
     'or set shape = "cone"'),
    ("up_zero", "falloff_x = 30\nfalloff_y = 20\nup = [0, 0, 0]\n", "lights[0].up", "non-zero"),
    ("up_parallel_default", "falloff_x = 30\nfalloff_y = 20\n", "lights[0].up", "[0, 0, 1] for a spot"),
    ("up_two_numbers", "falloff_x = 30\nfalloff_y = 20\nup = [0, 1]\n", "lights[0].up", "3 numbers"),
]


@pytest.mark.parametrize("keys, key, fix", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_pyramid_keys_name_the_key_and_the_fix(tmp_path, keys, key, fix):
    """Straight down with the default up = +y: parallel, so every case but the up ones sets
    up = [0, 0, 1] first."""
    if "up" not in key:
        keys = "up = [0, 0, 1]\n" + keys
    with pytest.raises(SceneError) as info:
        scene_with(tmp_path, keys=keys)
    message = str(info.value)
    assert info.value.key == key, message
    assert f": {key}: expected " in message and ", got " in message and fix in message, message


def write_light(tmp_path, light: str):
    path = tmp_path / "light.toml"
    path.write_text('[scene]\nchapter = 15\n[camera]\nposition = [0, 0, -3]\ntarget = [0, 0, 0]\n'
                    '[[objects]]\nmesh = "sphere"\n[[lights]]\n' + light)
    return path


@pytest.mark.parametrize("light, key, fix", [
    ('type = "spot"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\nfalloff = 30\nfalloff_x = 20\n',
     "lights[0].falloff_x", 'or set shape = "pyramid"'),
    ('type = "spot"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\nfalloff = 30\nup = [0, 0, 1]\n',
     "lights[0].up", 'or set shape = "pyramid"'),
    ('type = "spot"\nshape = "square"\nposition = [0, 2, 0]\ndirection = [0, -1, 0]\nfalloff = 30\n',
     "lights[0].shape", '"cone" | "pyramid"'),
    ('type = "point"\nshape = "pyramid"\nposition = [0, 2, 0]\n', "lights[0].shape", "a point light uses"),
    ('type = "directional"\ndirection = [0, -1, 0]\nfalloff_y = 3\n', "lights[0].falloff_y",
     "a directional light uses"),
], ids=["pyramid_key_on_cone", "up_on_cone", "unknown_shape", "shape_on_point", "falloff_y_on_directional"])
def test_pyramid_keys_elsewhere_are_refused(tmp_path, light, key, fix):
    with pytest.raises(SceneError) as info:
        load_scene(write_light(tmp_path, light))
    assert info.value.key == key and fix in str(info.value), str(info.value)


def test_cone_spot_is_the_default_shape(tmp_path):
    scene = load_scene(write_light(tmp_path, 'type = "spot"\nposition = [0, 2, 0]\ntarget = [0, 0, 0]\n'
                                             "falloff = 30\nhotspot = 10\n"))
    light = scene.lights[0]
    assert light.pyramid is None and (light.hotspot, light.falloff) == (10.0, 30.0)


def test_pbr_refuses_a_pyramid_spot(tmp_path):
    """Mitsuba's spot emitter is a cone: a [pbr] golden could not match, so the loader says so."""
    with pytest.raises(SceneError) as info:
        scene_with(tmp_path, keys='up = [0, 0, 1]\nfalloff_x = 30\nfalloff_y = 20\n'
                                  'attenuation = { model = "inverse_square" }',
                   extra='shading = "phong"\n[lighting]\nclamp = false\n[pbr]')
    assert info.value.key == "lights[0].shape" and "Mitsuba's spot emitter is round" in str(info.value)
