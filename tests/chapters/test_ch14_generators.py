"""Chapter 14 mesh generators: winding, normals, uvs, closedness, and the teapot data."""

import numpy as np
import pytest

from impl.mesh import GENERATORS, teapot as teapot_mesh
from impl.mesh.generators import box, cone, cylinder, icosphere, plane, quad, torus, uv_sphere
from impl.mesh.normals import face_normals
from impl.mesh.teapot_data import PARTS, PATCHES, POINTS
from impl.mesh.topology import euler_characteristic, is_closed, is_consistently_wound, signed_volume
from impl.mesh.weld import weld

ALL = sorted(GENERATORS)
# Closed surfaces and their Euler characteristic after welding the uv seams (14.3).
CLOSED = {"box": 2, "sphere": 2, "icosphere": 2, "cylinder": 2, "cone": 2, "torus": 0}
VOLUME = {  # exact volume, and the tessellation's relative shortfall bound
    "box": (1.0, 1e-12), "sphere": (4 / 3 * np.pi, 0.05), "icosphere": (4 / 3 * np.pi, 0.05),
    "cylinder": (2 * np.pi, 0.01), "cone": (2 * np.pi / 3, 0.01), "torus": (2 * np.pi**2 * 0.0625, 0.05),
}


def test_generator_names_match_the_contract():
    assert set(GENERATORS) == {"box", "plane", "quad", "sphere", "icosphere", "cylinder", "cone", "torus", "teapot"}
    assert GENERATORS["sphere"] is uv_sphere


@pytest.mark.parametrize("name", ALL)
def test_normals_are_unit_and_uvs_in_unit_square(name):
    mesh = GENERATORS[name]()
    assert mesh.positions.dtype == np.float64 and mesh.indices.dtype == np.int32
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-12)
    # The icosphere's seam triangles keep u continuous by running past 1 (wrap = repeat).
    u_max = 1.1 if name == "icosphere" else 1 + 1e-12
    assert mesh.uvs.min() >= -1e-12 and mesh.uvs[:, 0].max() <= u_max and mesh.uvs[:, 1].max() <= 1 + 1e-12


@pytest.mark.parametrize("name", ALL)
def test_winding_agrees_with_vertex_normals(name):
    # cross(p1-p0, p2-p0) must point the same way as the outward vertex normals.
    mesh = GENERATORS[name]()
    agree = np.einsum("ij,ij->i", face_normals(mesh.positions, mesh.indices), mesh.normals[mesh.indices].mean(1))
    assert agree.min() > (0.6 if name == "teapot" else 0.95)  # teapot: real creases at spout lip/handle root


@pytest.mark.parametrize("name", ALL)
def test_textures_are_not_mirrored_seen_from_outside(name):
    # Seen from the front, u runs right and v runs down, so the uv triangle has the same
    # clockwise (y-down) orientation as the quad's (0,0), (1,0), (1,1): positive area.
    mesh = GENERATORS[name]()
    t = mesh.uvs[mesh.indices]
    area2 = (t[:, 1, 0] - t[:, 0, 0]) * (t[:, 2, 1] - t[:, 0, 1]) - (t[:, 2, 0] - t[:, 0, 0]) * (t[:, 1, 1] - t[:, 0, 1])
    assert np.all(area2 > 0)


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_closed_generators_are_watertight_outward_manifolds(name):
    mesh = weld(GENERATORS[name](), 1e-9)
    assert is_closed(mesh.indices) and is_consistently_wound(mesh.indices)
    assert euler_characteristic(mesh.indices) == CLOSED[name]
    exact, shortfall = VOLUME[name]
    volume = signed_volume(mesh.positions, mesh.indices)
    assert exact * (1 - shortfall) < volume <= exact * (1 + 1e-12)


@pytest.mark.parametrize("name", ["sphere", "icosphere"])
def test_sphere_face_normals_point_away_from_the_centre(name):
    mesh = GENERATORS[name]()
    p = mesh.triangles()
    assert np.all(np.einsum("ij,ij->i", face_normals(mesh.positions, mesh.indices), p.mean(1)) > 0)
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), 1.0, atol=1e-12)


