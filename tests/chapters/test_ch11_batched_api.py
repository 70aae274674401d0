"""The batched API contract across chapters 5-11: every function keeps float32 as float32 and
broadcasts leading shapes (the classes of chapter 11 wrap these conventions)."""

import numpy as np
import pytest

from impl.math import euler as E
from impl.math import mathutil as MU
from impl.math import matrix as M
from impl.math import homogeneous as H
from impl.math import quaternion as Q
from impl.math import transform as T
from impl.math import vector as V

f = np.float32
v = np.ones((2, 3), f) / np.sqrt(f(3))
m = np.tile(np.eye(3, dtype=f), (2, 1, 1)) * f(2)
q = np.tile(np.array([1, 0, 0, 0], f), (2, 1))
t = f(0.3)

CALLS = {
    "vector.negate": lambda: V.negate(v), "vector.magnitude": lambda: V.magnitude(v),
    "vector.scale": lambda: V.scale(v, 2.0), "vector.divide": lambda: V.divide(v, 2.0),
    "vector.normalize": lambda: V.normalize(v), "vector.distance": lambda: V.distance(v, v),
    "vector.angle_between": lambda: V.angle_between(v, v + 1), "vector.project_parallel": lambda: V.project_parallel(v, v),
    "vector.project_perpendicular": lambda: V.project_perpendicular(v, v), "vector.cross": lambda: V.cross(v, v),
    "vector.triple_product": lambda: V.triple_product(v, v, v),
    "matrix.determinant": lambda: M.determinant(m), "matrix.determinant_4x4": lambda: M.determinant(np.eye(4, dtype=f)),
    "matrix.inverse": lambda: M.inverse(m), "matrix.adjoint": lambda: M.adjoint(m),
    "matrix.gram_schmidt": lambda: M.gram_schmidt(m), "matrix.orthogonalize": lambda: M.orthogonalize(m),
    "transform.rotate_x": lambda: T.rotate_x(t), "transform.rotate_axis": lambda: T.rotate_axis(v, 0.3),
    "transform.rotate_vector_axis": lambda: T.rotate_vector_axis(v, v, 0.3), "transform.scale": lambda: T.scale(v),
    "transform.scale_along": lambda: T.scale_along(v, 2.0), "transform.scale_vector_along": lambda: T.scale_vector_along(v, v, 2.0),
    "transform.project_plane": lambda: T.project_plane(v), "transform.reflect": lambda: T.reflect(v),
    "transform.shear_xy": lambda: T.shear_xy(t, t), "transform.rotation_2d": lambda: T.rotation_2d(t),
    "transform.shear_x_2d": lambda: T.shear_x_2d(t), "transform.compose": lambda: T.compose(m, m),
    "homogeneous.translation": lambda: H.translation(v), "homogeneous.from_linear": lambda: H.from_linear(m, v),
    "homogeneous.transform_points": lambda: H.transform_points(v, H.translation(v)),
    "homogeneous.transform_directions": lambda: H.transform_directions(v, H.translation(v)),
    "homogeneous.about_point": lambda: H.about_point(m, v), "homogeneous.perspective_projection": lambda: H.perspective_projection(f(2)),
    "homogeneous.project_points": lambda: H.project_points(v, f(2)),
    "homogeneous.affine_inverse": lambda: H.affine_inverse(H.from_linear(m, v)),
    "quaternion.negate": lambda: Q.negate(q), "quaternion.magnitude": lambda: Q.magnitude(q),
    "quaternion.normalize": lambda: Q.normalize(q), "quaternion.conjugate": lambda: Q.conjugate(q),
    "quaternion.inverse": lambda: Q.inverse(q), "quaternion.difference": lambda: Q.difference(q, q),
    "quaternion.dot": lambda: Q.dot(q, q), "quaternion.scale": lambda: Q.scale(q, 2.0), "quaternion.log": lambda: Q.log(q),
    "quaternion.exp": lambda: Q.exp(q), "quaternion.pow": lambda: Q.pow(q, 0.5),
    "quaternion.from_axis_angle": lambda: Q.from_axis_angle(v, 0.3), "quaternion.from_rotate_about": lambda: Q.from_rotate_about(0, t),
    "quaternion.rotation_angle": lambda: Q.rotation_angle(q), "quaternion.rotation_axis": lambda: Q.rotation_axis(q),
    "quaternion.angle_between": lambda: Q.angle_between(q, q),
    "quaternion.squad_control_points": lambda: Q.squad_control_points(np.stack([q[0]] * 3)),
    "quaternion.squad": lambda: Q.squad(q, q, q, q, t), "quaternion.align_hemispheres": lambda: Q.align_hemispheres(q),
    "euler.inertial_to_object_matrix": lambda: E.inertial_to_object_matrix(v),
    "euler.object_to_inertial_quaternion": lambda: E.object_to_inertial_quaternion(v),
    "euler.from_inertial_to_object_quaternion": lambda: E.from_inertial_to_object_quaternion(q),
    "euler.interpolate": lambda: E.interpolate(v, v, t),
    "mathutil.wrap_pi": lambda: MU.wrap_pi(t), "mathutil.wrap_canonical": lambda: MU.wrap_canonical(v),
    "mathutil.safe_acos": lambda: MU.safe_acos(v),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_float32_stays_float32(name):
    out = CALLS[name]()
    assert out.dtype == np.float32 and np.all(np.isfinite(out))


def test_broadcasting_of_leading_shapes():
    rng = np.random.default_rng(0)
    a = Q.normalize(rng.normal(size=(4, 1, 4)))
    b = Q.normalize(rng.normal(size=(5, 4)))
    prod = Q.book_product(a, b)
    assert prod.shape == (4, 5, 4)
    assert np.allclose(prod[2, 3], Q.book_product(a[2, 0], b[3]))
    vec = rng.normal(size=(6, 1, 1, 3))
    assert Q.rotate(a, vec).shape == (6, 4, 1, 3)
    assert Q.slerp(a, b, np.linspace(0, 1, 5)).shape == (4, 5, 4)
    assert E.object_to_inertial_matrix(rng.normal(size=(2, 1)), rng.normal(size=7), 0.3).shape == (2, 7, 3, 3)
    assert T.rotate_axis(V.normalize(rng.normal(size=(3, 3))), np.zeros((2, 1))).shape == (2, 3, 3, 3)
    assert M.inverse(np.eye(3) + 0.1 * rng.normal(size=(2, 5, 3, 3))).shape == (2, 5, 3, 3)
