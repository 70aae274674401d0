"""Portal rendering over a room graph (16.6.2, figs. 16.10-16.14).

Rooms are graph nodes, portals (door polygons, world space) are edges. Depth-first from the
viewer's room V, with the clip rectangle starting as the whole window:

1. Render V (its objects frustum-tested).
2. For each open portal of the current room: clip the portal polygon to the frustum, project it,
   take its screen bounding rectangle and **intersect** it with the current rectangle; empty ->
   skip. Rectangles only narrow along a path ("additive" visibility means cumulative [AMBIG]).
3. Project the room behind it (the box of its objects); if it overlaps the narrowed rectangle,
   render it (each object whose screen rectangle overlaps) and recurse with that rectangle.

Cycles: a room already on the current path is never re-entered; a room reached by several
paths is visible through any of them (the union). Closed doors (``open = false``) are dropped
for the frame. Rectangles are closed (touching counts), so culling stays conservative.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from impl.geometry import aabb_corners

from .frustum import BOX_FACES, boxes_visible, clip_polygon, holds_frustum_centre, to_clip
from .view import View, clip_to_screen

__all__ = ["Rect", "Portal", "PortalGraph", "PortalResult", "polygon_rect", "box_rect"]


@dataclass(frozen=True)
class Rect:
    """A closed screen rectangle ``[x0, x1] x [y0, y1]`` in pixels (y down)."""
    x0: float
    y0: float
    x1: float
    y1: float

    def intersect(self, other: "Rect") -> "Rect | None":
        r = Rect(max(self.x0, other.x0), max(self.y0, other.y0),
                 min(self.x1, other.x1), min(self.y1, other.y1))
        return r if r.x0 <= r.x1 and r.y0 <= r.y1 else None

    def contains(self, other: "Rect") -> bool:
        return self.x0 <= other.x0 and self.y0 <= other.y0 and other.x1 <= self.x1 and other.y1 <= self.y1


def _rect_of_clip_polygons(polygons, view: View) -> Rect | None:
    pts = [clip_polygon(p, view.clip_style) for p in polygons]
    pts = [p for p in pts if len(p)]
    if not pts:
        return None
    screen = clip_to_screen(np.concatenate(pts), view.width, view.height)
    window = Rect(0.0, 0.0, float(view.width), float(view.height))
    return window.intersect(Rect(*screen.min(axis=0), *screen.max(axis=0)))


def polygon_rect(view: View, polygon) -> Rect | None:
    """Screen bounding rectangle of a world polygon ``(K, 3)`` clipped to the frustum; ``None``
    when the polygon lies wholly outside it (16.6.2 step 2)."""
    return _rect_of_clip_polygons([to_clip(polygon, view)], view)


def box_rect(view: View, box_min, box_max) -> Rect | None:
    """Screen bounding rectangle of a world AABB: its faces clipped to the frustum, or the whole
    window when the box encloses the frustum (the camera inside a room); ``None`` if invisible."""
    if holds_frustum_centre(view, box_min, box_max):
        return Rect(0.0, 0.0, float(view.width), float(view.height))
    clip = to_clip(aabb_corners(box_min, box_max), view)
    return _rect_of_clip_polygons([clip[list(f)] for f in BOX_FACES], view)


@dataclass(frozen=True)
class Portal:
    """A doorway polygon between two rooms; ``open=False`` is a closed door."""
    rooms: tuple[str, str]
    vertices: np.ndarray            # (K, 3) world space
    open: bool = True
    name: str = ""


@dataclass
class PortalResult:
    objects: np.ndarray                                  # selected object indices, ascending
    viewer_room: str | None
    rendered: list[str] = field(default_factory=list)    # rooms rendered, in visiting order
    considered: list[str] = field(default_factory=list)  # rooms behind a tested portal
    rects: dict = field(default_factory=dict)            # room -> clip rectangles it was drawn with
    portals_tested: int = 0
    closed_skipped: int = 0


class PortalGraph:
    """Rooms named by the objects' ``group``; ``boxes`` are the objects' world AABBs. Objects
    without a room are treated as outside the graph: frustum-tested and always kept."""

    def __init__(self, rooms_of_objects, box_min, box_max, portals):
        self.room_of = [str(r) for r in rooms_of_objects]
        self.box_min, self.box_max = np.asarray(box_min, float), np.asarray(box_max, float)
        self.portals = list(portals)
        self.rooms = sorted({r for r in self.room_of if r})
        for p in self.portals:
            for room in p.rooms:
                if room not in self.rooms:
                    raise ValueError(f"portal {p.name or p.rooms}: expected a room among "
                                     f"{self.rooms}, got {room!r}. Name rooms by the objects' group.")
        self.members = {r: np.array([k for k, g in enumerate(self.room_of) if g == r], int)
                        for r in self.rooms}
        self.bounds = {}
        for r, m in self.members.items():
            valid = m[np.all(self.box_min[m] <= self.box_max[m], axis=1)]
            if len(valid):
                self.bounds[r] = (self.box_min[valid].min(0), self.box_max[valid].max(0))

    def room_at(self, point) -> str | None:
        """The first room (sorted by name) whose bounds contain ``point``."""
        point = np.asarray(point, float)
        for r in self.rooms:
            if r in self.bounds and np.all(self.bounds[r][0] <= point) and np.all(point <= self.bounds[r][1]):
                return r
        return None

    def traverse(self, view: View, viewer_room: str | None = None) -> PortalResult:
        """Run the portal algorithm from ``viewer_room`` (default: the room holding the eye)."""
        room = viewer_room if viewer_room is not None else self.room_at(view.eye)
        loose = np.array([k for k, g in enumerate(self.room_of) if not g], int)
        selected = [loose] if len(loose) else []
        if room is None:                                  # outside every room: frustum only
            every = np.arange(len(self.room_of))
            selected = [every[boxes_visible(view, self.box_min, self.box_max, exact=False)]]
            return PortalResult(np.unique(np.concatenate(selected)), None)
        if room not in self.rooms:
            raise ValueError(f"portals: expected viewer_room among {self.rooms}, got {room!r}")
        result = PortalResult(np.zeros(0, int), room)
        window = Rect(0.0, 0.0, float(view.width), float(view.height))

        def render_room(name, rect):
            if name not in result.rendered:
                result.rendered.append(name)
            result.rects.setdefault(name, []).append(rect)
            objs = self.members[name]
            if name == room:
                selected.append(objs[boxes_visible(view, self.box_min[objs], self.box_max[objs], exact=False)])
                return
            for k in objs:
                r = box_rect(view, self.box_min[k], self.box_max[k])
                if r is not None and r.intersect(rect) is not None:
                    selected.append(np.array([k]))

        def visit(name, rect, path):
            render_room(name, rect)
            for portal in self.portals:
                if name not in portal.rooms:
                    continue
                other = portal.rooms[1] if portal.rooms[0] == name else portal.rooms[0]
                if other in path:
                    continue                              # cycle guard
                if not portal.open:
                    result.closed_skipped += 1
                    continue
                result.portals_tested += 1
                if other not in result.considered:
                    result.considered.append(other)
                prect = polygon_rect(view, portal.vertices)
                narrowed = prect.intersect(rect) if prect is not None else None
                if narrowed is None or other not in self.bounds:
                    continue
                room_rect = box_rect(view, *self.bounds[other])
                if room_rect is None or room_rect.intersect(narrowed) is None:
                    continue
                visit(other, narrowed, path | {other})

        visit(room, window, {room})
        result.objects = np.unique(np.concatenate(selected)) if selected else np.zeros(0, int)
        return result
