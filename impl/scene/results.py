"""What a renderer hands back for a fixture: the one definition shared by ``impl.render`` (which
fills it), ``reference`` (whose ``gbuffer`` golden pass produces the same channels and whose
golden files store them) and the harness (which compares and reports them).

A render result has ``color`` (H, W, 3) float32 linear RGB, ``gbuffer`` = {channel: array} with
the channels of :data:`GBUFFER_CHANNELS` in that order (sampled at the pixel centres, whatever
the supersampling), and ``stats`` = {key: value} with the keys of :data:`RENDER_STATS`.

It lives in ``impl.scene`` because that is the one ``impl`` package ``reference`` may import
(docs/ARCHITECTURE.md); it is plain data, like the fixture model in :mod:`impl.scene.model`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["GBUFFER_CHANNELS", "GBufferChannel", "RENDER_STATS", "RENDER_TIMINGS"]


@dataclass(frozen=True)
class GBufferChannel:
    """One G-buffer channel: per-pixel ``components`` (() for a scalar, else their EXR channel
    suffixes, e.g. ("X", "Y", "Z")), its numpy ``dtype``, the value of background pixels (no
    surface) and what it holds."""
    name: str
    components: tuple[str, ...]
    dtype: type
    background: float
    meaning: str

    def shape(self, height: int, width: int) -> tuple[int, ...]:
        """The array shape of this channel for an image of ``height`` x ``width`` pixels."""
        return (height, width) + ((len(self.components),) if self.components else ())


#: The G-buffer channels in their fixed order. Transparent objects (opacity < 1) never enter
#: the G-buffer: it describes the nearest opaque, alpha-tested-in surface of each pixel centre.
GBUFFER_CHANNELS: dict[str, GBufferChannel] = {c.name: c for c in (
    GBufferChannel("depth", (), np.float32, math.inf,
                   "camera-space z of the surface ((p - eye) . forward, 15.3.2)"),
    GBufferChannel("normal", ("X", "Y", "Z"), np.float32, 0.0,
                   "world shading normal: the interpolated vertex normals, renormalised"),
    GBufferChannel("geo_normal", ("X", "Y", "Z"), np.float32, 0.0,
                   "world geometric normal of the triangle, cross(p1 - p0, p2 - p0) normalised"),
    GBufferChannel("uv", ("U", "V"), np.float32, 0.0,
                   "texture coordinates (the barycentrics (b1, b2) when the mesh has none)"),
    GBufferChannel("object_id", (), np.int32, 0,
                   "1-based index of the object in the fixture's [[objects]] order; 0 = background"),
    GBufferChannel("triangle_id", (), np.int32, -1,
                   "index of the triangle within its object's mesh; -1 = background"),
    GBufferChannel("albedo", ("R", "G", "B"), np.float32, 0.0,
                   "m_diff at the surface: diffuse colour times the texture or pattern colour"),
)}

#: ``stats`` keys of a render result (the harness reports them on each scene page).
RENDER_STATS: dict[str, str] = {
    "objects_submitted": "objects handed to the pipeline (after [visibility] culling)",
    "triangles_submitted": "their triangles",
    "triangles_drawn": "triangles that reached the rasteriser after culling and clipping (15.9)",
    "ssaa": "N of the NxN samples per pixel",
    "timings_ms": "wall time of each stage in ms, keys RENDER_TIMINGS",
    "visibility": "only for a [visibility] fixture: the statistics of "
                  "impl.visibility.select_objects (see impl/visibility/select.py)",
}

#: ``stats["timings_ms"]`` keys, in pipeline order.
RENDER_TIMINGS = ("prepare", "raster", "light_and_shade", "resolve", "gbuffer_at_centres", "total")
