"""``select_objects(scene)``: the objects a frame must submit, by the fixture's ``[visibility]``.

``[visibility]`` keys (all optional except ``method``; ``select_objects(scene, **overrides)``
overrides them). Their defaults and checks are defined once, in
:data:`impl.scene.visibility_table.METHODS` (the loader validates the fixture's table with it);
:data:`METHODS` here adds each method's builder and query:

=============  =============================================================================
method         "frustum" | "grid" | "quadtree" | "octree" | "bsp" | "pvs" | "occlusion" | "portals"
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
split_static   grid/quadtree/octree/bsp: true splits objects straddling grid lines, node boundaries
               or planes into pieces, each in one region (static scenes, 16.3, 16.4, 16.5.2); an
               object is submitted, whole, when any of its pieces is selected (default false)
batch          occlusion: objects per front-to-back batch (default 4); the first batch is drawn
               unqueried, every later box is rasterised against the z-buffer (16.1.2)
=============  =============================================================================

Rooms / cells are the objects' ``group``; objects without a group are frustum-tested only.
Stats: ``method``, ``objects_total``, ``objects_selected``, ``triangles_selected``,
``objects_tested`` (individual box tests), ``nodes_visited`` / ``cells_visited``,
``rooms_rendered`` / ``rooms_considered`` / ``rooms_untouched``, occlusion: ``objects_queried``,
``objects_occluded``, ``occluders``, ``near_kept``, ``samples_passed``, ``samples_per_query``,
``depth_passes``; split_static: ``pieces_total``, ``pieces_selected``, ``objects_split``; ``build_s`` (structure, memoised
per objects tuple: ``structure_cached``), ``query_s``, ``time_s``.
"""
from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from impl.geometry import aabb_bounding_sphere
from impl.render import render
from impl.render.placement import object_rotations
from impl.scene.limits import MAX_GRID_CELLS
from impl.scene.schema import Checker
from impl.scene.visibility_table import METHODS as METHOD_SPECS, check_rooms, parse_visibility, resolved

from .bounds import object_boxes, world_vertices
from .frustum import boxes_visible, frustum_corners, spheres_visible
from .grid import Grid
from .object_bsp import ObjectBSP
from .occlusion_culling import occlusion_cull
from .occlusion_query import DepthQuery
from .octree import Octree
from .portal import Portal, PortalGraph
from .pvs import compute_pvs
from .quadtree import Quadtree
from .split import split_along_grid, split_into_tree, world_triangles
from .view import view_from_camera

__all__ = ["Selection", "select_objects", "METHODS", "METHOD_KEYS"]

# Structures are built once per objects tuple (scenes that differ only in the camera share it)
# and method keys: {key: (objects, built)}; the objects are kept so their id stays unique.
_BUILT: OrderedDict = OrderedDict()
_BUILT_SIZE = 8
QUERY_KEYS = ("exact_clipping", "volume", "viewer_room")   # keys that do not change the structure


@dataclass(frozen=True)
class Selection:
    indices: np.ndarray         # (K,) ascending object indices to submit
    stats: dict


@dataclass
class Frame:
    """What a method's query sees: the scene, its resolved keys, the built structure, the view."""
    scene: object
    params: dict
    built: dict
    view: object
    stats: dict = field(default_factory=dict)

    @property
    def everyone(self) -> np.ndarray:
        return np.arange(len(self.scene.objects))

    def frustum_only(self, candidates) -> np.ndarray:
        """The candidates whose boxes the frustum keeps (16.1), counted in ``objects_tested``."""
        candidates = np.asarray(candidates, int)
        self.stats["objects_tested"] = self.stats.get("objects_tested", 0) + len(candidates)
        box_min, box_max = self.built["box_min"], self.built["box_max"]
        return candidates[boxes_visible(self.view, box_min[candidates], box_max[candidates],
                                        self.params["exact_clipping"])]


