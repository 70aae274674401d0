"""15.9.2-15.10: the compiled rasteriser on plain clip-space arrays: the top-left fill rule on
exact sample centres, clipping (all six planes, behind the eye), culling sign, scissor, and a
fuzz of hostile triangles run with numba's bounds checking on."""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import textwrap

import numpy as np

from builders import one_object, raster_direct, screen_to_clip, subprocess_env
from impl.render.layout import DrawnMarks, Fragments, SampleBuffers, Viewport
from impl.render.raster import rasterize

NO_FRAGMENTS = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))


def test_top_left_rule_on_sample_centres():
    # square with all four edges through sample centres: 20.5..40.5 x 10.5..30.5
    quad = screen_to_clip([[20.5, 10.5], [40.5, 10.5], [40.5, 30.5], [20.5, 30.5]], 64, 48)
    _, tri, _, _, _ = raster_direct(quad, [[0, 1, 2], [0, 2, 3]], 64, 48)
    rows, cols = np.nonzero(tri >= 0)
    assert (cols.min(), cols.max()) == (20, 39)  # left edge in, right edge out
    assert (rows.min(), rows.max()) == (10, 29)  # top edge in, bottom edge out
    assert (tri >= 0).sum() == 400
    # the diagonal 0-2 passes through centres: each belongs to exactly one of the two triangles
    diag = [(r, c) for r in range(10, 30) for c in range(20, 40) if c - 20 == r - 10]
    assert all(tri[r, c] >= 0 for r, c in diag)


def test_abutting_triangles_tile_without_overlap_in_a_grid():
    # a 5x4 grid of quads (two triangles each) with vertices on arbitrary non-dyadic positions
    rng = np.random.default_rng(7)
    xs = np.sort(rng.uniform(3, 61, 6))
    ys = np.sort(rng.uniform(3, 45, 5))
    gx, gy = np.meshgrid(xs, ys)
    gx += rng.uniform(-1.5, 1.5, gx.shape) * (np.arange(6) % 5 != 0)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    tris = []
    for j in range(4):
        for i in range(5):
            a, b, c, d = j * 6 + i, j * 6 + i + 1, (j + 1) * 6 + i + 1, (j + 1) * 6 + i
            tris += [[a, b, c], [a, c, d]] if (i + j) % 2 else [[a, b, d], [b, c, d]]
    clip = screen_to_clip(pts, 64, 48, w=rng.uniform(1, 3))
    count = np.zeros((48, 64), int)
    for t in tris:
        count += raster_direct(clip, [t], 64, 48)[1] >= 0
    whole = raster_direct(clip, tris, 64, 48)[1] >= 0
    assert count.max() == 1 and np.array_equal(count == 1, whole)


def test_cull_sign_clockwise_on_screen_is_front():
    cw = screen_to_clip([[10, 10], [30, 10], [10, 30]], 64, 48)   # right, then down: clockwise
    assert (raster_direct(cw, [[0, 1, 2]], 64, 48, cull=1)[1] >= 0).any()
    assert not (raster_direct(cw, [[0, 2, 1]], 64, 48, cull=1)[1] >= 0).any()
    assert (raster_direct(cw, [[0, 2, 1]], 64, 48, cull=2)[1] >= 0).any()
    assert not (raster_direct(cw, [[0, 1, 2]], 64, 48, cull=2)[1] >= 0).any()


def test_drawn_triangles_and_their_vertices_are_marked_for_lighting():
    # front, back (culled) and off-screen triangles: only the front one and its vertices are marked
    pts = [[10, 10], [30, 10], [10, 30], [40, 40], [50, 40], [40, 45], [100, 10], [120, 10], [100, 30]]
    clip = screen_to_clip(pts, 64, 48)
    tris = np.array([[0, 1, 2], [3, 5, 4], [6, 7, 8]], np.int32)
    geometry, materials = one_object(clip, tris, 1)
    tri_used, vert_used = np.zeros(3, np.uint8), np.zeros(9, np.uint8)
    buf = SampleBuffers(np.full((48, 64), np.inf), np.full((48, 64), -1, np.int32), np.zeros((48, 64)),
                        np.zeros((48, 64)))
    drawn, _ = rasterize(geometry, materials, np.arange(3, dtype=np.int64),
                         Viewport(False, 1, np.array([0, 0, 64, 48], np.int64)), buf, False, NO_FRAGMENTS,
                         DrawnMarks(tri_used, vert_used))
    assert drawn == 1 and list(tri_used) == [1, 0, 0] and list(vert_used) == [1, 1, 1] + [0] * 6


def test_scissor_limits_the_written_pixels():
    quad = screen_to_clip([[0, 0], [64, 0], [64, 48], [0, 48]], 64, 48)
    tri = raster_direct(quad, [[0, 1, 2], [0, 2, 3]], 64, 48, scissor=(10, 5, 20, 30))[1]
    rows, cols = np.nonzero(tri >= 0)
    assert (rows.min(), rows.max(), cols.min(), cols.max()) == (5, 29, 10, 19)


