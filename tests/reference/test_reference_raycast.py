"""The ray walk of reference/raycast.py: a ray continued past rejected surfaces (culled faces,
alpha-tested texels, transparent layers) stays the pixel-centre ray.

Oracle (exact_walk.py): the exact float64 intersections of Mitsuba's own pixel-centre ray (its
float32 origin and direction, taken as exact) with every triangle, walked in t order with the
same rejection rules. A continuation that left the line
(the old origin offset along the geometric normal, 9e-5·(1 + |p|) per layer) puts tilted and
curved targets off by >= 1e-5 relative; on the line, Mitsuba's float32 hit is within a few
ulps (2^-24 = 6e-8 each) of the exact one, hence the tolerance 1e-6 relative (16 ulps) on the
hit point (relative to its eye distance) and on the camera-z depth.
"""
import numpy as np
import pytest

import refscenes as rs
from exact_walk import exact_walk
from reference.passes.gbuffer import render_gbuffer
from reference.raycast import KEEP, MAX_LAYERS, SKIP, STOP, backend, film_positions, step_past, trace
from reference.scene_builder import build_scene
from reference.surfaces import classifier

REL_TOL = 1e-6
EYE = (0.0, 0.3, -5.0)
WIDTH, HEIGHT = 32, 24


def sheet_stack(kind: str, layers: int):
    """``layers`` tilted 6x6 quads between the eye and the targets, each rejected by ``kind``."""
    out = []
    for k in range(layers):
        positions, indices, normals, uvs = rs.quad_xy(6.0)
        if kind == "cull_back":                       # seen from behind, culled as back faces
            indices, normals = indices[:, ::-1].copy(), -normals
        mat = rs.material((0.2, 0.9, 0.2))
        cull = {"cull_back": "back", "cull_front": "front"}.get(kind, "none")
        if kind == "alpha":
            texels = np.full((2, 2, 4), 0.2, np.float32)         # alpha 0.2 < cutoff everywhere
            mat = rs.material((0.2, 0.9, 0.2), texture=rs.texture(texels), alpha_cutoff=0.5)
        elif kind == "opacity":
            mat = rs.material((0.2, 0.9, 0.2), opacity=0.5)
        out.append(rs.obj(f"sheet{k}", (positions, indices, normals, uvs), position=(0.1, -0.05, -2.5 + 0.17 * k),
                          orientation=(9.0 + k, 12.0 - 2 * k, 0.0), mat=mat, cull=cull))
    return out


def targets(cull: str):
    """A UV sphere (left) and a tilted plane (right) behind the sheets, both with ``cull``;
    with cull = "front" the plane is turned round (seen from behind, like the sphere's inner
    far half, which then lies behind one more rejected layer: its own front half)."""
    plane = list(rs.quad_xy(2.4))
    if cull == "front":
        plane[1], plane[2] = plane[1][:, ::-1].copy(), -plane[2]
    return [rs.obj("ball", rs.sphere(1.0, 12, 24), position=(-1.1, 0.0, 1.0), cull=cull),
            rs.obj("tilted", tuple(plane), position=(1.2, 0.1, 0.8), orientation=(35.0, -25.0, 0.0), cull=cull)]


def check_walk(sc, transparent):
    built = build_scene(sc)
    be = backend(built)
    film = film_positions(WIDTH, HEIGHT, 1).reshape(-1, 2)
    o, d, maxt = be.camera_rays(film)
    tr = trace(built, film, classifier(sc, transparent=transparent), be)
    exact = exact_walk(built, sc.objects, o, d, maxt, transparent)
    eye, fwd = built.camera.eye, built.camera.forward
    t_star, obj_star = exact.t, exact.obj
    assert np.array_equal(tr.final.obj, obj_star), "a ray stopped at another surface than the exact walk"
    hit = obj_star >= 0
    p_star = o[hit] + t_star[hit, None] * d[hit]
    scale = np.linalg.norm(p_star - eye, axis=1)
    off = np.linalg.norm(tr.final.p[hit] - p_star, axis=1) / scale
    z, z_star = (tr.final.p[hit] - eye) @ fwd, (p_star - eye) @ fwd
    assert off.max() <= REL_TOL and (np.abs(z - z_star) / z_star).max() <= REL_TOL, \
        f"hit point off the pixel-centre ray by {off.max():.2e}, depth by {(np.abs(z - z_star) / z_star).max():.2e}"
    kept = {}
    for rays, h in tr.kept:
        for r, p in zip(rays, h.p):
            kept.setdefault(int(r), []).append(p)
    for r, layers in enumerate(exact.kept):
        got = np.array(kept.get(r, np.zeros((0, 3))))
        assert len(got) == len(layers), f"ray {r}: {len(got)} transparent layers recorded, {len(layers)} exist"
        if layers:
            want = o[r] + np.array(layers)[:, None] * d[r]
            err = np.linalg.norm(got - want, axis=1) / np.linalg.norm(want - eye, axis=1)
            assert err.max() <= REL_TOL
    return obj_star


