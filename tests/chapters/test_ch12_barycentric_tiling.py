"""Fig. 12.20, the barycentric tiling: the affine form of eq. 12.24 used by the renderer's
pattern, the colour of each kind of cell, and the rendered fixture ch12_barycentric_tiling."""
from pathlib import Path

import numpy as np
import pytest

from impl.geometry import barycentric_3d, from_barycentric
from impl.render import render
from impl.render.camera import world_to_clip
from impl.render.pattern import BARYCENTRIC_COLOURS, barycentric_affine, pattern_rgb
from impl.render.screen import clip_to_screen
from impl.scene import load_scene

FIXTURE = Path(__file__).resolve().parents[1] / "scenes" / "ch12_barycentric_tiling.toml"
RNG = np.random.default_rng(1220)
TRIANGLE = np.array([[-1.0, 0.5, -0.6], [-0.2, 0.1, 1.0], [1.2, -0.3, -0.4]])


def colour_at(point, triangle=TRIANGLE):
    out = np.zeros(4)
    pattern_rgb(barycentric_affine(triangle)[None], 0, *point, BARYCENTRIC_COLOURS, out)
    return out[:3]


def test_affine_map_equals_eq_12_24_on_and_off_the_plane():
    """[p, 1] @ A reproduces barycentric_3d (which projects off-plane points onto the plane);
    both are affine in p, so only rounding separates them (1e-12 at |p| ~ 10)."""
    a = barycentric_affine(TRIANGLE)
    p = RNG.normal(size=(500, 3)) * 10
    expected, ok = barycentric_3d(p, *TRIANGLE)
    assert ok.all()
    np.testing.assert_allclose(np.c_[p, np.ones(len(p))] @ a, expected, atol=1e-12)


def test_degenerate_triangle_is_refused():
    with pytest.raises(ValueError, match="non-zero area"):
        barycentric_affine(np.array([[0.0, 0, 0], [1, 1, 1], [2, 2, 2]]))


# (barycentric coordinates of a cell's centroid, sign code, parity): the triangle itself, a
# vertex region, an edge region, and copies upright and turned by 180 degrees in each
CELLS = [
    ((1 / 3, 1 / 3, 1 / 3), 7, 0),            # the triangle (+, +, +): white
    ((4 / 3, -2 / 3, 1 / 3), 5, 0),           # an upright copy in the (+, -, +) edge region
    ((2 / 3, 2 / 3, -1 / 3), 6, 1),           # turned copy across edge v1 v2: (+, +, -)
    ((-1 / 3, 2 / 3, 2 / 3), 3, 1),           # turned copy across edge v2 v3: (-, +, +)
    ((7 / 3, -2 / 3, -2 / 3), 4, 0),          # beyond vertex v1: (+, -, -)
    ((-2 / 3, 7 / 3, -2 / 3), 2, 0),          # beyond vertex v2: (-, +, -)
    ((-1 / 3, -1 / 3, 5 / 3), 1, 1),          # beyond vertex v3, turned: (-, -, +)
]


@pytest.mark.parametrize("b, code, parity", CELLS)
def test_each_kind_of_cell_gets_its_colour(b, code, parity):
    point = from_barycentric(np.array(b), *TRIANGLE)
    np.testing.assert_array_equal(colour_at(point), BARYCENTRIC_COLOURS[parity, code])
    # a point lifted off the plane along the normal is projected back: same cell
    n = np.cross(TRIANGLE[1] - TRIANGLE[0], TRIANGLE[2] - TRIANGLE[0])
    np.testing.assert_array_equal(colour_at(point + 3.0 * n), BARYCENTRIC_COLOURS[parity, code])


def test_turned_copies_are_darker_and_the_all_negative_code_is_unused():
    np.testing.assert_allclose(BARYCENTRIC_COLOURS[1], 0.6 * BARYCENTRIC_COLOURS[0])
    assert len({tuple(c) for c in BARYCENTRIC_COLOURS[0, 1:]}) == 7   # seven distinct regions


def test_rendered_fixture_shows_the_cells_where_the_book_puts_them():
    """Project cell centroids of the fixture's triangle to pixels and read the render there
    (cells near the triangle cover tens of pixels, so a pixel centre within half a pixel of
    the projected centroid is inside the same cell; colours are exact: ambient 1, m_diff 1)."""
    scene = load_scene(FIXTURE)
    tri = scene.objects[0].material.pattern.triangle
    image = render(scene).color
    h, w = image.shape[:2]
    _, _, m = world_to_clip(scene.camera, w, h)
    checked = 0
    for i in range(-2, 3):
        for j in range(-2, 3):
            for base, parity in (((1 / 3, 1 / 3, 1 / 3), 0), ((2 / 3, 2 / 3, -1 / 3), 1)):
                b = np.array([base[0] + i, base[1] + j, base[2] - i - j])
                p = from_barycentric(b, *tri)
                x, y, _ = clip_to_screen(np.append(p, 1.0) @ m, w, h)
                if not (0 <= x < w and 0 <= y < h):
                    continue
                code = int((b >= 0) @ np.array([4, 2, 1]))
                np.testing.assert_allclose(image[int(y), int(x)], BARYCENTRIC_COLOURS[parity, code],
                                           atol=1e-6, err_msg=f"cell with centroid b = {b}")
                checked += 1
    assert checked >= 30
