"""The gbuffer and book passes on hand-built scenes: handedness, depth, ids, textures,
culling and mirroring, transparency, alpha test, supersampling, fog and shading modes."""
import numpy as np
import pytest

import refscenes as rs
from reference.passes.book import render_book
from reference.passes.gbuffer import render_gbuffer
from reference.scene_builder import build_scene
from reference.texture_lookup import sample
from reference.variant import mitsuba

WHITE_AMBIENT = dict(ambient=(1, 1, 1), lighting=rs.Lighting(diffuse_term=False, specular_term=False))


def passes(sc):
    built = build_scene(sc)
    return render_gbuffer(sc, built), render_book(sc, built)


def markers_scene(name="markers", salt=""):
    return rs.scene(name, [rs.obj("x_marker", rs.cube(0.5), position=(2, 0, 0), mat=rs.material((1, 0, 0))),
                           rs.obj("origin", rs.cube(0.5), mat=rs.material((1, 1, 1))),
                           rs.obj("y_marker", rs.cube(0.5), position=(0, 2, 0), mat=rs.material((0, 1, 0)))],
                    cam=rs.camera(position=(0, 0, -8)), width=64, height=48, salt=salt, **WHITE_AMBIENT)


def test_world_plus_x_appears_on_the_right_and_plus_y_at_the_top():
    g, book = passes(markers_scene())
    cols = np.flatnonzero((g["object_id"] == 1).any(axis=0))
    rows = np.flatnonzero((g["object_id"] == 3).any(axis=1))
    assert cols.min() > 32 and rows.max() < 24
    assert np.allclose(book[g["object_id"] == 1], [1, 0, 0])


def test_impl_render_agrees_on_the_mirror():
    from impl.render import render
    sc = markers_scene()
    g, _ = passes(sc)
    ours = render(sc).gbuffer["object_id"]
    assert (ours == 1).sum() > 10 and np.flatnonzero((ours == 1).any(axis=0)).min() > 32
    assert np.mean(ours != g["object_id"]) < 0.01


def test_depth_is_camera_z_not_the_ray_length_from_the_near_plane():
    """A wall at z = 10 facing a camera at the origin with near = 2: depth is 10 in every pixel,
    while Mitsuba's si.t = |p| - near/cos varies from 8 up."""
    sc = rs.scene("wall", [rs.obj("w", rs.quad_xy(100, z=10.0))], cam=rs.camera((0, 0, 0), (0, 0, 1), near=2.0),
                  width=32, height=24, **WHITE_AMBIENT)
    g, _ = passes(sc)
    np.testing.assert_allclose(g["depth"], 10.0, rtol=1e-6)


def test_background_pixels_follow_contract_e():
    sc = rs.scene("empty", [rs.obj("w", rs.quad_xy(0.1))], width=16, height=12, background=(0.2, 0.3, 0.4),
                  **WHITE_AMBIENT)
    g, book = passes(sc)
    bg = g["object_id"] == 0
    assert bg.sum() > 150
    assert np.isinf(g["depth"][bg]).all() and (g["triangle_id"][bg] == -1).all()
    assert not g["normal"][bg].any() and not g["uv"][bg].any() and not g["albedo"][bg].any()
    assert np.allclose(book[bg], [0.2, 0.3, 0.4])
    assert {k: v.dtype for k, v in g.items()} == {"depth": np.float32, "normal": np.float32,
                                                   "geo_normal": np.float32, "uv": np.float32,
                                                   "object_id": np.int32, "triangle_id": np.int32,
                                                   "albedo": np.float32}


def test_object_ids_follow_fixture_order_in_a_second_scene_of_the_process():
    g1, _ = passes(markers_scene())
    reordered = markers_scene("markers_reversed", salt="2")
    reordered = rs.scene("rev", list(reversed(reordered.objects)), cam=reordered.camera, width=64, height=48,
                         **WHITE_AMBIENT)
    g2, _ = passes(reordered)
    mapping = {1: 3, 2: 2, 3: 1, 0: 0}
    assert np.array_equal(np.vectorize(mapping.get)(g1["object_id"]), g2["object_id"])


def quadrant_texels():
    t = np.zeros((4, 4, 3), np.float32)
    t[:2, :2] = (1, 0, 0)      # top-left red
    t[:2, 2:] = (0, 1, 0)      # top-right green
    t[2:, :2] = (0, 0, 1)      # bottom-left blue
    t[2:, 2:] = (1, 1, 0)      # bottom-right yellow
    return t