def test_triangle_crossing_all_six_planes_and_behind_the_eye():
    # camera-space triangle spanning far beyond every side plane, the far plane, and the eye plane
    from impl.render.clip import clip_matrix
    m = clip_matrix(1.0, 1.0, 0.5, 10.0)
    cam = np.array([[-50.0, -40.0, -5.0, 1.0], [60.0, -30.0, 30.0, 1.0], [0.0, 80.0, 4.0, 1.0]])
    clip = cam @ m
    depth, tri, b1, b2, drawn = raster_direct(clip, [[0, 1, 2]], 64, 64, cull=0)
    hit = tri >= 0
    assert drawn == 1 and hit.any()
    z = depth[hit]
    assert np.all((z >= 0.5 - 1e-9) & (z <= 10.0 + 1e-9))
    # every written depth lies on the triangle's plane: reconstruct camera points from (b1, b2)
    b0 = 1 - b1[hit] - b2[hit]
    p = b0[:, None] * cam[0, :3] + b1[hit][:, None] * cam[1, :3] + b2[hit][:, None] * cam[2, :3]
    assert np.allclose(p[:, 2], z, rtol=1e-9)
    # and projects back to its own pixel centre (no wrap-around from behind the eye)
    rows, cols = np.nonzero(hit)
    assert np.allclose(p[:, 0] / p[:, 2], (cols + 0.5) / 32 - 1, atol=1e-9)
    assert np.allclose(p[:, 1] / p[:, 2], 1 - (rows + 0.5) / 32, atol=1e-9)
    # entirely behind the eye: nothing
    behind = cam.copy()
    behind[:, 2] = [-1.0, -2.0, -3.0]
    assert raster_direct(behind @ m, [[0, 1, 2]], 64, 64, cull=0)[4] == 0


def test_supersampled_grid_positions():
    # a vertical edge at screen x = 10.3: sample columns at (k + 0.5)/4 -> x = 10.125 inside,
    # 10.375 outside
    quad = screen_to_clip([[0, 0], [10.3, 0], [10.3, 48], [0, 48]], 64, 48)
    tri = raster_direct(quad, [[0, 1, 2], [0, 2, 3]], 64, 48, n_ss=4)[1]
    assert np.all(tri[:, 40] >= 0) and np.all(tri[:, 41] < 0)


FUZZ = textwrap.dedent("""
    import json
    import numpy as np
    from builders import make_object, make_scene, raster_direct
    from impl.render import render
    from impl.render.clip import clip_matrix
    rng = np.random.default_rng(0)
    m = clip_matrix(1.2, 1.6, 0.1, 50.0)
    specials = [np.nan, np.inf, -np.inf, 1e300, -1e300, 1e30, 0.0, -0.0, 1e-300]
    n_tri = 0
    for trial in range(60):
        v = rng.normal(0, 5, (30, 3)) * rng.choice([1e-6, 1, 100, 1e8], (30, 1))
        mask = rng.random(v.shape) < 0.08
        v[mask] = rng.choice(specials, mask.sum())
        v[rng.random(30) < 0.2, 2] *= -1
        tris = rng.integers(0, 30, (40, 3)).astype(np.int32)
        tris[:5, 1] = tris[:5, 0]           # zero-area triangles
        clip = np.concatenate([v, np.ones((30, 1))], 1) @ m
        for n_ss in (1, 3):
            depth, tri, b1, b2, drawn = raster_direct(clip, tris, 37, 23, cull=int(trial % 3), n_ss=n_ss)
            assert np.all(np.isfinite(depth[tri >= 0])) and np.all(depth[tri >= 0] >= 0.1 - 1e-9)
            n_tri += drawn
        obj = make_object(v, tris, cull=("back", "front", "none")[trial % 3],
                          uvs=rng.normal(0, 1e6, (30, 2)))
        res = render(make_scene([obj], width=29, height=17, ssaa=1 + trial % 2))
        assert res.color.shape == (17, 29, 3)
    print(json.dumps({"triangles_drawn": int(n_tri)}))
""")


def test_fuzz_hostile_triangles_with_bounds_checking(tmp_path):
    here = os.path.dirname(os.path.abspath(__file__))
    script = tmp_path / "fuzz.py"
    script.write_text(FUZZ)
    env = subprocess_env(NUMBA_BOUNDSCHECK="1",
                         NUMBA_CACHE_DIR=os.path.join(tempfile.gettempdir(), "mathprimer3d-numba-boundscheck"))
    proc = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env,
                          cwd=os.path.dirname(os.path.dirname(here)), timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert json.loads(proc.stdout.strip().splitlines()[-1])["triangles_drawn"] > 0
