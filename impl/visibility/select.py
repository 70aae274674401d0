"""``select_objects(scene)``: the objects a frame must submit, by the fixture's ``[visibility]``.

``[visibility]`` keys (all optional except ``method``; ``select_objects(scene, **overrides)``
overrides them):

=============  =============================================================================
method         "frustum" | "grid" | "quadtree" | "octree" | "bsp" | "pvs" | "portals"
exact_clipping true: boxes no single plane rejects are decided by clipping their faces (16.1.1);
               default false (they are kept: "often cheaper to just render")
volume         frustum: "box" (AABB outcodes, default) or "sphere" (world planes, 13.15)
cell_size      grid: cell edge (default: twice the median object extent; objects larger than a
               cell are kept aside and always tested); ``axes`` = "xz" (default, 2D) or "xyz";
               ``ring`` = 1 (the neighbour margin of nearest-cell assignment)
subdivision    quadtree/octree: "adaptive" (default: split nodes holding more than
               ``max_objects`` = 8) or "fixed" (every node splits down to ``max_depth``)
max_depth      quadtree/octree (default 5) and bsp (default 16)
max_objects    quadtree/octree: see subdivision; bsp: leaf size (default 2)
min_size       quadtree/octree: smallest child width (default 0); ``looseness`` = 1 (2: loose)
normals        bsp: "axes" (default) or "boxes" (the objects' box face normals); ``w_split`` = 3,
               ``w_balance`` = 1 (score weights)
viewpoints     pvs: {room = [[x, y, z], ...]} sample points per cell; ``resolution`` = 64 (cube
               face size of the ID renders)
portals        portals: [{name, rooms = [a, b], vertices = [[x, y, z], ...], open = true}];
               ``viewer_room`` (default: the room whose bounds hold the camera)
=============  =============================================================================

Rooms / cells are the objects' ``group``; objects without a group are frustum-tested only.
Stats: ``method``, ``objects_total``, ``objects_selected``, ``triangles_selected``,
``objects_tested`` (individual box tests), ``nodes_visited`` / ``cells_visited``,
``rooms_rendered`` / ``rooms_considered`` / ``rooms_untouched``, ``build_s`` (structure, memoised
per objects tuple: ``structure_cached``), ``query_s``, ``time_s``.
"""
from __future__ import annotations

import difflib
import time
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from impl.geometry import aabb_bounding_sphere
from impl.render.transform import object_rotations

from .bounds import object_boxes, world_vertices
from .frustum import boxes_visible, frustum_corners, spheres_visible
from .grid import Grid
from .object_bsp import ObjectBSP
from .octree import Octree
from .portal import Portal, PortalGraph
from .pvs import compute_pvs
from .quadtree import Quadtree
from .view import view_from_camera

__all__ = ["Selection", "select_objects", "METHOD_KEYS"]

_COMMON = {"method", "exact_clipping"}
METHOD_KEYS = {
    "frustum": _COMMON | {"volume"},
    "grid": _COMMON | {"cell_size", "axes", "ring"},
    "quadtree": _COMMON | {"subdivision", "max_depth", "max_objects", "min_size", "looseness"},
    "octree": _COMMON | {"subdivision", "max_depth", "max_objects", "min_size", "looseness"},
    "bsp": _COMMON | {"normals", "max_objects", "max_depth", "w_split", "w_balance"},
    "pvs": _COMMON | {"viewpoints", "resolution"},
    "portals": _COMMON | {"portals", "viewer_room"},
}

# Structures are built once per objects tuple (scenes that differ only in the camera share it)
# and method keys: {key: (objects, built)}; the objects are kept so their id stays unique.
_BUILT: OrderedDict = OrderedDict()
_BUILT_SIZE = 8


@dataclass(frozen=True)
class Selection:
    indices: np.ndarray         # (K,) ascending object indices to submit
    stats: dict


