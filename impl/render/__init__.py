"""Chapter 15: the rendering pipeline, compiled with numba (``cache=True``).

    from impl.scene import load_scene
    from impl.render import render, write_image
    result = render(load_scene("tests/scenes/ch15_teapot_phong.toml"), ssaa=2)
    result.color                  # (H, W, 3) float32 linear RGB
    result.gbuffer["depth"]       # camera-space z, inf on the background (impl.scene.results)
    write_image("teapot.exr", result, "normal")

Modules: ``camera`` (15.1-15.2 window, pixel aspect, zoom/fov, view matrix), ``placement``
(model->world), ``clip`` (eq. 15.4/15.5, outcodes, Sutherland-Hodgman 15.9.2), ``screen``
(eq. 15.6), ``cull`` (15.9.1), ``raster`` (15.10 coverage/depth kernel), ``shading`` (15.4
lighting and fog), ``texture`` (15.6), ``fragment`` (per-fragment shading kernel), ``pipeline``
(``render``), ``image_io`` (``write_image``). Command line: ``python -m impl render``.
"""
from impl.render.image_io import PASSES, write_image
from impl.render.pipeline import RenderResult, render

__all__ = ["PASSES", "RenderResult", "render", "write_image"]