def test_texture_top_left_texel_appears_at_the_top_left():
    tex = rs.texture(quadrant_texels(), "nearest")
    sc = rs.scene("quad", [rs.obj("q", rs.quad_xy(2.0), mat=rs.material((1, 1, 1), texture=tex))],
                  cam=rs.camera((0, 0, -2.5)), width=64, height=64, **WHITE_AMBIENT)
    g, book = passes(sc)
    inside = g["object_id"] == 1
    ys, xs = np.nonzero(inside)
    top, left, bottom, right = ys.min(), xs.min(), ys.max(), xs.max()
    np.testing.assert_allclose(book[top + 1, left + 1], [1, 0, 0])
    np.testing.assert_allclose(book[top + 1, right - 1], [0, 1, 0])
    np.testing.assert_allclose(book[bottom - 1, left + 1], [0, 0, 1])
    assert g["uv"][top, left].max() < 0.05 and g["uv"][bottom, right].min() > 0.95
    np.testing.assert_allclose(g["albedo"][inside], book[inside], atol=1e-6)


@pytest.mark.parametrize("filt", ["nearest", "bilinear"])
@pytest.mark.parametrize("wrap", ["repeat", "clamp", "mirror"])
def test_numpy_texture_lookup_equals_mitsuba_bitmap(filt, wrap):
    """Our texture sampler (used for albedo and the book pass) against Mitsuba's raw float32
    bitmap texture at uvs inside and outside [0, 1] (float32 evaluation: 2e-6)."""
    mi = mitsuba()
    if not mi.variant().startswith("llvm"):
        pytest.skip("vectorised texture evaluation needs the llvm variant")
    import drjit as dr
    rng = np.random.default_rng(1)
    texels = rng.random((5, 7, 3)).astype(np.float32)
    uv = rng.uniform(-1.3, 2.3, (500, 2))
    uv[:8] = [[0, 0], [1, 1], [0.5, 0.5], [1 / 7, 0.1], [0.999, 0.001], [-0.5, 1.5], [2, -1], [0.07, 0.9]]
    tex = mi.load_dict({"type": "bitmap", "bitmap": mi.Bitmap(texels), "raw": True,
                        "filter_type": filt, "wrap_mode": wrap})
    si = dr.zeros(mi.SurfaceInteraction3f, len(uv))
    si.uv = mi.Point2f(mi.Float(uv[:, 0].astype(np.float32)), mi.Float(uv[:, 1].astype(np.float32)))
    theirs = np.array(tex.eval(si)).T
    ours = sample(texels, uv.astype(np.float32), filt, wrap)
    if filt == "nearest":      # texel boundaries: float32 rounding may pick the neighbour
        ok = np.isclose(ours, theirs, atol=2e-6).all(axis=1)
        assert ok.mean() > 0.99
    else:
        np.testing.assert_allclose(ours, theirs, atol=2e-6)


def cube_scene(cull, scale=(1, 1, 1), name="cube"):
    return rs.scene(name, [rs.obj("c", rs.cube(1.0), cull=cull, scale=scale, orientation=(30, 20, 0))],
                    cam=rs.camera((0, 0, -4)), width=48, height=36, **WHITE_AMBIENT)


def test_culling_modes_choose_the_faces_seen_and_continue_the_ray():
    from reference.coordinate_frames import camera_frame
    forward = camera_frame(rs.camera((0, 0, -4))).forward
    out = {}
    for cull in ("back", "front", "none"):
        g, _ = passes(cube_scene(cull))
        out[cull] = (g["object_id"] == 1, np.einsum("hwc,c->hw", g["geo_normal"], forward), g["depth"])
    back_hit, back_facing, back_depth = out["back"]
    front_hit, front_facing, front_depth = out["front"]
    assert back_hit.sum() > 150 and np.array_equal(back_hit, front_hit)
    assert (back_facing[back_hit] < 0).all() and (front_facing[front_hit] > 0).all()
    assert (front_depth[front_hit] > back_depth[back_hit]).all()       # the inside faces lie behind
    np.testing.assert_array_equal(out["none"][2], back_depth)


