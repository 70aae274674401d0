"""The ``EulerAngles`` class (Listings 11.2-11.3): heading, pitch, bank in radians, floats.

``from_*`` are constructors (classmethods) returning canonical angles; the book's bugs are
fixed: the matrix conversions use a working gimbal test (the listing's ``9.99999`` threshold
is dead code) and ``from_object_to_world_matrix`` takes the gimbal heading from m13 (not
m23); ``canonize`` moves the bank into the heading with the correct sign at pitch = +90 deg.
All conversions compute pitch with atan2 (exact near gimbal lock; the quaternion listings'
``pitch = (pi/2) sp`` above |sp| > 0.9999 is off by up to 0.013 rad). Returned heading and
bank lie in (-pi, pi]. ``EulerAngles()`` is the identity (the C++ leaves it uninitialized).
"""

import math

import numpy as np

__all__ = ["EulerAngles", "K_EULER_ANGLES_IDENTITY", "BOOK_CANONIZE_TOLERANCE"]

_PI = math.pi
_TWO_PI = 2 * math.pi
_HALF_PI = math.pi / 2
_GIMBAL = 64 * 2.220446049250313e-16      # cos(pitch) at or below this is gimbal lock
BOOK_CANONIZE_TOLERANCE = 1e-4            # Listing 11.3: |pitch| > pi/2 - 1e-4 is gimbal lock


def _wrap(t):
    """t + k 2 pi in (-pi, pi]."""
    r = _PI - ((_PI - t) % _TWO_PI)
    return _PI if r <= -_PI else r


def _atan2(y, x):
    """atan2 in (-pi, pi]: -pi (from y = -0.0 or a tiny negative y) becomes pi."""
    a = math.atan2(y, x)
    return _PI if a <= -_PI else a


def _angles(sp, a21, a22, a11, a12, a31, a32):
    """As impl.math.euler._angles_from for one matrix (inertial->object layout)."""
    cp = math.hypot(a21, a22)
    if cp <= _GIMBAL:
        pitch, bank, sb, cb = math.copysign(_HALF_PI, sp), 0.0, 0.0, 1.0
    else:
        pitch, bank = math.atan2(sp, cp), _atan2(a21, a22)
        sb, cb = math.sin(bank), math.cos(bank)
    return _new(_atan2(sb * a32 - cb * a31, cb * a11 - sb * a12), pitch, bank)


def _from_quaternion(q, sign):
    """Euler angles of the inertial->object quaternion [sign w, x, y, z] (Eq 10.23 entries)."""
    w, x, y, z = sign * q.w, q.x, q.y, q.z
    return _angles(-2 * (y * z + w * x), 2 * (x * y - w * z), 1 - 2 * (x * x + z * z),
                   1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z + w * y),
                   2 * (y * z - w * x))


class EulerAngles:
    """Heading-pitch-bank Euler angles (10.3), object->inertial orientation."""

    __slots__ = ("heading", "pitch", "bank")
    __hash__ = None

    def __init__(self, heading=0.0, pitch=0.0, bank=0.0):
        self.heading = float(heading)
        self.pitch = float(pitch)
        self.bank = float(bank)

    def __iter__(self):
        yield self.heading
        yield self.pitch
        yield self.bank

    def __repr__(self):
        return f"EulerAngles({self.heading!r}, {self.pitch!r}, {self.bank!r})"

    def __eq__(self, o):
        if type(o) is not EulerAngles:
            return NotImplemented
        return self.heading == o.heading and self.pitch == o.pitch and self.bank == o.bank

    def to_array(self, dtype=np.float64):
        return np.array((self.heading, self.pitch, self.bank), dtype=dtype)

    @classmethod
    def from_array(cls, a):
        if len(a) != 3:
            raise ValueError(f"EulerAngles.from_array: expected 3 angles (h, p, b), got {len(a)}")
        return cls(a[0], a[1], a[2])

    def identity(self):
        """Set all three angles to 0."""
        self.heading = self.pitch = self.bank = 0.0
        return self

    def canonize(self, gimbal_tolerance=BOOK_CANONIZE_TOLERANCE):
        """Make canonical in place (Listing 11.3, fixed): pitch folded into [-pi/2, pi/2]; within
        ``gimbal_tolerance`` of +-90 deg the bank goes into the heading, heading -= bank at +90
        and heading += bank at -90 (the book always adds). Heading and bank come back in
        (-pi, pi] like every conversion's, not in wrapPi's [-pi, pi) (a deliberate departure, see
        ``impl.math.euler.canonize``). Returns self."""
        p = _wrap(self.pitch)
        h, b = self.heading, self.bank
        if p < -_HALF_PI:
            p, h, b = -_PI - p, h + _PI, b + _PI
        elif p > _HALF_PI:
            p, h, b = _PI - p, h + _PI, b + _PI
        if abs(p) > _HALF_PI - gimbal_tolerance:
            h = h - b if p > 0 else h + b
            b = 0.0
        else:
            b = _wrap(b)
        self.heading, self.pitch, self.bank = _wrap(h), p, b
        return self

    @classmethod
    def from_object_to_inertial_quaternion(cls, q):
        """From q_object->inertial (Listing 10.6, exact): its conjugate is inertial->object."""
        return _from_quaternion(q, -1.0)

    @classmethod
    def from_inertial_to_object_quaternion(cls, q):
        """From q_inertial->object (Listing 10.5, exact): sp = -2(yz + wx)."""
        return _from_quaternion(q, 1.0)

    @classmethod
    def from_object_to_world_matrix(cls, m):
        """From a Matrix4x3 object->world (translation ignored, orthogonal 3x3 assumed):
        sp = -m32, b = atan2(m12, m22), h from b; gimbal: b = 0, h = atan2(-m13, m11)."""
        return _angles(-m.m32, m.m12, m.m22, m.m11, m.m21, m.m13, m.m23)

    @classmethod
    def from_world_to_object_matrix(cls, m):
        """From a Matrix4x3 world->object: sp = -m23, b = atan2(m21, m22), h from b; gimbal:
        b = 0, h = atan2(-m31, m11)."""
        return _angles(-m.m23, m.m21, m.m22, m.m11, m.m12, m.m31, m.m32)

    @classmethod
    def from_rotation_matrix(cls, m):
        """From a RotationMatrix (which holds inertial->object): as from_world_to_object_matrix."""
        return cls.from_world_to_object_matrix(m)


_object_new = object.__new__


def _new(h, p, b):
    e = _object_new(EulerAngles)
    e.heading = h
    e.pitch = p
    e.bank = b
    return e


K_EULER_ANGLES_IDENTITY = EulerAngles(0.0, 0.0, 0.0)