def _check(params: dict) -> str:
    method = params.get("method")
    if method not in METHOD_KEYS:
        raise ValueError(f"[visibility] method: expected one of {sorted(METHOD_KEYS)}, got "
                         f"{method!r}. Set method to one of them.")
    for key in params:
        if key not in METHOD_KEYS[method]:
            near = difflib.get_close_matches(key, sorted(METHOD_KEYS[method]), n=1)
            hint = f" Did you mean {near[0]!r}?" if near else ""
            raise ValueError(f"[visibility] {key}: expected a key of method {method!r} "
                             f"({sorted(METHOD_KEYS[method])}), got {key!r}.{hint}")
    return method


def _build(scene, method: str, params: dict) -> dict:
    """The method's structure over the scene's objects (independent of the camera)."""
    box_min, box_max = object_boxes(scene.objects)
    built = {"box_min": box_min, "box_max": box_max}
    if method == "grid":
        axes = {"xz": (0, 2), "xyz": (0, 1, 2)}.get(params.get("axes", "xz"))
        if axes is None:
            raise ValueError(f"[visibility] axes: expected 'xz' or 'xyz', got {params['axes']!r}")
        valid = np.all(box_min <= box_max, 1)
        extent = (box_max - box_min)[valid][:, axes]
        default = 2.0 * float(np.median(extent.max(axis=1))) if len(extent) else 1.0
        cell = float(params.get("cell_size", default))
        built["grid"] = Grid(box_min, box_max, max(cell, 1e-9), axes=axes)
    elif method in ("quadtree", "octree"):
        subdivision = params.get("subdivision", "adaptive")
        if subdivision not in ("adaptive", "fixed"):
            raise ValueError(f"[visibility] subdivision: expected 'adaptive' or 'fixed', got "
                             f"{subdivision!r}")
        tree_cls = Quadtree if method == "quadtree" else Octree
        built["tree"] = tree_cls(
            box_min, box_max, max_depth=int(params.get("max_depth", 5)),
            max_objects=None if subdivision == "fixed" else int(params.get("max_objects", 8)),
            min_size=float(params.get("min_size", 0.0)), looseness=float(params.get("looseness", 1.0)))
    elif method == "bsp":
        normals = params.get("normals", "axes")
        if normals not in ("axes", "boxes"):
            raise ValueError(f"[visibility] normals: expected 'axes' or 'boxes', got {normals!r}")
        rotations = object_rotations(scene.objects)
        built["bsp"] = ObjectBSP([world_vertices(o, r) for o, r in zip(scene.objects, rotations)],
                                 frames=list(rotations) if normals == "boxes" else None,
                                 max_objects=int(params.get("max_objects", 2)),
                                 max_depth=int(params.get("max_depth", 16)),
                                 w_split=float(params.get("w_split", 3.0)),
                                 w_balance=float(params.get("w_balance", 1.0)))
    elif method == "pvs":
        built["pvs"] = compute_pvs(scene, params.get("viewpoints", {}), int(params.get("resolution", 64)))
        built["graph"] = PortalGraph([o.group for o in scene.objects], box_min, box_max, [])
    elif method == "portals":
        portals = [Portal(rooms=tuple(p["rooms"]), vertices=np.asarray(p["vertices"], float),
                          open=bool(p.get("open", True)), name=str(p.get("name", "")))
                   for p in params.get("portals", [])]
        built["graph"] = PortalGraph([o.group for o in scene.objects], box_min, box_max, portals)
    return built


def _built(scene, method: str, params: dict) -> tuple[dict, bool]:
    """:func:`_build`, memoised per objects tuple and build keys (LRU of 8)."""
    build_keys = sorted((k, repr(v)) for k, v in params.items() if k not in ("exact_clipping", "volume", "viewer_room"))
    key = (id(scene.objects), method, tuple(build_keys),
           (scene.camera.near, scene.camera.far, scene.image.background.tobytes()) if method == "pvs" else None)
    hit = _BUILT.get(key)
    if hit is not None and hit[0] is scene.objects:
        _BUILT.move_to_end(key)
        return hit[1], True
    built = _build(scene, method, params)
    _BUILT[key] = (scene.objects, built)
    while len(_BUILT) > _BUILT_SIZE:
        _BUILT.popitem(last=False)
    return built, False


