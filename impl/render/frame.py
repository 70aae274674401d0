"""One frame's submitted objects packed into flat arrays for the compiled kernels (15.3.1,
the placement and mirroring rows of the impl/__init__.py conventions): every object's vertices
placed model -> world -> clip in one compiled pass, the triangles re-indexed into the joint vertex
array (winding reversed for mirroring placements), objects without vertex normals detached (every
corner its own vertex with the face normal), and the per-object material tables.

Nothing here loops over triangles or vertices in Python; the per-object work is a few list
comprehensions, so scenes of many small objects stay cheap. The placements of a scene's objects
do not depend on the camera and are memoised per objects tuple (as the visibility structures
are), which also gives every object the same placement whatever subset is submitted.
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from impl.mesh.normals import face_normals
from impl.render.layout import (BLEND_MODES, CULL_MODES, O_BLEND, O_CULL, O_CUTOFF, O_DIFFUSE,
                                O_HAS_UV, O_MIRRORED, O_OPACITY, O_PATTERN, O_SHADING, O_SHININESS,
                                O_SPECULAR, O_TEX,
                                OBJ_FLOAT_COLUMNS, OBJ_INT_COLUMNS, SHADING_MODES, DrawnMarks,
                                Geometry, Materials, read_only)
from impl.render.pattern import BARYCENTRIC_COLOURS, barycentric_affine
from impl.render.texture import pack_textures
from impl.render.placement import Placements, place_objects, transform_objects
from impl.render.threads import executor, runs, worth_threads

__all__ = ["Frame", "pack_frame_geometry", "scene_placements"]

_PLACEMENTS: OrderedDict = OrderedDict()
_PLACEMENTS_SIZE = 8


@dataclass
class Frame:
    """The submitted objects of one frame, packed into flat arrays for the compiled kernels."""
    fixture_index: np.ndarray      # (O,) index of each packed object in scene.objects
    tri_offset: np.ndarray         # (O,) first packed triangle of each object
    vert_range: np.ndarray         # (O, 2) packed vertex range [start, stop) of each object
    positions: np.ndarray          # (V, 3) world
    normals: np.ndarray            # (V, 3) world unit shading normals (face normals if none)
    uvs: np.ndarray                # (V, 2)
    clip: np.ndarray               # (V, 4)
    tris: np.ndarray               # (F, 3) int32, winding reversed for mirrored objects
    tri_obj: np.ndarray            # (F,) int32 packed object of each triangle
    obj_int: np.ndarray            # (O, OBJ_INT_COLUMNS) int64
    obj_f: np.ndarray              # (O, OBJ_FLOAT_COLUMNS) float64
    texels: np.ndarray
    tex_info: np.ndarray
    patterns: np.ndarray           # (O, 4, 3) affine barycentric map of patterned objects (fig. 12.20)
    opaque: np.ndarray             # (F_opaque,) int64 triangle list in fixture order
    transparent: np.ndarray        # (F_transparent,) int64 in fixture order: layered objects
                                   # (Material.layered: opacity < 1 or a non-alpha blend mode)
    tri_used: np.ndarray = None    # (F,) uint8, set by the rasteriser: triangle drawn
    vert_used: np.ndarray = None   # (V,) uint8, set by the rasteriser: vertex of a drawn triangle

    def __post_init__(self):
        self.tri_used = np.zeros(len(self.tris), np.uint8)
        self.vert_used = np.zeros(len(self.positions), np.uint8)

    @cached_property
    def geometry(self) -> Geometry:
        """The triangle arrays as the kernels take them (read-only, see
        :func:`impl._kernel_cache.kernel_input`)."""
        return read_only(Geometry(self.clip, self.positions, self.normals, self.uvs, self.tris, self.tri_obj))

    @cached_property
    def materials(self) -> Materials:
        """The material tables, textures and patterns as the kernels take them (read-only)."""
        return read_only(Materials(self.obj_int, self.obj_f, self.texels, self.tex_info, self.patterns,
                                   BARYCENTRIC_COLOURS))

    @property
    def marks(self) -> DrawnMarks:
        """What the rasteriser drew (set by it): the lighting is evaluated only there."""
        return DrawnMarks(self.tri_used, self.vert_used)


def scene_placements(scene) -> Placements:
    """:func:`impl.render.placement.place_objects` of all of ``scene.objects``, memoised per
    objects tuple (LRU of 8)."""
    key = id(scene.objects)
    hit = _PLACEMENTS.get(key)
    if hit is not None and hit[0] is scene.objects:
        _PLACEMENTS.move_to_end(key)
        return hit[1]
    placements = place_objects(scene.objects)
    _PLACEMENTS[key] = (scene.objects, placements)
    while len(_PLACEMENTS) > _PLACEMENTS_SIZE:
        _PLACEMENTS.popitem(last=False)
    return placements


def _indices(objs) -> list[np.ndarray]:
    """Each object's (F, 3) index array; a clear error for a malformed one."""
    out = [np.asarray(o.indices) for o in objs]
    for obj, idx in zip(objs, out):
        if idx.ndim != 2 or idx.shape[1] != 3:
            raise ValueError(f"object {obj.name!r}: expected (F, 3) indices, got shape {idx.shape}; fix the "
                             f"mesh's index list")
    return out


