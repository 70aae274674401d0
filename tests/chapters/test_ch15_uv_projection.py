"""15.6 texture coordinates by projection (planar, spherical, cylindrical, cubic): the
projections reproduce the generators' own uvs where those are the same mapping, cubic mapping is
never mirrored, seams get duplicated vertices and nothing else changes. Tolerance 1e-12 (float64
atan2/acos of unit vectors); equality checks are exact."""
import numpy as np
import pytest

from builders import fixture_toml
from impl.geometry import signed_area_2d
from impl.mesh import box, icosphere, plane, quad, teapot, uv_sphere
from impl.mesh.uv_projection import UV_PROJECTIONS, project_uvs
from impl.scene import SceneError, load_scene


def _corner_uvs(m):
    return m.uvs[m.indices]


@pytest.mark.parametrize("mesh, method", [
    (quad((2.0, 3.0)), "planar_z"),                  # the camera-facing quad: (0,0) top-left
    (plane((4.0, 2.0), (3, 2)), "planar_y"),         # the floor seen from above: u with +x, v with -z
    (uv_sphere(rings=12, segments=24), "spherical"),  # latitude-longitude, v = 0 at +y
    (icosphere(subdivisions=2), "spherical"),         # same seam and pole rules
])
def test_projection_reproduces_the_generators_uvs(mesh, method):
    projected = project_uvs(mesh, method)
    np.testing.assert_allclose(_corner_uvs(projected), _corner_uvs(mesh), atol=1e-12)


@pytest.mark.parametrize("method", UV_PROJECTIONS)
def test_projection_keeps_the_geometry_and_duplicates_only_seams(method):
    pot = teapot(4)
    out = project_uvs(pot, method)
    assert out.triangle_count == pot.triangle_count
    np.testing.assert_array_equal(out.positions[out.indices], pot.positions[pot.indices])
    np.testing.assert_array_equal(out.normals[out.indices], pot.normals[pot.indices])
    # one vertex per distinct (source vertex, uv) pair of the corners: seams only, nothing else
    uv = _corner_uvs(out)
    pairs = np.concatenate([pot.indices.reshape(-1, 1), uv.reshape(-1, 2)], 1)
    assert len(np.unique(pairs, axis=0)) == out.vertex_count
    assert out.vertex_count >= pot.vertex_count
    if method in ("spherical", "cylindrical"):
        assert uv[..., 0].min() >= 0 and uv[..., 0].max() < 2 and uv[..., 1].min() >= 0 and uv[..., 1].max() <= 1
        assert np.all(np.ptp(uv[..., 0], axis=1) <= 0.5 + 1e-12)     # no triangle wraps the long way
    else:
        assert uv.min() >= 0 and uv.max() <= 1 + 1e-12


def test_cubic_projection_is_never_mirrored():
    """Seen from outside, every front face keeps the texture's handedness: a clockwise triangle
    (y up) has clockwise uvs in the image's y-down frame, i.e. negative y-up signed area (12.6.2)."""
    for mesh in (box((2.0, 1.0, 3.0)), icosphere(subdivisions=2), teapot(4)):
        uv = _corner_uvs(project_uvs(mesh, "cubic"))
        area = signed_area_2d(uv[:, 0], uv[:, 1], uv[:, 2])
        assert np.all(area <= 1e-12)
    # each box face gets the whole unit square
    b = project_uvs(box(), "cubic")
    uv = _corner_uvs(b).reshape(6, 6, 2)
    for face in uv:
        assert {tuple(p) for p in np.round(face, 12)} == {(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)}


def test_cylindrical_v_runs_down_the_height_and_u_around():
    pot = teapot(4)
    out = project_uvs(pot, "cylindrical")
    y = out.positions[:, 1]
    np.testing.assert_allclose(out.uvs[:, 1], (y.max() - y) / np.ptp(y), atol=1e-12)
    d = out.positions - (out.positions.min(0) + out.positions.max(0)) / 2
    ok = np.hypot(d[:, 0], d[:, 2]) > 1e-6
    u = np.mod(np.arctan2(d[ok, 2], d[ok, 0]) / (2 * np.pi), 1.0)
    np.testing.assert_allclose(np.mod(out.uvs[ok, 0], 1.0), u, atol=1e-12)


def test_bad_method_and_scene_key(tmp_path):
    with pytest.raises(ValueError, match="planar_z"):
        project_uvs(box(), "planar")
    scene = tmp_path / "s.toml"

    def boxed(projection):
        return fixture_toml(scene={"chapter": 15, "description": "x"}, image={"width": 8, "height": 6},
                            objects=[{"mesh": "box", "uv_projection": projection}])
    scene.write_text(boxed("spherecal"))
    with pytest.raises(SceneError, match="uv_projection.*spherical"):
        load_scene(scene)
    scene.write_text(boxed("cubic"))
    obj = load_scene(scene).objects[0]
    np.testing.assert_allclose(obj.uvs[obj.indices], _corner_uvs(project_uvs(box(), "cubic")), atol=0)
