"""Negative controls: deliberately wrong impl renders of real fixtures, compared against their
real Mitsuba goldens with the default policies, must be rejected by every pass that can see
the perturbation (the tolerances are not vacuous). The
unperturbed render must pass, so each rejection is due to the perturbation alone.

Which passes can see what: the G-buffer holds geometry, uv and albedo but no lighting, so a
missing light is only visible to ``book`` and ``pbr``; a flipped v is visible wherever uvs are
stored (``gbuffer``) and, on textured objects, in the colour passes.

The comparisons run with the scene, as the harness does, so every tie rule
(reference/harness/ties.py) is active: the tie fixtures (ch15_tie_*) are perturbed too, and a
depth-order error at a small gap must still be an error, not a tie.
"""
import dataclasses
import math

import numpy as np
import pytest

from impl.render import render
from impl.scene import load_scene
from reference.goldens import read_golden
from reference.harness import options
from reference.harness.compare import compare_pass
from reference.harness.plugin import pbr_sampling, stale_reason


def camera_shift_1px(scene):
    """Move a look-at camera (position and target) right by one pixel's width at the target."""
    cam = scene.camera
    assert cam.target is not None, "the 1 px control needs a look-at camera"
    forward = cam.target - cam.position
    dist = np.linalg.norm(forward)
    forward = forward / dist
    up = cam.up if cam.up is not None else np.array([0.0, 1.0, 0.0])
    right = np.cross(up, forward)
    right /= np.linalg.norm(right)
    step = right * 2 * dist * math.tan(math.radians(cam.fov_x) / 2) / scene.image.width
    return dataclasses.replace(scene, camera=dataclasses.replace(
        cam, position=cam.position + step, target=cam.target + step))


def albedo_2_percent(scene):
    return dataclasses.replace(scene, objects=tuple(
        dataclasses.replace(o, material=dataclasses.replace(o.material, diffuse=o.material.diffuse * 1.02))
        for o in scene.objects))


def missing_light(scene):
    assert scene.lights, "the missing-light control needs a lit fixture"
    return dataclasses.replace(scene, lights=scene.lights[1:])


def mirrored_handedness(scene):
    """The world mirrored in the x = 0 plane (objects and lights; the camera stays): what a
    renderer with the wrong handedness would draw. R' = D R D with D = diag(-1, 1, 1):
    heading and bank change sign, quaternion [w, x, y, z] -> [w, x, -y, -z]; the scale's x
    sign flips, so the winding rule keeps the outside out."""
    flip = np.array([-1.0, 1.0, 1.0])

    def obj(o):
        kw = {"position": o.position * flip, "scale": o.scale * flip}
        if o.orientation is not None:
            kw["orientation"] = o.orientation * np.array([-1.0, 1.0, -1.0])
        if o.quaternion is not None:
            kw["quaternion"] = o.quaternion * np.array([1.0, 1.0, -1.0, -1.0])
        return dataclasses.replace(o, **kw)

    def light(lt):
        return dataclasses.replace(
            lt, position=None if lt.position is None else lt.position * flip,
            direction=None if lt.direction is None else lt.direction * flip)

    return dataclasses.replace(scene, objects=tuple(obj(o) for o in scene.objects),
                               lights=tuple(light(lt) for lt in scene.lights))


def flipped_v(scene):
    def obj(o):
        return o if o.uvs is None else dataclasses.replace(o, uvs=o.uvs * [1.0, -1.0] + [0.0, 1.0])
    return dataclasses.replace(scene, objects=tuple(obj(o) for o in scene.objects))


#: How far depth_order_swapped moves the first object back: 0.02 at depth ~4 is 5e-3
#: relative, 50 times the G-buffer's depth tolerance, yet a small offset.
DEPTH_SWAP = 0.02


