"""Scene fixture validation: one bad fixture per rule, each must raise a SceneError whose
message names the file, the key path, what was expected and how to fix it."""
from __future__ import annotations

import os

import pytest

from impl.scene import SceneError, load_scene

BASE = {
    "scene": "[scene]\nchapter = 15\n",
    "image": "[image]\nwidth = 32\nheight = 24\n",
    "camera": "[camera]\nposition = [0, 0, -3]\ntarget = [0, 0, 0]\n",
    "objects": ('[[objects]]\nmesh = "triangles"\nvertices = [[-1, -1, 0], [0, 1, 0], [1, -1, 0]]\n'
                "indices = [[0, 1, 2]]\n"),
    "lights": "",
    "extra": "",
}
TRI = BASE["objects"]
DIRECTIONAL = '[[lights]]\ntype = "directional"\ndirection = [0, 0, 1]\n'
PBR = "[pbr]\n[lighting]\nclamp = false\n"
PATTERN = 'material = {{ pattern = {{ type = "{type}", triangle = {tri} }} }}\n'
PTRI = "[[0, 0, 0], [0, 1, 0], [1, 0, 0]]"
POINT_SQ = '[[lights]]\ntype = "point"\nposition = [0, 2, -2]\nattenuation = { model = "inverse_square" }\n'


def cam(**kw):
    """A [camera] table from keyword values written verbatim."""
    return "[camera]\n" + "".join(f"{k} = {v}\n" for k, v in kw.items())


def write(folder, name="bad", **sections):
    parts = {**BASE, **sections}
    path = folder / f"{name}.toml"
    path.write_text("\n".join(p for p in parts.values() if p))
    return path