def test_mirrored_object_keeps_its_outside_front_facing():
    """scale x = -1 reverses the winding (impl/__init__.py conventions): back-face culling still shows the outside
    (the nearest faces, as with no culling), front-face culling the inside."""
    depth = {cull: passes(cube_scene(cull, scale=(-1, 1, 1), name=f"mirror_{cull}"))[0]["depth"]
             for cull in ("back", "front", "none")}
    hit = np.isfinite(depth["none"])
    assert hit.sum() > 150
    np.testing.assert_array_equal(depth["back"], depth["none"])
    assert (depth["front"][hit] > depth["none"][hit]).all()


def test_alpha_blending_composes_front_over_behind():
    """A red quad of opacity 0.3 in front of a white wall: 0.3*red + 0.7*white (no depth write:
    the wall stays in the G-buffer, the transparent quad does not appear in it)."""
    sc = rs.scene("blend", [rs.obj("wall", rs.quad_xy(10, z=1.0), mat=rs.material((1, 1, 1))),
                            rs.obj("glass", rs.quad_xy(1, z=0.0), mat=rs.material((1, 0, 0), opacity=0.3))],
                  cam=rs.camera((0, 0, -3)), width=32, height=24, **WHITE_AMBIENT)
    g, book = passes(sc)
    np.testing.assert_allclose(book[12, 16], [1.0, 0.7, 0.7], atol=1e-6)
    np.testing.assert_allclose(book[0, 0], [1, 1, 1])
    assert (g["object_id"] == 1).all()


def test_two_transparent_layers_blend_in_fixture_order():
    lay = dict(cam=rs.camera((0, 0, -3)), width=8, height=6, **WHITE_AMBIENT)
    objs = [rs.obj("wall", rs.quad_xy(10, z=1.0), mat=rs.material((0, 0, 0))),
            rs.obj("far", rs.quad_xy(10, z=0.5), mat=rs.material((1, 0, 0), opacity=0.5)),
            rs.obj("near", rs.quad_xy(10, z=0.0), mat=rs.material((0, 1, 0), opacity=0.5))]
    _, book = passes(rs.scene("layers", objs, **lay))
    # far first: (0.5,0,0); then near: 0.5*(0,1,0) + 0.5*(0.5,0,0)
    np.testing.assert_allclose(book[3, 4], [0.25, 0.5, 0.0], atol=1e-6)
    _, book2 = passes(rs.scene("layers2", [objs[0], objs[2], objs[1]], **lay))
    np.testing.assert_allclose(book2[3, 4], [0.5, 0.25, 0.0], atol=1e-6)


def test_blend_modes_compose_per_layer_in_fixture_order():
    """reference's own compositing (15.10): add, subtract, multiply over a wall of D, clamped to
    [0, 1]; add then subtract differs from subtract then add where the sum saturates."""
    import dataclasses

    def mat(colour, blend):
        return dataclasses.replace(rs.material(colour), blend=blend)
    lay = dict(cam=rs.camera((0, 0, -3)), width=8, height=6, **WHITE_AMBIENT)
    d, s = np.array([0.2, 0.5, 0.8]), np.array([0.3, 0.7, 0.1])
    wall = rs.obj("wall", rs.quad_xy(10, z=1.0), mat=rs.material(d))
    expected = {"add": np.minimum(d + s, 1), "subtract": np.maximum(d - s, 0), "multiply": d * s}
    for blend, want in expected.items():
        sc = rs.scene(f"blend_{blend}", [wall, rs.obj("layer", rs.quad_xy(10, z=0.0), mat=mat(s, blend))], **lay)
        g, book = passes(sc)
        np.testing.assert_allclose(book[3, 4], want, atol=1e-6, err_msg=blend)
        assert (g["object_id"] == 1).all()                     # layers are not in the G-buffer
    a, b = np.array([0.9, 0.9, 0.9]), np.array([0.4, 0.6, 0.2])
    add = rs.obj("add", rs.quad_xy(10, z=0.0), mat=mat(a, "add"))
    sub = rs.obj("sub", rs.quad_xy(10, z=0.5), mat=mat(b, "subtract"))
    _, add_first = passes(rs.scene("add_sub", [wall, add, sub], **lay))
    _, sub_first = passes(rs.scene("sub_add", [wall, sub, add], **lay))
    np.testing.assert_allclose(add_first[3, 4], np.maximum(np.minimum(d + a, 1) - b, 0), atol=1e-6)
    np.testing.assert_allclose(sub_first[3, 4], np.minimum(np.maximum(d - b, 0) + a, 1), atol=1e-6)


