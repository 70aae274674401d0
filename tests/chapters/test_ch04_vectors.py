"""Chapter 4: vectors as arrays and as displacements (4.4 exercises, test ideas)."""

import itertools

import numpy as np

from impl.math import Vector3


def test_exercise_1b_component_sum():
    a = np.array([13, 8])
    b = Vector3.from_array([4, 0, 5])
    c = np.array([16, -1, 4, 6])
    # b_y + c_x + a_x + b_z, components x, y, z, w = indices 0..3 (4.1); b through Vector3's names
    assert b.y + c[0] + a[0] + b.z == 34


def test_eq_4_1_component_indexing_erratum():
    # printed c = [5 6 7 8] with c1 = cx = 6 ... c4 = cw = 9; the rule is c_i = component i,
    # so x, y, z are components 1, 2, 3 (0-based 0, 1, 2) in Vector3 and in its array form
    v = Vector3.from_array(np.array([6, 7, 8]))
    assert (v.x, v.y, v.z) == (6, 7, 8)
    assert list(v) == [6, 7, 8] and v.to_array().tolist() == [6, 7, 8]


def test_displacement_steps_in_any_order():
    steps = [Vector3(1, 0, 0), Vector3(0, -3, 0), Vector3(0, 0, 4)]
    for order in itertools.permutations(steps):
        total = Vector3()
        for s in order:
            total = total + s
        assert total == Vector3(1, -3, 4)
