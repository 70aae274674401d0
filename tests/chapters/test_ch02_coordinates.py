"""Chapter 2: the 8 2D axis orientations (2.2), handedness of the 48 3D axis conventions
(2.3.4, exercises 2 and 3), fig. 2.14's clockwise cycles. Exact (entries 0 and +-1)."""

import itertools

import numpy as np
import pytest

from impl.math import handedness, matrix, transform


def _frames():
    """All 48 signed permutation matrices: rows = where +x, +y, +z point in the book's frame."""
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            m = np.zeros((3, 3))
            for row, (col, s) in enumerate(zip(perm, signs)):
                m[row, col] = s
            out.append(m)
    return np.array(out)


def test_48_conventions_split_24_left_24_right():
    dets = matrix.determinant(_frames())
    assert len(dets) == 48
    assert np.sum(dets == 1) == 24 and np.sum(dets == -1) == 24


def test_book_frame_is_left_handed():
    # det +1 = same handedness as the book's left-handed frame (exercise 2's rule)
    assert matrix.determinant(np.eye(3)) == 1


def test_negating_axes_and_swapping():
    m = np.eye(3)
    one = m * np.array([[-1], [1], [1]])
    two = m * np.array([[-1], [-1], [1]])
    swap = m[[1, 0, 2]]
    assert matrix.determinant(one) == -1      # negating one axis flips handedness
    assert matrix.determinant(two) == 1       # negating two keeps it
    assert matrix.determinant(swap) == -1     # swapping two axes flips it


def test_3ds_max_frame_is_right_handed():
    # exercise 3: +x right, +y forward, +z up -> rows (1,0,0), (0,0,1), (0,1,0) in (right, up, forward)
    m = np.array([[1, 0, 0], [0, 0, 1], [0, 1, 0]], dtype=float)
    assert matrix.determinant(m) == -1


def test_eight_2d_axis_orientations_four_rotations_four_flips():
    """2.2, fig. 2.7: 8 distinct orientations; rotations keep the standard handedness, flips
    mirror it; each is recognised and brought back to the standard form."""
    orientations = handedness.axis_orientations_2d()
    frames = [m for _, _, m in orientations]
    assert len({m.tobytes() for m in frames}) == 8
    for kind, k, m in orientations:
        assert handedness.handedness(m) == ("standard" if kind == "rotation" else "flipped")
        assert handedness.to_standard_form_2d(m) == (kind, k)
        # rotating it back by k quarter turns (and mirroring first for a flip) gives the standard form
        back = m @ transform.rotation_2d(-k * np.pi / 2)
        if kind == "flip":
            back = np.diag([-1.0, 1.0]) @ back
        np.testing.assert_allclose(back, np.eye(2), atol=1e-15)
    # screen space (+x right, +y down, fig. 2.6) is a flip
    assert handedness.to_standard_form_2d([[1, 0], [0, -1]])[0] == "flip"
    with pytest.raises(ValueError, match="perpendicular"):
        handedness.to_standard_form_2d([[1, 1], [0, 1]])


def test_handedness_classifier_3d():
    frames = _frames()
    labels = [handedness.handedness(m) for m in frames]
    assert labels.count("left") == 24 and labels.count("right") == 24
    assert handedness.handedness(np.eye(3)) == "left"                        # the book's frame
    assert handedness.handedness([[1, 0, 0], [0, 0, 1], [0, 1, 0]]) == "right"   # 3ds Max (ex. 3)
    # any basis, not only signed permutations: a sheared, scaled frame keeps its handedness
    assert handedness.handedness([[2, 0.3, 0], [0.1, 1, 0.2], [0, 0.4, 3]]) == "left"
    assert handedness.handedness([[2, 0.3, 0], [0.1, 1, 0.2], [0, 0.4, -3]]) == "right"
    with pytest.raises(ValueError, match="dependent"):
        handedness.handedness([[1, 0, 0], [0, 1, 0], [1, 1, 0]])


@pytest.mark.parametrize("axis, left, right", [
    (0, "+y +z -y -z +y", "+y -z -y +z +y"),
    (1, "+x -z -x +z +x", "+x +z -x -z +x"),
    (2, "+x +y -x -y +x", "+x -y -x +y +x"),
])
def test_fig_2_14_clockwise_rotation_both_columns(axis, left, right):
    """Fig. 2.14: clockwise looking from +axis toward the origin, in the book's left-handed frame
    and in the right-handed one with +z toward the viewer (rows (1,0,0), (0,1,0), (0,0,-1))."""
    assert " ".join(handedness.clockwise_cycle(np.eye(3), axis)) == left
    assert " ".join(handedness.clockwise_cycle(np.diag([1.0, 1.0, -1.0]), axis)) == right
