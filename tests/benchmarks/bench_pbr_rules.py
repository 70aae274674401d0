"""Measurements behind two [pbr] rules (not collected by pytest; needs Mitsuba).

    python tests/benchmarks/bench_pbr_rules.py smooth     # the smooth-normal rule
    python tests/benchmarks/bench_pbr_rules.py noise [--runs 30 --runs-high 4]

``smooth``: spheres (and a few other curved meshes) of several tessellations under ambient
only, a light from the camera's side, a light from behind and a point light, rendered by impl
and by the pbr pass with the loader's smooth-normal rule switched off; per case the rule's
prediction (impl.scene.pbr_smooth.predict: band fraction, bias) next to the harness's measured
z-test rejections and bias_relative, and whether the rule accepts it.

``noise``: a [pbr] scene with two point lights (Mitsuba picks one emitter per sample) on 5 % of
a 96 x 64 image, its golden re-rendered with independent seeds at 256 and 4096 spp; per spp and
impl (correct, the first light 2 % brighter, every light 2 % brighter) how often the old gate
(bias_relative <= 5e-3) and the noise-aware one (bias_relative_significant <= 5e-3) fail.
Prints markdown tables for tests/benchmarks/RESULTS.md.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
from pathlib import Path

import numpy as np

import impl.scene.loader as loader
import reference.passes.pbr as pbr_pass
from impl.scene import load_scene
from impl.scene.pbr_smooth import MAX_BAND_FRACTION, MAX_BIAS, predict
from impl.visibility.driver import render_scene
from reference.harness import options
from reference.harness.compare import ztest_metrics

LIGHTS = {
    "ambient": ('[ambient]\ncolor = [0.6, 0.6, 0.6]\n', "path"),
    "side": ('[[lights]]\ntype = "directional"\ndirection = [0.6, -0.5, 0.6]\ncolor = [1.0, 0.95, 0.9]\n', "direct"),
    "behind": ('[[lights]]\ntype = "directional"\ndirection = [-0.9, -0.2, -0.4]\ncolor = [1.0, 0.95, 0.9]\n', "direct"),
    "point": ('[[lights]]\ntype = "point"\nposition = [2.5, 1.5, 0.5]\ncolor = [8, 8, 8]\n'
              'attenuation = { model = "inverse_square" }\n', "direct"),
}
MESHES = [(f"sphere {r}x{2 * r}", "sphere", f"{{ radius = 1.0, rings = {r}, segments = {2 * r} }}", tuple(LIGHTS))
          for r in (8, 12, 16, 20, 24, 32, 48)] + [
    ("icosphere 2", "icosphere", "{ radius = 1.0, subdivisions = 2 }", ("side",)),
    ("icosphere 3", "icosphere", "{ radius = 1.0, subdivisions = 3 }", ("ambient", "behind")),
    ("cylinder 16", "cylinder", "{ radius = 1.0, height = 2.0, segments = 16 }", ("point",)),
    ("cylinder 32", "cylinder", "{ radius = 1.0, height = 2.0, segments = 32 }", ("point",)),
]

SMOOTH = """[scene]
chapter = 15
description = "bench_pbr_rules smooth"
[image]
width = 256
height = 192
[camera]
position = [0, 0.5, -4]
target = [0, 0, 0]
fov_x = 40
{light}
[[objects]]
name = "o"
mesh = "{mesh}"
params = {params}
shading = "phong"
material = {{ diffuse = [0.8, 0.5, 0.2] }}
[lighting]
clamp = false
[pbr]
integrator = "{integrator}"
spp = 256
max_depth = 2
"""

NOISE = """[scene]
chapter = 15
description = "bench_pbr_rules noise: two point lights, 5 % coverage"
[image]
width = 96
height = 64
[camera]
position = [0, 0.5, -9]
target = [0, 0, 0]
fov_x = 40
[[lights]]
type = "point"
position = [-2.5, 2.5, -2.5]
color = [8.0, 8.0, 8.0]
attenuation = { model = "inverse_square" }
[[lights]]
type = "point"
position = [2.5, 0.5, -2.0]
color = [2.0, 2.0, 2.0]
attenuation = { model = "inverse_square" }
[[objects]]
name = "ball"
mesh = "sphere"
params = { radius = 0.7, rings = 48, segments = 96 }
shading = "phong"
material = { diffuse = [0.8, 0.5, 0.2] }
[lighting]
clamp = false
[pbr]
integrator = "direct"
spp = 256
"""


def _load(text: str, folder: Path):
    path = folder / "bench.toml"
    path.write_text(text)
    return load_scene(path)


def _metrics(impl_color, mean, variance, spp):
    return ztest_metrics(impl_color, mean, variance, spp, options.resolve({}, "pbr", "x").params)[0]


def smooth() -> None:
    loader.check_smooth_normals = lambda ck, scene: None          # measure what the rule refuses
    print("| mesh | light | max angle | predicted band | z-test rejections | predicted bias | "
          "bias_relative | z_pass | rule |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for label, mesh, params, lights in MESHES:
            for light in lights:
                text, integrator = LIGHTS[light]
                scene = _load(SMOOTH.format(light=text, mesh=mesh, params=params, integrator=integrator), Path(tmp))
                pred = predict(scene)
                mean, var, settings = pbr_pass.render_pbr(scene)
                m = _metrics(render_scene(scene).color, mean, var, settings["spp"])
                ok = pred.band_fraction <= MAX_BAND_FRACTION and pred.bias <= MAX_BIAS
                print(f"| {label} | {light} | {pred.max_angle_deg:.1f} | {pred.band_fraction:.2e} | "
                      f"{1 - m['z_pass_fraction']:.2e} | {pred.bias:.2e} | {m['bias_relative']:.2e} | "
                      f"{m['z_pass_fraction']:.4f} | {'accepted' if ok else 'refused'} |", flush=True)


def noise(runs: int, runs_high: int) -> None:
    original = pbr_pass._samples
    offset = [0]
    pbr_pass._samples = lambda built, integ, film, seed, bg: original(built, integ, film, seed + offset[0], bg)
    with tempfile.TemporaryDirectory() as tmp:
        scene = _load(NOISE, Path(tmp))

    def brighter(lights):
        return dataclasses.replace(scene, lights=tuple(
            dataclasses.replace(li, color=li.color * 1.02) if k in lights else li for k, li in enumerate(scene.lights)))
    impls = {"correct": render_scene(scene), "light 0 +2 %": render_scene(brighter({0})),
             "every light +2 %": render_scene(brighter({0, 1}))}
    print("| spp | impl | runs | old gate fails | noise-aware gate fails | bias_relative range | "
          "se of the mean (relative) | bias_z range |")
    print("|---:|---|---:|---:|---:|---|---:|---|")
    for spp, n in ((256, runs), (4096, runs_high)):
        rows = {name: [] for name in impls}
        for r in range(n):
            offset[0] = 1000 * (r + 1) + spp                           # independent seeds per run
            mean, var, settings = pbr_pass.render_pbr(
                dataclasses.replace(scene, pbr=dataclasses.replace(scene.pbr, spp=spp)))
            for name, img in impls.items():
                rows[name].append(_metrics(img.color, mean, var, settings["spp"]))
        for name, ms in rows.items():
            b = np.array([m["bias_relative"] for m in ms])
            z = np.abs([m["bias_z"] for m in ms])
            old = int(np.sum(b > 5e-3))
            new = int(np.sum([m["bias_relative_significant"] > 5e-3 for m in ms]))
            print(f"| {spp} | {name} | {n} | {old} | {new} | {b.min():.1e} - {b.max():.1e} | "
                  f"{np.mean([m['bias_se_relative'] for m in ms]):.1e} | {z.min():.1f} - {z.max():.1f} |", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=("smooth", "noise"))
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--runs-high", type=int, default=4)
    args = ap.parse_args()
    smooth() if args.what == "smooth" else noise(args.runs, args.runs_high)


if __name__ == "__main__":
    sys.exit(main())
