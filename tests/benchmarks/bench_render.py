"""Renderer benchmark (not collected by pytest): ``python tests/benchmarks/bench_render.py``.

Same run, same machine, ratios only (timings on shared VMs swing 2x):
  * impl full lit frame (Gouraud, one directional light, fog, G-buffer) of a ~100k-triangle
    sphere at 512x512 vs VTK through pyvista offscreen (smooth shading, camera azimuth changed
    per frame) -- target >= 4x faster;
  * vs impl's own bare pass (model->clip transform + coverage + depth) -- target <= 2x;
  * the same at 1M triangles / 1024x1024;
  * cold start: the first render in a fresh process with the numba cache warm and cold.
Writes tests/benchmarks/results/render.md.
"""
from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from impl.mesh.generators import uv_sphere  # noqa: E402
from impl.render import render  # noqa: E402
from impl.render.camera import camera_basis, view_matrix, zoom_xy  # noqa: E402
from impl.render.clip import clip_matrix  # noqa: E402
from impl.render.layout import (OBJ_FLOAT_COLUMNS, OBJ_INT_COLUMNS, O_CULL, O_OPACITY, O_SHADING,  # noqa: E402
                                O_TEX, CULL_BACK, GOURAUD, DrawnMarks, Fragments, Geometry, Materials,
                                SampleBuffers, Viewport, read_only)
from impl.render.pattern import BARYCENTRIC_COLOURS  # noqa: E402
from impl.render.raster import rasterize  # noqa: E402
from impl.render.texture import pack_textures  # noqa: E402
from impl.render.placement import model_to_world  # noqa: E402
from impl.scene.model import (Camera, Fog, Image, Light, Lighting, Material, Object,  # noqa: E402
                              Scene)

FRAMES = 8
FOV = 50.0
DISTANCE = 3.0


def sphere_object(n_rings):
    m = uv_sphere(1.0, n_rings, n_rings)
    mat = Material(np.array([0.8, 0.6, 0.4]), np.array([0.3, 0.3, 0.3]), 20.0)
    return m, Object("sphere", m.positions, m.indices.astype(np.int32), m.normals, m.uvs, np.zeros(3), None,
                     None, np.ones(3), mat, "gouraud", "back")


def scene_at(obj, size, azimuth_deg):
    a = np.radians(azimuth_deg)
    eye = DISTANCE * np.array([np.sin(a), 0.3, -np.cos(a)])
    cam = Camera(eye, np.zeros(3), np.array([0.0, 1.0, 0.0]), None, FOV, 0.1, 100.0)
    light = Light("directional", np.ones(3), np.ones(3), None, np.array([0.57735, -0.57735, 0.57735]))
    return Scene("bench", 15, "", Path("bench.toml"), "", Image(size, size, np.zeros(3), 1), cam, (obj,),
                 (light,), np.array([0.1, 0.1, 0.1]), Fog(np.array([0.5, 0.5, 0.6]), 2.0, 4.0, "radial"),
                 Lighting(), None, {}, {})


def bare_pass(obj, scene):
    """Model->clip transform (the same compiled pass) + coverage + depth: no lighting, no
    shading, no G-buffer."""
    size = scene.image.width
    eye, basis = camera_basis(scene.camera)
    zx, zy = zoom_xy(FOV, size, size)
    vc = view_matrix(eye, basis) @ clip_matrix(zx, zy, 0.1, 100.0)
    clip = model_to_world(obj, vc)[2]
    obj_int = np.zeros((1, OBJ_INT_COLUMNS), np.int64)
    obj_int[0, O_CULL], obj_int[0, O_TEX], obj_int[0, O_SHADING] = CULL_BACK, -1, GOURAUD
    obj_f = np.zeros((1, OBJ_FLOAT_COLUMNS))
    obj_f[0, O_OPACITY] = 1.0
    texels, info = pack_textures([])
    buf = SampleBuffers(np.full((size, size), np.inf), np.full((size, size), -1, np.int32),
                        np.zeros((size, size)), np.zeros((size, size)))
    nf, nv = len(obj.indices), len(clip)
    geometry = read_only(Geometry(clip, np.zeros((nv, 3)), np.zeros((nv, 3)), np.zeros((nv, 2)), obj.indices,
                                  np.zeros(nf, np.int32)))
    materials = read_only(Materials(obj_int, obj_f, texels, info, np.zeros((1, 4, 3)), BARYCENTRIC_COLOURS))
    rasterize(geometry, materials, np.arange(nf, dtype=np.int64), Viewport(False, 1, np.array([0, 0, size, size])),
              buf, False, Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0)),
              DrawnMarks(np.zeros(nf, np.uint8), np.zeros(nv, np.uint8)))
    return buf.tri


def time_frames(fn, frames=FRAMES):
    fn(0)  # warm (JIT cache load, allocations)
    times = []
    for k in range(frames):
        t = time.perf_counter()
        fn(5.0 * (k + 1))
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e3, min(times) * 1e3


