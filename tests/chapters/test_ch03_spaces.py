"""Chapter 3: object, inertial and world space; local<->parent transforms (3.5, test ideas)."""

import math

import numpy as np
import pytest

from impl.math import EulerAngles, Matrix4x3, RotationMatrix, Vector3, euler, transform


def test_local_to_parent_maps_origin_and_axes():
    pos = Vector3(3.0, -2.0, 7.0)
    e = EulerAngles(0.4, -0.3, 1.2)
    m = Matrix4x3().setup_local_to_parent(pos, e)
    o = Vector3() * m
    assert (o.x, o.y, o.z) == pytest.approx((3.0, -2.0, 7.0), abs=1e-12)
    rows = euler.object_to_inertial_matrix(0.4, -0.3, 1.2)
    for i, axis in enumerate((Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(0, 0, 1))):
        image = axis * m - o            # the object axis, as a direction in the parent space
        assert list(image) == pytest.approx(rows[i].tolist(), abs=1e-12)


def test_local_parent_local_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(20):
        pos = Vector3(*rng.normal(size=3))
        e = EulerAngles(*rng.uniform(-3, 3, size=3))
        to_parent = Matrix4x3().setup_local_to_parent(pos, e)
        to_local = Matrix4x3().setup_parent_to_local(pos, e)
        p = Vector3(*rng.normal(size=3))
        back = (p * to_parent) * to_local
        assert list(back) == pytest.approx(list(p), abs=1e-12)


def test_object_to_world_is_rotate_then_translate():
    # 3.5: object->world = object->inertial (rotation) then inertial->world (translation)
    e = (0.7, 0.2, -0.4)
    t = np.array([12.0, 0.0, 6.0])
    p = np.array([0.0, 100.0, 0.0])
    m = Matrix4x3().setup_local_to_parent(Vector3(*t), EulerAngles(*e))
    expected = p @ euler.object_to_inertial_matrix(*e) + t
    assert list(Vector3(*p) * m) == pytest.approx(expected.tolist(), abs=1e-9)


def test_exercise_2_one_reading():
    # exercise 6 of 3.6 (ambiguous): counter-clockwise 42 deg seen from above = -42 deg in LH
    r = transform.rotate_y(math.radians(-42))
    expected = [[0.743145, 0, 0.669131], [0, 1, 0], [-0.669131, 0, 0.743145]]
    assert np.allclose(r, expected, atol=1e-6)
    # a point at the object origin ends at the translation [12, 0, 6]
    assert np.allclose(np.zeros(3) @ r + [12, 0, 6], [12, 0, 6])


def test_rotation_matrix_directions_are_inverse():
    r = RotationMatrix().setup(EulerAngles(0.3, 0.2, 0.1))
    v = Vector3(1.0, 2.0, 3.0)
    back = r.inertial_to_object(r.object_to_inertial(v))
    assert list(back) == pytest.approx([1.0, 2.0, 3.0], abs=1e-12)
