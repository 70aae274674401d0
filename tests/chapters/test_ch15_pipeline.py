"""Chapter 15 pipeline end to end on hand-built scenes: G-buffer contract (E), coverage,
depth, determinism, mirroring, transparency, supersampling, the visibility hook.

The scenes are built from ``impl.scene.model`` dataclasses directly (``tests/builders.py``),
so these tests do not depend on the fixture loader.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from builders import make_material, make_object, make_scene, quad_object
from impl.render import render
from impl.scene.model import Attenuation, Light


def pixel_centres(width, height):
    return np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)


def test_gbuffer_contract_keys_dtypes_and_background():
    res = render(make_scene([quad_object(-0.5, -0.5, 0.5, 0.5, 2.0)]))
    g = res.gbuffer
    expect = {"depth": ((48, 64), np.float32), "normal": ((48, 64, 3), np.float32),
              "geo_normal": ((48, 64, 3), np.float32), "uv": ((48, 64, 2), np.float32),
              "object_id": ((48, 64), np.int32), "triangle_id": ((48, 64), np.int32),
              "albedo": ((48, 64, 3), np.float32)}
    assert set(g) == set(expect)
    for key, (shape, dtype) in expect.items():
        assert g[key].shape == shape and g[key].dtype == dtype, key
    assert res.color.shape == (48, 64, 3) and res.color.dtype == np.float32
    bg = g["object_id"] == 0
    assert bg.any() and (~bg).any()
    assert np.all(np.isinf(g["depth"][bg])) and np.all(g["triangle_id"][bg] == -1)
    assert np.all(g["normal"][bg] == 0) and np.all(g["uv"][bg] == 0) and np.all(g["albedo"][bg] == 0)
    # the quad faces the camera: geometric normal (0, 0, -1), depth exactly 2 (camera z)
    assert np.allclose(g["geo_normal"][~bg], [0, 0, -1])
    assert np.allclose(g["depth"][~bg], 2.0, rtol=1e-6)
    for key in ("objects_submitted", "triangles_submitted", "triangles_drawn", "timings_ms"):
        assert key in res.stats
    assert res.stats["triangles_submitted"] == 2 and res.stats["triangles_drawn"] == 2


def test_camera_facing_quad_covers_exactly_the_pixel_centres_inside():
    # 90 deg fov, 64x48, quad in camera space at z = 4: x_screen = 32 + 32 x / 4 and
    # y_screen = 24 - 32 y / 4 (zoom_y = zoom_x * W/H = 4/3 -> 24 * 4/3 / 4 = 8 px per unit).
    x0, y0, x1, y1, z = -1.3, -0.71, 2.05, 1.4, 4.0
    res = render(make_scene([quad_object(x0, y0, x1, y1, z)]))
    cx, cy = pixel_centres(64, 48)
    sx0, sx1 = 32 + 8 * x0, 32 + 8 * x1
    sy0, sy1 = 24 - 8 * y1, 24 - 8 * y0
    inside = (cx >= sx0) & (cx < sx1) & (cy >= sy0) & (cy < sy1)
    assert np.array_equal(res.gbuffer["object_id"] > 0, inside)


def _fan(n, centre_z=3.0, radius=2.0, phase=0.1):
    """n triangles around a centre vertex, clockwise seen from the camera (front faces)."""
    ang = phase - 2 * np.pi * np.arange(n) / n  # decreasing angle = clockwise with y up
    rim = np.stack([radius * np.cos(ang), radius * np.sin(ang), np.full(n, centre_z)], axis=1)
    verts = np.vstack([[0.0, 0.0, centre_z], rim])
    tris = [[0, 1 + k, 1 + (k + 1) % n] for k in range(n)]
    return verts, tris


@pytest.mark.parametrize("n", [7, 64])
def test_fan_around_a_vertex_has_no_gaps_and_no_double_draws(n):
    verts, tris = _fan(n)
    scene = make_scene([make_object(verts, tris)], width=96, height=96)
    # count every sample's coverage with one object per triangle: the sum must be 1 inside
    objs = [make_object(verts, [t], name=f"t{k}") for k, t in enumerate(tris)]
    covered = np.zeros((96, 96), int)
    for k in range(n):
        covered += render(make_scene(objs, width=96, height=96), objects=[k]).gbuffer["object_id"] > 0
    whole = render(scene).gbuffer["object_id"] > 0
    assert covered.max() == 1, "a shared-edge pixel was drawn twice"
    assert np.array_equal(covered == 1, whole), "a gap: the union differs from the whole polygon"
    # and the whole fan covers the pixel centres inside the n-gon (centre of the image sits on
    # the shared vertex: every triangle meets there)
    assert whole[48, 48] and whole[47, 47] and whole[47, 48] and whole[48, 47]


def test_shared_edge_of_two_triangles_drawn_once_random():
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(20):
        a, b = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
        c, d = rng.uniform(-2, 2, 2), rng.uniform(-2, 2, 2)
        p = lambda q: [q[0], q[1], 3.0]
        t1, t2 = [p(a), p(b), p(c)], [p(b), p(a), p(d)]
        objs = [make_object(t1, [[0, 1, 2]], cull="none"), make_object(t2, [[0, 1, 2]], cull="none")]
        masks = [render(make_scene(objs, width=80, height=80), objects=[k]).gbuffer["object_id"] > 0
                 for k in range(2)]
        # c and d on the same side of ab: the triangles overlap, skip those draws
        side = lambda q: np.sign((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]))
        if side(c) != side(d):
            assert not np.any(masks[0] & masks[1])
            checked += masks[0].any() and masks[1].any()
    assert checked >= 5                      # enough pairs that really share a drawn edge


def test_perspective_correct_uv_on_a_receding_plane():
    # a floor plane y = -1 from z = 1 to z = 9, uv: u = (x + 2)/4, v = (9 - z)/8 (v = 0 far)
    verts = [[-2, -1, 9], [2, -1, 9], [2, -1, 1], [-2, -1, 1]]
    obj = make_object(verts, [[0, 1, 2], [0, 2, 3]], uvs=[[0, 0], [1, 0], [1, 1], [0, 1]],
                      cull="none")
    w, h = 64, 64
    res = render(make_scene([obj], width=w, height=h, fov_x=90.0))
    g = res.gbuffer
    hit = g["object_id"] > 0
    cx, cy = pixel_centres(w, h)
    # camera ray through the centre: direction (xn, yn, 1) with xn = (cx - 32)/32, yn = (32 - cy)/32
    xn, yn = (cx - w / 2) / (w / 2), (h / 2 - cy) / (h / 2)
    t = -1.0 / yn[hit]          # hit the plane y = -1 at z = t
    u_exact, v_exact = (xn[hit] * t + 2) / 4, (9 - t) / 8
    assert hit.sum() > 500
    # float32 storage of uv: 1e-5 absolute is ~100 ulps at 1
    assert np.max(np.abs(g["uv"][hit][:, 0] - u_exact)) < 1e-5
    assert np.max(np.abs(g["uv"][hit][:, 1] - v_exact)) < 1e-5
    assert np.allclose(g["depth"][hit], t, rtol=1e-6)
    # screen-linear (affine) interpolation would be off by far more than that
    assert np.max(np.abs(v_exact - (1 - (cy[hit] - cy[hit].min()) / np.ptp(cy[hit])))) > 0.05


def test_depth_interpenetration_line_is_where_the_depths_cross():
    # two triangles crossing along x = 0: A's depth 4 + x, B's depth 4 - x
    a = make_object([[-2, 2, 2], [2, 2, 6], [0, -2, 4]], [[0, 1, 2]], name="a")
    b = make_object([[-2, 2, 6], [2, 2, 2], [0, -2, 4]], [[0, 1, 2]], name="b")
    res = render(make_scene([a, b], width=64, height=64, fov_x=90.0))
    ids = res.gbuffer["object_id"]
    cx, _ = pixel_centres(64, 64)
    both = ids > 0
    assert np.all(ids[both & (cx < 31.5)] == 1) and np.all(ids[both & (cx > 32.5)] == 2)


def test_equal_depth_first_drawn_wins_and_nearer_wins():
    far = quad_object(-1, -1, 1, 1, 5.0, name="far")
    near = quad_object(-0.5, -0.5, 0.5, 0.5, 3.0, name="near")
    ids = render(make_scene([far, near])).gbuffer["object_id"]
    assert ids[24, 32] == 2 and ids[24, 26] == 1
    ids = render(make_scene([near, far])).gbuffer["object_id"]
    assert ids[24, 32] == 1
    same = [quad_object(-1, -1, 1, 1, 5.0), quad_object(-1, -1, 1, 1, 5.0)]
    assert np.all(render(make_scene(same)).gbuffer["object_id"][24, 27:37] == 1)


def test_colour_only_render_skips_the_gbuffer_and_keeps_the_colour():
    from impl.mesh.generators import torus
    m = torus()
    obj = make_object(m.positions, m.indices, normals=m.normals, position=(0, 0, 3), shading="gouraud")
    light = [Light("directional", np.ones(3), np.ones(3), None, np.array([0.0, -1.0, 1.0]) / math.sqrt(2))]
    for ssaa in (1, 3):
        full = render(make_scene([obj], lights=light), ssaa=ssaa)
        bare = render(make_scene([obj], lights=light), ssaa=ssaa, gbuffer=False)
        assert bare.gbuffer == {} and np.array_equal(full.color, bare.color)


def test_two_renders_are_bit_identical():
    verts, tris = _fan(40)
    lights = [Light("point", np.ones(3), np.ones(3), np.array([1.0, 1.0, 0.0]), None,
                    Attenuation("linear", 1.0, 6.0))]
    scene = make_scene([make_object(verts, tris, material=make_material(specular=(1, 1, 1), shininess=8))],
                       lights=lights, ambient=(0.1, 0.1, 0.1), ssaa=2)
    a, b = render(scene), render(scene)
    assert a.color.tobytes() == b.color.tobytes()
    for key in a.gbuffer:
        assert a.gbuffer[key].tobytes() == b.gbuffer[key].tobytes()


def test_mirrored_object_keeps_outside_front_faces_and_normals():
    # a closed box mirrored in x: back-face culling must still show the outside
    from impl.mesh.generators import box
    m = box(1.0)
    mk = lambda scale, cull="back": make_object(m.positions, m.indices, normals=m.normals,
                                                 position=(0, 0, 3), scale=scale, cull=cull)
    plain = render(make_scene([mk((1, 1, 1))])).gbuffer
    mirrored = render(make_scene([mk((-1, 1, 1))])).gbuffer
    hit = plain["object_id"] > 0
    assert np.array_equal(hit, mirrored["object_id"] > 0)
    # the visible face is the front face z = -0.5 at depth 2.5, outward normal -z
    assert np.allclose(mirrored["depth"][hit], 2.5, rtol=1e-6)
    assert np.allclose(mirrored["geo_normal"][hit], [0, 0, -1], atol=1e-6)
    assert np.allclose(mirrored["normal"][hit], [0, 0, -1], atol=1e-6)
    # reverse culling shows the inside back face at depth 3.5
    inside = render(make_scene([mk((-1, 1, 1), "front")])).gbuffer
    assert np.isclose(inside["depth"][24, 32], 3.5, rtol=1e-6)
    assert np.all(inside["depth"][hit] > 2.5)


def test_zero_quaternion_is_a_clear_error():
    tri = make_object([[-1, 1, 3], [1, 1, 3], [0, -1, 3]], [[0, 1, 2]], quaternion=(0, 0, 0, 0), name="bad")
    with pytest.raises(ValueError, match="'bad': expected a non-zero quaternion"):
        render(make_scene([tri]))


def test_cull_modes_on_a_single_triangle():
    cw = [[-1, 1, 3], [1, 1, 3], [0, -1, 3]]      # clockwise seen from the camera: front
    ccw = [cw[0], cw[2], cw[1]]
    for verts, mode, visible in [(cw, "back", True), (ccw, "back", False), (cw, "front", False),
                                 (ccw, "front", True), (cw, "none", True), (ccw, "none", True)]:
        ids = render(make_scene([make_object(verts, [[0, 1, 2]], cull=mode)])).gbuffer["object_id"]
        assert (ids.max() > 0) == visible, (mode, visible)


def test_sphere_in_a_non_square_window_is_a_circle():
    from impl.mesh.generators import uv_sphere
    m = uv_sphere(1.0, 48, 96)
    obj = make_object(m.positions, m.indices, normals=m.normals, position=(0, 0, 5))
    g = render(make_scene([obj], width=160, height=80, fov_x=60.0)).gbuffer
    rows, cols = np.nonzero(g["object_id"] > 0)
    w, h = cols.max() - cols.min() + 1, rows.max() - rows.min() + 1
    assert abs(w - h) <= 1, (w, h)  # the book's inverted ratio would give w/h = 4


def test_alpha_blending_and_alpha_test():
    back = quad_object(-2, -2, 2, 2, 6.0, material=make_material((0.0, 0.0, 1.0)), name="back")
    glass = quad_object(-1, -1, 1, 1, 3.0, material=make_material((1.0, 0.0, 0.0), opacity=0.25), name="glass")
    res = render(make_scene([glass, back]))
    c = res.color[24, 32]
    assert np.allclose(c, [0.25, 0.0, 0.75], atol=1e-6)    # a src + (1 - a) dst, drawn after opaque
    assert res.gbuffer["object_id"][24, 32] == 2           # transparent: not in the G-buffer
    # a transparent object behind an opaque one is hidden (depth-tested)
    hidden = quad_object(-1, -1, 1, 1, 8.0, material=make_material((1.0, 0.0, 0.0), opacity=0.5))
    assert np.allclose(render(make_scene([back, hidden])).color[24, 32], [0, 0, 1])
    # alpha test: opacity 1, texture alpha 0.3 < cutoff 0.5 -> discarded (no colour, no depth)
    from impl.scene.model import Texture
    tex = Texture(Path("t"), np.full((2, 2, 4), [1, 1, 1, 0.3], np.float32), "nearest", "clamp")
    cut = quad_object(-1, -1, 1, 1, 3.0, material=make_material((1, 1, 1), texture=tex, alpha_cutoff=0.5))
    res = render(make_scene([cut, back]))
    assert res.gbuffer["object_id"][24, 32] == 2 and np.allclose(res.color[24, 32], [0, 0, 1])
    keep = dataclasses.replace(cut, material=dataclasses.replace(cut.material, alpha_cutoff=0.2))
    assert render(make_scene([keep, back])).gbuffer["object_id"][24, 32] == 1
    # transparent objects: a textured one (alpha = opacity * texel alpha) then an untextured one
    # (alpha = opacity alone, not the previous object's texel alpha)
    textured = quad_object(-2, -1, -0.5, 1, 3.0, material=make_material((1, 0, 0), texture=tex, opacity=0.5))
    plain = quad_object(0.5, -1, 2, 1, 3.0, material=make_material((1, 0, 0), opacity=0.5))
    wall = quad_object(-6, -6, 6, 6, 6.0, material=make_material((0.0, 0.0, 1.0)), name="wall")
    res = render(make_scene([textured, plain, wall]))
    assert np.allclose(res.color[24, 20], [0.15, 0, 0.85], atol=1e-6)   # alpha 0.5 * 0.3
    assert np.allclose(res.color[24, 44], [0.5, 0, 0.5], atol=1e-6)


def test_supersampling_averages_an_ordered_grid():
    # a half-plane edge at x_screen = 32.3: pixel 32 is 30% covered -> with 4x4 samples at
    # (k + 0.5)/4 = .125 .375 ... one column of four (.125) lies left of .3 -> 25%
    edge = -1 + 2 * 32.3 / 64  # clip-space x of the edge at z = 1 (zoom 1)
    obj = quad_object(-5, -5, edge * 4, 5, 4.0, material=make_material((1, 1, 1)))
    col = render(make_scene([obj]), ssaa=4).color[:, 32, 0]
    assert np.allclose(col, 0.25, atol=1e-6)
    assert np.allclose(render(make_scene([obj]), ssaa=1).color[:, 32, 0], 0.0)   # centre .5 > .3
    # the G-buffer stays at pixel centres under SSAA
    assert np.array_equal(render(make_scene([obj]), ssaa=4).gbuffer["object_id"],
                          render(make_scene([obj]), ssaa=1).gbuffer["object_id"])


def test_object_selection_and_ids_are_fixture_ids():
    objs = [quad_object(-2, -2, -1, -1, 3.0, name="a"), quad_object(1, 1, 2, 2, 3.0, name="b")]
    res = render(make_scene(objs), objects=[1])
    assert set(np.unique(res.gbuffer["object_id"])) == {0, 2}
    assert res.stats["objects_submitted"] == 1
    with pytest.raises(ValueError, match="object indices"):
        render(make_scene(objs), objects=[5])
    with pytest.raises(ValueError, match="ssaa"):
        render(make_scene(objs), ssaa=0)
    with pytest.raises(ValueError, match="lower ssaa"):
        render(make_scene(objs, width=4096, height=4096), ssaa=8)


def test_visibility_driver_selects_when_the_scene_asks_and_render_never_does(monkeypatch):
    import impl.visibility.driver as vis
    from impl.visibility import render_scene

    class Selection:
        def __init__(self, indices, stats):
            self.indices, self.stats = indices, stats

    calls = []

    def select_objects(scene):
        calls.append(scene)
        return Selection([0], {"method": "frustum", "culled": 1})

    monkeypatch.setattr(vis, "select_objects", select_objects, raising=False)
    objs = [quad_object(-2, -2, -1, -1, 3.0), quad_object(1, 1, 2, 2, 3.0)]
    res = render_scene(make_scene(objs, visibility={"method": "frustum"}))
    assert len(calls) == 1 and res.stats["visibility"] == {"method": "frustum", "culled": 1}
    assert set(np.unique(res.gbuffer["object_id"])) == {0, 1}
    # render itself is a pure function of the objects it is given: it never selects
    whole = render(make_scene(objs, visibility={"method": "frustum"}))
    assert set(np.unique(whole.gbuffer["object_id"])) == {0, 1, 2} and "visibility" not in whole.stats
    render_scene(make_scene(objs))    # scenes without a method never call the selection
    assert len(calls) == 1


def test_directx_and_opengl_clip_styles_give_the_same_image():
    from impl.mesh.generators import torus
    m = torus()
    obj = make_object(m.positions, m.indices, normals=m.normals, position=(0, 0, 3),
                      orientation=(20, 40, 0))
    light = [Light("directional", np.ones(3), np.ones(3), None, np.array([0.0, -1.0, 1.0]) / math.sqrt(2))]
    gl = render(make_scene([obj], lights=light, clip_style="opengl"))
    dx = render(make_scene([obj], lights=light, clip_style="directx"))
    assert np.array_equal(gl.color, dx.color)
    assert np.array_equal(gl.gbuffer["object_id"], dx.gbuffer["object_id"])


def _reference_packing(objs):
    """Object by object with model_to_world (the one-object placement of 15.3.1): joint
    positions, normals, triangles -- what the batched packing must reproduce."""
    from impl.mesh.normals import face_normals
    from impl.render.placement import model_to_world
    pos, nrm, tris, nv = [], [], [], 0
    for obj in objs:
        p, n, _, mirrored = model_to_world(obj)
        idx = np.asarray(obj.indices)[:, [0, 2, 1]] if mirrored else np.asarray(obj.indices)
        if n is None:
            n = np.repeat(face_normals(p, idx), 3, axis=0)
            p, idx = p[idx.reshape(-1)], np.arange(3 * len(idx)).reshape(-1, 3)
        pos.append(p)
        nrm.append(n)
        tris.append(idx + nv)
        nv += len(p)
    return np.concatenate(pos), np.concatenate(nrm), np.concatenate(tris)


def test_batched_packing_equals_object_by_object_placement():
    """Mixed objects in one frame: with and without vertex normals (detached), mirrored,
    non-uniformly scaled, rotated by Euler angles and by a quaternion; the packed arrays equal
    the per-object placement exactly (the same arithmetic in one compiled pass)."""
    from impl.mesh.generators import box, uv_sphere
    from impl.render.camera import world_to_clip
    from impl.render.frame import pack_frame_geometry
    b, s = box((1.0, 2.0, 0.5)), uv_sphere(0.7, 6, 8)
    objs = [make_object(b.positions, b.indices, normals=b.normals, position=(1, 0, 5), scale=[1, 2, 3],
                        orientation=(30, 10, -5), name="scaled box"),
            make_object(s.positions, s.indices, position=(-1, 0, 6), scale=[-1, 1, 1], name="mirrored, detached"),
            make_object(s.positions, s.indices, normals=s.normals, position=(0, 1, 7),
                        quaternion=(0.9, 0.1, 0.3, 0.0), scale=-2.0, name="negative uniform"),
            make_object(b.positions, b.indices, position=(0, -1, 4), name="detached box")]
    sc = make_scene(objs)
    frame = pack_frame_geometry(sc, [0, 1, 2, 3], world_to_clip(sc.camera, 64, 48)[2])
    pos, nrm, tris = _reference_packing(objs)
    np.testing.assert_array_equal(frame.positions, pos)
    np.testing.assert_array_equal(frame.normals, nrm)
    np.testing.assert_array_equal(frame.tris, tris)
    assert frame.tris.dtype == np.int32                                  # the kernels' one signature
    assert frame.obj_int[:, 4].tolist() == [0, 1, 1, 0]                  # O_MIRRORED
    counts = [len(b.positions), 3 * len(s.indices), len(s.positions), 3 * len(b.indices)]
    np.testing.assert_array_equal(frame.vert_range[:, 1] - frame.vert_range[:, 0], counts)
    sub = pack_frame_geometry(sc, [1, 3], world_to_clip(sc.camera, 64, 48)[2])   # a subset: same placement
    start = np.cumsum([0] + counts)
    np.testing.assert_array_equal(sub.positions, np.concatenate([frame.positions[start[1]:start[2]],
                                                                 frame.positions[start[3]:]]))


def test_bad_indices_and_zero_scale_are_clear_errors():
    tri = dict(positions=[[0, 0, 2], [0, 1, 2], [1, 0, 2]], indices=[[0, 1, 2]])
    good = make_object(**tri, name="good")
    with pytest.raises(ValueError, match=r"object 'broken': expected \(F, 3\) indices in \[0, 3\), got range \[0, 3\]"):
        render(make_scene([good, make_object(tri["positions"], [[0, 1, 3]], name="broken")]))
    with pytest.raises(ValueError, match=r"object 'flat'.*expected \(F, 3\) indices, got shape \(3,\)"):
        render(make_scene([dataclasses.replace(good, name="flat", indices=np.array([0, 1, 2], np.int32))]))
    with pytest.raises(ValueError, match=r"object 'squashed': expected a non-zero scale on every axis"):
        render(make_scene([good, make_object(**tri, scale=[1, 0, 1], name="squashed")]))


def test_placements_are_memoised_per_objects_tuple():
    from impl.render.frame import scene_placements
    sc = make_scene([quad_object(-1, -1, 1, 1, 3)])
    assert scene_placements(sc) is scene_placements(sc)
    moved = dataclasses.replace(sc, objects=(dataclasses.replace(sc.objects[0], position=np.array([0.0, 0, 1])),))
    assert scene_placements(moved).translation[0, 2] == 1.0


@pytest.mark.parametrize("scale", [1.0, -1.0])
def test_rendering_never_writes_into_the_scene_meshes(scale):
    """One object: the packed triangles may share its index array (read only); a mirrored one
    gets reversed copies. Either way the scene's arrays are unchanged after rendering."""
    obj = quad_object(-1, -1, 1, 1, 3, scale=scale)
    before = [a.copy() for a in (obj.positions, obj.indices, obj.uvs)]
    render(make_scene([obj]))
    render(make_scene([obj, quad_object(-2, -2, -1, -1, 4)]))
    for a, b in zip(before, (obj.positions, obj.indices, obj.uvs)):
        np.testing.assert_array_equal(a, b)


def test_double_buffering_has_no_observable_meaning_a_finished_frame_is_never_touched():
    """15.5: double buffering keeps the displayed (front) frame intact while the next one is drawn
    into the back buffer. This pipeline displays nothing and returns each frame as new arrays once
    it is complete, so the property that remains is that a returned frame is never written
    again: rendering a different frame afterwards leaves the first one's colour and G-buffer
    unchanged (the "flip" is the return)."""
    first = render(make_scene([quad_object(-0.5, -0.5, 0.5, 0.5, 2.0)]))
    kept = {"color": first.color.copy(), **{k: v.copy() for k, v in first.gbuffer.items()}}
    second = render(make_scene([quad_object(-1.0, -0.2, 0.3, 0.9, 3.0, material=make_material((0.2, 0.9, 0.1)))]))
    assert not np.array_equal(second.color, first.color)
    assert np.array_equal(first.color, kept["color"])
    for key, value in first.gbuffer.items():
        assert np.array_equal(value, kept[key], equal_nan=True), key
    for key in first.gbuffer:
        assert not np.shares_memory(first.gbuffer[key], second.gbuffer[key]), key
    assert not np.shares_memory(first.color, second.color)