def depth_order_swapped(scene):
    """The first object moved DEPTH_SWAP back along the camera's view direction: in
    ch15_tie_depth_order red then lies 0.01 behind blue (the overlap shows the wrong quad); in
    ch15_depth_interpenetration the intersection line moves (a band of wrong-object pixels
    whose depths differ by 0 to 0.02)."""
    cam = scene.camera
    forward = cam.target - cam.position
    forward = forward / np.linalg.norm(forward)
    first = scene.objects[0]
    return dataclasses.replace(scene, objects=(
        dataclasses.replace(first, position=first.position + DEPTH_SWAP * forward),) + scene.objects[1:])


CONTROLS = {"camera shift 1 px": camera_shift_1px, "albedo +2 %": albedo_2_percent,
            "missing light": missing_light, "mirrored handedness": mirrored_handedness,
            "flipped v": flipped_v, "depth order swapped": depth_order_swapped}

# fixture -> control -> the passes that must reject it
CASES = {
    "ch02_handedness_markers": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "missing light": ("book",), "mirrored handedness": ("gbuffer", "book"),
        "flipped v": ("gbuffer",)},
    "ch15_texture_quad_bilinear": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "mirrored handedness": ("gbuffer", "book"), "flipped v": ("gbuffer", "book")},
    "ch15_pbr_sphere_directional": {
        "camera shift 1 px": ("gbuffer", "book", "pbr"), "albedo +2 %": ("gbuffer", "book", "pbr"),
        "missing light": ("book", "pbr"), "mirrored handedness": ("gbuffer", "book", "pbr")},
    "ch15_tie_depth_order": {"depth order swapped": ("gbuffer", "book")},
    "ch15_depth_interpenetration": {"depth order swapped": ("gbuffer", "book")},
    "ch15_tie_room_corner": {
        "camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book"),
        "missing light": ("book",), "mirrored handedness": ("gbuffer", "book")},
    "ch15_tie_floor_edge": {"albedo +2 %": ("gbuffer", "book"), "missing light": ("book",)},
    "ch15_tie_ssaa_edge": {"albedo +2 %": ("gbuffer", "book"), "missing light": ("book",)},
    "ch15_ssaa": {"camera shift 1 px": ("gbuffer", "book"), "albedo +2 %": ("gbuffer", "book")},
    "ch15_tie_texel_edge": {
        "camera shift 1 px": ("gbuffer", "book"), "flipped v": ("gbuffer", "book"),
        "albedo +2 %": ("gbuffer", "book")},
}


@pytest.fixture(scope="module")
def loaded(request):
    """fixture name -> (scene, golden, unperturbed impl render)."""
    harness = request.config.pluginmanager.get_plugin("golden-harness")
    out = {}
    for name in CASES:
        scene = load_scene(harness.scenes_dir / f"{name}.toml")
        golden = read_golden(name, root=harness.golden_dir)
        if not golden.exists or stale_reason(scene, golden):
            pytest.fail(f"negative controls need a fresh golden of {name} in {harness.golden_dir}: "
                        f"run  python -m reference render {name}")
        out[name] = (scene, golden, render(scene))
    return out


def verdicts(scene, golden, impl, passes):
    spp, dof = pbr_sampling(golden.meta)
    return {p: compare_pass(p, options.resolve(scene.compare, p), impl, golden,
                            ssaa=scene.image.ssaa, spp=spp, dof=dof, flip=False, scene=scene)
            for p in passes}


@pytest.mark.parametrize("name", sorted(CASES))
def test_unperturbed_render_passes(loaded, name):
    scene, golden, impl = loaded[name]
    passes = options.active_passes(scene.compare, scene.pbr is not None)
    for p, comp in verdicts(scene, golden, impl, passes).items():
        assert comp.status == "pass", (name, p, comp.failure_lines())


@pytest.mark.parametrize("name, control", [(n, c) for n in sorted(CASES) for c in CASES[n]])
def test_perturbed_render_is_rejected(loaded, name, control):
    scene, golden, _ = loaded[name]
    perturbed = CONTROLS[control](scene)
    must_reject = CASES[name][control]
    results = verdicts(scene, golden, render(perturbed), must_reject)
    accepted = {p: [(g["metric"], g["value"], g["threshold"]) for g in c.gates]
                for p, c in results.items() if c.status == "pass"}
    assert not accepted, f"{name} with {control!r} was accepted by {accepted}"
