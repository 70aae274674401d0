"""Chapter 4: vectors as arrays and as displacements (4.4 exercises, test ideas)."""

import itertools

import numpy as np

from impl.math import Vector3


def test_exercise_1b_component_sum():
    a = np.array([13, 8])
    b = np.array([4, 0, 5])
    c = np.array([16, -1, 4, 6])
    # b_y + c_x + a_x + b_z, components x, y, z, w = indices 0..3 (4.1)
    assert b[1] + c[0] + a[0] + b[2] == 34


def test_eq_4_1_component_indexing_erratum():
    # printed c = [5 6 7 8] with c1 = cx = 6 ... c4 = cw = 9; the rule is c_i = component i
    c = np.array([6, 7, 8, 9])
    cx, cy, cz, cw = c
    assert (c[0], c[3]) == (cx, cw) == (6, 9)


def test_displacement_steps_in_any_order():
    steps = [Vector3(1, 0, 0), Vector3(0, -3, 0), Vector3(0, 0, 4)]
    for order in itertools.permutations(steps):
        total = Vector3()
        for s in order:
            total = total + s
        assert total == Vector3(1, -3, 4)
