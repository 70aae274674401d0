"""[pbr] rules on shading and culling (impl/scene/pbr_rules.py): a fixture whose impl image
cannot match Mitsuba's per-point, never-culling render is refused with a SceneError naming the
key and the change; what does match (flat or Gouraud where that equals per-point lighting, cull
"back"/"none" with no back face in view) is accepted."""
from __future__ import annotations

import numpy as np
import pytest

from impl.mesh import GENERATORS
from impl.scene import SceneError, load_scene
from impl.scene.pbr_rules import is_closed

HEAD = '[scene]\nchapter = 15\n[image]\nwidth = 32\nheight = 24\n[lighting]\nclamp = false\n[pbr]\n'
CAMERA = '[camera]\nposition = [1.5, 2.0, -3.0]\ntarget = [0, 0, 0]\n'
BOX = '[[objects]]\nmesh = "box"\nparams = { size = 1.0 }\norientation = { heading = 20, pitch = 0, bank = 0 }\n'
SPHERE = '[[objects]]\nmesh = "sphere"\nparams = { radius = 1.0, rings = 8, segments = 16 }\n'
PLANE = '[[objects]]\nmesh = "plane"\nparams = { size = [4.0, 4.0] }\n'
DIRECTIONAL = '[[lights]]\ntype = "directional"\ndirection = [0.3, -1.0, 0.5]\n'
POINT = '[[lights]]\ntype = "point"\nposition = [1, 2, -1]\nattenuation = { model = "inverse_square" }\n'
SPOT = ('[[lights]]\ntype = "spot"\nposition = [0, 3, -1]\ntarget = [0, 0, 0]\nfalloff = 40\nhotspot = 10\n'
        'attenuation = { model = "inverse_square" }\n')


GREY = "background = [0.2, 0.2, 0.2]\n"      # an [image] line: a back face in view then differs


def load(tmp_path, *parts, camera=CAMERA, background=""):
    path = tmp_path / "pbr_case.toml"
    path.write_text(HEAD.replace("height = 24\n", "height = 24\n" + background) + camera + "".join(parts))
    return load_scene(path)


BELOW = '[camera]\nposition = [0, -2, -3]\ntarget = [0, 0, 0]\n'
INSIDE = '[camera]\nposition = [0.2, 0.1, -0.5]\ntarget = [0, 0, 1]\n'
BIG_BOX = '[[objects]]\nmesh = "box"\nparams = { size = 4.0 }\nshading = "phong"\n'
REJECTED = [
    # (id, object tables, lights, camera, [image] background line, key, fragment of the message)
    ("flat_box_under_a_spot_light", BOX + 'shading = "flat"\n', SPOT, CAMERA, "", "objects[0].shading",
     'Set shading = "phong": impl lights a flat-shaded object once per triangle'),
    ("flat_sphere_under_a_point_light", SPHERE + 'shading = "flat"\n', POINT, CAMERA, "", "objects[0].shading",
     "lights[0] change across a triangle"),
    ("gouraud_sphere_under_a_point_light", SPHERE + 'shading = "gouraud"\n', POINT, CAMERA, "",
     "objects[0].shading", "at the vertices and interpolates the colours"),
    ("gouraud_after_a_directional_light_a_point_light", SPHERE + 'shading = "gouraud"\n',
     DIRECTIONAL + POINT, CAMERA, "", "objects[0].shading", "lights[1]"),
    ("gouraud_sphere_under_a_directional_light", SPHERE + 'shading = "gouraud"\n', DIRECTIONAL, CAMERA, "",
     "objects[0].shading", "vertex normals that differ"),
    ("cull_front", SPHERE + 'shading = "phong"\ncull = "front"\n', POINT, CAMERA, "", "objects[0].cull",
     "Mitsuba does not cull"),
    ("eye_inside_a_closed_box", BIG_BOX, POINT, INSIDE, GREY, "image.background",
     "the eye is inside the closed mesh"),
    ("near_plane_cuts_a_sphere", SPHERE + 'shading = "phong"\n', POINT,
     '[camera]\nposition = [0, 0, -1.05]\ntarget = [0, 0, 0]\nnear = 0.1\n', GREY, "image.background",
     "the near plane (near = 0.1) cuts the closed mesh open"),
    ("eye_below_a_plane", PLANE + 'shading = "phong"\n', POINT, BELOW, GREY, "image.background",
     "impl culls it to the background"),
    ("eye_below_a_plane_cull_none", PLANE + 'shading = "phong"\ncull = "none"\n', POINT, BELOW, "",
     "objects[0].cull", 'impl lights it with cull = "none"'),
    ("eye_below_a_plane_oriented_camera", PLANE + 'shading = "phong"\n', DIRECTIONAL,
     '[camera]\nposition = [0, -2, -3]\norientation = { heading = 0, pitch = -30, bank = 0 }\n', GREY,
     "image.background", "behind triangle 0 of the open mesh"),
]


