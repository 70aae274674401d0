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
    """Eq. 4.1 prints c = [5 6 7 8] next to c1 = cx = 6 ... c4 = cw = 9: the printed vector and
    its listed components disagree. Under the rule c_i = component i (1-based), x, y, z, w the
    1st to 4th, the listed components belong to c = [6 7 8 9]: the printed vector gives 5..8."""
    listed = {"x": 6, "y": 7, "z": 8, "w": 9}                    # c1 = cx = 6 ... c4 = cw = 9
    printed = [5, 6, 7, 8]
    names = ("x", "y", "z", "w")                                 # 4.1: the 4th component is w
    assert [printed[i] for i in range(4)] != [listed[n] for n in names]     # the erratum
    c = [listed[n] for n in names]
    assert c == [6, 7, 8, 9]
    v = Vector3.from_array(np.array(c[:3]))                     # Vector3 names the first three
    assert (v.x, v.y, v.z) == (listed["x"], listed["y"], listed["z"])
    assert list(v) == c[:3] and v.to_array().tolist() == c[:3]
    p = Vector3.from_array(printed[:3])
    assert (p.x, p.y, p.z) == (5, 6, 7) != (listed["x"], listed["y"], listed["z"])


def test_displacement_steps_in_any_order():
    steps = [Vector3(1, 0, 0), Vector3(0, -3, 0), Vector3(0, 0, 4)]
    for order in itertools.permutations(steps):
        total = Vector3()
        for s in order:
            total = total + s
        assert total == Vector3(1, -3, 4)
