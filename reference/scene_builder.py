"""A loaded ``impl.scene.Scene`` -> a Mitsuba 3 scene of the same triangles.

Vertices and normals are transformed to world space here (the placement row of the impl/__init__.py conventions: scale, rotate,
translate; normals by the inverse transpose; mirrored objects get every triangle's index
order reversed so that front faces stay the outside, and, without uvs, per-corner uvs that keep
the listed order's barycentrics). The sensor reproduces the book's
left-handed camera: Mitsuba's camera-local +x is image *left*, so its ``to_world`` has the
columns (-right, up, forward, eye) -- the ``look_at`` frame mirrored by ``scale([-1, 1, 1])``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .coordinate_frames import CameraFrame, camera_frame, object_placement
from .variant import mitsuba


@dataclass(frozen=True)
class WorldMesh:
    """One fixture object in world space (index order already fixed for mirroring)."""
    index: int                    # 0-based fixture order (object id - 1)
    positions: np.ndarray         # (V, 3) float64
    indices: np.ndarray           # (F, 3) int64
    normals: np.ndarray | None    # (V, 3) unit, or None
    uvs: np.ndarray | None        # (V, 2), or None
    face_normals: np.ndarray      # (F, 3) unit, outward: normalize(cross(p1 - p0, p2 - p0))
    mirrored: bool


@dataclass
class BuiltScene:
    """The Mitsuba scene plus everything the passes need to interpret its hits."""
    mi_scene: object
    camera: CameraFrame
    meshes: tuple[WorldMesh, ...]
    shape_names: tuple[str, ...]      # Mitsuba shape id of each mesh, in fixture order
    width: int
    height: int


def world_mesh(obj, index: int) -> WorldMesh:
    placement = object_placement(obj)
    positions = placement.points(obj.positions)
    indices = np.asarray(obj.indices, np.int64)
    if indices.ndim != 2 or indices.shape[1] != 3 or len(indices) == 0:
        raise ValueError(f"object {obj.name!r}: expected (F, 3) triangle indices with F > 0, "
                         f"got shape {indices.shape}")
    normals = None if obj.normals is None else placement.normals(obj.normals)
    uvs = None if obj.uvs is None else np.asarray(obj.uvs, np.float64)
    if placement.mirrors and uvs is None:
        positions, indices, normals, uvs = listed_barycentric_uvs(positions, indices, normals)
    if placement.mirrors:
        indices = indices[:, ::-1].copy()
    p0, p1, p2 = (positions[indices[:, k]] for k in range(3))
    fn = np.cross(p1 - p0, p2 - p0)
    length = np.linalg.norm(fn, axis=1, keepdims=True)
    fn = np.divide(fn, length, out=np.zeros_like(fn), where=length > 0)
    return WorldMesh(index, positions, indices, normals, uvs, fn, placement.mirrors)


def listed_barycentric_uvs(positions, indices, normals):
    """A mesh without uvs has uv = the barycentrics (b1, b2) of its *listed* corner order
    (impl.scene.results). Mitsuba's uv of such a mesh is (b1, b2) of the order it is given, which for a
    mirrored object is the reversed one: (w1, w0) instead of (w1, w2). So every triangle gets
    its own three corners with uvs (0, 0), (1, 0), (0, 1) in listed order, whose interpolation
    is (w1, w2) whatever the order; positions and normals are copied unchanged."""
    corners = np.asarray(indices).reshape(-1)
    uvs = np.tile([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], (len(indices), 1))
    return (positions[corners], np.arange(len(corners), dtype=np.int64).reshape(-1, 3),
            None if normals is None else normals[corners], uvs)


def sensor_matrix(frame: CameraFrame) -> np.ndarray:
    """4x4 column-vector camera->world matrix with local +x = -right (the mirror)."""
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = -frame.right, frame.up, frame.forward, frame.eye
    return m


def _mi_mesh(mi, name: str, mesh: WorldMesh, with_normals: bool, bsdf=None):
    has_n = with_normals and mesh.normals is not None
    has_uv = mesh.uvs is not None
    props = mi.Properties()
    if bsdf is not None:
        props["bsdf"] = bsdf
    m = mi.Mesh(name, len(mesh.positions), len(mesh.indices), props=props,
                has_vertex_normals=has_n, has_vertex_texcoords=has_uv)
    params = mi.traverse(m)

    def put(key, array, dtype):
        params[key] = type(params[key])(np.ascontiguousarray(array, dtype).ravel())
    put("vertex_positions", mesh.positions, np.float32)
    put("faces", mesh.indices, np.uint32)
    if has_n:
        put("vertex_normals", mesh.normals, np.float32)
    if has_uv:
        put("vertex_texcoords", mesh.uvs, np.float32)
    params.update()
    return m


def diffuse_bsdf(mi, material):
    """Mitsuba ``diffuse`` with reflectance m_diff (*) texture (a raw float32 bitmap)."""
    diffuse = np.asarray(material.diffuse, np.float32)
    tex = material.texture
    if tex is None:
        return mi.load_dict({"type": "diffuse", "reflectance": {"type": "rgb", "value": diffuse.tolist()}})
    texels = np.asarray(tex.texels, np.float32)[..., :3] * diffuse
    return mi.load_dict({"type": "diffuse", "reflectance": {
        "type": "bitmap", "bitmap": mi.Bitmap(np.ascontiguousarray(texels)), "raw": True,
        "filter_type": tex.filter, "wrap_mode": tex.wrap}})


def build_scene(scene, *, emitters=None, pbr: bool = False) -> BuiltScene:
    """Build the Mitsuba scene of ``scene``. ``pbr=True`` adds diffuse BSDFs and drops the
    vertex normals of flat-shaded objects (their shading normal is the face normal). The
    sensor's own sampler is never used: the passes choose every film position themselves."""
    mi = mitsuba()
    frame = camera_frame(scene.camera)
    width, height = scene.image.width, scene.image.height
    meshes = tuple(world_mesh(obj, k) for k, obj in enumerate(scene.objects))
    names = tuple(f"object{k:04d}" for k in range(len(meshes)))
    desc = {
        "type": "scene",
        "embree_use_robust_intersections": True,
        "sensor": {
            "type": "perspective", "fov": float(frame.fov_x), "fov_axis": "x",
            "near_clip": frame.near, "far_clip": frame.far,
            "to_world": mi.ScalarTransform4f(sensor_matrix(frame).tolist()),
            "film": {"type": "hdrfilm", "width": width, "height": height, "pixel_format": "rgba",
                     "component_format": "float32", "rfilter": {"type": "box"}},
            "sampler": {"type": "stratified", "sample_count": 1, "jitter": False},
        },
    }
    for name, mesh, obj in zip(names, meshes, scene.objects):
        bsdf = diffuse_bsdf(mi, obj.material) if pbr else None
        with_normals = not (pbr and obj.shading == "flat")
        desc[name] = _mi_mesh(mi, name, mesh, with_normals, bsdf)
    for k, emitter in enumerate(emitters or ()):
        desc[f"emitter{k:02d}"] = emitter
    return BuiltScene(mi.load_dict(desc), frame, meshes, names, width, height)