def _pack_triangles(objs, idx, n_vert, n_tri, v_start, tri_offset, mirrored, layered, pool, threads):
    """(tris (F, 3) int32 into the joint vertex array, winding reversed for mirroring placements;
    tri_obj (F,) int32; opaque (F,) int64 when no object is layered, else None) of the objects'
    index arrays ``idx``, after checking every index of object o against [0, ``n_vert[o]``) (one
    min and one max per object). With a ``pool``, the triangles are split into ``threads`` runs
    packed by its threads (numpy releases the GIL; the same values)."""
    n_obj, nt = len(objs), int(n_tri.sum())
    local = _concat(idx, 3, np.int32)          # one object: may be its mesh's array, never written
    moved = n_obj > 1 or bool(mirrored.any())
    tris = np.empty((nt, 3), np.int32) if moved else local
    # one object on one thread: every triangle's object is 0 (calloc: no pass over the array)
    tri_obj = np.zeros(nt, np.int32) if n_obj == 1 and pool is None else np.empty(nt, np.int32)
    # every triangle in order when no object is layered; filled by the runs when split
    opaque = None if layered.any() else np.empty(nt, np.int64) if pool is not None else np.arange(nt, dtype=np.int64)
    full = np.flatnonzero(n_tri > 0)           # objects with triangles, in order

    def pack(a, b):
        """Triangles a <= t < b: (objects of ``full`` in the run, their index minima, maxima)."""
        if a == 0 and b == nt:
            objs_in, seg, counts = full, tri_offset[full], n_tri[full] if moved else None
        else:
            objs_in = full[(tri_offset[full] < b) & (tri_offset[full] + n_tri[full] > a)]
            seg = np.maximum(tri_offset[objs_in], a) - a
            counts = np.minimum(tri_offset[objs_in] + n_tri[objs_in], b) - a - seg
        if not len(objs_in):
            return objs_in, np.zeros(0, np.int32), np.zeros(0, np.int32)
        flat, starts = local[a:b].reshape(-1), 3 * seg
        lo, hi = np.minimum.reduceat(flat, starts), np.maximum.reduceat(flat, starts)
        if n_obj > 1:
            tri_obj[a:b] = np.repeat(objs_in.astype(np.int32), counts)
        elif pool is not None:
            tri_obj[a:b] = 0
        if moved:
            shifted = local[a:b] + np.repeat(v_start[objs_in].astype(np.int32), counts)[:, None] \
                if n_obj > 1 else local[a:b]
            flip = np.repeat(mirrored[objs_in], counts)[:, None] if mirrored[objs_in].any() else None
            tris[a:b] = shifted if flip is None else np.where(flip, shifted[:, [0, 2, 1]], shifted)
        if opaque is not None and pool is not None:
            for c in range(a, b, _FILL_BLOCK):     # small temporaries, reused by the allocator
                opaque[c:min(b, c + _FILL_BLOCK)] = np.arange(c, min(b, c + _FILL_BLOCK))
        return objs_in, lo, hi

    if pool is None:
        _, lo, hi = pack(0, nt)
    else:                                      # each object's extremes over the runs it spans
        lo, hi = np.zeros(n_obj, np.int64), np.zeros(n_obj, np.int64)
        lo[full], hi[full] = np.iinfo(np.int64).max, np.iinfo(np.int64).min
        for objs_in, run_lo, run_hi in pool.map(lambda r: pack(*r), runs(nt, threads)):
            np.minimum.at(lo, objs_in, run_lo)
            np.maximum.at(hi, objs_in, run_hi)
        lo, hi = lo[full], hi[full]
    bad = np.flatnonzero((lo < 0) | (hi >= n_vert[full]))
    if len(bad):
        o = int(full[bad[0]])
        raise ValueError(f"object {objs[o].name!r}: expected (F, 3) indices in [0, {n_vert[o]}), got range "
                         f"[{lo[bad[0]]}, {hi[bad[0]]}]; fix the mesh's index list")
    return tris, tri_obj, opaque


_FILL_BLOCK = 1 << 16


def _starts(counts) -> np.ndarray:
    """Exclusive prefix sums: where each object's run of vertices or triangles starts."""
    return np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64) if len(counts) else \
        np.zeros(0, np.int64)


def _concat(arrays, width, dtype=np.float64) -> np.ndarray:
    if not arrays:
        return np.zeros((0, width), dtype)
    return np.ascontiguousarray(arrays[0] if len(arrays) == 1 else np.concatenate(arrays), dtype=dtype)