def test_box_has_24_detached_vertices_and_face_normals():
    mesh = box((2.0, 4.0, 6.0))
    assert mesh.vertex_count == 24 and mesh.triangle_count == 12
    np.testing.assert_allclose(np.abs(mesh.positions).max(0), [1, 2, 3])
    np.testing.assert_allclose(face_normals(mesh.positions, mesh.indices), mesh.normals[mesh.indices[:, 0]])


def test_quad_faces_a_camera_at_minus_z_with_uv_origin_top_left():
    mesh = quad((2.0, 1.0))
    np.testing.assert_allclose(face_normals(mesh.positions, mesh.indices), [[0, 0, -1]] * 2)
    top_left = np.argmin(mesh.positions[:, 0] - mesh.positions[:, 1])
    np.testing.assert_allclose(mesh.positions[top_left], [-1, 0.5, 0])
    np.testing.assert_allclose(mesh.uvs[top_left], [0, 0])
    # u grows with +x, v grows with -y
    assert np.corrcoef(mesh.uvs[:, 0], mesh.positions[:, 0])[0, 1] > 0.99
    assert np.corrcoef(mesh.uvs[:, 1], mesh.positions[:, 1])[0, 1] < -0.99


def test_plane_faces_up_with_v_growing_toward_minus_z():
    mesh = plane((2.0, 3.0), (4, 2))
    assert mesh.vertex_count == 15 and mesh.triangle_count == 16
    np.testing.assert_allclose(face_normals(mesh.positions, mesh.indices), np.tile([0, 1, 0], (16, 1)))
    np.testing.assert_allclose(mesh.uvs[:, 0], (mesh.positions[:, 0] + 1) / 2)
    np.testing.assert_allclose(mesh.uvs[:, 1], (1.5 - mesh.positions[:, 2]) / 3)


def test_uv_sphere_u_grows_toward_plus_x_on_the_side_facing_minus_z():
    mesh = uv_sphere(rings=8, segments=16)
    front = (mesh.positions[:, 2] < -0.5) & (np.abs(mesh.positions[:, 1]) < 0.5)
    order = np.argsort(mesh.positions[front, 0])
    assert np.all(np.diff(mesh.uvs[front][order, 0]) >= -1e-12)
    north = mesh.positions[:, 1] > 1 - 1e-12
    np.testing.assert_allclose(mesh.uvs[north, 1], 0.0)
    # each pole vertex serves one triangle and takes the u of that triangle's middle
    np.testing.assert_allclose(np.sort(mesh.uvs[north, 0]), (np.arange(16) + 0.5) / 16)
    pole_triangles = mesh.indices[np.isin(mesh.indices, np.flatnonzero(north)).any(1)]
    np.testing.assert_allclose(mesh.uvs[pole_triangles].mean(1)[:, 0], mesh.uvs[pole_triangles][:, :, 0].max(1) - 0.5 / 16)


@pytest.mark.parametrize("make", [lambda: cylinder(segments=0), lambda: cone(radius=-1.0),
                                  lambda: torus(minor_segments=2.5), lambda: icosphere(subdivisions=-1),
                                  lambda: box((1, 2)), lambda: plane(segments=(0, 1)), lambda: teapot_mesh(0),
                                  lambda: plane(segments=(1, 2, 3)), lambda: uv_sphere(radius="big"),
                                  lambda: uv_sphere(rings=True)])
def test_bad_parameters_raise_value_error_naming_them(make):
    with pytest.raises(ValueError, match="expected"):
        make()


# --- Newell's teapot --------------------------------------------------------------------------

def test_teapot_table_has_32_patches_over_306_control_points():
    assert PATCHES.shape == (32, 16) and POINTS.shape == (306, 3)
    assert PATCHES.min() == 0 and PATCHES.max() == 305
    assert sum(a * b for _, a, b in PARTS.values()) == 32


def test_teapot_table_is_mirror_symmetric_about_its_xz_plane():
    mirrored = POINTS * [1, -1, 1]
    distance = np.abs(mirrored[:, None] - POINTS[None]).sum(-1).min(1)
    assert distance.max() == 0.0


