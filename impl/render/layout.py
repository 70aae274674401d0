"""The packed layouts the compiled chapter 15 kernels read, each defined once here: the named
tuples of arrays the kernels take (:class:`Geometry`, :class:`Materials`, :class:`Viewport`,
:class:`SampleBuffers`, :class:`Fragments`, :class:`DrawnMarks`, :class:`Lit`,
:class:`ShadeTarget`, :class:`GBufferTargets`), the columns of the per-object, light, frame and texture tables, and
the integer codes stored in them (cull modes, shading modes, light types, ...).

numba compiles named tuples as kernel arguments (a struct of arrays), so a kernel reads
``geometry.tris`` instead of the 14th of 36 positional arrays. Tables stay plain float64 / int64
arrays indexed by the column constants below, which keeps one compiled signature for every
scene.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from impl._kernel_cache import kernel_input

# -- integer codes ------------------------------------------------------------------------------
#: backface culling (15.9.1): "back" keeps front faces, "front" keeps back faces
CULL_NONE, CULL_BACK, CULL_FRONT = 0, 1, 2
CULL_MODES = {"none": CULL_NONE, "back": CULL_BACK, "front": CULL_FRONT}
#: shading frequency (15.4.10)
FLAT, GOURAUD, PHONG = 0, 1, 2
SHADING_MODES = {"flat": FLAT, "gouraud": GOURAUD, "phong": PHONG}
#: light types and distance attenuation models (15.4.6-15.4.7)
LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT = 0, 1, 2
LIGHT_TYPES = {"directional": LIGHT_DIRECTIONAL, "point": LIGHT_POINT, "spot": LIGHT_SPOT}
LIGHT_SPOT_PYRAMID = 3       # a spot with shape = "pyramid" (15.4.2)
ATTENUATION_NONE, ATTENUATION_LINEAR, ATTENUATION_INVERSE_SQUARE = 0, 1, 2
ATTENUATION_MODELS = {"none": ATTENUATION_NONE, "linear": ATTENUATION_LINEAR,
                      "inverse_square": ATTENUATION_INVERSE_SQUARE}
#: fog distance (15.4.9) and specular model (15.4.3)
FOG_OFF, FOG_RADIAL, FOG_DEPTH = 0, 1, 2
SPECULAR_BLINN, SPECULAR_PHONG = 0, 1
#: frame-buffer write of layered objects (15.10 step 3; impl.scene.model.Material.blend)
BLEND_ALPHA, BLEND_ADD, BLEND_SUBTRACT, BLEND_MULTIPLY = 0, 1, 2, 3
BLEND_MODES = {"alpha": BLEND_ALPHA, "add": BLEND_ADD, "subtract": BLEND_SUBTRACT,
               "multiply": BLEND_MULTIPLY}
#: texture filter and wrap modes (15.6)
FILTER_NEAREST, FILTER_BILINEAR = 0, 1
FILTERS = {"nearest": FILTER_NEAREST, "bilinear": FILTER_BILINEAR}
WRAP_REPEAT, WRAP_CLAMP, WRAP_MIRROR = 0, 1, 2
WRAPS = {"repeat": WRAP_REPEAT, "clamp": WRAP_CLAMP, "mirror": WRAP_MIRROR}

# -- per-object tables (Materials.obj_int int64, Materials.obj_f float64) -----------------------
O_CULL, O_TEX, O_HAS_UV, O_SHADING, O_MIRRORED, O_PATTERN, O_BLEND = 0, 1, 2, 3, 4, 5, 6
OBJ_INT_COLUMNS = 7          # O_TEX = texture index or -1; O_PATTERN = 1 for a barycentric pattern
O_DIFFUSE, O_SPECULAR, O_SHININESS, O_OPACITY, O_CUTOFF = 0, 3, 6, 7, 8
OBJ_FLOAT_COLUMNS = 9        # O_DIFFUSE and O_SPECULAR are RGB triples

# -- light rows (float64 (L, LIGHT_COLUMNS)) ----------------------------------------------------
L_TYPE, L_COLOR, L_SPECULAR, L_POSITION, L_DIRECTION = 0, 1, 4, 7, 10   # triples from L_COLOR on
L_ATTENUATION, L_D_MIN, L_D_MAX, L_HOTSPOT, L_FALLOFF = 13, 14, 15, 16, 17   # angles in radians
# a pyramid spot: L_HOTSPOT / L_FALLOFF hold its x half-angles, then the light frame's unit x and
# y axes (triples) and its y half-angles
L_AXIS_X, L_AXIS_Y, L_HOTSPOT_Y, L_FALLOFF_Y = 18, 21, 24, 25
LIGHT_COLUMNS = 26

# -- the frame vector (float64 (FRAME_SIZE,)) ---------------------------------------------------
# eye(3) forward(3) ambient(3) fog colour(3) fog d_min, d_max, fog mode (FOG_*), specular model
# (SPECULAR_*), ambient/diffuse/specular term switches, clamp, background colour(3)
F_EYE, F_FWD, F_AMB, F_FOG, F_FOG_MIN, F_FOG_MAX, F_FOG_MODE = 0, 3, 6, 9, 12, 13, 14
F_SPEC_MODEL, F_AMB_ON, F_DIFF_ON, F_SPEC_ON, F_CLAMP, F_BACKGROUND = 15, 16, 17, 18, 19, 20
FRAME_SIZE = 23

# -- texture table (int64 (T, TEX_INFO_COLUMNS)); texels: float32 (N, 4) RGBA, all textures ----
T_OFFSET, T_WIDTH, T_HEIGHT, T_FILTER, T_WRAP = 0, 1, 2, 3, 4
TEX_INFO_COLUMNS = 5

#: rows of the rasteriser's polygon scratch buffers: a triangle clipped by the six planes of
#: the view volume keeps at most 3 + 6 = 9 vertices (each plane adds at most one)
MAX_CLIPPED_VERTICES = 16


class Geometry(NamedTuple):
    """The frame's packed triangles (:func:`impl.render.frame.pack_frame_geometry`)."""
    clip: np.ndarray        # (V, 4) float64 clip-space vertices
    positions: np.ndarray   # (V, 3) float64 world positions
    normals: np.ndarray     # (V, 3) float64 world unit normals
    uvs: np.ndarray         # (V, 2) float64 texture coordinates
    tris: np.ndarray        # (T, 3) int32 vertex indices, clockwise = front
    tri_obj: np.ndarray     # (T,) int32 object (row of the material tables) of each triangle