def pack_frame_geometry(scene, order, view_clip, threads=1) -> Frame:
    """Transform and pack the objects ``order`` (fixture indices) of ``scene``; big frames
    transformed and packed on ``threads`` threads (the same values, see
    :mod:`impl.render.threads`)."""
    order = np.asarray(order, np.int64)
    objs = [scene.objects[k] for k in order]
    n_obj = len(objs)
    place = scene_placements(scene).take(order)
    idx = _indices(objs)
    n_vert = np.array([len(o.positions) for o in objs], np.int64)
    n_tri = np.array([len(i) for i in idx], np.int64)
    v_start, tri_offset = _starts(n_vert), _starts(n_tri)
    layered = np.array([o.material.layered for o in objs], bool)
    pool = executor(threads) if worth_threads(threads, triangles=int(n_tri.sum())) else None
    tris, tri_obj, opaque = _pack_triangles(objs, idx, n_vert, n_tri, v_start, tri_offset, place.mirrored, layered,
                                            pool, threads)

    detach = np.array([o.normals is None for o in objs], bool)
    positions = _concat([o.positions for o in objs], 3)
    normals = _concat([np.zeros((len(o.positions), 3)) if o.normals is None else o.normals for o in objs], 3)
    uvs = _concat([np.zeros((len(o.positions), 2)) if o.uvs is None else o.uvs for o in objs], 2)
    pool = executor(threads) if worth_threads(threads, points=len(positions)) else None
    world, normals, clip = transform_objects(positions, normals, n_vert, place, view_clip, pool, threads)
    if detach.any():
        world, normals, uvs, clip, tris, n_vert = _detach(detach, world, normals, uvs, clip, tris, tri_obj,
                                                          tri_offset, n_tri, v_start, n_vert)
        v_start = _starts(n_vert)
    obj_int, obj_f, textures, patterns = _materials(objs, place)
    texels, tex_info = pack_textures(textures)
    if opaque is None:                                     # triangles are in fixture order
        transparent = layered[tri_obj]
        opaque, transparent = np.flatnonzero(~transparent), np.flatnonzero(transparent)
    else:
        transparent = np.zeros(0, np.int64)
    return Frame(order, tri_offset, np.stack([v_start, v_start + n_vert], axis=1), world, normals, uvs, clip,
                 tris, tri_obj, obj_int, obj_f, texels, tex_info, patterns, opaque, transparent)


def _detach(detach, world, normals, uvs, clip, tris, tri_obj, tri_offset, n_tri, v_start, n_vert):
    """Objects without vertex normals: every triangle corner becomes its own vertex carrying
    the face normal (impl/__init__.py conventions, "Vertex normals"); the other objects' vertices
    are kept, in object order."""
    source, new_count = [], n_vert.copy()
    for o in range(len(detach)):
        if detach[o]:
            source.append(tris[tri_offset[o]:tri_offset[o] + n_tri[o]].reshape(-1))
            new_count[o] = 3 * n_tri[o]
        else:
            source.append(np.arange(v_start[o], v_start[o] + n_vert[o]))
    source = np.concatenate(source)
    new_start = _starts(new_count)
    detached_tri = detach[tri_obj]
    new_normals = normals[source]
    corners = (new_start[tri_obj][:, None] + 3 * (np.arange(len(tris)) - tri_offset[tri_obj])[:, None]
               + np.arange(3))
    new_normals[corners[detached_tri].reshape(-1)] = np.repeat(face_normals(world, tris[detached_tri]), 3, axis=0)
    new_tris = np.where(detached_tri[:, None], corners, tris - v_start[tri_obj][:, None] + new_start[tri_obj][:, None])
    return world[source], new_normals, uvs[source], clip[source], new_tris.astype(np.int32), new_count


def _materials(objs, place):
    """The per-object integer and float tables of the kernels, the textures (deduplicated) and
    the barycentric pattern maps."""
    n_obj = len(objs)
    mats = [o.material for o in objs]
    obj_int = np.zeros((n_obj, OBJ_INT_COLUMNS), np.int64)
    obj_f = np.zeros((n_obj, OBJ_FLOAT_COLUMNS))
    patterns = np.zeros((n_obj, 4, 3))
    textures, tex_index = [], {}
    obj_int[:, O_TEX] = -1
    for o, mat in enumerate(mats):
        if mat.texture is not None:
            obj_int[o, O_TEX] = tex_index.setdefault(id(mat.texture), len(textures))
            if obj_int[o, O_TEX] == len(textures):
                textures.append(mat.texture)
        if mat.pattern is not None:
            obj_int[o, O_PATTERN] = 1
            patterns[o] = barycentric_affine(mat.pattern.triangle)
    if n_obj:
        obj_int[:, O_CULL] = [CULL_MODES[o.cull] for o in objs]
        obj_int[:, O_HAS_UV] = [o.uvs is not None for o in objs]
        obj_int[:, O_SHADING] = [SHADING_MODES[o.shading] for o in objs]
        obj_int[:, O_MIRRORED] = place.mirrored
        obj_int[:, O_BLEND] = [BLEND_MODES[m.blend] for m in mats]
        obj_f[:, O_DIFFUSE:O_DIFFUSE + 3] = [m.diffuse for m in mats]
        obj_f[:, O_SPECULAR:O_SPECULAR + 3] = [m.specular for m in mats]
        obj_f[:, O_SHININESS] = [m.shininess for m in mats]
        obj_f[:, O_OPACITY] = [m.opacity for m in mats]
        obj_f[:, O_CUTOFF] = [m.alpha_cutoff for m in mats]
    return obj_int, obj_f, textures, patterns
