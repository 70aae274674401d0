"""The ``Matrix4x3`` class (Listings 11.8-11.9): a general affine transform, source->target,
as the 3x3 linear part ``m11 .. m33`` plus the translation row ``tx, ty, tz`` (floats).

``p * M`` (Vector3 on the left) = ``p M3x3 + t``; ``A * B`` applies A, then B. Axis indices of
``setup_rotate``, ``setup_shear`` and ``setup_reflect`` are the book's 1 (x), 2 (y), 3 (z).
Book bugs fixed: ``identity`` sets tz = 0 (the listing sets 1.0), ``from_quaternion`` uses
m13 = 2xz - 2wy (the listing uses w*x). Non-unit axes, bad axis indices and singular inverses
raise ValueError (the C++ asserts). ``Matrix4x3()`` is the identity.
"""

import math

import numpy as np

from .vector_class import Vector3, _new as _vec

__all__ = ["Matrix4x3", "determinant", "inverse", "get_translation",
           "get_position_from_parent_to_local_matrix", "get_position_from_local_to_parent_matrix"]

_NAMES = ("m11", "m12", "m13", "m21", "m22", "m23", "m31", "m32", "m33", "tx", "ty", "tz")
_object_new = object.__new__


def _check_axis_index(axis, name):
    if axis not in (1, 2, 3):
        raise ValueError(f"{name}: axis must be 1 (x), 2 (y) or 3 (z), got {axis!r}")


def _check_unit_sq(n, name):
    """The listings assert |n . n - 1| < 0.01 (the squared length)."""
    sq = n.x * n.x + n.y * n.y + n.z * n.z
    if not abs(sq - 1.0) < 0.01:
        raise ValueError(f"{name}: the axis must be unit length (|n.n - 1| < 0.01), got n.n = "
                         f"{sq:.6g}; normalize it first")


