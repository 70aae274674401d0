"""Greedy shrinking of a failing fixture document: drop objects, lights and features one at a
time, keeping each removal while the fixture still fails the same way, until no single removal
keeps it failing (or the evaluation budget is spent).

The edits are plain deletions of TOML keys, array entries and tables (defaults then apply), so
a shrunk fixture reads like a hand-written one with the irrelevant parts taken out.
"""
from __future__ import annotations

import copy
from collections.abc import Callable, Iterator

#: optional top-level tables, in the order they are tried
TABLES = ("visibility", "fog", "lighting", "ambient", "pbr")
IMAGE_KEYS = ("ssaa", "background")
CAMERA_KEYS = ("pixel_aspect", "clip_style", "up", "near", "far", "fov_x")
OBJECT_KEYS = ("array", "orientation", "quaternion", "scale", "normals", "weld", "cull", "shading",
               "uv_projection", "uvs", "vertex_normals")
MATERIAL_KEYS = (("texture", "texture_filter", "texture_wrap"), ("pattern",), ("opacity",), ("blend",),
                 ("alpha_cutoff",), ("specular", "shininess"), ("texture_filter",), ("texture_wrap",),
                 ("diffuse",))
LIGHT_KEYS = (("attenuation",), ("hotspot",), ("hotspot_x",), ("hotspot_y",), ("up",), ("specular",))


def _without(doc: dict, path: tuple, keys: tuple) -> dict | None:
    """A copy of ``doc`` with ``keys`` removed from the table at ``path`` (None: nothing to remove)."""
    new = copy.deepcopy(doc)
    parent, table = None, new
    for step in path:
        parent, table = table, table[step]
    present = [k for k in keys if k in table]
    if not present:
        return None
    for k in present:
        del table[k]
    if not table and isinstance(parent, dict):      # an emptied sub-table (material = {}) goes too
        del parent[path[-1]]
    return new


def _drop_entry(doc: dict, array: str, k: int) -> dict:
    new = copy.deepcopy(doc)
    del new[array][k]
    if not new[array]:
        del new[array]
    return new


def candidates(doc: dict) -> Iterator[tuple[str, dict]]:
    """Every one-step reduction of ``doc``, largest first: (what it removes, the new document)."""
    for array in ("objects", "lights"):
        for k in reversed(range(len(doc.get(array, [])))):
            yield f"{array}[{k}]", _drop_entry(doc, array, k)
    for name in TABLES:
        if name in doc:
            yield f"[{name}]", _without(doc, (), (name,))
    for k, light in enumerate(doc.get("lights", [])):
        for keys in LIGHT_KEYS:
            new = _without(doc, ("lights", k), keys)
            if new is not None:
                yield f"lights[{k}].{'+'.join(keys)}", new
    for k, obj in enumerate(doc.get("objects", [])):
        for key in OBJECT_KEYS:
            new = _without(doc, ("objects", k), (key,))
            if new is not None:
                yield f"objects[{k}].{key}", new
        for keys in MATERIAL_KEYS:
            if "material" in obj:
                new = _without(doc, ("objects", k, "material"), keys)
                if new is not None:
                    yield f"objects[{k}].material.{'+'.join(keys)}", new
    for table, keys in (("image", IMAGE_KEYS), ("camera", CAMERA_KEYS)):
        for key in keys:
            new = _without(doc, (table,), (key,))
            if new is not None:
                yield f"{table}.{key}", new


def shrink(doc: dict, still_fails: Callable[[dict], bool], budget: int = 40) -> tuple[dict, list[str], int]:
    """Greedily remove parts of ``doc`` while ``still_fails(new_doc)``; at most ``budget`` calls
    of ``still_fails``. Each pass walks the reductions once (after a kept removal it goes on
    with the next reduction of the smaller document: the list shifts by exactly the removed
    entry); passes repeat until one keeps nothing. Returns (shrunk document, the removals
    kept, in order, calls made)."""
    removed: list[str] = []
    calls = 0
    while calls < budget:
        kept_any, position = False, 0
        while calls < budget:
            remaining = list(candidates(doc))[position:]
            if not remaining:
                break
            what, new = remaining[0]
            calls += 1
            if still_fails(new):
                doc, kept_any = new, True
                removed.append(what)
            else:
                position += 1
        if not kept_any:
            break
    return doc, removed, calls
