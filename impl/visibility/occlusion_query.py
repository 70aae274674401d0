"""Occlusion queries (16.1.2) on the chapter 15 rasteriser: draw occluders' depth, then rasterise
a bounding box against that z-buffer without writing anything and count the samples that pass.

:class:`DepthQuery` keeps one depth buffer per sample grid the frame is drawn on: the NxN
supersampled grid and, for N > 1, the pixel centres of the G-buffer pass (:func:`impl.render.render`
draws both), so a box whose samples all fail on both grids hides its object on both.

* :meth:`DepthQuery.draw` packs objects exactly as the pipeline does
  (:func:`impl.render.frame.pack_frame_geometry`) and runs the same opaque pass of
  :func:`impl.render.raster.rasterize`: the buffer holds, per sample, the nearest camera z of the
  drawn objects (the strict ``z < stored`` test keeps the minimum whatever the order), with
  their own cull modes and alpha tests. Layered objects (transparent or blended) write no depth
  (15.10) and are not drawn.
* :meth:`DepthQuery.count` packs the box as a 12-triangle mesh (wound clockwise seen from
  outside, back faces culled, opaque, no texture) and runs the rasteriser's transparent pass
  (depth test, no write) with no room for fragments: it returns the number of fragments that
  passed. The front faces of a box tile its silhouette, each sample once (the fill rule), so
  that is the number of visible samples; a back face is never nearer than the front face of the
  same sample, so dropping them loses nothing.
"""
from __future__ import annotations

import numpy as np

from impl.render.camera import world_to_clip
from impl.render.frame import pack_frame_geometry
from impl.render.layout import (CULL_BACK, O_CULL, O_OPACITY, O_TEX, OBJ_FLOAT_COLUMNS, OBJ_INT_COLUMNS,
                                DrawnMarks, Fragments, Geometry, Materials, SampleBuffers, Viewport,
                                read_only)
from impl.render.pattern import BARYCENTRIC_COLOURS
from impl.render.raster import rasterize
from impl.render.texture import pack_textures

__all__ = ["BOX_TRIANGLES", "box_corners", "DepthQuery"]

#: the 12 triangles of a box whose corner k is (x1 if k & 1, y1 if k & 2, z1 if k & 4), clockwise
#: seen from outside (front faces, impl/__init__.py conventions)
BOX_TRIANGLES = np.array([[0, 2, 3], [0, 3, 1], [4, 5, 7], [4, 7, 6],     # z0, z1
                          [0, 1, 5], [0, 5, 4], [2, 6, 7], [2, 7, 3],     # y0, y1
                          [0, 4, 6], [0, 6, 2], [1, 3, 7], [1, 7, 5]],    # x0, x1
                         np.int32)
_NO_FRAGMENTS = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int32), np.zeros(0), np.zeros(0))


def box_corners(lo, hi) -> np.ndarray:
    """``(8, 3)`` corners of the box ``[lo, hi]``, corner k taking hi on axis b where bit b is set."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    bits = (np.arange(8)[:, None] >> np.arange(3)) & 1
    return np.where(bits == 1, hi, lo)


def _box_materials() -> Materials:
    obj_int = np.zeros((1, OBJ_INT_COLUMNS), np.int64)
    obj_int[0, O_TEX], obj_int[0, O_CULL] = -1, CULL_BACK
    obj_f = np.zeros((1, OBJ_FLOAT_COLUMNS))
    obj_f[0, O_OPACITY] = 1.0
    texels, tex_info = pack_textures([])
    return read_only(Materials(obj_int, obj_f, texels, tex_info, np.zeros((1, 4, 3)), BARYCENTRIC_COLOURS))


class DepthQuery:
    """The z-buffers of one frame of ``scene`` (its camera and image, ``ssaa`` overriding the
    image's N) and the occlusion query against them."""

    def __init__(self, scene, ssaa: int | None = None):
        width, height = scene.image.width, scene.image.height
        n_ss = int(scene.image.ssaa if ssaa is None else ssaa)
        self.scene = scene
        _, _, self.view_clip = world_to_clip(scene.camera, width, height)
        directx = scene.camera.clip_style == "directx"
        scissor = np.array([0, 0, width, height], np.int64)
        grids = [n_ss] if n_ss == 1 else [n_ss, 1]
        self.viewports = [Viewport(directx, n, scissor) for n in grids]
        self.buffers = [SampleBuffers(np.full((height * n, width * n), np.inf),
                                      np.full((height * n, width * n), -1, np.int32),
                                      np.zeros((height * n, width * n)), np.zeros((height * n, width * n)))
                        for n in grids]
        self._materials = _box_materials()
        self._tri_list = np.arange(len(BOX_TRIANGLES), dtype=np.int64)

    @property
    def sample_count(self) -> int:
        """Samples per query (all grids together)."""
        return int(sum(b.depth.size for b in self.buffers))

    def draw(self, objects) -> None:
        """Add the depth of the opaque triangles of ``objects`` (fixture indices) to every grid."""
        objects = np.asarray(sorted(int(k) for k in objects), np.int64)
        if not len(objects):
            return
        with np.errstate(all="ignore"):       # non-finite vertices are dropped by the rasteriser
            frame = pack_frame_geometry(self.scene, objects, self.view_clip)
        for viewport, buf in zip(self.viewports, self.buffers):
            rasterize(frame.geometry, frame.materials, frame.opaque, viewport, buf, False, _NO_FRAGMENTS,
                      frame.marks)

    def count(self, lo, hi) -> int:
        """Samples of every grid where a front face of the box ``[lo, hi]`` is nearer than the stored
        depth (16.1.2: rasterise the bounding volume, write nothing, count what passes)."""
        corners = box_corners(lo, hi)
        clip = np.ascontiguousarray(np.hstack([corners, np.ones((8, 1))]) @ self.view_clip)
        geometry = read_only(Geometry(clip, corners, np.zeros((8, 3)), np.zeros((8, 2)), BOX_TRIANGLES,
                                      np.zeros(len(BOX_TRIANGLES), np.int32)))   # the kernels' one form
        marks = DrawnMarks(np.zeros(len(BOX_TRIANGLES), np.uint8), np.zeros(8, np.uint8))
        passed = 0
        for viewport, buf in zip(self.viewports, self.buffers):
            _, n = rasterize(geometry, self._materials, self._tri_list, viewport, buf, True, _NO_FRAGMENTS,
                             marks)
            passed += int(n)
        return passed