@pytest.mark.parametrize("layers", [1, 2, 10])
@pytest.mark.parametrize("target_cull", ["back", "front", "none"])
@pytest.mark.parametrize("kind", ["cull_back", "cull_front", "alpha", "opacity"])
def test_hits_behind_rejected_layers_are_the_pixel_centre_rays_hits(kind, target_cull, layers):
    objects = sheet_stack(kind, layers) + targets(target_cull)
    sc = rs.scene(f"walk_{kind}_{target_cull}_{layers}", objects, cam=rs.camera(EYE, (0, 0, 0.5), fov_x=50.0),
                  width=WIDTH, height=HEIGHT)
    for transparent in (("skip", "keep") if kind == "opacity" else ("skip",)):
        stopped_at = check_walk(sc, transparent)
        assert (stopped_at == layers).sum() > 100 and (stopped_at == layers + 1).sum() > 100   # both targets seen


def test_a_front_culled_sphere_shows_the_exact_depth_of_its_far_inner_wall():
    """The case of issue 10: a sphere with cull = "front" seen from outside. Its G-buffer depth
    is the camera z where the pixel-centre ray meets the far half's triangle plane (float64)."""
    sc = rs.scene("inside_far_wall", [rs.obj("ball", rs.sphere(1.0, 16, 32), cull="front")],
                  cam=rs.camera((0.0, 0.4, -4.0), (0, 0, 0), fov_x=40.0), width=36, height=27)
    built = build_scene(sc)
    film = film_positions(36, 27, 1).reshape(-1, 2)
    o, d, maxt = backend(built).camera_rays(film)
    t_star = exact_walk(built, sc.objects, o, d, maxt, "skip").t
    g = render_gbuffer(sc, built)
    depth = g["depth"].reshape(-1)
    hit = np.isfinite(t_star)
    assert hit.sum() > 300 and np.array_equal(np.isfinite(depth), hit)
    z_star = (o[hit] + t_star[hit, None] * d[hit] - built.camera.eye) @ built.camera.forward
    assert (np.abs(depth[hit] - z_star) / z_star).max() <= REL_TOL
    assert (np.einsum("ij,ij->i", g["geo_normal"].reshape(-1, 3)[hit], d[hit]) > 0).all()   # inner walls


class _LineBackend:
    """A fake backend: every segment reports a hit of a new triangle 1.0 further on, and
    records the segment origins it was given."""

    def __init__(self, o, d, maxt):
        self.rays, self.origins, self.count = (o, d, maxt), [], 0

    def camera_rays(self, film):
        return self.rays

    def intersect(self, o, d, maxt):
        from reference.raycast import Hits
        self.origins.append(o.copy())
        h = Hits.empty(len(o))
        h.valid[:] = maxt > 1.0
        h.t[:] = np.where(h.valid, 1.0, np.inf)
        h.p[:] = o + d
        h.n[:] = -d
        h.obj[:] = np.where(h.valid, 0, -1)
        h.prim[:] = np.where(h.valid, self.count, -1)
        self.count += 1
        return h


def test_every_continued_segment_starts_on_the_original_line_beyond_the_rejected_hit():
    """Segment k+1 starts at o + s_{k+1}·d with s_{k+1} = s_k + t_k + eps_t, computed from the
    original ray every time (no drift: 1e-12 after 50 layers far from the origin); the walk
    ends when the next start passes the ray's far end."""
    d = np.array([[0.6, 0.0, 0.8], [0.0, 1.0, 0.0]])
    o = np.array([[1e3, -2.0, 3.0], [0.0, 0.0, 0.0]])
    maxt = np.array([50.5, 50.5])
    be = _LineBackend(o, d, maxt)
    tr = trace(None, np.zeros((2, 2)), lambda h, dd: np.full(len(h.obj), SKIP), be)
    assert not tr.final.valid.any() and len(be.origins) == 51      # 50 hits, then a miss (< 1.0 left)
    s = np.zeros(2)
    for seg in be.origins:
        np.testing.assert_allclose(seg, o + s[:, None] * d, rtol=0, atol=1e-12 * 1e3)
        s = s + 1.0 + step_past(o + (s + 1.0)[:, None] * d)


def test_eps_t_is_64_float32_ulps_of_the_hit():
    p = np.array([[0.0, 0.0, 0.0], [-3.0, 2.0, 1.0]])
    np.testing.assert_allclose(step_past(p), 2.0 ** -24 * 64 * np.array([1.0, 4.0]))


def test_a_walk_through_too_many_layers_is_an_error():
    be = _LineBackend(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), np.array([1e6]))
    with pytest.raises(RuntimeError, match=f"more than {MAX_LAYERS}"):
        trace(None, np.zeros((1, 2)), lambda h, dd: np.full(len(h.obj), SKIP), be)


def test_stop_and_keep_end_and_record():
    be = _LineBackend(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), np.array([10.0]))
    calls = iter([KEEP, KEEP, STOP])
    tr = trace(None, np.zeros((1, 2)), lambda h, dd: np.array([next(calls)]), be)
    assert tr.final.valid[0] and tr.final.prim[0] == 2 and [h.prim[0] for _, h in tr.kept] == [0, 1]
    z = 0.0
    for _ in range(2):                       # two rejected hits, each 1.0 into its segment
        z += 1.0
        z += step_past(np.array([[0.0, 0.0, z]]))[0]
    assert tr.final.p[0, 2] == pytest.approx(z + 1.0, rel=1e-12)
