"""Scene fixtures (TOML): schema, validation, loading and tessellation into plain data
(:mod:`impl.scene.model`) read by both ``impl.render`` and the Mitsuba ``reference``."""
from .model import (Attenuation, Camera, Fog, Image, Light, Lighting, Material, Object, Pbr,
                    Scene, Texture)

__all__ = ["Attenuation", "Camera", "Fog", "Image", "Light", "Lighting", "Material", "Object",
           "Pbr", "Scene", "Texture"]