def render_object_ids(scene) -> np.ndarray:
    """The ``object_id`` G-buffer of every object of ``scene`` (PVS's ID renders, 16.6.1)."""
    return render(scene).gbuffer["object_id"]


# -- the methods: build (camera-independent, memoised) and query (per frame) -------------------------

def _no_structure(scene, p, box_min, box_max) -> dict:
    return {}


def _frustum(f: Frame):
    if f.params["volume"] == "box":
        return f.frustum_only(f.everyone)
    box_min, box_max = f.built["box_min"], f.built["box_max"]
    valid = np.all(box_min <= box_max, 1)                    # empty boxes: a point sphere at 0
    centers, radii = aabb_bounding_sphere(np.where(valid[:, None], box_min, 0.0),
                                          np.where(valid[:, None], box_max, 0.0))   # 12.4.3
    f.stats["objects_tested"] = len(f.everyone)
    return f.everyone[spheres_visible(f.view, centers, radii) & valid]


def _build_grid(scene, p, box_min, box_max) -> dict:
    axes = {"xz": (0, 2), "xyz": (0, 1, 2)}[p["axes"]]
    valid = np.all(box_min <= box_max, 1)
    extent = (box_max - box_min)[valid][:, axes]
    cell = p["cell_size"]
    if cell is None:
        cell = 2.0 * float(np.median(extent.max(axis=1))) if len(extent) else 1.0
    split = p["split_static"] and valid.any()
    if split:                        # the grid covers the objects' boxes, cut along its lines
        origin = box_min[valid][:, axes].min(axis=0)
        span = box_max[valid][:, axes].max(axis=0) - origin
    else:                            # the grid covers the box centres (nearest-cell assignment)
        centers = ((box_min + box_max) / 2.0)[valid][:, axes]
        span = np.ptp(centers, axis=0) if len(centers) else np.zeros(len(axes))
    cells = float(np.prod(np.floor(span / max(cell, 1e-300)) + 1))
    if cells > MAX_GRID_CELLS:
        raise ValueError(f"{scene.path}: visibility.cell_size: expected a cell edge giving at most "
                         f"{MAX_GRID_CELLS} cells, got {cell:g} ({cells:.3g} cells over the objects' "
                         f"extent {span.round(6).tolist()}). Use a larger cell_size.")
    cell = max(cell, 1e-9)
    if not split:
        return {"grid": Grid(box_min, box_max, cell, axes=axes)}
    shape = np.floor(span / cell).astype(int) + 1
    pieces = split_along_grid(*world_triangles(scene), origin, np.full(len(axes), cell), shape, axes)
    piece_min, piece_max = pieces.boxes()
    return {"grid": Grid(piece_min, piece_max, cell, origin=origin, shape=shape, axes=axes), "pieces": pieces,
            "piece_min": piece_min, "piece_max": piece_max}


def _owners(f: Frame, items) -> np.ndarray:
    """The objects of the selected items: themselves, or the owners of split pieces."""
    pieces = f.built.get("pieces")
    if pieces is None:
        return np.asarray(items, int)
    f.stats.update(pieces_total=pieces.count, pieces_selected=int(len(items)),
                   objects_split=int(np.sum(np.bincount(pieces.owner, minlength=1) > 1)))
    return np.unique(pieces.owner[np.asarray(items, int)])


def _grid(f: Frame):
    grid = f.built["grid"]
    corners = frustum_corners(f.view)
    query = grid.query(corners.min(0), corners.max(0), ring=int(f.params["ring"]))
    f.stats.update(cells_visited=query.cells_visited, cells_total=grid.cell_count)
    if "pieces" not in f.built:
        return f.frustum_only(query.objects)
    items, lo, hi = query.objects, f.built["piece_min"], f.built["piece_max"]
    f.stats["objects_tested"] = len(items)
    return _owners(f, items[boxes_visible(f.view, lo[items], hi[items], f.params["exact_clipping"])])