def test_alpha_test_discards_fragments_below_the_cutoff():
    texels = np.ones((2, 2, 4), np.float32)
    texels[:, 0, 3] = 0.1           # left half nearly transparent
    mat = rs.material((0, 1, 0), texture=rs.texture(texels, "nearest"), alpha_cutoff=0.5)
    sc = rs.scene("cutout", [rs.obj("wall", rs.quad_xy(10, z=1.0), mat=rs.material((1, 1, 1))),
                             rs.obj("leaf", rs.quad_xy(2, z=0.0), mat=mat)],
                  cam=rs.camera((0, 0, -3)), width=40, height=30, **WHITE_AMBIENT)
    g, book = passes(sc)
    leaf = g["object_id"] == 2
    assert leaf.any()
    cols = np.flatnonzero(leaf.any(axis=0))
    assert cols.min() >= 20               # only the right (opaque) half remains
    assert np.allclose(book[leaf], [0, 1, 0]) and np.allclose(book[15, 15], [1, 1, 1])


def test_supersampling_averages_an_ordered_grid():
    """ssaa = 4: every pixel is k/16 white; an edge pixel mixes."""
    sc = rs.scene("ssaa", [rs.obj("q", rs.quad_xy(1.37), orientation=(0, 0, 17), mat=rs.material((1, 1, 1)))],
                  cam=rs.camera((0, 0, -2)), width=32, height=24, ssaa=4, **WHITE_AMBIENT)
    _, book = passes(sc)
    k = book[..., 0] * 16
    np.testing.assert_allclose(k, np.round(k), atol=1e-4)
    assert ((k > 0.5) & (k < 15.5)).sum() > 20


def test_fog_matches_the_book_example():
    """15.4.9: d_min 10, d_max 50, d = 20 -> f = 0.25; (1,0,0) fogged to grey 0.5 -> (0.875, 0.125, 0.125)."""
    from impl.scene.model import Fog
    for distance in ("radial", "depth"):
        sc = rs.scene("fog", [rs.obj("w", rs.quad_xy(200, z=20.0), mat=rs.material((1, 0, 0)))],
                      cam=rs.camera((0, 0, 0), (0, 0, 1)), width=31, height=21,
                      fog=Fog(np.array([0.5, 0.5, 0.5]), 10.0, 50.0, distance), **WHITE_AMBIENT)
        _, book = passes(sc)
        np.testing.assert_allclose(book[10, 15], [0.875, 0.125, 0.125], atol=1e-5)
        if distance == "depth":
            np.testing.assert_allclose(book, np.broadcast_to([0.875, 0.125, 0.125], book.shape), atol=1e-5)
        else:
            assert book[0, 0, 0] < 0.87      # radial: corners are farther, more fog


@pytest.mark.parametrize("with_normals", [True, False])
def test_flat_is_constant_per_triangle_and_gouraud_interpolates_vertex_light(with_normals):
    """A point light near one corner of a big triangle: flat gives one colour (evaluated at the
    centroid), Gouraud is linear in the 3D barycentrics of the vertex values (max at that
    vertex), Phong peaks inside. Without vertex normals the face normal is used at the corners."""
    tri = (np.array([[-2.0, -1.5, 0], [0, 2, 0], [2, -1.5, 0]]), np.array([[0, 1, 2]], np.int32),
           np.tile([0.0, 0.0, -1.0], (3, 1)), None)
    light = rs.point((-1.8, -1.3, -0.3), attenuation=("none", 0.0, 0.0))
    out = {}
    for mode in ("flat", "gouraud", "phong"):
        sc = rs.scene(mode, [rs.obj("t", tri, shading=mode, with_uvs=False, with_normals=with_normals)],
                      lights=[light],
                      cam=rs.camera((0, 0, -5)), width=48, height=36)
        g, book = passes(sc)
        out[mode] = (g, book[..., 0])
    g, flat = out["flat"]
    hit = g["object_id"] == 1
    centroid = tri[0].mean(axis=0)
    expected = np.dot([0, 0, -1], (light.position - centroid) / np.linalg.norm(light.position - centroid))
    np.testing.assert_allclose(flat[hit], 0.8 * expected, atol=1e-6)
    gour = out["gouraud"][1]
    b1, b2 = g["uv"][..., 0], g["uv"][..., 1]   # no uvs: uv = barycentrics (b1, b2)
    lv = np.array([np.dot([0, 0, -1], (light.position - v) / np.linalg.norm(light.position - v)) for v in tri[0]])
    np.testing.assert_allclose(gour[hit], (0.8 * ((1 - b1 - b2) * lv[0] + b1 * lv[1] + b2 * lv[2]))[hit], atol=2e-5)
    phong = out["phong"][1]
    assert phong[hit].max() > gour[hit].max() - 1e-3