# (id, sections overriding BASE, key path in the message, a fragment of the fix)
CASES = [
    ("unknown_top_key", dict(extra="[camra]\nfov_x = 1\n"), "camra", 'Did you mean "camera"'),
    ("unknown_camera_key", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", fov="60")),
     "camera.fov", 'Did you mean "fov_x"'),
    ("unknown_object_key", dict(objects=TRI + "positon = [0, 0, 0]\n"), "objects[0].positon",
     'Did you mean "position"'),
    ("unknown_material_key", dict(objects=TRI + "material = { difuse = [1, 0, 0] }\n"),
     "objects[0].material.difuse", 'Did you mean "diffuse"'),
    ("unknown_light_key", dict(lights=DIRECTIONAL + "colour = [1, 1, 1]\n"), "lights[0].colour",
     'Did you mean "color"'),
    ("width_string", dict(image='[image]\nwidth = "32"\nheight = 24\n'), "image.width", "whole number"),
    ("width_float", dict(image="[image]\nwidth = 32.0\nheight = 24\n"), "image.width", "whole number"),
    ("position_two_numbers", dict(camera=cam(position="[0, 0]", target="[0, 0, 1]")), "camera.position",
     "3 numbers"),
    ("fov_bool", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", fov_x="true")),
     "camera.fov_x", "0 < fov_x < 180"),
    ("fov_negative", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", fov_x="-10")),
     "camera.fov_x", "0 < fov_x < 180"),
    ("fov_zero", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", fov_x="0")),
     "camera.fov_x", "0 < fov_x < 180"),
    ("fov_180", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", fov_x="180")),
     "camera.fov_x", "0 < fov_x < 180"),
    ("near_zero", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", near="0")),
     "camera.near", "near clip distance > 0"),
    ("near_ge_far", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", near="10", far="5")),
     "camera.far", "larger than near"),
    ("near_eq_far", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", near="5", far="5")),
     "camera.far", "larger than near"),
    ("pixel_aspect_zero", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", pixel_aspect="0")),
     "camera.pixel_aspect", "> 0"),
    ("width_zero", dict(image="[image]\nwidth = 0\nheight = 24\n"), "image.width", "1..4096"),
    ("height_negative", dict(image="[image]\nwidth = 32\nheight = -24\n"), "image.height", "1..4096"),
    ("height_over_limit", dict(image="[image]\nwidth = 32\nheight = 5000\n"), "image.height", "1..4096"),
    ("ssaa_nine", dict(image="[image]\nssaa = 9\n"), "image.ssaa", "1..8"),
    ("ssaa_zero", dict(image="[image]\nssaa = 0\n"), "image.ssaa", "1..8"),
    ("background_negative", dict(image="[image]\nbackground = [-1, 0, 0]\n"), "image.background",
     "linear colour"),
    ("shading_enum", dict(objects=TRI + 'shading = "smooth"\n'), "objects[0].shading",
     '"flat" | "gouraud" | "phong"'),
    ("cull_enum", dict(objects=TRI + 'cull = "backface"\n'), "objects[0].cull", 'Did you mean "back"'),
    ("clip_style_enum", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", clip_style='"dx"')),
     "camera.clip_style", '"opengl" | "directx"'),
    ("specular_model_enum", dict(extra='[lighting]\nspecular = "blin"\n'), "lighting.specular",
     'Did you mean "blinn"'),
    ("mesh_enum", dict(objects='[[objects]]\nmesh = "sphere2"\n'), "objects[0].mesh", 'Did you mean "sphere"'),
    ("light_type_enum", dict(lights='[[lights]]\ntype = "area"\n'), "lights[0].type", '"directional"'),
    ("fog_distance_enum", dict(extra='[fog]\ncolor = [1, 1, 1]\nd_min = 1\nd_max = 2\ndistance = "z"\n'),
     "fog.distance", '"radial" | "depth"'),
    ("filter_enum", dict(objects=TRI + '[objects.material]\ntexture = "builtin:checker"\n'
                         'texture_filter = "trilinear"\n'), "objects[0].material.texture_filter", '"bilinear"'),
    ("wrap_enum", dict(objects=TRI + '[objects.material]\ntexture = "builtin:checker"\ntexture_wrap = "wrap"\n'),
     "objects[0].material.texture_wrap", '"repeat" | "clamp" | "mirror"'),
    ("terms_unknown", dict(extra='[lighting]\nterms = ["diffuse", "emissive"]\n'), "lighting.terms",
     'terms = ["diffuse"]'),
    ("terms_duplicate", dict(extra='[lighting]\nterms = ["diffuse", "diffuse"]\n'), "lighting.terms",
     'terms = ["diffuse"]'),
    ("clamp_not_bool", dict(extra="[lighting]\nclamp = 1\n"), "lighting.clamp", "true or false"),
    ("camera_target_and_orientation", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]",
                                                      orientation="{ heading = 0 }")),
     "camera.orientation", "Remove one"),
    ("camera_no_aim", dict(camera=cam(position="[0, 0, -3]")), "camera", "Add one of them"),
    ("target_equals_position", dict(camera=cam(position="[1, 2, 3]", target="[1, 2, 3]")), "camera.target",
     "Move the target"),
    ("up_parallel", dict(camera=cam(position="[0, 5, 0]", target="[0, 0, 0]")), "camera.up",
     "Choose another up"),
    ("up_zero", dict(camera=cam(position="[0, 0, -3]", target="[0, 0, 0]", up="[0, 0, 0]")), "camera.up",
     "Choose another up"),
    ("up_with_orientation", dict(camera=cam(position="[0, 0, -3]", orientation="{ heading = 10 }",
                                            up="[0, 1, 0]")), "camera.up", "only applies together with target"),
    ("orientation_unknown_angle", dict(objects=TRI + "orientation = { yaw = 10 }\n"),
     "objects[0].orientation.yaw", "Valid keys: bank, heading, pitch"),
    ("object_orientation_and_quaternion", dict(objects=TRI + "orientation = { heading = 10 }\n"
                                               "quaternion = [1, 0, 0, 0]\n"), "objects[0].quaternion", "Remove one"),
    ("quaternion_zero", dict(objects=TRI + "quaternion = [0, 0, 0, 0]\n"), "objects[0].quaternion", "[1, 0, 0, 0]"),
    ("quaternion_three", dict(objects=TRI + "quaternion = [1, 0, 0]\n"), "objects[0].quaternion", "4 numbers"),
    ("scale_zero", dict(objects=TRI + "scale = [1, 0, 1]\n"), "objects[0].scale", "zero scale"),
    ("light_direction_zero", dict(lights='[[lights]]\ntype = "directional"\ndirection = [0, 0, 0]\n'),
     "lights[0].direction", "direction the light travels"),
    ("light_direction_missing", dict(lights='[[lights]]\ntype = "directional"\n'), "lights[0].direction",
     "Add direction"),
    ("spot_direction_zero", dict(lights='[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\n'
                                 "direction = [0, 0, 0]\nfalloff = 30\n"), "lights[0].direction",
     "direction the light travels"),
    ("spot_target_at_light", dict(lights='[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\n'
                                  "target = [0, 1, 0]\nfalloff = 30\n"), "lights[0].target", "Move the target"),
    ("spot_no_aim", dict(lights='[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\nfalloff = 30\n'),
     "lights[0].direction", "Aim the spot"),
    ("spot_hotspot_ge_falloff", dict(lights='[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\n'
                                     "direction = [0, -1, 0]\nhotspot = 30\nfalloff = 30\n"),
     "lights[0].hotspot", "narrower than the falloff"),
    ("spot_falloff_90", dict(lights='[[lights]]\ntype = "spot"\nposition = [0, 1, 0]\n'
                             "direction = [0, -1, 0]\nfalloff = 90\n"), "lights[0].falloff", "(0, 90)"),
    ("directional_with_position", dict(lights=DIRECTIONAL + "position = [0, 1, 0]\n"), "lights[0].position",
     "a directional light uses direction"),
    ("point_with_hotspot", dict(lights='[[lights]]\ntype = "point"\nposition = [0, 1, 0]\nhotspot = 10\n'),
     "lights[0].hotspot", "a point light uses"),
    ("attenuation_dmin_ge_dmax", dict(lights='[[lights]]\ntype = "point"\nposition = [0, 1, 0]\n'
                                      'attenuation = { model = "linear", d_min = 5, d_max = 2 }\n'),
     "lights[0].attenuation.d_max", "larger than d_min"),
    ("attenuation_dmin_without_linear", dict(lights='[[lights]]\ntype = "point"\nposition = [0, 1, 0]\n'
                                             'attenuation = { model = "inverse_square", d_min = 5 }\n'),
     "lights[0].attenuation.d_min", 'model = "linear"'),
    ("fog_dmin_ge_dmax", dict(extra="[fog]\ncolor = [1, 1, 1]\nd_min = 5\nd_max = 5\n"), "fog.d_max",
     "larger than d_min"),
    ("fog_dmin_negative", dict(extra="[fog]\ncolor = [1, 1, 1]\nd_min = -1\nd_max = 5\n"), "fog.d_min", ">= 0"),
    ("fog_no_color", dict(extra="[fog]\nd_min = 1\nd_max = 5\n"), "fog.color", "Add color"),
    ("name_differs_from_stem", dict(scene='[scene]\nname = "other"\nchapter = 15\n'), "scene.name",
     "Rename the file"),
    ("chapter_missing", dict(scene="[scene]\n"), "scene.chapter", "Add chapter = N"),
    ("chapter_out_of_range", dict(scene="[scene]\nchapter = 99\n"), "scene.chapter", "[1, 17]"),
    ("scene_missing", dict(scene=""), "scene", "Add [scene]"),
    ("no_objects", dict(objects=""), "objects", "Add [[objects]]"),
    ("objects_as_table", dict(objects='[objects]\nmesh = "box"\n'), "objects", "[[objects]]"),
    ("mesh_missing", dict(objects="[[objects]]\nname = \"x\"\n"), "objects[0].mesh", "Add mesh ="),
    ("index_out_of_range", dict(objects='[[objects]]\nmesh = "triangles"\n'
                                "vertices = [[0, 0, 0], [0, 1, 0], [1, 0, 0]]\nindices = [[0, 1, 3]]\n"),
     "objects[0].indices", "There are 3 vertices"),
    ("indices_not_triples", dict(objects='[[objects]]\nmesh = "triangles"\n'
                                 "vertices = [[0, 0, 0], [0, 1, 0], [1, 0, 0]]\nindices = [0, 1, 2]\n"),
     "objects[0].indices", "3 integers per row"),
    ("strip_too_short", dict(objects='[[objects]]\nmesh = "strip"\n'
                             "vertices = [[0, 0, 0], [0, 1, 0], [1, 0, 0]]\nindices = [0, 1]\n"),
     "objects[0].indices", "vertex indices in order"),
    ("uvs_wrong_count", dict(objects=TRI + "uvs = [[0, 0], [1, 0]]\n"), "objects[0].uvs", "one [u, v] per vertex"),
    ("vertex_normals_zero", dict(objects=TRI + "vertex_normals = [[0, 0, -1], [0, 0, 0], [0, 0, -1]]\n"),
     "objects[0].vertex_normals", "non-zero normal per vertex"),
    ("vertex_normals_and_recompute", dict(objects=TRI + "vertex_normals = [[0, 0, -1], [0, 0, -1], "
                                          '[0, 0, -1]]\nnormals = "average"\n'), "objects[0].normals",
     "not both"),
    ("params_on_triangles", dict(objects=TRI + "params = { radius = 1 }\n"), "objects[0].params",
     'applies to mesh = box'),
    ("file_on_generator", dict(objects='[[objects]]\nmesh = "box"\nfile = "x.ply"\n'), "objects[0].file",
     'applies to mesh = file'),
    ("generator_unknown_param", dict(objects='[[objects]]\nmesh = "sphere"\nparams = { radius = 1, rigns = 8 }\n'),
     "objects[0].params.rigns", 'Did you mean "rings"'),
    ("generator_bad_value", dict(objects='[[objects]]\nmesh = "sphere"\nparams = { radius = -1 }\n'),
     "objects[0].params", "The generator said"),
    ("duplicate_names", dict(objects=TRI + 'name = "a"\n' + TRI + 'name = "a"\n'), "objects[1].name",
     "Object 1 already has this name"),
    ("duplicate_name_after_array", dict(objects=TRI + 'name = "a"\narray = { count = [2, 1, 1], spacing = [1, 0, 0] }\n'
                                        + TRI + 'name = "a[1,0,0]"\n'), "objects[1].name",
     "Object 2 already has this name"),
    ("array_count_zero", dict(objects=TRI + "array = { count = [0, 1, 1], spacing = [1, 0, 0] }\n"),
     "objects[0].array.count[0]", ">= 1"),
    ("array_no_spacing", dict(objects=TRI + "array = { count = [2, 1, 1] }\n"), "objects[0].array.spacing",
     "Add spacing"),
    ("weld_negative", dict(objects=TRI + "weld = -1\n"), "objects[0].weld", "welding distance >= 0"),
    ("shininess_negative", dict(objects=TRI + "material = { shininess = -2 }\n"), "objects[0].material.shininess",
     "m_gls >= 0"),
    ("diffuse_negative", dict(objects=TRI + "material = { diffuse = [-1, 0, 0] }\n"),
     "objects[0].material.diffuse", "linear colour"),
    ("blend_unknown", dict(objects=TRI + 'material = { blend = "screen" }\n'), "objects[0].material.blend",
     '"alpha" | "add" | "subtract" | "multiply"'),
    ("blend_typo", dict(objects=TRI + 'material = { blend = "multipy" }\n'), "objects[0].material.blend",
     'Did you mean "multiply"'),
    ("blend_not_a_string", dict(objects=TRI + "material = { blend = 1 }\n"), "objects[0].material.blend",
     'Use one of "alpha"'),
    ("blend_add_with_opacity", dict(objects=TRI + 'material = { blend = "add", opacity = 0.5 }\n'),
     "objects[0].material.opacity", 'only alpha blending weights by opacity'),
    ("blend_multiply_with_opacity", dict(objects=TRI + 'material = { blend = "multiply", opacity = 0.9 }\n'),
     "objects[0].material.opacity", 'use blend = "alpha"'),
    ("opacity_zero", dict(objects=TRI + "material = { opacity = 0 }\n"), "objects[0].material.opacity",
     "opacity in (0, 1]"),
    ("alpha_cutoff_above_one", dict(objects=TRI + "material = { alpha_cutoff = 2 }\n"),
     "objects[0].material.alpha_cutoff", "[0, 1]"),
    ("filter_without_texture", dict(objects=TRI + 'material = { texture_filter = "nearest" }\n'),
     "objects[0].material.texture_filter", "Add texture ="),
    ("unknown_builtin", dict(objects=TRI + 'material = { texture = "builtin:quadrant" }\n'),
     "objects[0].material.texture", 'Did you mean "builtin:quadrants"'),
    ("pattern_unknown_type", dict(objects=TRI + PATTERN.format(type="checker", tri=PTRI)),
     "objects[0].material.pattern.type", '"barycentric"'),
    ("pattern_without_type", dict(objects=TRI + f"material = {{ pattern = {{ triangle = {PTRI} }} }}\n"),
     "objects[0].material.pattern.type", 'Add type = "barycentric"'),
    ("pattern_two_vertices", dict(objects=TRI + PATTERN.format(type="barycentric", tri="[[0, 0, 0], [1, 0, 0]]")),
     "objects[0].material.pattern.triangle", "three world-space vertices"),
    ("pattern_degenerate", dict(objects=TRI + PATTERN.format(type="barycentric",
                                                             tri="[[0, 0, 0], [1, 1, 1], [2, 2, 2]]")),
     "objects[0].material.pattern.triangle", "degenerate triangle are undefined"),
    ("pattern_and_texture", dict(objects=TRI + 'material = { texture = "builtin:checker", pattern = '
                                 f'{{ type = "barycentric", triangle = {PTRI} }} }}\n'),
     "objects[0].material.pattern", "Remove texture or pattern"),
    ("pbr_pattern", dict(objects=TRI + PATTERN.format(type="barycentric", tri=PTRI), lights=POINT_SQ,
                         extra=PBR), "objects[0].material.pattern", "Mitsuba's stock integrators cannot represent it"),
    ("compare_not_table", dict(scene="compare = 3\n[scene]\nchapter = 15\n"), "compare", "[compare]"),
    ("pbr_clamped", dict(extra="[pbr]\n"), "lighting.clamp", "Mitsuba does not clamp"),
    ("pbr_max_depth_one", dict(extra="[pbr]\nmax_depth = 1\n"), "pbr.max_depth", "max_depth >= 2"),
    ("pbr_spp_zero", dict(extra="[pbr]\nspp = 0\n"), "pbr.spp", "[1, 65536]"),
    ("pbr_specular", dict(objects=TRI + "material = { specular = [0.5, 0.5, 0.5] }\n", extra=PBR),
     "objects[0].material.specular", "Mitsuba's stock integrators cannot represent it"),
    ("pbr_fog", dict(extra=PBR + "[fog]\ncolor = [1, 1, 1]\nd_min = 1\nd_max = 5\n"), "fog",
     "Mitsuba's stock integrators cannot represent it"),
    ("pbr_linear_attenuation", dict(lights='[[lights]]\ntype = "point"\nposition = [0, 1, -1]\n'
                                    'attenuation = { model = "linear", d_min = 1, d_max = 5 }\n', extra=PBR),
     "lights[0].attenuation.model", "always fall off as 1/d^2"),
    ("pbr_point_without_attenuation", dict(lights='[[lights]]\ntype = "point"\nposition = [0, 1, -1]\n',
                                           extra=PBR), "lights[0].attenuation.model", "1/d^2"),
    ("pbr_opacity", dict(objects=TRI + "material = { opacity = 0.5 }\n", extra=PBR),
     "objects[0].material.opacity", "Mitsuba's stock integrators cannot represent it"),
    ("pbr_blend_add", dict(objects=TRI + 'material = { blend = "add" }\n', extra=PBR),
     "objects[0].material.blend", "Mitsuba's stock integrators cannot represent it"),
    ("pbr_alpha_cutoff", dict(objects=TRI + "material = { alpha_cutoff = 0.5 }\n", extra=PBR),
     "objects[0].material.alpha_cutoff", "Mitsuba's stock integrators cannot represent it"),
    ("pbr_two_objects", dict(objects=TRI + TRI, lights=POINT_SQ, extra=PBR), "objects",
     "keep one convex object"),
    ("pbr_concave", dict(objects='[[objects]]\nmesh = "torus"\n'
                         "params = { major_segments = 8, minor_segments = 4 }\n", extra=PBR),
     "objects[0].mesh", "a concave mesh shadows itself"),
]