def _tree_builder(tree_cls):
    def build(scene, p, box_min, box_max) -> dict:
        tree = tree_cls(box_min, box_max, max_depth=int(p["max_depth"]),
                        max_objects=None if p["subdivision"] == "fixed" else int(p["max_objects"]),
                        min_size=float(p["min_size"]), looseness=float(p["looseness"]))
        if not p["split_static"]:
            return {"tree": tree}
        pieces = split_into_tree(tree, *world_triangles(scene))
        return {"tree": tree.with_items(*pieces.boxes(), pieces.region), "pieces": pieces}
    return build


def _tree(f: Frame):
    tree = f.built["tree"]
    query = tree.frustum_query(f.view, f.params["exact_clipping"])
    f.stats.update(nodes_visited=query.nodes_visited, nodes_total=tree.node_count,
                   objects_tested=query.objects_tested)
    return _owners(f, query.objects)


def _build_bsp(scene, p, box_min, box_max) -> dict:
    rotations = object_rotations(scene.objects)
    vertices = [world_vertices(o, r) for o, r in zip(scene.objects, rotations)]
    return {"bsp": ObjectBSP(vertices, frames=list(rotations) if p["normals"] == "boxes" else None,
                             max_objects=int(p["max_objects"]), max_depth=int(p["max_depth"]),
                             w_split=float(p["w_split"]), w_balance=float(p["w_balance"]),
                             triangles=[v[o.indices] for v, o in zip(vertices, scene.objects)]
                             if p["split_static"] else None)}


def _bsp(f: Frame):
    bsp = f.built["bsp"]
    chosen, visited = bsp.frustum_query(f.view, f.params["exact_clipping"])
    f.stats.update(nodes_visited=visited, nodes_total=bsp.node_count)
    if bsp.triangles is not None:
        stored = bsp.source[np.concatenate([n.objects for n in bsp.nodes]).astype(int)] if bsp.nodes \
            else np.zeros(0, int)
        f.stats.update(pieces_total=int(len(stored)), pieces_selected=int(len(chosen)),
                       objects_split=int(np.sum(np.bincount(stored, minlength=1) > 1)))
    return np.unique(bsp.source[chosen])


def _build_pvs(scene, p, box_min, box_max) -> dict:
    return {"pvs": compute_pvs(scene, p["viewpoints"], render_object_ids, int(p["resolution"])),
            "graph": PortalGraph([o.group for o in scene.objects], box_min, box_max, [])}


def _pvs(f: Frame):
    pvs, cell = f.built["pvs"], f.built["graph"].room_at(f.view.eye)
    f.stats["cell"] = cell
    if cell not in pvs:                                   # no PVS for this cell: frustum only
        return f.frustum_only(f.everyone)
    loose = [k for k, o in enumerate(f.scene.objects) if not o.group]
    return f.frustum_only(np.union1d(pvs[cell], loose))


def _occlusion(f: Frame):
    zbuffer = DepthQuery(f.scene)
    result = occlusion_cull(f.frustum_only(f.everyone), f.built["box_min"], f.built["box_max"],
                            [not o.material.layered for o in f.scene.objects], f.view.world_to_clip,
                            float(f.scene.camera.near), int(f.params["batch"]), zbuffer.draw, zbuffer.count)
    f.stats.update(objects_queried=result.queried, objects_occluded=len(result.occluded),
                   occluders=result.occluders, near_kept=result.near_kept,
                   samples_passed=result.samples_passed, samples_per_query=zbuffer.sample_count,
                   depth_passes=result.depth_passes)
    return result.visible


def _build_portals(scene, p, box_min, box_max) -> dict:
    portals = [Portal(rooms=tuple(q["rooms"]), vertices=np.asarray(q["vertices"], float),
                      open=bool(q.get("open", True)), name=str(q.get("name", ""))) for q in p["portals"]]
    return {"graph": PortalGraph([o.group for o in scene.objects], box_min, box_max, portals)}