def test_specular_models_follow_the_book_example():
    """15.4.4: n = (0,0,-1), l = normalise(0,1,-1), v = (0,0,-1): Phong^8 = 0.0625, Blinn^8 = 0.5308."""
    from reference.book_shading import light_sums
    for model, expected in (("phong", 0.0625), ("blinn", 0.5308)):
        sc = rs.scene("s", [], lights=[rs.directional((0, -1, 1))], cam=rs.camera((0, 0, -5)),
                      lighting=rs.Lighting(specular_model=model))
        _, spec = light_sums(sc, np.zeros((1, 3)), np.array([[0.0, 0, -1]]), 8.0)
        np.testing.assert_allclose(spec[0], expected, atol=1e-4)


def test_specular_from_behind_has_no_n_dot_l_gate():
    """Eq. 15.13-15.14 clamp only the diffuse cosine: light 3 deg below the surface (from beyond),
    eye 10 deg above it: diffuse 0, Phong (v.r)^16 = cos(13 deg)^16, Blinn (n.h)^16 with
    h = normalise(v + l). Tolerance 1e-12 (float64 algebra)."""
    from reference.book_shading import light_sums
    a, b = np.radians(3.0), np.radians(10.0)
    l = np.array([0.0, -np.sin(a), np.cos(a)])
    v = np.array([0.0, np.sin(b), -np.cos(b)])
    h = (v + l) / np.linalg.norm(v + l)
    for model, expected in (("phong", np.cos(a + b) ** 16), ("blinn", h[1] ** 16)):
        sc = rs.scene("s", [], lights=[rs.directional(-l)], cam=rs.camera(tuple(5 * v)),
                      lighting=rs.Lighting(specular_model=model))
        diff, spec = light_sums(sc, np.zeros((1, 3)), np.array([[0.0, 1, 0]]), 16.0)
        np.testing.assert_array_equal(diff[0], 0.0)
        np.testing.assert_allclose(spec[0], expected, atol=1e-12)
        assert spec[0, 0] > 0.3


def test_attenuation_and_spot_cone_follow_15_4_7():
    from reference.book_shading import attenuation, spot_cone
    np.testing.assert_allclose(attenuation("linear", 2, 10, np.array([1.0, 2, 6, 10, 12])), [1, 1, 0.5, 0, 0])
    np.testing.assert_allclose(attenuation("inverse_square", 0, 0, np.array([2.0])), [0.25])
    light = rs.spot((0, 0, 0), (0, 0, 1), 10, 30)
    angles = np.radians([0, 10, 20, 30, 40])
    to_point = np.stack([np.sin(angles), np.zeros(5), np.cos(angles)], -1)
    np.testing.assert_allclose(spot_cone(light, to_point), [1, 1, 0.5, 0, 0], atol=1e-9)


def test_barycentric_pattern_colours_each_kind_of_cell():
    """Fig. 12.20 in reference's own formula (least squares in the edge basis): the centroids
    of the triangle, of upright and turned copies and of the vertex regions get the table's
    colour, also when lifted off the plane (orthogonal projection)."""
    from impl.scene import BARYCENTRIC_COLOURS
    from reference.texture_lookup import barycentric_pattern
    tri = np.array([[-1.0, 0.5, -0.6], [-0.2, 0.1, 1.0], [1.2, -0.3, -0.4]])
    cells = [((1 / 3, 1 / 3, 1 / 3), 7, 0), ((2 / 3, 2 / 3, -1 / 3), 6, 1), ((-1 / 3, 2 / 3, 2 / 3), 3, 1),
             ((7 / 3, -2 / 3, -2 / 3), 4, 0), ((-2 / 3, 7 / 3, -2 / 3), 2, 0), ((-1 / 3, -1 / 3, 5 / 3), 1, 1),
             ((4 / 3, -2 / 3, 1 / 3), 5, 0)]
    b = np.array([c[0] for c in cells])
    points = b @ tri + 2.0 * np.cross(tri[1] - tri[0], tri[2] - tri[0])
    expected = np.array([BARYCENTRIC_COLOURS[parity, code] for _, code, parity in cells])
    np.testing.assert_array_equal(barycentric_pattern(tri, points), expected)
