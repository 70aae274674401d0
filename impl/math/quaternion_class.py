"""The ``Quaternion`` class (Listings 11.4-11.5) on plain floats ``w, x, y, z``.

``a * b`` is the book's product (Eq 10.13): rotate by a, then by b. ``Quaternion()`` is the
identity (the C++ leaves it uninitialized). Book behaviour kept and documented: ``normalize``
of the zero quaternion gives the identity (the release fallback); ``get_rotation_axis`` of the
identity is (1, 0, 0); ``pow`` returns q unchanged when |w| > 0.9999; ``slerp`` clamps t to
[0, 1] and lerps (without renormalizing) when cos(omega) > 0.9999. Non-unit axes raise ValueError
(the C++ asserts). The batched module ``impl.math.quaternion`` has the full algebra.
"""

import math

import numpy as np

from .vector_class import Vector3

__all__ = ["Quaternion", "K_QUATERNION_IDENTITY", "dot_product", "slerp", "conjugate", "pow"]


class Quaternion:
    """A rotation quaternion [w, (x, y, z)] (11.3)."""

    __slots__ = ("w", "x", "y", "z")
    __hash__ = None

    def __init__(self, w=1.0, x=0.0, y=0.0, z=0.0):
        self.w = float(w)
        self.x = float(x)
        self.y = float(y)
        self.z = float(z)

    def __iter__(self):
        yield self.w
        yield self.x
        yield self.y
        yield self.z

    def __repr__(self):
        return f"Quaternion({self.w!r}, {self.x!r}, {self.y!r}, {self.z!r})"

    def __eq__(self, o):
        if type(o) is not Quaternion:
            return NotImplemented
        return self.w == o.w and self.x == o.x and self.y == o.y and self.z == o.z

    def to_array(self, dtype=np.float64):
        """[w, x, y, z] as a numpy array (the batched layout)."""
        return np.array((self.w, self.x, self.y, self.z), dtype=dtype)

    @classmethod
    def from_array(cls, a):
        if len(a) != 4:
            raise ValueError(f"Quaternion.from_array: expected 4 components [w, x, y, z], got {len(a)}")
        return cls(a[0], a[1], a[2], a[3])

    def identity(self):
        """Set to [1, (0, 0, 0)]."""
        self.w, self.x, self.y, self.z = 1.0, 0.0, 0.0, 0.0
        return self

    def _about(self, theta, i):
        half = theta * 0.5
        self.w = math.cos(half)
        s = math.sin(half)
        self.x, self.y, self.z = (s if i == 0 else 0.0), (s if i == 1 else 0.0), (s if i == 2 else 0.0)
        return self

    def set_to_rotate_about_x(self, theta):
        return self._about(theta, 0)

    def set_to_rotate_about_y(self, theta):
        return self._about(theta, 1)

    def set_to_rotate_about_z(self, theta):
        return self._about(theta, 2)

    def set_to_rotate_about_axis(self, axis, theta):
        """[cos(theta/2), sin(theta/2) axis] (Eq 10.4); | |axis| - 1 | must be < 0.01."""
        mag = math.sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z)
        if not abs(mag - 1.0) < 0.01:
            raise ValueError(f"set_to_rotate_about_axis: axis must be unit length (within 0.01), "
                             f"got length {mag:.6g}; normalize it first")
        half = theta * 0.5
        s = math.sin(half)
        self.w, self.x, self.y, self.z = math.cos(half), axis.x * s, axis.y * s, axis.z * s
        return self

    def set_to_rotate_object_to_inertial(self, e):
        """Eq 10.25 from EulerAngles e (half angles)."""
        sp, cp = math.sin(e.pitch * 0.5), math.cos(e.pitch * 0.5)
        sb, cb = math.sin(e.bank * 0.5), math.cos(e.bank * 0.5)
        sh, ch = math.sin(e.heading * 0.5), math.cos(e.heading * 0.5)
        self.w = ch * cp * cb + sh * sp * sb
        self.x = ch * sp * cb + sh * cp * sb
        self.y = -ch * sp * sb + sh * cp * cb
        self.z = -sh * sp * cb + ch * cp * sb
        return self

    def set_to_rotate_inertial_to_object(self, e):
        """Eq 10.24 from EulerAngles e (half angles)."""
        sp, cp = math.sin(e.pitch * 0.5), math.cos(e.pitch * 0.5)
        sb, cb = math.sin(e.bank * 0.5), math.cos(e.bank * 0.5)
        sh, ch = math.sin(e.heading * 0.5), math.cos(e.heading * 0.5)
        self.w = ch * cp * cb + sh * sp * sb
        self.x = -ch * sp * cb - sh * cp * sb
        self.y = ch * sp * sb - sh * cp * cb
        self.z = sh * sp * cb - ch * cp * sb
        return self

    def __mul__(self, a):
        """The book's product (Eq 10.13): ``self * a`` = rotate by self, then by a."""
        q = _object_new(Quaternion)
        w1, x1, y1, z1 = self.w, self.x, self.y, self.z
        w2, x2, y2, z2 = a.w, a.x, a.y, a.z
        q.w = w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2
        q.x = w1 * x2 + x1 * w2 + z1 * y2 - y1 * z2
        q.y = w1 * y2 + y1 * w2 + x1 * z2 - z1 * x2
        q.z = w1 * z2 + z1 * w2 + y1 * x2 - x1 * y2
        return q

    def __imul__(self, a):
        r = self * a
        self.w, self.x, self.y, self.z = r.w, r.x, r.y, r.z
        return self

    def normalize(self):
        """Scale to unit length in place; the zero quaternion becomes the identity (the
        listing's release-build fallback after its assert)."""
        mag = math.sqrt(self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z)
        if mag > 0.0:
            k = 1.0 / mag
            self.w *= k
            self.x *= k
            self.y *= k
            self.z *= k
        else:
            self.identity()
        return self

    def get_rotation_angle(self):
        """theta = 2 safeAcos(w), in [0, 2 pi]."""
        w = self.w
        return 2.0 * (math.pi if w <= -1.0 else 0.0 if w >= 1.0 else math.acos(w))

    def get_rotation_axis(self):
        """The unit axis; (1, 0, 0) when sin^2(theta/2) = 1 - w^2 <= 0 (the identity)."""
        s2 = 1.0 - self.w * self.w
        if s2 <= 0.0:
            return Vector3(1.0, 0.0, 0.0)
        k = 1.0 / math.sqrt(s2)
        return Vector3(self.x * k, self.y * k, self.z * k)