class Matrix4x3:
    """An affine 4x3 matrix (11.5): [x y z 1] [[m11 m12 m13 0] ... [tx ty tz 1]]."""

    __slots__ = _NAMES
    __hash__ = None

    def __init__(self):
        self.identity()

    def __repr__(self):
        return "Matrix4x3(" + ", ".join(f"{n}={getattr(self, n)!r}" for n in _NAMES) + ")"

    def to_matrix4(self, dtype=np.float64):
        """As the 4x4 homogeneous row-vector matrix [[M3x3, 0], [t, 1]] (impl.math.homogeneous)."""
        out = np.zeros((4, 4), dtype=dtype)
        out[:4, :3] = np.array([getattr(self, n) for n in _NAMES]).reshape(4, 3)
        out[3, 3] = 1
        return out

    @classmethod
    def from_matrix4(cls, a):
        """From a 4x4 affine row-vector matrix (its last column is dropped)."""
        a = np.asarray(a, dtype=float)
        if a.shape != (4, 4):
            raise ValueError(f"Matrix4x3.from_matrix4: expected shape (4, 4), got {a.shape}")
        m = _object_new(cls)
        for n, v in zip(_NAMES, a[:, :3].ravel().tolist()):
            setattr(m, n, v)
        return m

    def _set3(self, r):
        (self.m11, self.m12, self.m13, self.m21, self.m22, self.m23,
         self.m31, self.m32, self.m33) = r

    def identity(self):
        """3x3 = I and t = 0 (the listing sets tz = 1.0: a bug)."""
        self._set3((1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
        self.tx = self.ty = self.tz = 0.0
        return self

    def zero_translation(self):
        self.tx = self.ty = self.tz = 0.0
        return self

    def set_translation(self, d):
        """t = d, 3x3 unchanged."""
        self.tx, self.ty, self.tz = float(d.x), float(d.y), float(d.z)
        return self

    def setup_translation(self, d):
        """3x3 = I, t = d."""
        self._set3((1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
        return self.set_translation(d)

    @staticmethod
    def _rotation(orient):
        from .rotation_matrix_class import RotationMatrix

        if isinstance(orient, RotationMatrix):
            return orient
        return RotationMatrix().setup(orient)

    def setup_local_to_parent(self, pos, orient):
        """Local->parent from a position and EulerAngles or RotationMatrix (inertial->object):
        3x3 = R^T, t = pos, so p_parent = p_local R^T + pos."""
        r = self._rotation(orient)
        self._set3((r.m11, r.m21, r.m31, r.m12, r.m22, r.m32, r.m13, r.m23, r.m33))
        return self.set_translation(pos)

    def setup_parent_to_local(self, pos, orient):
        """Parent->local: 3x3 = R, t = -(pos R) (translate by -pos, then rotate)."""
        r = self._rotation(orient)
        self._set3((r.m11, r.m12, r.m13, r.m21, r.m22, r.m23, r.m31, r.m32, r.m33))
        self.tx = -(pos.x * r.m11 + pos.y * r.m21 + pos.z * r.m31)
        self.ty = -(pos.x * r.m12 + pos.y * r.m22 + pos.z * r.m32)
        self.tz = -(pos.x * r.m13 + pos.y * r.m23 + pos.z * r.m33)
        return self

    def setup_rotate(self, axis, theta):
        """Rotation about a cardinal axis 1/2/3 (Eq 8.2-8.4) or a unit Vector3 (Eq 8.5); t = 0."""
        s, c = math.sin(theta), math.cos(theta)
        if isinstance(axis, Vector3):
            _check_unit_sq(axis, "setup_rotate")
            a = 1.0 - c
            x, y, z = axis.x, axis.y, axis.z
            ax, ay, az = a * x, a * y, a * z
            self._set3((ax * x + c, ax * y + z * s, ax * z - y * s,
                        ay * x - z * s, ay * y + c, ay * z + x * s,
                        az * x + y * s, az * y - x * s, az * z + c))
        else:
            _check_axis_index(axis, "setup_rotate")
            if axis == 1:
                self._set3((1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c))
            elif axis == 2:
                self._set3((c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c))
            else:
                self._set3((c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0))
        return self.zero_translation()

    @classmethod
    def from_quaternion(cls, q):
        """Eq 10.23 (rotate by q), t = 0; m13 = 2xz - 2wy (fixed; the listing has 2xz - 2wx)."""
        m = _object_new(cls)
        ww, xx, yy, zz = 2.0 * q.w, 2.0 * q.x, 2.0 * q.y, 2.0 * q.z
        m.m11 = 1.0 - yy * q.y - zz * q.z
        m.m12 = xx * q.y + ww * q.z
        m.m13 = xx * q.z - ww * q.y
        m.m21 = xx * q.y - ww * q.z
        m.m22 = 1.0 - xx * q.x - zz * q.z
        m.m23 = yy * q.z + ww * q.x
        m.m31 = xx * q.z + ww * q.y
        m.m32 = yy * q.z - ww * q.x
        m.m33 = 1.0 - xx * q.x - yy * q.y
        m.tx = m.ty = m.tz = 0.0
        return m

    def setup_scale(self, s):
        """diag(sx, sy, sz) (Eq 8.7), t = 0."""
        self._set3((float(s.x), 0.0, 0.0, 0.0, float(s.y), 0.0, 0.0, 0.0, float(s.z)))
        return self.zero_translation()

    def setup_scale_along_axis(self, axis, k):
        """S(n, k) (Eq 8.9) for a unit Vector3 axis, t = 0."""
        _check_unit_sq(axis, "setup_scale_along_axis")
        a = k - 1.0
        x, y, z = axis.x, axis.y, axis.z
        self._set3((1 + a * x * x, a * x * y, a * x * z, a * x * y, 1 + a * y * y, a * y * z,
                    a * x * z, a * y * z, 1 + a * z * z))
        return self.zero_translation()

    def setup_shear(self, axis, s, t):
        """Shear by the axis-th coordinate: 1: y += s x, z += t x; 2: x += s y, z += t y;
        3: x += s z, y += t z (Eq 8.19); t = 0."""
        _check_axis_index(axis, "setup_shear")
        if axis == 1:
            self._set3((1.0, s, t, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
        elif axis == 2:
            self._set3((1.0, 0.0, 0.0, s, 1.0, t, 0.0, 0.0, 1.0))
        else:
            self._set3((1.0, 0.0, 0.0, 0.0, 1.0, 0.0, s, t, 1.0))
        return self.zero_translation()

    def setup_project(self, n):
        """Orthographic projection onto the plane through the origin perpendicular to the unit
        Vector3 n (Eq 8.16), t = 0."""
        _check_unit_sq(n, "setup_project")
        x, y, z = n.x, n.y, n.z
        self._set3((1 - x * x, -x * y, -x * z, -x * y, 1 - y * y, -y * z, -x * z, -y * z, 1 - z * z))
        return self.zero_translation()

    def setup_reflect(self, axis, k=0.0):
        """Reflect about the plane x = k, y = k or z = k (axis 1/2/3; translation 2k on that
        axis), or about the plane through the origin perpendicular to a unit Vector3 (Eq 8.18)."""
        if isinstance(axis, Vector3):
            _check_unit_sq(axis, "setup_reflect")
            x, y, z = axis.x, axis.y, axis.z
            self._set3((1 - 2 * x * x, -2 * x * y, -2 * x * z, -2 * x * y, 1 - 2 * y * y,
                        -2 * y * z, -2 * x * z, -2 * y * z, 1 - 2 * z * z))
            return self.zero_translation()
        _check_axis_index(axis, "setup_reflect")
        d = [1.0, 1.0, 1.0]
        d[axis - 1] = -1.0
        self._set3((d[0], 0.0, 0.0, 0.0, d[1], 0.0, 0.0, 0.0, d[2]))
        t = [0.0, 0.0, 0.0]
        t[axis - 1] = 2.0 * k
        self.tx, self.ty, self.tz = t
        return self

    def _transform_point(self, p):
        """``p * M`` for a Vector3 point p (called by ``Vector3.__mul__``): p M3x3 + t."""
        x, y, z = p.x, p.y, p.z
        return _vec(x * self.m11 + y * self.m21 + z * self.m31 + self.tx,
                    x * self.m12 + y * self.m22 + z * self.m32 + self.ty,
                    x * self.m13 + y * self.m23 + z * self.m33 + self.tz)

    def __mul__(self, b):
        """``A * B``: apply A, then B: r3x3 = A3x3 B3x3, r.t = A.t B3x3 + B.t."""
        if type(b) is not Matrix4x3:
            return NotImplemented
        a = self
        r = _object_new(Matrix4x3)
        r.m11 = a.m11 * b.m11 + a.m12 * b.m21 + a.m13 * b.m31
        r.m12 = a.m11 * b.m12 + a.m12 * b.m22 + a.m13 * b.m32
        r.m13 = a.m11 * b.m13 + a.m12 * b.m23 + a.m13 * b.m33
        r.m21 = a.m21 * b.m11 + a.m22 * b.m21 + a.m23 * b.m31
        r.m22 = a.m21 * b.m12 + a.m22 * b.m22 + a.m23 * b.m32
        r.m23 = a.m21 * b.m13 + a.m22 * b.m23 + a.m23 * b.m33
        r.m31 = a.m31 * b.m11 + a.m32 * b.m21 + a.m33 * b.m31
        r.m32 = a.m31 * b.m12 + a.m32 * b.m22 + a.m33 * b.m32
        r.m33 = a.m31 * b.m13 + a.m32 * b.m23 + a.m33 * b.m33
        r.tx = a.tx * b.m11 + a.ty * b.m21 + a.tz * b.m31 + b.tx
        r.ty = a.tx * b.m12 + a.ty * b.m22 + a.tz * b.m32 + b.ty
        r.tz = a.tx * b.m13 + a.ty * b.m23 + a.tz * b.m33 + b.tz
        return r

    def __imul__(self, b):
        r = self * b
        if r is NotImplemented:
            return r
        for n in _NAMES:
            setattr(self, n, getattr(r, n))
        return self


def determinant(m):
    """The determinant of the 3x3 part (Eq 9.2)."""
    return (m.m11 * (m.m22 * m.m33 - m.m23 * m.m32) + m.m12 * (m.m23 * m.m31 - m.m21 * m.m33)
            + m.m13 * (m.m21 * m.m32 - m.m22 * m.m31))


def inverse(m):
    """The inverse affine transform: r3x3 = adj / det (Eq 9.7), r.t = -(t r3x3). ValueError if
    the 3x3 part is singular (|det| <= 3 eps times the product of its row lengths)."""
    det = determinant(m)
    rows = (math.sqrt(m.m11 ** 2 + m.m12 ** 2 + m.m13 ** 2) * math.sqrt(m.m21 ** 2 + m.m22 ** 2 + m.m23 ** 2)
            * math.sqrt(m.m31 ** 2 + m.m32 ** 2 + m.m33 ** 2))
    if not abs(det) > 3 * 2.220446049250313e-16 * rows:
        raise ValueError(f"inverse: the 3x3 part is singular (determinant {det:.3g}); "
                         f"a projection has no inverse")
    k = 1.0 / det
    r = _object_new(Matrix4x3)
    r.m11 = (m.m22 * m.m33 - m.m23 * m.m32) * k
    r.m12 = (m.m13 * m.m32 - m.m12 * m.m33) * k
    r.m13 = (m.m12 * m.m23 - m.m13 * m.m22) * k
    r.m21 = (m.m23 * m.m31 - m.m21 * m.m33) * k
    r.m22 = (m.m11 * m.m33 - m.m13 * m.m31) * k
    r.m23 = (m.m13 * m.m21 - m.m11 * m.m23) * k
    r.m31 = (m.m21 * m.m32 - m.m22 * m.m31) * k
    r.m32 = (m.m12 * m.m31 - m.m11 * m.m32) * k
    r.m33 = (m.m11 * m.m22 - m.m12 * m.m21) * k
    r.tx = -(m.tx * r.m11 + m.ty * r.m21 + m.tz * r.m31)
    r.ty = -(m.tx * r.m12 + m.ty * r.m22 + m.tz * r.m32)
    r.tz = -(m.tx * r.m13 + m.ty * r.m23 + m.tz * r.m33)
    return r


def get_translation(m):
    """(tx, ty, tz) as a Vector3."""
    return _vec(m.tx, m.ty, m.tz)


def get_position_from_parent_to_local_matrix(m):
    """The local origin in parent space from a rigid parent->local matrix: -(t M3x3^T)."""
    return _vec(-(m.tx * m.m11 + m.ty * m.m12 + m.tz * m.m13),
                -(m.tx * m.m21 + m.ty * m.m22 + m.tz * m.m23),
                -(m.tx * m.m31 + m.ty * m.m32 + m.tz * m.m33))


def get_position_from_local_to_parent_matrix(m):
    """The local origin in parent space from a local->parent matrix: t."""
    return _vec(m.tx, m.ty, m.tz)
