"""``render_scene(scene)``: render a fixture as it asks, honouring its ``[visibility]`` table.

The chapter 15 pipeline (:func:`impl.render.render`) draws exactly the objects it is given; this
driver, one layer above it, first asks :func:`impl.visibility.select_objects` which objects a
frame must submit when the fixture has a ``[visibility]`` table (16.1-16.6), renders those and
records the selection's statistics in ``result.stats["visibility"]``. Culling never changes the
image: the result equals ``render(scene)`` pixel for pixel. ``python -m impl render`` and the
golden harness's default renderer use this function.
"""
from __future__ import annotations

import dataclasses
import numbers

from impl.render import RenderResult, render
from impl.scene.limits import MAX_SSAA

__all__ = ["render_scene"]


def select_objects(scene):
    """:func:`impl.visibility.select.select_objects`, imported on first use: the structures of
    16.2-16.6 are loaded only for a fixture with a ``[visibility]`` table."""
    from .select import select_objects as select

    return select(scene)


def _drawn_as(scene, ssaa):
    """``scene`` with the sample grid the frame is drawn on (an occlusion query must see the
    samples the render uses); a bad ``ssaa`` is left for ``render`` to refuse."""
    valid = isinstance(ssaa, numbers.Integral) and 1 <= ssaa <= MAX_SSAA
    if not valid or ssaa == scene.image.ssaa:
        return scene
    return dataclasses.replace(scene, image=dataclasses.replace(scene.image, ssaa=int(ssaa)))


def render_scene(scene, *, ssaa: int | None = None, gbuffer: bool = True,
                 threads: int | None = None) -> RenderResult:
    """Render ``scene`` with :func:`impl.render.render`, submitting only the objects its
    ``[visibility]`` method selects (every object when it has none); ``ssaa``, ``gbuffer`` and
    ``threads`` as for ``render``."""
    if not scene.visibility.get("method"):
        return render(scene, ssaa=ssaa, gbuffer=gbuffer, threads=threads)
    selection = select_objects(_drawn_as(scene, ssaa))
    result = render(scene, ssaa=ssaa, objects=selection.indices, gbuffer=gbuffer, threads=threads)
    result.stats = {"visibility": selection.stats, **result.stats}
    return result
