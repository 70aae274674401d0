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
    """3.6 exercise 2 (ambiguous): one reading, object->world = rotate 42 deg counter-clockwise
    seen from above (heading -42 deg in the left-handed frame, R_y(-42 deg)) then translate by
    [12, 0, 6]. The book's matrix to 6 decimals (atol 1e-6); points through Matrix4x3."""
    r = transform.rotate_y(math.radians(-42))
    expected = np.array([[0.743145, 0, 0.669131], [0, 1, 0], [-0.669131, 0, 0.743145]])
    assert np.allclose(r, expected, atol=1e-6)
    m = Matrix4x3().setup_local_to_parent(Vector3(12, 0, 6), EulerAngles(math.radians(-42), 0, 0))
    assert list(Vector3() * m) == pytest.approx([12, 0, 6], abs=1e-12)          # the object origin
    for axis, row in zip((Vector3(1, 0, 0), Vector3(0, 0, 1)), (expected[0], expected[2])):
        assert list(axis * m) == pytest.approx((row + [12, 0, 6]).tolist(), abs=1e-6)
    east = Vector3(1, 0, 0) * m - Vector3(12, 0, 6)
    assert east.z > 0          # counter-clockwise from above turns +x (east) toward +z (north)


def test_lamp_example_3_5():
    """3.5: the lamp at (0, 100) on the robot (2D, x right, y up) rotated 45 deg: the point turns
    counter-clockwise to (-70.71, 70.71) in inertial space, on the -x, +y side (the figure's
    "about (-300, 600)" is read at the figure's scale, which the text does not give), while the
    axes turn the opposite way (clockwise); then inertial -> world is the robot's translation
    only, putting the lamp on the positive side of both world axes (the figure's "(1200, 1000)").
    Through the classes: bank +45 deg turns points counter-clockwise as seen from -z."""
    lamp = np.array([0.0, 100.0])
    inertial = lamp @ transform.rotation_2d(math.radians(45))
    np.testing.assert_allclose(inertial, [-50 * math.sqrt(2), 50 * math.sqrt(2)], atol=1e-12)
    axes = transform.rotation_2d(math.radians(-45))          # inertial axes, in object coordinates
    np.testing.assert_allclose([lamp @ axes[0], lamp @ axes[1]], inertial, atol=1e-12)
    robot = Vector3(1270.0, 930.0, 0.0)
    m = Matrix4x3().setup_local_to_parent(robot, EulerAngles(0, 0, math.radians(45)))
    world = Vector3(0, 100, 0) * m
    assert list(world) == pytest.approx([1270 + inertial[0], 930 + inertial[1], 0], abs=1e-9)
    assert world.x > 0 and world.y > 0
    back = world * Matrix4x3().setup_parent_to_local(robot, EulerAngles(0, 0, math.radians(45)))
    assert list(back) == pytest.approx([0, 100, 0], abs=1e-9)


def test_rotation_matrix_directions_are_inverse():
    r = RotationMatrix().setup(EulerAngles(0.3, 0.2, 0.1))
    v = Vector3(1.0, 2.0, 3.0)
    back = r.inertial_to_object(r.object_to_inertial(v))
    assert list(back) == pytest.approx([1.0, 2.0, 3.0], abs=1e-12)
