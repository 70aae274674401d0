"""reference.coordinate_frames and the Mitsuba camera: rotations from the book vs Mitsuba's transforms,
the projection of every pixel centre, pixel aspect, and the independence of `reference`."""
import ast
from pathlib import Path

import numpy as np
import pytest

import refscenes as rs
from reference.coordinate_frames import camera_frame, euler_object_to_world, object_placement, quaternion_matrix
from reference.variant import mitsuba

REFERENCE = Path(__file__).resolve().parents[2] / "reference"


def test_euler_matrix_matches_the_book_example():
    # chapters-01-11 exercise 10.7(3): M_inertial->object for h = 30, p = -22 (tolerance: 6 printed digits)
    m_i2o = np.array([[0.866025, -0.187303, 0.463592], [0, 0.927184, 0.374607], [-0.5, -0.324419, 0.802965]])
    np.testing.assert_allclose(euler_object_to_world([30, -22, 0]), m_i2o.T, atol=1e-6)


@pytest.mark.parametrize("axis, angle", [([0, 1, 0], 30.0), ([1, 0, 0], -22.0), ([0, 0, 1], 75.0),
                                         ([1, 2, -0.5], 123.0)])
def test_book_rotations_equal_mitsuba_rotate_on_coordinates(axis, angle):
    """Row-vector left-handed matrices are the transposes of column-vector right-handed ones,
    so v @ M(book) equals Mitsuba's rotate(axis, angle) applied to v (float32: 1e-6)."""
    mi = mitsuba()
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    half = np.radians(angle) / 2
    q = np.r_[np.cos(half), np.sin(half) * axis]
    t = np.array(mi.ScalarTransform4f().rotate(axis.tolist(), angle).matrix, float)[:3, :3]
    v = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [0.3, -0.7, 2.0]])
    np.testing.assert_allclose(v @ quaternion_matrix(q), v @ t.T, atol=1e-6)
    if axis[1] == 1 or axis[0] == 1 or axis[2] == 1:
        hpb = {1: [angle, 0, 0], 0: [0, angle, 0], 2: [0, 0, angle]}[int(np.argmax(axis))]
        np.testing.assert_allclose(v @ euler_object_to_world(hpb), v @ t.T, atol=1e-6)


def test_placement_scales_then_rotates_then_translates_and_reports_mirrors():
    o = rs.obj("a", rs.cube(), position=(1, 2, 3), orientation=(90, 0, 0), scale=(2, 1, 1))
    pl = object_placement(o)
    # +x scaled to 2, heading 90 turns +x to -z (8.2.2: about y, +x -> -z), then translate
    np.testing.assert_allclose(pl.points([[1.0, 0, 0]]), [[1, 2, 1]], atol=1e-12)
    assert not pl.mirrors
    assert object_placement(rs.obj("b", rs.cube(), scale=(-1, 1, 1))).mirrors
    # normals: inverse transpose keeps them perpendicular to the transformed surface
    n = pl.normals([[1.0, 1.0, 0.0]])
    tangent = pl.points([[0.0, 0, 0], [1.0, -1.0, 0.0]])
    assert abs(np.dot(n[0], tangent[1] - tangent[0])) < 1e-12


@pytest.mark.parametrize("pixel_aspect", [1.0, 2.0, 0.75])
@pytest.mark.parametrize("cam", ["lookat", "euler"])
def test_every_pixel_centre_projects_like_the_book(pixel_aspect, cam):
    """Pixel (i, j)'s ray has camera-space x/z = (2(i+.5)/W - 1)/zoom_x and y/z = (1 - 2(j+.5)/H)/zoom_y
    (eq. 15.2, corrected 15.2.4; float32 rays: 2e-6), starts on the near plane, and a wall
    perpendicular to forward at distance 10 has camera z = 10 everywhere (float32 hits: 2e-5)."""
    from reference.passes.gbuffer import render_gbuffer
    from reference.raycast import backend, film_positions
    from reference.scene_builder import build_scene
    if cam == "lookat":
        camera = rs.camera(position=(1, 2, -3), target=(1.5, 2.2, 0), fov_x=70, pixel_aspect=pixel_aspect)
    else:
        camera = rs.camera(position=(1, 2, -3), orientation=(20, -10, 15), fov_x=70, pixel_aspect=pixel_aspect)
    f = camera_frame(camera)
    corners = f.eye + 10 * f.forward + 100 * np.array(
        [-f.right + f.up, f.right + f.up, f.right - f.up, -f.right - f.up])
    wall = rs.obj("wall", (corners, np.array([[0, 1, 2], [0, 2, 3]], np.int32), None, None), cull="none",
                  with_normals=False, with_uvs=False)
    sc = rs.scene("wall", [wall], cam=camera, width=40, height=30)
    built = build_scene(sc)
    g = render_gbuffer(sc, built)
    assert (g["object_id"] == 1).all()
    np.testing.assert_allclose(g["depth"], 10.0, rtol=2e-5)
    o, d, _ = backend(built).camera_rays(film_positions(40, 30, 1, pixel_aspect).reshape(-1, 2))
    jj, ii = np.meshgrid(np.arange(30), np.arange(40), indexing="ij")
    zoom_x, zoom_y = f.zooms(40, 30)
    np.testing.assert_allclose(((d @ f.right) / (d @ f.forward)).reshape(30, 40),
                               (2 * (ii + 0.5) / 40 - 1) / zoom_x, atol=2e-6)
    np.testing.assert_allclose(((d @ f.up) / (d @ f.forward)).reshape(30, 40),
                               (1 - 2 * (jj + 0.5) / 30) / zoom_y, atol=2e-6)
    np.testing.assert_allclose((o - f.eye) @ f.forward, camera.near, rtol=1e-5)


def _imports(path: Path):
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.module


def test_reference_imports_nothing_of_impl_but_impl_scene():
    """The golden suite is a second implementation: it may read scenes (impl.scene) only, and
    write files through impl.atomic (file writing, which nothing compares; a leaf module)."""
    modules = [p for p in REFERENCE.rglob("*.py") if "harness" not in p.relative_to(REFERENCE).parts]
    assert len(modules) >= 10
    offending = [(p.name, m) for p in modules for m in _imports(p)
                 if (m == "impl" or m.startswith("impl.")) and not (m == "impl.scene" or m.startswith("impl.scene."))
                 and m != "impl.atomic"]
    assert offending == []


def test_impl_atomic_is_a_leaf_that_imports_nothing_of_impl():
    """impl.atomic may be imported by every layer of impl and by reference because it imports
    no other part of impl."""
    atomic = REFERENCE.parent / "impl" / "atomic.py"
    assert [m for m in _imports(atomic) if m == "impl" or m.startswith("impl.")] == []


def test_independence_check_catches_a_forbidden_import(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text("import numpy\nfrom impl.render import render\nfrom impl.scene import load_scene\n")
    assert [m for m in _imports(bad) if m.startswith("impl") and not m.startswith("impl.scene")] == ["impl.render"]
