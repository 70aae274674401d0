"""Scene fixtures (TOML): schema, validation, loading and tessellation into plain data
(:mod:`impl.scene.model`) read by both ``impl.render`` and the Mitsuba ``reference``.

``load_scene(path, root=None) -> Scene``, ``list_fixtures(root="tests/scenes")``,
``read_document(path)`` (the checked TOML document alone) and ``SceneError`` are the public
entry points; limits are in :mod:`impl.scene.limits`, the ``[visibility]`` and ``[compare]``
tables in :mod:`impl.scene.visibility_table` and :mod:`impl.scene.compare_table`; the format is described in tests/scenes/README.md.
"""
from .errors import SceneError
from .loader import list_fixtures, load_scene, read_document
from .model import (BARYCENTRIC_COLOURS, Attenuation, BarycentricPattern, Camera, Fog, Image, Light,
                    Lighting, Material, Object, Pbr, Scene, SpotPyramid, Texture)

__all__ = ["BARYCENTRIC_COLOURS", "Attenuation", "BarycentricPattern", "Camera", "Fog", "Image", "Light", "Lighting", "Material", "Object",
           "Pbr", "Scene", "SceneError", "SpotPyramid", "Texture", "list_fixtures", "load_scene", "read_document"]