def vtk_frames(mesh, size, frames=FRAMES):
    import pyvista as pv
    pv.OFF_SCREEN = True
    faces = np.hstack([np.full((len(mesh.indices), 1), 3), mesh.indices[:, ::-1]]).astype(np.int64).ravel()
    poly = pv.PolyData(mesh.positions.copy(), faces)
    poly.point_data["Normals"] = mesh.normals
    pl = pv.Plotter(off_screen=True, window_size=(size, size), lighting="none")
    pl.add_mesh(poly, color=(0.8, 0.6, 0.4), smooth_shading=True, specular=0.3, specular_power=20)
    pl.add_light(pv.Light(position=(-1, 1, -1), focal_point=(0, 0, 0), light_type="scene light"))
    pl.camera.position, pl.camera.focal_point, pl.camera.up = (0, 0.9, -DISTANCE), (0, 0, 0), (0, 1, 0)
    pl.camera.view_angle = 2 * np.degrees(np.arctan(np.tan(np.radians(FOV / 2))))  # square: = FOV
    pl.show(auto_close=False)
    pl.render()
    times = []
    for _ in range(frames):
        pl.camera.azimuth += 5.0
        t = time.perf_counter()
        pl.render()
        pl.screenshot(return_img=True)
        times.append(time.perf_counter() - t)
    pl.close()
    return statistics.median(times) * 1e3, min(times) * 1e3


COLD = textwrap.dedent("""
    import time
    t0 = time.perf_counter()
    from impl.scene import load_scene
    from impl.render import render
    t1 = time.perf_counter()
    render(load_scene("tests/scenes/ch15_teapot_gouraud.toml"))
    t2 = time.perf_counter()
    print(f"{t1 - t0:.3f} {t2 - t1:.3f}")
""")


def cold_start(cache_dir):
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", COLD], capture_output=True, text=True, cwd=ROOT, env=env,
                         check=True).stdout.split()
    return float(out[0]), float(out[1]), time.perf_counter() - t


def main():
    load_before = os.getloadavg()[0]
    rows = []
    for rings, size in [(224, 512), (708, 1024)]:
        mesh, obj = sphere_object(rings)
        full = time_frames(lambda az: render(scene_at(obj, size, az), gbuffer=False))
        with_g = time_frames(lambda az: render(scene_at(obj, size, az)))
        bare = time_frames(lambda az: bare_pass(obj, scene_at(obj, size, az)))
        res = render(scene_at(obj, size, 0))
        try:
            vtk = vtk_frames(mesh, size)
        except Exception as exc:  # no offscreen OpenGL on this machine
            print(f"VTK failed: {exc}", file=sys.stderr)
            vtk = (float("nan"), float("nan"))
        rows.append((len(mesh.indices), size, full, bare, vtk, res.stats, with_g))
        print(rows[-1][:5], flush=True)
    cache_dir = tempfile.mkdtemp(prefix="numba-cold-")
    cold = cold_start(cache_dir)
    warm = cold_start(cache_dir)  # the next process, on the cache the cold run filled
    write_report(rows, cold, warm, (load_before, os.getloadavg()[0]))


def write_report(rows, cold, warm, load):
    lines = ["# Renderer benchmark (`tests/benchmarks/bench_render.py`)", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
             f"Python {platform.python_version()}; single-threaded numba kernels. Timings are "
             "medians over frames (min in brackets), camera azimuth changed every frame. "
             f"1-minute load average {load[0]:.1f} before, {load[1]:.1f} after (other jobs share "
             "the machine; compare ratios, not absolute times).", "",
             "Scene: uv_sphere, one directional light, Gouraud, radial fog, ambient; \"full lit frame\" = "
             "`render(scene, gbuffer=False)` (the colour image), \"+ G-buffer\" = `render(scene)` (also the "
             "seven contract-E G-buffer channels); bare = the same compiled model->clip pass + the "
             "coverage/depth kernel, no lighting or shading; "
             "VTK: pyvista offscreen, smooth shading, one light, `render()` + screenshot readback "
             "(no fog: VTK has none).", "",
             "| triangles | size | impl full lit frame (ms) | + G-buffer (ms) | impl bare coverage+depth (ms) "
             "| VTK (ms) | full/bare | VTK/full | (full+G)/bare | VTK/(full+G) | drawn |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for nt, size, full, bare, vtk, stats, with_g in rows:
        lines.append(f"| {nt:,} | {size}^2 | {full[0]:.1f} [{full[1]:.1f}] | {with_g[0]:.1f} [{with_g[1]:.1f}] | "
                     f"{bare[0]:.1f} [{bare[1]:.1f}] | {vtk[0]:.1f} [{vtk[1]:.1f}] | {full[0] / bare[0]:.2f} | "
                     f"{vtk[0] / full[0]:.2f} | {with_g[0] / bare[0]:.2f} | {vtk[0] / with_g[0]:.2f} | "
                     f"{stats['triangles_drawn']:,} |")
    t = rows[0][5]["timings_ms"]
    lines += ["", "Split of one 512^2 frame with the G-buffer (`render(scene).stats[\"timings_ms\"]`, ms): " +
              ", ".join(f"{k} {v:.1f}" for k, v in t.items() if k != "total"), "",
              "Targets: VTK/full >= 4, full/bare <= 2.", "",
              "Cold start, first render of `ch15_teapot_gouraud` in a fresh process (s):", "",
              "| numba cache | import | first render | process wall |", "|---|---|---|---|",
              f"| cold (fresh `NUMBA_CACHE_DIR`) | {cold[0]:.2f} | {cold[1]:.2f} | {cold[2]:.2f} |",
              f"| warm (the cache the cold run filled) | {warm[0]:.2f} | {warm[1]:.2f} | {warm[2]:.2f} |", ""]
    out = ROOT / "tests" / "benchmarks" / "results" / "render.md"
    out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
