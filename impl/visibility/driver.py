"""``render_scene(scene)``: render a fixture as it asks, honouring its ``[visibility]`` table.

The chapter 15 pipeline (:func:`impl.render.render`) draws exactly the objects it is given; this
driver, one layer above it, first asks :func:`impl.visibility.select_objects` which objects a
frame must submit when the fixture has a ``[visibility]`` table (16.1-16.6), renders those and
records the selection's statistics in ``result.stats["visibility"]``. Culling never changes the
image: the result equals ``render(scene)`` pixel for pixel. ``python -m impl render`` and the
golden harness's default renderer use this function.
"""
from __future__ import annotations

from impl.render import RenderResult, render

from .select import select_objects

__all__ = ["render_scene"]


def render_scene(scene, *, ssaa: int | None = None, gbuffer: bool = True,
                 threads: int | None = None) -> RenderResult:
    """Render ``scene`` with :func:`impl.render.render`, submitting only the objects its
    ``[visibility]`` method selects (every object when it has none); ``ssaa``, ``gbuffer`` and
    ``threads`` as for ``render``."""
    if not scene.visibility.get("method"):
        return render(scene, ssaa=ssaa, gbuffer=gbuffer, threads=threads)
    selection = select_objects(scene)
    result = render(scene, ssaa=ssaa, objects=selection.indices, gbuffer=gbuffer, threads=threads)
    result.stats = {"visibility": selection.stats, **result.stats}
    return result