def select_objects(scene, **overrides) -> Selection:
    """Potentially visible objects of ``scene`` from its camera (see the module docstring)."""
    params = {**scene.visibility, **overrides}
    method = _check(params)
    exact = bool(params.get("exact_clipping", False))
    start = time.perf_counter()
    built, cached = _built(scene, method, params)
    built_at = time.perf_counter()
    view = view_from_camera(scene.camera, scene.image.width, scene.image.height)
    box_min, box_max = built["box_min"], built["box_max"]
    stats: dict = {"method": method, "objects_total": len(scene.objects), "structure_cached": cached}
    everyone = np.arange(len(scene.objects))

    def frustum_only(candidates):
        candidates = np.asarray(candidates, int)
        stats["objects_tested"] = stats.get("objects_tested", 0) + len(candidates)
        return candidates[boxes_visible(view, box_min[candidates], box_max[candidates], exact)]

    if method == "frustum":
        volume = params.get("volume", "box")
        if volume == "sphere":
            valid = np.all(box_min <= box_max, 1)             # empty boxes: a point sphere at 0
            centers, radii = aabb_bounding_sphere(np.where(valid[:, None], box_min, 0.0),
                                                  np.where(valid[:, None], box_max, 0.0))   # 12.4.3
            stats["objects_tested"] = len(everyone)
            chosen = everyone[spheres_visible(view, centers, radii) & valid]
        elif volume == "box":
            chosen = frustum_only(everyone)
        else:
            raise ValueError(f"[visibility] volume: expected 'box' or 'sphere', got {volume!r}")
    elif method == "grid":
        grid = built["grid"]
        corners = frustum_corners(view)
        query = grid.query(corners.min(0), corners.max(0), ring=int(params.get("ring", 1)))
        stats.update(cells_visited=query.cells_visited, cells_total=grid.cell_count)
        chosen = frustum_only(query.objects)
    elif method in ("quadtree", "octree"):
        tree = built["tree"]
        query = tree.frustum_query(view, exact)
        stats.update(nodes_visited=query.nodes_visited, nodes_total=tree.node_count,
                     objects_tested=query.objects_tested)
        chosen = query.objects
    elif method == "bsp":
        chosen, visited = built["bsp"].frustum_query(view, exact)
        stats.update(nodes_visited=visited, nodes_total=built["bsp"].node_count)
    elif method == "pvs":
        pvs, cell = built["pvs"], built["graph"].room_at(view.eye)
        stats["cell"] = cell
        if cell in pvs:
            loose = [k for k, o in enumerate(scene.objects) if not o.group]
            chosen = frustum_only(np.union1d(pvs[cell], loose))
        else:                                         # no PVS for this cell: frustum only
            chosen = frustum_only(everyone)
    else:                                             # portals
        graph = built["graph"]
        result = graph.traverse(view, params.get("viewer_room"))
        chosen = result.objects
        stats.update(viewer_room=result.viewer_room, rooms_rendered=result.rendered,
                     rooms_considered=[r for r in result.considered if r not in result.rendered],
                     rooms_untouched=[r for r in graph.rooms
                                      if r not in result.rendered and r not in result.considered],
                     portals_tested=result.portals_tested, closed_portals=result.closed_skipped,
                     portal_rects={r: [(q.x0, q.y0, q.x1, q.y1) for q in rs]
                                   for r, rs in result.rects.items()})
    chosen = np.asarray(np.sort(chosen), int)
    end = time.perf_counter()
    stats.update(objects_selected=int(len(chosen)),
                 triangles_selected=int(sum(len(scene.objects[k].indices) for k in chosen)),
                 triangles_total=int(sum(len(o.indices) for o in scene.objects)),
                 build_s=built_at - start, query_s=end - built_at, time_s=end - start)
    return Selection(chosen, stats)
