"""Chapter 15: the rendering pipeline (camera, clipping, culling, rasterisation, shading,
texturing), compiled with numba. ``render(scene)`` -> ``RenderResult``; ``write_image``."""
from impl.render.image_io import PASSES, write_image
from impl.render.pipeline import RenderResult, render

__all__ = ["PASSES", "RenderResult", "render", "write_image"]
