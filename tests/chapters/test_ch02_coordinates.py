"""Chapter 2: handedness of the 48 axis conventions (2.3.4, exercises 2 and 3)."""

import itertools

import numpy as np

from impl.math import matrix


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