def test_teapot_quadrant_patches_are_rotated_copies_and_tube_halves_mirrored():
    control = POINTS[PATCHES].reshape(32, 16, 3)
    quarter = {"body": [[0, -1, 0], [1, 0, 0], [0, 0, 1]], "lid": [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
               "bottom": [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]}
    for name, (first, around, bands) in PARTS.items():
        for band in range(bands):
            for k in range(around - 1):
                p = first + band * around + k
                if around == 4:
                    expected = control[p] @ np.array(quarter[name])
                else:  # handle/spout: the +y half mirrors the -y half, columns reversed
                    expected = (control[p] * [1, -1, 1]).reshape(4, 4, 3)[:, ::-1].reshape(16, 3)
                np.testing.assert_array_equal(expected, control[p + 1])


def test_teapot_bands_share_their_boundary_rows():
    for first, around, bands in PARTS.values():
        for band in range(bands - 1):
            for k in range(around):
                p = first + band * around + k
                np.testing.assert_array_equal(PATCHES[p, 12:], PATCHES[p + around, :4])


@pytest.fixture(scope="module")
def pot():
    return teapot_mesh(6)


def test_teapot_is_y_up_with_base_at_zero_and_spout_toward_plus_x(pot):
    lo, hi = pot.positions.min(0), pot.positions.max(0)
    assert lo[1] == 0.0 and abs(hi[1] - 3.15) < 1e-12
    assert hi[0] > 3.4 and lo[0] > -3.01          # spout tip at x = 3.43.., handle back at x = -3
    np.testing.assert_allclose([lo[2], hi[2]], [-2.0, 2.0], atol=1e-12)
    spout = pot.positions[pot.positions[:, 0] > 2.5]
    assert spout[:, 1].min() > 0.5                # the spout rises from the body's side


def test_teapot_is_tessellated_without_degenerate_triangles(pot):
    p = pot.triangles()
    assert np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).min() > 1e-10
    # 32 patches x 6 x 6 quads x 2, minus 6 collapsed triangles per pole patch (4 lid + 4 bottom)
    assert pot.triangle_count == 32 * 72 - 8 * 6


def test_teapot_faces_outward(pot):
    normals = face_normals(pot.positions, pot.indices)
    centre = pot.triangles().mean(1)
    assert signed_volume(pot.positions, pot.indices) > 20
    radius = np.hypot(centre[:, 0], centre[:, 2])
    wall = (centre[:, 1] > 0.2) & (centre[:, 1] < 2.3) & (radius > 1.4) & (np.abs(centre[:, 0]) < 1.45)
    radial = np.einsum("ij,ij->i", normals[wall][:, [0, 2]], centre[wall][:, [0, 2]])
    assert wall.sum() > 100 and np.all(radial > 0)                      # body wall faces out
    lid = (centre[:, 1] > 2.4) & (radius > 0.85) & (radius < 1.3)    # outside the knob
    assert lid.sum() > 50 and np.all(normals[lid, 1] > 0)              # lid dome faces up
    base = centre[:, 1] < 0.01
    assert base.sum() > 20 and np.all(normals[base, 1] < -0.99)          # flat base faces down
    # handle and spout tube (not the spout's rolled lip): away from their mid-plane z = 0
    tubes = (centre[:, 0] < -2.2) | ((centre[:, 0] > 2.2) & (centre[:, 1] < 2.3))
    side = np.abs(centre[:, 2]) > 0.1
    assert np.mean(np.sign(normals[tubes & side, 2]) == np.sign(centre[tubes & side, 2])) > 0.99


def test_teapot_shading_is_smooth_across_patch_seams(pot):
    welded = weld(pot, 1e-9)
    assert is_consistently_wound(welded.indices)
    # coincident vertices from different patches carry identical normals
    order = np.lexsort(pot.positions.T)
    same = np.all(pot.positions[order][1:] == pot.positions[order][:-1], axis=1)
    np.testing.assert_allclose(pot.normals[order][1:][same], pot.normals[order][:-1][same], atol=1e-12)
    assert same.sum() > 100
    top = np.argmax(pot.positions[:, 1])
    np.testing.assert_allclose(pot.normals[top], [0, 1, 0], atol=1e-9)
