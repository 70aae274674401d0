"""Plain data of a loaded scene fixture: the contract between the fixture loader,
``impl.render`` and the Mitsuba ``reference``.

Everything here is numbers and arrays; no behaviour beyond small derived properties.
Both renderers read the *same* instance (``impl.scene.load_scene(path)``), so the
triangle arrays are identical, while each renderer derives the camera basis and the
model->world transform by its own code (that is what the golden comparison proves).

Conventions (the book's, see ``impl`` package docstring):

* World space is left-handed, +x east/right, +y up, +z north/forward.
* Mesh triangles are listed clockwise when seen from the front (outside); the face
  normal ``cross(p1 - p0, p2 - p0)`` then points to the front (book ch. 5, 12.6.1).
* Angles in these dataclasses are in **degrees**, exactly as written in the fixture.
* Colours are linear RGB floats.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

ShadingMode = Literal["flat", "gouraud", "phong"]
CullMode = Literal["back", "front", "none"]
LightType = Literal["directional", "point", "spot"]
AttenuationModel = Literal["none", "linear", "inverse_square"]
FogDistance = Literal["radial", "depth"]
SpecularModel = Literal["blinn", "phong"]
ClipStyle = Literal["opengl", "directx"]
TextureFilter = Literal["nearest", "bilinear"]
TextureWrap = Literal["repeat", "clamp", "mirror"]
BlendMode = Literal["alpha", "add", "subtract", "multiply"]
#: the frame-buffer write of a layered object (15.10 step 3; see :class:`Material`)
BLEND_MODES = ("alpha", "add", "subtract", "multiply")
#: dataclass field metadata: the field is fed to the golden content hash only when it differs
#: from its default (a field added after goldens existed, whose default is the old behaviour)
HASHED_UNLESS_DEFAULT = {"hashed_unless_default": True}


@dataclass(frozen=True)
class Image:
    """[image]: output size, background colour, NxN ordered-grid supersampling (15.10)."""
    width: int
    height: int
    background: np.ndarray            # (3,) linear RGB
    ssaa: int = 1                     # N: samples at ((k+0.5)/N, (l+0.5)/N) inside each pixel


@dataclass(frozen=True)
class Camera:
    """[camera]: either ``target`` + ``up`` (look-at) or ``orientation`` (heading, pitch, bank
    in degrees, camera object->world, 10.3) is set; the other is ``None``.

    ``fov_x`` is the full horizontal field of view in degrees; zoom_x = 1/tan(fov_x/2)
    (eq. 15.2) and zoom_y = zoom_x * (W/H) * pixel_aspect (corrected 15.2.4), where
    ``pixel_aspect`` = pixPhys_x / pixPhys_y (eq. 15.1).
    """
    position: np.ndarray              # (3,)
    target: np.ndarray | None         # (3,) or None
    up: np.ndarray | None             # (3,) or None (with target; default +y)
    orientation: np.ndarray | None    # (3,) heading, pitch, bank in degrees, or None
    fov_x: float
    near: float
    far: float
    pixel_aspect: float = 1.0
    clip_style: ClipStyle = "opengl"


@dataclass(frozen=True)
class Texture:
    """A texture map (15.6): linear float32 texels ``(H, W, C)``, C in {3, 4} (alpha last).
    8-bit files are read *raw* (byte / 255, no sRGB decoding). uv origin is the top-left:
    v = 0 is row 0. Bilinear texel centres sit at ((i + 0.5)/W, (j + 0.5)/H)."""
    path: Path
    texels: np.ndarray
    filter: TextureFilter = "bilinear"
    wrap: TextureWrap = "repeat"


# Fig. 12.20: colours of the barycentric tiling pattern, indexed [cell parity, sign code].
# sign code = 4 [b1 >= 0] + 2 [b2 >= 0] + [b3 >= 0] (code 0, all three negative, cannot occur as
# b1 + b2 + b3 = 1); parity 1 where floor(b1) + floor(b2) + floor(b3) < 0 (it is then -1: the
# copies of the triangle turned by 180 degrees, drawn at 60 %), else 0 (the upright copies).
_SIGN_COLOURS = np.array([[0.0, 0.0, 0.0],                            # (-, -, -): impossible
                          [0.2, 0.3, 1.0], [0.1, 0.9, 0.2], [0.1, 0.9, 0.9],   # (-,-,+) (-,+,-) (-,+,+)
                          [1.0, 0.2, 0.2], [1.0, 0.3, 1.0], [1.0, 0.9, 0.1],   # (+,-,-) (+,-,+) (+,+,-)
                          [1.0, 1.0, 1.0]])                           # (+, +, +): the triangle's side
BARYCENTRIC_COLOURS = np.stack([_SIGN_COLOURS, 0.6 * _SIGN_COLOURS])


@dataclass(frozen=True)
class BarycentricPattern:
    """material.pattern (fig. 12.20): m_diff is multiplied by the colour of the cell of the
    plane's tiling by copies of ``triangle`` that holds the shaded point.

    The point's barycentric coordinates (b1, b2, b3) are taken with respect to ``triangle``
    after projecting the point onto the triangle's plane (eq. 12.24); the cell's colour is
    ``BARYCENTRIC_COLOURS[parity, sign code]`` (see the table's comment): the signs tell the
    seven regions of fig. 12.20, the parity of floor(b1) + floor(b2) + floor(b3) alternates
    between neighbouring triangle-sized cells."""
    triangle: np.ndarray              # (3, 3) world-space v1, v2, v3 (rows)


@dataclass(frozen=True)
class Material:
    """Material of the standard lighting model (15.4): m_diff (= m_amb, 15.8.2),
    m_spec, m_gls, opacity (alpha blending) and alpha_cutoff (alpha test, 15.10); at most one
    of texture and pattern.

    ``blend`` is how a layered object's colour src (lit, fogged, clamped) is written over the
    colour dst already in the frame buffer (15.10 step 3, "blend with the old colour by alpha
    (hardware may also add, subtract or multiply)"): ``alpha``: src a + dst (1 - a);
    ``add``: dst + src; ``subtract``: dst - src; ``multiply``: src dst (component-wise); the
    result clamped to [0, 1] when ``[lighting] clamp`` is on (a saturating frame buffer). The
    non-alpha modes ignore alpha (opacity must be 1; texture alpha serves the alpha test only)."""
    diffuse: np.ndarray               # (3,) m_diff; multiplied by the texture or pattern colour
    specular: np.ndarray              # (3,) m_spec
    shininess: float                  # m_gls
    texture: Texture | None = None
    opacity: float = 1.0              # < 1: blended "alpha*src + (1-alpha)*dst", no depth write
    alpha_cutoff: float = 0.0         # fragments with alpha < cutoff are discarded (alpha test)
    pattern: BarycentricPattern | None = None
    blend: BlendMode = field(default="alpha", metadata=HASHED_UNLESS_DEFAULT)

    @property
    def layered(self) -> bool:
        """Drawn as a blended layer after the opaque surfaces (no depth write, not in the
        G-buffer): opacity < 1, or a blend mode other than alpha."""
        return self.opacity < 1.0 or self.blend != "alpha"


@dataclass(frozen=True)
class Object:
    """[[objects]]: a model-space triangle mesh and its model->world placement.

    model->world = scale, then rotate (object->world orientation), then translate:
    ``p_world = (p_model * scale) @ R + position`` with row vectors. ``orientation`` is
    heading, pitch, bank in degrees, or ``quaternion`` is [w, x, y, z] (exactly one is set).
    """
    name: str
    positions: np.ndarray             # (V, 3) float64, model space
    indices: np.ndarray               # (F, 3) int32, clockwise front faces
    normals: np.ndarray | None        # (V, 3) float64 unit vertex normals, or None
    uvs: np.ndarray | None            # (V, 2) float64, or None
    position: np.ndarray              # (3,)
    orientation: np.ndarray | None    # (3,) heading, pitch, bank (deg), or None
    quaternion: np.ndarray | None     # (4,) [w, x, y, z], or None
    scale: np.ndarray                 # (3,) may contain negatives (mirroring flips winding)
    material: Material
    shading: ShadingMode = "gouraud"
    cull: CullMode = "back"
    mesh_kind: str = ""               # "sphere", "box", ..., "file", "strip" (informational)
    group: str = ""                   # optional label (rooms, visibility cells)


@dataclass(frozen=True)
class Attenuation:
    """Distance attenuation i(d) of point and spot lights (15.4.7)."""
    model: AttenuationModel = "none"
    d_min: float = 0.0
    d_max: float = 0.0


@dataclass(frozen=True)
class SpotPyramid:
    """A rectangular spot light (15.4.2: "a pyramid rather than a cone", as a projector's).

    The light's frame: z = the spot's unit ``direction``, x = normalise(up x z) and y = z x x
    (left-handed, as the camera's right and up, 15.2). A point seen from the light along the unit
    vector u has the horizontal angle atan2(|u.x|, u.z) and the vertical angle atan2(|u.y|, u.z);
    the pyramid's faces are where they equal ``falloff_x`` / ``falloff_y`` (half-angles in
    degrees, like the cone's ``falloff``). The book gives no angular falloff formula for either
    spot; as the cone's factor is linear in angle from the hotspot to the falloff cone, the
    pyramid's is linear in angle from the hotspot pyramid to the falloff pyramid on each axis, and
    the smaller of the two: ``min(ramp(theta_x; hotspot_x, falloff_x), ramp(theta_y; hotspot_y,
    falloff_y))``, ramp = 1 up to the hotspot, 0 from the falloff. Its level sets are nested
    pyramids, as the cone's are nested cones."""
    up: np.ndarray                    # (3,) unit, not parallel to direction: the footprint's +y side
    hotspot_x: float
    falloff_x: float
    hotspot_y: float
    falloff_y: float


@dataclass(frozen=True)
class Light:
    """[[lights]]: ``color`` is s_diff, ``specular`` is s_spec (defaults to color).

    ``direction`` is the direction the light *travels* (from the light into the scene) for
    directional and spot lights. ``hotspot`` / ``falloff`` are a round spot's half-angles from
    the axis in degrees; the cone factor is 1 inside the hotspot, 0 beyond the falloff and
    linear in angle between (as Mitsuba's spot emitter). A rectangular spot (``shape =
    "pyramid"``) has ``pyramid`` set instead (:class:`SpotPyramid`); hotspot and falloff are 0.
    """
    type: LightType
    color: np.ndarray                 # (3,)
    specular: np.ndarray              # (3,)
    position: np.ndarray | None       # (3,) point/spot
    direction: np.ndarray | None      # (3,) unit, directional/spot
    attenuation: Attenuation = field(default_factory=Attenuation)
    hotspot: float = 0.0
    falloff: float = 0.0
    pyramid: SpotPyramid | None = field(default=None, metadata=HASHED_UNLESS_DEFAULT)


@dataclass(frozen=True)
class Fog:
    """[fog]: linear fog density f(d) (eq. 15.15); ``distance`` "radial" = |p - eye|,
    "depth" = camera-space z."""
    color: np.ndarray
    d_min: float
    d_max: float
    distance: FogDistance = "radial"


@dataclass(frozen=True)
class Lighting:
    """[lighting]: specular model (eq. 15.8 Phong or 15.9-15.10 Blinn), which terms are on
    (for the "lighting components" scenes) and whether the final colour is clamped to [0, 1]."""
    specular_model: SpecularModel = "blinn"
    ambient_term: bool = True
    diffuse_term: bool = True
    specular_term: bool = True
    clamp: bool = True


@dataclass(frozen=True)
class Pbr:
    """[pbr]: a statistical golden from Mitsuba's stock integrators (Lambert only)."""
    integrator: Literal["direct", "path"] = "direct"
    spp: int = 256
    max_depth: int = 2


@dataclass(frozen=True)
class Scene:
    """A loaded fixture (``impl.scene.load_scene``). ``objects[k]`` has object id k + 1 in the
    G-buffer, 0 being the background; ``sha256`` decides when its goldens are stale."""
    name: str
    chapter: int
    description: str
    path: Path                        # the fixture file
    sha256: str                       # hash of the fixture file (and of the files it references)
    image: Image
    camera: Camera
    objects: tuple[Object, ...]
    lights: tuple[Light, ...]
    ambient: np.ndarray               # (3,) g_amb
    fog: Fog | None
    lighting: Lighting
    pbr: Pbr | None
    compare: dict                     # raw [compare] table for the harness
    visibility: dict                  # raw [visibility] table for impl.visibility
    files: tuple[Path, ...] = ()      # mesh/texture files referenced (resolved), first-use order
