"""14.1.5-14.1.6: triangle strips (parity, degenerate joins, skip flags) and fans."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from impl.mesh.generators import GENERATORS, cone, plane
from impl.mesh.normals import face_normals
from impl.mesh.strips import (fan_to_triangles, join_strips, strip_to_triangles, strip_triangles_all,
                              triangles_to_fan, triangles_to_strip, triangles_to_strips)


def oriented_set(triangles):
    """Triangles as a set of vertex cycles, each rotated to start at its smallest index."""
    out = set()
    for t in np.asarray(triangles).tolist():
        k = t.index(min(t))
        out.add(tuple(t[k:] + t[:k]))
    return out


def zigzag(n):
    """Strip vertices 0..n-1 laid out bottom/top so that triangle 0 is clockwise seen from -z."""
    k = np.arange(n)
    return np.stack([k * 0.5, k % 2, np.zeros(n)], 1).astype(float)


def test_strip_1_to_8_gives_6_triangles_all_clockwise_after_flipping_the_even_ones():
    strip = np.arange(1, 9)
    raw = strip_triangles_all(strip)
    assert raw.tolist() == [[1, 2, 3], [3, 2, 4], [3, 4, 5], [5, 4, 6], [5, 6, 7], [7, 6, 8]]
    normals = face_normals(np.vstack([[0, 0, 0], zigzag(8)]), strip_to_triangles(strip))
    np.testing.assert_allclose(normals, np.tile([0, 0, -1], (6, 1)))
    # without the swap every second triangle would face the other way
    unflipped = np.stack([strip[:-2], strip[1:-1], strip[2:]], 1)
    assert (face_normals(np.vstack([[0, 0, 0], zigzag(8)]), unflipped)[:, 2] > 0).sum() == 3


FIG_14_5 = [1, 2, 3, 4, 5, 6, 7, 7, 8, 8, 9, 10, 11, 12, 13]


def test_fig_14_5_joined_strip_has_13_triangles_4_degenerate_9_drawn():
    raw = strip_triangles_all(FIG_14_5)
    assert len(raw) == 13
    degenerate = [tuple(sorted(t)) for t in raw.tolist() if len(set(t)) < 3]
    assert sorted(degenerate) == [(6, 7, 7), (7, 7, 8), (7, 8, 8), (8, 8, 9)]
    drawn = strip_to_triangles(FIG_14_5)
    assert len(drawn) == 9
    assert [8, 9, 10] not in drawn.tolist() and [9, 8, 10] in drawn.tolist()   # (8,9,10) is CCW-listed
    # the drawn set equals the two strips drawn separately (the second on the odd parity)
    separate = oriented_set(strip_to_triangles(range(1, 8))) | oriented_set(strip_to_triangles(range(8, 14), parity=1))
    assert oriented_set(drawn) == separate


def test_fig_14_6_skip_flags_draw_the_same_9_triangles():
    strip = np.arange(1, 14)
    skip = np.isin(strip, [8, 9])
    drawn = strip_to_triangles(strip, skip=skip)
    assert len(drawn) == 9
    assert oriented_set(drawn) == oriented_set(strip_to_triangles(FIG_14_5))


def test_erratum_fig_14_6_row_8_is_ccw_by_position():
    # Printed: row 8 (triangle 6,7,8) marked CW. By strict alternation it is the 6th
    # triangle (odd 0-based position), i.e. listed counter-clockwise and emitted flipped.
    raw = strip_triangles_all(np.arange(1, 14))
    assert raw[5].tolist() == [7, 6, 8]
    assert raw[4].tolist() == [5, 6, 7]


def test_join_keeps_each_strip_orientation_with_4_or_5_degenerates():
    for first in (list(range(0, 6)), list(range(0, 7))):       # even / odd length first strip
        second = [20, 21, 22, 23]
        joined = join_strips([first, second])
        degenerates = len(strip_triangles_all(joined)) - len(strip_to_triangles(joined))
        assert degenerates == (4 if len(first) % 2 == 0 else 5)
        assert oriented_set(strip_to_triangles(joined)) == oriented_set(strip_to_triangles(first)) | oriented_set(
            strip_to_triangles(second))


@pytest.mark.parametrize("name", ["plane", "sphere", "torus", "teapot", "box"])
def test_strips_produce_the_same_oriented_triangles_as_the_list(name):
    mesh = GENERATORS[name](**({"segments": (6, 4)} if name == "plane" else {}))
    strip = triangles_to_strip(mesh.indices)
    assert oriented_set(strip_to_triangles(strip)) == oriented_set(mesh.indices)
    assert len(strip_to_triangles(strip)) == mesh.triangle_count


def test_a_strip_set_sends_t_plus_2s_vertices():
    mesh = plane(segments=(8, 8))
    strips = triangles_to_strips(mesh.indices)
    assert sum(len(s) for s in strips) == mesh.triangle_count + 2 * len(strips)
    assert len(strips) <= 16                      # long strips on a grid, not one per triangle


def test_fan_n_faces_from_n_plus_2_vertices_and_back():
    fan = [7, 1, 2, 3, 4, 5]
    triangles = fan_to_triangles(fan)
    assert triangles.tolist() == [[7, 1, 2], [7, 2, 3], [7, 3, 4], [7, 4, 5]]
    assert triangles_to_fan(triangles[::-1]).tolist() == fan
    rotated = np.roll(triangles, 1, axis=1)       # same oriented triangles, other starting corner
    assert triangles_to_fan(rotated).tolist() == fan


def test_cone_base_is_a_closed_fan():
    mesh = cone(segments=8)
    base = mesh.indices[-8:]
    fan = triangles_to_fan(base)
    assert len(fan) == 8 + 2 and fan[1] == fan[-1]
    assert oriented_set(fan_to_triangles(fan)) == oriented_set(base)


def test_triangles_without_a_common_vertex_are_not_a_fan():
    with pytest.raises(ValueError, match="sharing one vertex"):
        triangles_to_fan([[0, 1, 2], [3, 4, 5]])
    with pytest.raises(ValueError, match="consecutive fan"):
        triangles_to_fan([[0, 1, 2], [0, 3, 4]])


def test_bad_strip_input_raises():
    with pytest.raises(ValueError, match="1-D"):
        strip_to_triangles([[1, 2, 3]])
    with pytest.raises(ValueError, match="one flag per strip vertex"):
        strip_to_triangles([1, 2, 3, 4], skip=[True])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 6), min_size=0, max_size=30))
def test_strip_decoding_never_emits_degenerate_triangles(strip):
    drawn = strip_to_triangles(np.array(strip, dtype=np.int64))
    assert len(drawn) <= max(len(strip) - 2, 0)
    assert all(len(set(t)) == 3 for t in drawn.tolist())
    # re-stripping what was drawn gives back the same oriented triangles
    assert oriented_set(strip_to_triangles(triangles_to_strip(drawn))) == oriented_set(drawn)
