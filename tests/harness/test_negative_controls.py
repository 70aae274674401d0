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

The controls and the fixtures they perturb (``CONTROLS``, ``CASES``) are in ``tests/builders.py``
(``test_ties`` and ``tests/benchmarks/bench_harness_calibration.py`` use them too).
"""
import pytest

from builders import CASES, CONTROLS
from impl.render import render
from impl.scene import load_scene
from reference.goldens import golden_state, read_golden
from reference.harness import options
from reference.harness.compare import compare_pass
from reference.harness.plugin import pbr_sampling


@pytest.fixture(scope="module")
def loaded(request):
    """fixture name -> (scene, golden, unperturbed impl render)."""
    harness = request.config.pluginmanager.get_plugin("golden-harness")
    out = {}
    for name in CASES:
        scene = load_scene(harness.scenes_dir / f"{name}.toml")
        golden = read_golden(name, root=harness.golden_dir)
        if golden_state(scene, golden).status != "ok":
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
