"""The quadtree of listing 16.2: a :class:`~impl.visibility.octree.SpatialTree` over the x-z
ground plane with the book's named children (west = smaller x, south = smaller z).

Child slot bit 0 is east (x >= xCenter), bit 1 is north (z >= zCenter), so the slots are
``sw, se, nw, ne`` and the near-first order ``o ^ 0, o ^ 1, o ^ 2, o ^ 3`` is exactly the
listing's: e.g. an origin west and south of the centre visits ``sw, se, nw, ne``.
"""
from __future__ import annotations

from .octree import SpatialTree

__all__ = ["Quadtree", "CHILD_NAMES"]

CHILD_NAMES = ("sw", "se", "nw", "ne")


class Quadtree(SpatialTree):
    """A quadtree over x and z (16.4); see :class:`SpatialTree` for the keywords."""

    def __init__(self, box_min, box_max, **kwargs):
        super().__init__(box_min, box_max, axes=(0, 2), **kwargs)

    def named_child_order(self, node: int, org) -> list[str]:
        """The listing's visiting order of ``node``'s children as names (``["sw", "se", ...]``)."""
        slots = {c: s for s, c in enumerate(self.children(node))}
        return [CHILD_NAMES[slots[c]] for c in self.child_order(node, org)]
