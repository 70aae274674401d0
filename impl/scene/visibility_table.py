"""The ``[visibility]`` table (chapter 16): one entry per method naming its keys, their defaults
and their checks. The loader validates the table with it (:func:`parse_visibility`, a
:class:`SceneError` like every other table); :mod:`impl.visibility.select` reads the same table
for the defaults and to check ``select_objects(scene, **overrides)``.

Room names (``viewpoints``, ``portals[].rooms``, ``viewer_room``) must be groups of the scene's
objects (:func:`check_rooms`, once the objects are known).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .limits import MAX_BSP_DEPTH, MAX_GRID_RING, MAX_PVS_RESOLUTION, MAX_TREE_DEPTH
from .schema import Checker


@dataclass(frozen=True)
class Key:
    """One key of a method: its default (``None``: derived when the structure is built, see
    ``doc``), the check ``check(ck, key, value) -> value`` and what it means."""
    default: object
    check: Callable
    doc: str


def _choice(*options):
    return lambda ck, key, value: ck.choice(key, value, options)


def _integer(lo, hi=None):
    return lambda ck, key, value: ck.integer(key, value, lo=lo, hi=hi)


def _number(lo, hi=None, lo_open=False):
    return lambda ck, key, value: ck.number(key, value, lo=lo, hi=hi, lo_open=lo_open)


def _boolean(ck, key, value):
    return ck.boolean(key, value)


def _string(ck, key, value):
    return ck.string(key, value)


def _viewpoints(ck: Checker, key: str, value):
    """{room = [[x, y, z], ...]}: sample points per PVS cell."""
    if not isinstance(value, dict):
        ck.fail(key, "a table {room = [[x, y, z], ...]}", value,
                'Write viewpoints = { hallway = [[2.5, 1.5, 6.0]] } (rooms are the objects\' groups).')
    for room, points in value.items():
        ck.rows(f"{key}.{room}", points, 3)
    return value


def _portals(ck: Checker, key: str, value):
    """[[visibility.portals]] entries: name, rooms = [a, b], vertices (a convex polygon), open."""
    for k, entry in enumerate(ck.table_list(key, value)):
        t = ck.table(f"{key}[{k}]", entry, {"name", "rooms", "vertices", "open"})
        ck.string(f"{key}[{k}].name", t.get("name", ""))
        rooms = ck.require(t, f"{key}[{k}]", "rooms", "two room names", 'Add rooms = ["hall", "kitchen"].')
        if not isinstance(rooms, list) or len(rooms) != 2 or not all(isinstance(r, str) for r in rooms):
            ck.fail(f"{key}[{k}].rooms", "a list of two room names (object groups)", rooms,
                    'Write rooms = ["hall", "kitchen"]: the two rooms the portal joins.')
        ck.rows(f"{key}[{k}].vertices", ck.require(t, f"{key}[{k}]", "vertices", "the portal polygon",
                                                   "Add vertices = [[x, y, z], ...] (at least 3)."), 3, min_rows=3)
        ck.boolean(f"{key}[{k}].open", t.get("open", True))
    return value


_SPLIT = {"split_static": Key(False, _boolean, "true: objects straddling cells, nodes or planes are split "
                             "along them into pieces, each in one region (static scenes, 16.3, 16.4, 16.5.2); "
                             "an object is drawn (whole) when any of its pieces is potentially visible")}

_COMMON = {"exact_clipping": Key(False, _boolean, "true: boxes no single plane rejects are decided by "
                                 "clipping their faces (16.1.1); false: they are kept")}


def _tree(method: str) -> dict[str, Key]:
    return {"subdivision": Key("adaptive", _choice("adaptive", "fixed"),
                               '"adaptive": split nodes holding more than max_objects; "fixed": every node '
                               "splits down to max_depth"),
            "max_depth": Key(5, _integer(0, MAX_TREE_DEPTH[method]), "deepest level"),
            "max_objects": Key(8, _integer(1), "adaptive: split a node holding more objects"),
            "min_size": Key(0.0, _number(0), "smallest child width"),
            "looseness": Key(1.0, _number(1, 8), "1: tight nodes, 2: loose (each node twice its cell)"),
            **_SPLIT}


#: method -> {key: Key}; every method also takes ``method`` itself.
METHODS: dict[str, dict[str, Key]] = {
    "frustum": {**_COMMON, "volume": Key("box", _choice("box", "sphere"),
                                         '"box": AABB outcodes; "sphere": bounding spheres (13.15)')},
    "grid": {**_COMMON,
             "cell_size": Key(None, _number(0, lo_open=True), "cell edge (default: twice the median object "
                              "extent; objects larger than a cell are kept aside and always tested)"),
             "axes": Key("xz", _choice("xz", "xyz"), '"xz": a 2D grid, "xyz": 3D'),
             "ring": Key(1, _integer(0, MAX_GRID_RING), "neighbour margin of nearest-cell assignment"),
             **_SPLIT},
    "quadtree": {**_COMMON, **_tree("quadtree")},
    "octree": {**_COMMON, **_tree("octree")},
    "bsp": {**_COMMON,
            "normals": Key("axes", _choice("axes", "boxes"), '"axes" or "boxes" (the objects\' box face normals)'),
            "max_objects": Key(2, _integer(1), "leaf size"),
            "max_depth": Key(16, _integer(1, MAX_BSP_DEPTH), "deepest level"),
            "w_split": Key(3.0, _number(0), "score weight of split objects"),
            "w_balance": Key(1.0, _number(0), "score weight of imbalance"),
            **_SPLIT},
    "pvs": {**_COMMON,
            "viewpoints": Key({}, _viewpoints, "{room = [[x, y, z], ...]} sample points per cell"),
            "resolution": Key(64, _integer(1, MAX_PVS_RESOLUTION), "cube face size of the id renders")},
    "occlusion": {**_COMMON,
                  "batch": Key(4, _integer(1), "objects per front-to-back batch: the first batch is drawn "
                               "unqueried, each later object's box is queried against the z-buffer of the "
                               "objects kept before its batch (16.1.2)")},
    "portals": {**_COMMON,
                "portals": Key([], _portals, "[{name, rooms = [a, b], vertices = [[x, y, z], ...], open}]"),
                "viewer_room": Key(None, _string, "the camera's room (default: the room whose bounds "
                                   "hold the camera)")},
}


def parse_visibility(ck: Checker, table, key: str = "visibility") -> dict:
    """Check a ``[visibility]`` table (empty = no culling); returns the given keys unchanged."""
    if not isinstance(table, dict):
        ck.fail(key, "a table", table, f"Write it as [{key}] with method = \"...\" and its keys.")
    if not table:
        return {}
    method = ck.choice(f"{key}.method", ck.require(table, key, "method", "a culling method",
                       f'Add method = "{next(iter(METHODS))}" (or {", ".join(METHODS)}); remove the '
                       "table to submit every object."), METHODS)
    keys = METHODS[method]
    ck.table(key, table, {"method", *keys})
    for name, value in table.items():
        if name != "method":
            keys[name].check(ck, f"{key}.{name}", value)
    return table


def resolved(params: dict) -> dict:
    """A checked table with every key of its method, defaults filled in."""
    return {"method": params["method"],
            **{name: params.get(name, spec.default) for name, spec in METHODS[params["method"]].items()}}


def check_rooms(ck: Checker, table: dict, groups, key: str = "visibility") -> None:
    """Room names in the table must be groups of the objects."""
    rooms = sorted({g for g in groups if g})
    listed = ", ".join(f'"{r}"' for r in rooms) or "none (no object has a group)"

    def check(where, room):
        if room not in rooms:
            ck.fail(where, f"a room among the objects' groups ({listed})", room,
                    "Name rooms by the objects' group, or set group on the room's objects.")

    for room in table.get("viewpoints", {}):
        check(f"{key}.viewpoints.{room}", room)
    for k, portal in enumerate(table.get("portals", [])):
        for room in portal["rooms"]:
            check(f"{key}.portals[{k}].rooms", room)
    if "viewer_room" in table:
        check(f"{key}.viewer_room", table["viewer_room"])
