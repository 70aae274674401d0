"""reference: a mesh without uvs has uv = the barycentrics (b1, b2) of its listed corner order
(impl.scene.results), also when the object is mirrored (its index order is reversed for Mitsuba).

Found by the fuzzer (a mirrored inline triangle soup: uv_bad_fraction 1.0; the golden's v was
1 - u - v of impl's). Oracle: the pixel-centre ray's hit point from the golden's depth, and
its barycentrics in the world triangle in listed order (an affine map keeps barycentrics)."""
from __future__ import annotations

import numpy as np
import pytest

from builders import fixture_toml
from impl.scene import load_scene
from reference.coordinate_frames import camera_frame
from reference.passes.gbuffer import render_gbuffer
from reference.raycast import backend
from reference.scene_builder import build_scene

TRIANGLE = [[-1.5, -1.0, 0.0], [0.0, 1.5, 0.0], [1.5, -1.2, 0.0]]   # clockwise seen from -z


def _fixture(tmp_path, scale) -> str:
    path = tmp_path / "mirrored_uv.toml"
    path.write_text(fixture_toml(image={"width": 48, "height": 40},
                                 camera={"position": [0.2, 0.1, -5.0], "target": [0.0, 0.0, 0.0]},
                                 objects=[f'mesh = "triangles"\nvertices = {TRIANGLE}\nindices = [[0, 1, 2]]\n'
                                          f'scale = {scale}\ncull = "none"']))
    return load_scene(path, root=tmp_path)


def _listed_barycentrics(scene, depth):
    """(b1, b2) of each pixel centre's hit on the world triangle, corners in listed order."""
    frame = camera_frame(scene.camera)
    w, h = scene.image.width, scene.image.height
    zoom_x, zoom_y = frame.zooms(w, h)
    ys, xs = np.mgrid[0:h, 0:w] + 0.5
    sx, sy = (2 * xs / w - 1) / zoom_x, (1 - 2 * ys / h) / zoom_y
    d = frame.forward + sx[..., None] * frame.right + sy[..., None] * frame.up   # camera z = 1
    p = frame.eye + d * depth[..., None]
    obj = scene.objects[0]
    corners = np.asarray(TRIANGLE) * obj.scale + obj.position
    a = np.stack([corners[1] - corners[0], corners[2] - corners[0]], -1)[:2]     # the z = 0 plane
    b = np.linalg.solve(a, (p[..., :2] - corners[0, :2]).reshape(-1, 2).T).T
    return b.reshape(h, w, 2)


@pytest.mark.parametrize("scale", ["1.0", "[-1.0, 1.0, 1.0]", "[-1.2, -0.8, 1.0]", "[1.0, 1.0, -1.0]"])
def test_uv_of_a_mesh_without_uvs_is_the_listed_barycentrics(tmp_path, scale):
    scene = _fixture(tmp_path, scale)
    built = build_scene(scene)
    g = render_gbuffer(scene, built, backend(built))
    hit = g["object_id"] == 1
    assert hit.mean() > 0.1
    expected = _listed_barycentrics(scene, np.where(hit, g["depth"], 1.0))
    # float32 rays at near-normal incidence: barycentrics good to ~1e-6; a swapped corner is O(1)
    assert np.abs(g["uv"][hit] - expected[hit]).max() < 1e-4
    assert set(np.unique(g["triangle_id"][hit])) == {0}