def _portals(f: Frame):
    graph = f.built["graph"]
    result = graph.traverse(f.view, f.params["viewer_room"])
    f.stats.update(viewer_room=result.viewer_room, rooms_rendered=result.rendered,
                   rooms_considered=[r for r in result.considered if r not in result.rendered],
                   rooms_untouched=[r for r in graph.rooms
                                    if r not in result.rendered and r not in result.considered],
                   portals_tested=result.portals_tested, closed_portals=result.closed_skipped,
                   portal_rects={r: [(q.x0, q.y0, q.x1, q.y1) for q in rs] for r, rs in result.rects.items()})
    return result.objects


@dataclass(frozen=True)
class Method:
    """One culling method: its keys (with defaults and checks, ``impl.scene.visibility_table``), the
    builder of its camera-independent structure and the per-frame query."""
    keys: dict
    build: Callable
    query: Callable


_BUILDERS = {"frustum": (_no_structure, _frustum), "grid": (_build_grid, _grid),
             "quadtree": (_tree_builder(Quadtree), _tree), "octree": (_tree_builder(Octree), _tree),
             "bsp": (_build_bsp, _bsp), "pvs": (_build_pvs, _pvs), "occlusion": (_no_structure, _occlusion),
             "portals": (_build_portals, _portals)}
METHODS = {name: Method(METHOD_SPECS[name], *_BUILDERS[name]) for name in METHOD_SPECS}
METHOD_KEYS = {name: {"method", *m.keys} for name, m in METHODS.items()}


def _built(scene, method: str, given: dict, params: dict) -> tuple[dict, bool]:
    """The method's structure, memoised per objects tuple and the given build keys (LRU of 8)."""
    build_keys = sorted((k, repr(v)) for k, v in given.items() if k not in QUERY_KEYS)
    key = (id(scene.objects), method, tuple(build_keys),
           (scene.camera.near, scene.camera.far, scene.image.background.tobytes()) if method == "pvs" else None)
    hit = _BUILT.get(key)
    if hit is not None and hit[0] is scene.objects:
        _BUILT.move_to_end(key)
        return hit[1], True
    box_min, box_max = object_boxes(scene.objects)
    built = {"box_min": box_min, "box_max": box_max,
             "triangles": np.array([len(o.indices) for o in scene.objects], np.int64),
             **METHODS[method].build(scene, params, box_min, box_max)}
    _BUILT[key] = (scene.objects, built)
    while len(_BUILT) > _BUILT_SIZE:
        _BUILT.popitem(last=False)
    return built, False


def select_objects(scene, **overrides) -> Selection:
    """Potentially visible objects of ``scene`` from its camera (see the module docstring).
    ``overrides`` are checked like the fixture's table (a SceneError naming the key)."""
    given = {**scene.visibility, **overrides}
    ck = Checker(scene.path)
    parse_visibility(ck, given)
    if not given:
        ck.fail("visibility.method", "a culling method", "no [visibility] table",
                f"Add [visibility] with method = one of {', '.join(METHODS)}.", described=True)
    check_rooms(ck, given, [o.group for o in scene.objects])
    params = resolved(given)
    method = params["method"]
    start = time.perf_counter()
    built, cached = _built(scene, method, given, params)
    built_at = time.perf_counter()
    frame = Frame(scene, params, built, view_from_camera(scene.camera, scene.image.width, scene.image.height),
                  {"method": method, "objects_total": len(scene.objects), "structure_cached": cached})
    chosen = np.asarray(np.sort(METHODS[method].query(frame)), int)
    end = time.perf_counter()
    frame.stats.update(objects_selected=int(len(chosen)),
                       triangles_selected=int(built["triangles"][chosen].sum()),
                       triangles_total=int(built["triangles"].sum()),
                       build_s=built_at - start, query_s=end - built_at, time_s=end - start)
    return Selection(chosen, frame.stats)
