"""``select_objects(scene)``: the objects a frame must submit, by the fixture's ``[visibility]``.

``[visibility]`` keys (all optional except ``method``; ``select_objects(scene, **overrides)``
overrides them):

=============  =============================================================================
method         "frustum" | "grid" | "quadtree" | "octree" | "bsp" | "pvs" | "portals"
exact_clipping true: boxes no single plane rejects are decided by clipping their faces (16.1.1);
               default false (they are kept: "often cheaper to just render")
volume         frustum: "box" (AABB outcodes, default) or "sphere" (world planes, 13.15)
cell_size      grid: cell edge (default: the largest object extent, so every object fits one
               cell); ``axes`` = "xz" (default, 2D) or "xyz"; ``ring`` = 1 (neighbour margin)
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
``rooms_rendered`` / ``rooms_considered`` / ``rooms_untouched``, ``time_s``.
"""
from __future__ import annotations

import difflib
import time
from dataclasses import dataclass

import numpy as np

from .bounds import object_boxes, object_rotations, world_vertices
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

_PVS_CACHE: dict = {}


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


def select_objects(scene, **overrides) -> Selection:
    """Potentially visible objects of ``scene`` from its camera (see the module docstring)."""
    params = {**scene.visibility, **overrides}
    method = _check(params)
    exact = bool(params.get("exact_clipping", False))
    start = time.perf_counter()
    view = view_from_camera(scene.camera, scene.image.width, scene.image.height)
    box_min, box_max = object_boxes(scene.objects)
    stats: dict = {"method": method, "objects_total": len(scene.objects)}
    everyone = np.arange(len(scene.objects))

    def frustum_only(candidates):
        candidates = np.asarray(candidates, int)
        stats["objects_tested"] = stats.get("objects_tested", 0) + len(candidates)
        return candidates[boxes_visible(view, box_min[candidates], box_max[candidates], exact)]

    if method == "frustum":
        if params.get("volume", "box") == "sphere":
            centers = (box_min + box_max) / 2.0
            radii = np.where(np.all(box_min <= box_max, 1), np.linalg.norm(box_max - box_min, axis=1) / 2, -1.0)
            stats["objects_tested"] = len(everyone)
            chosen = everyone[spheres_visible(view, np.where(radii[:, None] >= 0, centers, 0.0), radii)
                              & (radii >= 0)]
        elif params.get("volume", "box") == "box":
            chosen = frustum_only(everyone)
        else:
            raise ValueError(f"[visibility] volume: expected 'box' or 'sphere', got {params['volume']!r}")
    elif method == "grid":
        axes = {"xz": (0, 2), "xyz": (0, 1, 2)}.get(params.get("axes", "xz"))
        if axes is None:
            raise ValueError(f"[visibility] axes: expected 'xz' or 'xyz', got {params['axes']!r}")
        valid = np.all(box_min <= box_max, 1)
        extent = (box_max - box_min)[valid][:, axes]
        cell = float(params.get("cell_size", extent.max() if len(extent) else 1.0))
        grid = Grid(box_min, box_max, max(cell, 1e-9), axes=axes)
        corners = frustum_corners(view)
        query = grid.query(corners.min(0), corners.max(0), ring=int(params.get("ring", 1)))
        stats.update(cells_visited=query.cells_visited, cells_total=grid.cell_count)
        chosen = frustum_only(query.objects)
    elif method in ("quadtree", "octree"):
        tree_cls = Quadtree if method == "quadtree" else Octree
        subdivision = params.get("subdivision", "adaptive")
        if subdivision not in ("adaptive", "fixed"):
            raise ValueError(f"[visibility] subdivision: expected 'adaptive' or 'fixed', got "
                             f"{subdivision!r}")
        tree = tree_cls(box_min, box_max, max_depth=int(params.get("max_depth", 5)),
                        max_objects=None if subdivision == "fixed" else int(params.get("max_objects", 8)),
                        min_size=float(params.get("min_size", 0.0)),
                        looseness=float(params.get("looseness", 1.0)))
        query = tree.frustum_query(view, exact)
        stats.update(nodes_visited=query.nodes_visited, nodes_total=tree.node_count,
                     objects_tested=query.objects_tested)
        chosen = query.objects
    elif method == "bsp":
        normals = params.get("normals", "axes")
        if normals not in ("axes", "boxes"):
            raise ValueError(f"[visibility] normals: expected 'axes' or 'boxes', got {normals!r}")
        rotations = object_rotations(scene.objects)
        bsp = ObjectBSP([world_vertices(o, r) for o, r in zip(scene.objects, rotations)],
                        frames=list(rotations) if normals == "boxes" else None,
                        max_objects=int(params.get("max_objects", 2)),
                        max_depth=int(params.get("max_depth", 16)),
                        w_split=float(params.get("w_split", 3.0)),
                        w_balance=float(params.get("w_balance", 1.0)))
        chosen, visited = bsp.frustum_query(view, exact)
        stats.update(nodes_visited=visited, nodes_total=bsp.node_count)
    elif method == "pvs":
        key = (scene.sha256, repr(params.get("viewpoints")), int(params.get("resolution", 64)))
        if key not in _PVS_CACHE:
            _PVS_CACHE[key] = compute_pvs(scene, params.get("viewpoints", {}),
                                          int(params.get("resolution", 64)))
        pvs = _PVS_CACHE[key]
        graph = PortalGraph([o.group for o in scene.objects], box_min, box_max, [])
        cell = graph.room_at(view.eye)
        stats["cell"] = cell
        if cell in pvs:
            loose = [k for k, o in enumerate(scene.objects) if not o.group]
            chosen = frustum_only(np.union1d(pvs[cell], loose))
        else:                                         # no PVS for this cell: frustum only
            chosen = frustum_only(everyone)
    else:                                             # portals
        portals = [Portal(rooms=tuple(p["rooms"]), vertices=np.asarray(p["vertices"], float),
                          open=bool(p.get("open", True)), name=str(p.get("name", "")))
                   for p in params.get("portals", [])]
        graph = PortalGraph([o.group for o in scene.objects], box_min, box_max, portals)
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
    stats.update(objects_selected=int(len(chosen)),
                 triangles_selected=int(sum(len(scene.objects[k].indices) for k in chosen)),
                 triangles_total=int(sum(len(o.indices) for o in scene.objects)),
                 time_s=time.perf_counter() - start)
    return Selection(chosen, stats)