@pytest.mark.parametrize("sections, key, fix", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_each_rule_names_file_key_and_fix(tmp_path, sections, key, fix):
    path = write(tmp_path, **sections)
    with pytest.raises(SceneError) as info:
        load_scene(path)
    err = info.value
    message = str(err)
    assert err.key == key, message
    assert message.startswith(f"{path}: {key}: expected "), message
    assert ", got " in message and fix in message, message
    assert isinstance(err, ValueError)


def test_base_fixture_is_valid(tmp_path):
    """The cases above fail because of their one change, not because of the base."""
    scene = load_scene(write(tmp_path, lights=DIRECTIONAL))
    assert len(scene.objects) == 1 and len(scene.lights) == 1


def test_toml_syntax_error(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("[scene\nchapter = 15\n")
    with pytest.raises(SceneError, match=r"broken\.toml: \(toml\): expected valid UTF-8 TOML.*line 1"):
        load_scene(path)


def test_missing_fixture_file(tmp_path):
    with pytest.raises(SceneError, match=r"nope\.toml: \(file\): expected a readable scene fixture"):
        load_scene(tmp_path / "nope.toml")


# ---- referenced files: missing, wrong kind, outside the fixtures folder ---------------------

def mesh_object(file):
    return f'[[objects]]\nmesh = "file"\nfile = "{file}"\n'


def test_missing_mesh_file(tmp_path):
    path = write(tmp_path, objects=mesh_object("meshes/nope.ply"))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.key == "objects[0].file" and "an existing file" in str(info.value)
    assert "Check the spelling" in str(info.value)


def test_missing_texture_file(tmp_path):
    path = write(tmp_path, objects=TRI + 'material = { texture = "textures/nope.png" }\n')
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.key == "objects[0].material.texture" and "an existing file" in str(info.value)


def test_mesh_file_wrong_suffix(tmp_path):
    (tmp_path / "x.stl").write_text("solid x\nendsolid x\n")
    with pytest.raises(SceneError, match=r"objects\[0\]\.file: expected a file ending in \.ply or \.obj"):
        load_scene(write(tmp_path, objects=mesh_object("x.stl")))


def test_unreadable_texture(tmp_path):
    (tmp_path / "broken.png").write_bytes(b"not a png at all")
    path = write(tmp_path, objects=TRI + 'material = { texture = "broken.png" }\n')
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.key == "objects[0].material.texture" and "a readable image" in str(info.value)


def test_path_leaving_the_folder_with_dotdot(tmp_path):
    fixtures = tmp_path / "scenes"
    fixtures.mkdir()
    (tmp_path / "outside.ply").write_text("ply\n")
    path = write(fixtures, objects=mesh_object("../outside.ply"))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.key == "objects[0].file"
    assert "may not leave" in str(info.value) and str(path) in str(info.value)


def test_path_leaving_the_folder_through_a_symlink(tmp_path):
    fixtures = tmp_path / "scenes"
    (fixtures / "textures").mkdir(parents=True)
    (tmp_path / "secret.png").write_bytes(b"\x89PNG")
    os.symlink(tmp_path / "secret.png", fixtures / "textures" / "link.png")
    path = write(fixtures, objects=TRI + 'material = { texture = "textures/link.png" }\n')
    with pytest.raises(SceneError, match="may not leave the folder"):
        load_scene(path)


def test_absolute_path_is_rejected(tmp_path):
    (tmp_path / "a.ply").write_text("ply\n")
    with pytest.raises(SceneError, match="a relative path"):
        load_scene(write(tmp_path, objects=mesh_object(str(tmp_path / "a.ply"))))


def test_root_allows_sibling_folders_inside_it(tmp_path):
    """With root = the fixtures folder, a fixture in a subfolder may use ../textures/..."""
    from impl.scene.texture_images import quadrants

    import OpenImageIO as oiio

    (tmp_path / "textures").mkdir()
    (tmp_path / "sub").mkdir()
    png = tmp_path / "textures" / "q.png"
    out = oiio.ImageOutput.create(str(png))
    out.open(str(png), oiio.ImageSpec(64, 64, 3, "uint8"))
    out.write_image((quadrants() * 255).round().astype("uint8"))
    out.close()
    path = write(tmp_path / "sub", objects=TRI + 'material = { texture = "../textures/q.png" }\n')
    scene = load_scene(path, root=tmp_path)
    assert scene.objects[0].material.texture.path == png.resolve()
    with pytest.raises(SceneError, match="may not leave"):
        load_scene(path)          # default root = the fixture's own folder
