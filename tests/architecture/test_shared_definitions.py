"""The shared definitions of impl/scene/results.py are what both sides produce: impl's render
result and reference's golden layout use exactly those G-buffer channels, dtypes, background
values and stats keys (docs/ARCHITECTURE.md, "The shared definitions")."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from impl.render import render
from impl.scene import load_scene
from impl.scene.results import GBUFFER_CHANNELS, RENDER_STATS, RENDER_TIMINGS
from impl.visibility import render_scene
from reference.goldens import GBUFFER_LAYOUT, channels_to_gbuffer, gbuffer_to_channels

SCENES = Path(__file__).resolve().parents[1] / "scenes"


def test_impl_render_result_follows_the_definition():
    scene = load_scene(SCENES / "ch15_teapot_phong.toml")
    result = render(scene, ssaa=2)
    h, w = scene.image.height, scene.image.width
    assert list(result.gbuffer) == list(GBUFFER_CHANNELS)
    for name, ch in GBUFFER_CHANNELS.items():
        a = result.gbuffer[name]
        assert a.shape == ch.shape(h, w) and a.dtype == ch.dtype, name
        background = a[result.gbuffer["object_id"] == 0]
        assert background.size and np.all(background == ch.background), name
    assert set(result.stats) == set(RENDER_STATS) - {"visibility"}
    assert tuple(result.stats["timings_ms"]) == RENDER_TIMINGS


def test_visibility_stats_only_for_a_visibility_fixture():
    scene = load_scene(SCENES / "ch16_grid_city.toml")
    assert set(render_scene(scene).stats) == set(RENDER_STATS)


def test_golden_layout_stores_every_channel_with_its_dtype():
    assert list(GBUFFER_LAYOUT) == list(GBUFFER_CHANNELS)
    gb = {name: np.zeros(ch.shape(2, 3), ch.dtype) for name, ch in GBUFFER_CHANNELS.items()}
    back = channels_to_gbuffer(gbuffer_to_channels(gb))
    assert {k: (v.shape, v.dtype) for k, v in back.items()} == {k: (v.shape, v.dtype) for k, v in gb.items()}