@pytest.mark.parametrize("objects, lights, camera, background, key, fragment", [c[1:] for c in REJECTED],
                         ids=[c[0] for c in REJECTED])
def test_what_cannot_match_mitsuba_is_refused_with_key_and_fix(tmp_path, objects, lights, camera, background,
                                                              key, fragment):
    with pytest.raises(SceneError) as info:
        load(tmp_path, objects, lights, camera=camera, background=background)
    message = str(info.value)
    assert info.value.key == key, message
    assert message.startswith(f"{tmp_path / 'pbr_case.toml'}: {key}: expected ") and fragment in message, message


ACCEPTED = [
    # flat under directional lights: a face's n.l is the same at every point (and Mitsuba gets
    # the face normal: no vertex normals for flat objects in the pbr pass)
    ("flat_box_under_directional_lights", BOX + 'shading = "flat"\n',
     DIRECTIONAL + DIRECTIONAL.replace("[0.3, -1.0, 0.5]", "[-1, -0.2, 0.4]"), CAMERA),
    # Gouraud where each triangle's vertex normals are equal: per-vertex colours are equal
    ("gouraud_plane_under_a_directional_light", PLANE + 'shading = "gouraud"\n', DIRECTIONAL, CAMERA),
    ("gouraud_sphere_without_vertex_normals", SPHERE + 'shading = "gouraud"\nnormals = "none"\n',
     DIRECTIONAL, CAMERA),
    # no light term at all: the ambient g_amb * m_diff is constant
    ("flat_box_ambient_only", BOX + 'shading = "flat"\n', '[ambient]\ncolor = [0.5, 0.5, 0.5]\n', CAMERA),
    ("phong_box_under_a_spot_light", BOX + 'shading = "phong"\n', SPOT, CAMERA),
    ("phong_sphere_cull_none_from_outside", SPHERE + 'shading = "phong"\ncull = "none"\n', POINT, CAMERA),
    ("mirrored_plane_seen_from_above", PLANE + 'shading = "phong"\nscale = [-1, 1, 1]\n', POINT, CAMERA),
    # a back face in view: black in Mitsuba, culled to the black background in impl
    ("plane_from_below_culled_to_black", PLANE + 'shading = "phong"\n', POINT, BELOW),
    ("eye_inside_a_box_culled_to_black", BIG_BOX, POINT, INSIDE),
    ("quaternion_box_from_outside", '[[objects]]\nmesh = "box"\nquaternion = [0.9, 0.1, 0.3, 0.2]\n'
     'shading = "phong"\n', POINT, '[camera]\nposition = [0, 0.5, -3]\norientation = { heading = 0, pitch = 10, bank = 0 }\n'),
]


@pytest.mark.parametrize("objects, lights, camera", [c[1:] for c in ACCEPTED], ids=[c[0] for c in ACCEPTED])
def test_what_matches_mitsuba_is_accepted(tmp_path, objects, lights, camera):
    scene = load(tmp_path, objects, lights, camera=camera)
    assert scene.pbr is not None and len(scene.objects) == 1


def test_lights_without_the_diffuse_term_do_not_count(tmp_path):
    """terms = ["ambient"]: a point light contributes nothing, so Gouraud is exact. (The sphere
    is fine enough for the ambient sliver rule of pbr_smooth, which an 8-ring one breaks.)"""
    path = tmp_path / "ambient_terms.toml"
    fine = SPHERE.replace("rings = 8, segments = 16", "rings = 32, segments = 64")
    path.write_text(HEAD.replace("clamp = false\n", 'clamp = false\nterms = ["ambient"]\n') + CAMERA + fine
                    + 'shading = "gouraud"\n' + POINT + '[ambient]\ncolor = [0.5, 0.5, 0.5]\n')
    assert load_scene(path).objects[0].shading == "gouraud"


def test_closed_means_every_edge_shared_after_welding_seams():
    for kind, params in (("sphere", dict(radius=1.0, rings=8, segments=16)), ("box", {}),
                         ("icosphere", dict(subdivisions=1)), ("cylinder", {})):
        mesh = GENERATORS[kind](**params)
        assert is_closed(mesh.positions, mesh.indices), kind
    plane = GENERATORS["plane"]()
    assert not is_closed(plane.positions, plane.indices)
    box = GENERATORS["box"]()
    assert not is_closed(box.positions, box.indices[2:])          # one face's triangles removed
    assert not is_closed(np.zeros((0, 3)), np.zeros((0, 3), int))
