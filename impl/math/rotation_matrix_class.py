"""The ``RotationMatrix`` class (Listings 11.6-11.7): an orthogonal 3x3 that stores the
inertial->object rotation (``m11 .. m33``, floats). The direction of use is picked per call:
``inertial_to_object(v) = v M`` and ``object_to_inertial(v) = v M^T``. ``RotationMatrix()`` is
the identity (the C++ leaves it uninitialized). There is deliberately no inverse or product.
"""

import math

import numpy as np

from .vector_class import _new as _vec

__all__ = ["RotationMatrix"]

_NAMES = ("m11", "m12", "m13", "m21", "m22", "m23", "m31", "m32", "m33")


class RotationMatrix:
    """Inertial->object rotation matrix (11.4)."""

    __slots__ = _NAMES
    __hash__ = None

    def __init__(self):
        self.identity()

    def identity(self):
        """Set to I."""
        self.m11, self.m12, self.m13 = 1.0, 0.0, 0.0
        self.m21, self.m22, self.m23 = 0.0, 1.0, 0.0
        self.m31, self.m32, self.m33 = 0.0, 0.0, 1.0
        return self

    def __repr__(self):
        return "RotationMatrix(" + ", ".join(f"{n}={getattr(self, n)!r}" for n in _NAMES) + ")"

    def to_array(self, dtype=np.float64):
        """The 3x3 as a numpy array (row vectors: v_object = v_inertial @ a)."""
        return np.array([getattr(self, n) for n in _NAMES], dtype=dtype).reshape(3, 3)

    @classmethod
    def from_array(cls, a):
        a = np.asarray(a, dtype=float)
        if a.shape != (3, 3):
            raise ValueError(f"RotationMatrix.from_array: expected shape (3, 3), got {a.shape}")
        r = cls.__new__(cls)
        for n, v in zip(_NAMES, a.ravel().tolist()):
            setattr(r, n, v)
        return r

    def setup(self, e):
        """Eq 10.21 (M_inertial->object) from EulerAngles e (full angles). Returns self."""
        sh, ch = math.sin(e.heading), math.cos(e.heading)
        sp, cp = math.sin(e.pitch), math.cos(e.pitch)
        sb, cb = math.sin(e.bank), math.cos(e.bank)
        self.m11 = ch * cb + sh * sp * sb
        self.m12 = -ch * sb + sh * sp * cb
        self.m13 = sh * cp
        self.m21 = sb * cp
        self.m22 = cb * cp
        self.m23 = -sp
        self.m31 = -sh * cb + ch * sp * sb
        self.m32 = sb * sh + ch * sp * cb
        self.m33 = ch * cp
        return self

    @classmethod
    def from_inertial_to_object_quaternion(cls, q):
        """Eq 10.23 applied to q_inertial->object."""
        r = cls.__new__(cls)
        w, x, y, z = q.w, q.x, q.y, q.z
        r.m11, r.m12, r.m13 = 1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)
        r.m21, r.m22, r.m23 = 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)
        r.m31, r.m32, r.m33 = 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
        return r

    @classmethod
    def from_object_to_inertial_quaternion(cls, q):
        """The transpose of Eq 10.23 (signs of the w terms flipped), from q_object->inertial."""
        r = cls.__new__(cls)
        w, x, y, z = q.w, q.x, q.y, q.z
        r.m11, r.m12, r.m13 = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
        r.m21, r.m22, r.m23 = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
        r.m31, r.m32, r.m33 = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
        return r

    def inertial_to_object(self, v):
        """v M: an inertial-space Vector3 in object space."""
        return _vec(self.m11 * v.x + self.m21 * v.y + self.m31 * v.z,
                    self.m12 * v.x + self.m22 * v.y + self.m32 * v.z,
                    self.m13 * v.x + self.m23 * v.y + self.m33 * v.z)

    def object_to_inertial(self, v):
        """v M^T: an object-space Vector3 in inertial space."""
        return _vec(self.m11 * v.x + self.m12 * v.y + self.m13 * v.z,
                    self.m21 * v.x + self.m22 * v.y + self.m23 * v.z,
                    self.m31 * v.x + self.m32 * v.y + self.m33 * v.z)