class Materials(NamedTuple):
    """Per-object material tables, the packed textures and the barycentric patterns."""
    obj_int: np.ndarray     # (O, OBJ_INT_COLUMNS) int64
    obj_f: np.ndarray       # (O, OBJ_FLOAT_COLUMNS) float64
    texels: np.ndarray      # (N, 4) float32 RGBA of every texture
    tex_info: np.ndarray    # (T, TEX_INFO_COLUMNS) int64
    patterns: np.ndarray    # (O, 4, 3) float64 affine barycentric maps (fig. 12.20)
    pattern_colours: np.ndarray   # (2, 8, 3) impl.scene.BARYCENTRIC_COLOURS


class Viewport(NamedTuple):
    """Where the rasteriser draws: clip style, NxN samples per pixel, scissor in pixels."""
    directx: bool           # DirectX clip z (0 <= z <= w) instead of OpenGL (-w <= z <= w)
    n_ss: int               # N of the NxN sample grid
    scissor: np.ndarray     # (4,) int64 x0, y0, x1, y1 in pixels (x1, y1 exclusive)


class SampleBuffers(NamedTuple):
    """The depth / triangle / barycentric buffers of one sample grid, (H*N, W*N) each."""
    depth: np.ndarray       # float64 camera z, inf = nothing drawn
    tri: np.ndarray         # int32 triangle index, -1 = nothing drawn
    b1: np.ndarray          # float64 barycentric of vertex 1 of the triangle
    b2: np.ndarray          # float64 barycentric of vertex 2


class Fragments(NamedTuple):
    """Fragments in drawing order: sample index, triangle and barycentrics (b1, b2)."""
    sample: np.ndarray      # int64 (empty for a dense pass: fragment k is sample k)
    tri: np.ndarray         # int32
    b1: np.ndarray          # float64
    b2: np.ndarray          # float64


class DrawnMarks(NamedTuple):
    """1 for every triangle (and its vertices) that reached the rasteriser after cull and clip."""
    tri_used: np.ndarray    # (T,) uint8
    vert_used: np.ndarray   # (V,) uint8


class Lit(NamedTuple):
    """Lighting evaluated before shading: per-triangle (flat) and per-vertex (Gouraud) values,
    the light rows and the frame vector."""
    face_diff: np.ndarray   # (T, 3) v_diff at the centroids of flat triangles
    face_spec: np.ndarray   # (T, 3) v_spec
    vert_diff: np.ndarray   # (V, 3) v_diff at the vertices of Gouraud objects
    vert_spec: np.ndarray   # (V, 3) v_spec
    vert_fog: np.ndarray    # (V,) fog density at the vertices
    lights: np.ndarray      # (L, LIGHT_COLUMNS)
    frame: np.ndarray       # (FRAME_SIZE,)


class ShadeTarget(NamedTuple):
    """Where the fragment kernel writes: the (samples, 3) float32 colour, whether the fragments
    are the dense sample grid (fragment k = sample k, background where no triangle), whether to
    blend over the colour, and whether to fill the G-buffer (from the dense depth buffer)."""
    color: np.ndarray
    dense: bool
    blend: bool
    want_g: bool
    depth: np.ndarray       # (samples,) float64 camera z (dense with G-buffer only)
    gbuf: "GBufferTargets"


class GBufferTargets(NamedTuple):
    """Flat per-sample G-buffer outputs (the channels of ``impl.scene.results.GBUFFER_CHANNELS``,
    in that order) and the id maps written into them."""
    depth: np.ndarray
    normal: np.ndarray
    geo_normal: np.ndarray
    uv: np.ndarray
    object_id: np.ndarray
    triangle_id: np.ndarray
    albedo: np.ndarray
    obj_ids: np.ndarray     # (O,) int32 1-based fixture index of each packed object
    tri_offset: np.ndarray  # (O,) int32 first triangle of each object (triangle id = t - offset)


def read_only(inputs):
    """The named tuple of input arrays ``inputs`` (a :class:`Geometry` or :class:`Materials`) with
    every array a read-only C-contiguous view of the same dtype: the one form the kernels are
    compiled for, whether an array came from the scene loader (read-only) or was computed
    (see :func:`impl._kernel_cache.kernel_input`)."""
    return type(inputs)(*(kernel_input(a, np.asarray(a).dtype) for a in inputs))