_object_new = object.__new__


def _new(w, x, y, z):
    q = _object_new(Quaternion)
    q.w, q.x, q.y, q.z = w, x, y, z
    return q


def dot_product(a, b):
    """a . b = w1 w2 + x1 x2 + y1 y2 + z1 z2 (Eq 10.14)."""
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z


def conjugate(q):
    """q* = [w, -v] (Eq 10.7)."""
    return _new(q.w, -q.x, -q.y, -q.z)


def slerp(q0, q1, t):
    """The class slerp of Listing 11.5: t <= 0 gives q0, t >= 1 gives q1 (as given); shortest
    arc; cos(omega) > 0.9999 falls back to the plain lerp (not renormalized)."""
    if t <= 0.0:
        return _new(q0.w, q0.x, q0.y, q0.z)
    if t >= 1.0:
        return _new(q1.w, q1.x, q1.y, q1.z)
    cos_omega = dot_product(q0, q1)
    w1, x1, y1, z1 = q1.w, q1.x, q1.y, q1.z
    if cos_omega < 0.0:
        w1, x1, y1, z1, cos_omega = -w1, -x1, -y1, -z1, -cos_omega
    if not cos_omega < 1.1:
        raise ValueError(f"slerp: expected unit quaternions (|q0 . q1| < 1.1), got {cos_omega:.6g}")
    if cos_omega > 0.9999:
        k0, k1 = 1.0 - t, t
    else:
        sin_omega = math.sqrt(1.0 - cos_omega * cos_omega)
        omega = math.atan2(sin_omega, cos_omega)
        one_over = 1.0 / sin_omega
        k0 = math.sin((1.0 - t) * omega) * one_over
        k1 = math.sin(t * omega) * one_over
    return _new(k0 * q0.w + k1 * w1, k0 * q0.x + k1 * x1, k0 * q0.y + k1 * y1, k0 * q0.z + k1 * z1)


def pow(q, exponent):
    """q^exponent by Listing 10.1: alpha = acos(w), w' = cos(alpha e), v' = v sin(alpha e)/sin(alpha);
    returned unchanged when |w| > 0.9999 (the listing's guard against dividing by sin(alpha) ~ 0)."""
    if abs(q.w) > 0.9999:
        return _new(q.w, q.x, q.y, q.z)
    alpha = math.acos(q.w)
    new_alpha = alpha * exponent
    mult = math.sin(new_alpha) / math.sin(alpha)
    return _new(math.cos(new_alpha), q.x * mult, q.y * mult, q.z * mult)


K_QUATERNION_IDENTITY = Quaternion(1.0, 0.0, 0.0, 0.0)
