"""The ``Vector3`` class of Listing 6.1, on plain Python floats (about a microsecond per op).

Book behaviour kept: exact ``==``; ``v * w`` is the dot product; ``normalize()`` leaves the zero
vector unchanged; the constructors are the listing's (none, a copy, or x, y, z: ``Vector3(5)`` or
``Vector3(1, 2)`` raise TypeError, there is no scalar constructor); no cross-product operator
(``cross_product``).
Decisions for Python: ``Vector3()`` is the zero vector (the C++ leaves it uninitialized);
``v / 0`` raises ZeroDivisionError (the C++ multiplies by 1/0 unchecked, giving inf/NaN).
"""

import math

import numpy as np

__all__ = ["Vector3", "vector_mag", "cross_product", "distance", "K_ZERO_VECTOR"]


_NONE = object()      # marks an argument not given


class Vector3:
    """A 3D vector (or point) with public x, y, z (6.2)."""

    __slots__ = ("x", "y", "z")
    __hash__ = None  # mutable, like the C++ value type

    def __init__(self, x=_NONE, y=_NONE, z=_NONE):
        """Vector3() (zero), Vector3(v) (a copy of a Vector3) or Vector3(x, y, z) (Listing 6.1)."""
        if z is _NONE:
            if y is _NONE and x is _NONE:
                self.x = self.y = self.z = 0.0
                return
            if y is _NONE and type(x) is Vector3:
                self.x, self.y, self.z = x.x, x.y, x.z
                return
            given = [a for a in (x, y) if a is not _NONE]
            raise TypeError(f"Vector3{tuple(given)!r}: expected no arguments, a Vector3 to copy, or "
                            "all three of x, y, z (Listing 6.1 has no scalar constructor); use "
                            "Vector3(k, k, k) to fill, or Vector3.from_array(a)")
        self.x = float(x)
        self.y = float(y)
        self.z = float(z)

    @classmethod
    def from_array(cls, a):
        """From any length-3 sequence or array."""
        if len(a) != 3:
            raise ValueError(f"Vector3.from_array: expected 3 components, got {len(a)}")
        return cls(a[0], a[1], a[2])

    def to_array(self, dtype=np.float64):
        return np.array((self.x, self.y, self.z), dtype=dtype)

    def copy(self):
        return _new(self.x, self.y, self.z)

    def __iter__(self):
        yield self.x
        yield self.y
        yield self.z

    def __repr__(self):
        return f"Vector3({self.x!r}, {self.y!r}, {self.z!r})"

    def __eq__(self, a):
        if type(a) is not Vector3:
            return NotImplemented
        return self.x == a.x and self.y == a.y and self.z == a.z

    def __ne__(self, a):
        if type(a) is not Vector3:
            return NotImplemented
        return self.x != a.x or self.y != a.y or self.z != a.z

    def zero(self):
        """Set to (0, 0, 0)."""
        self.x = self.y = self.z = 0.0

    def __neg__(self):
        return _new(-self.x, -self.y, -self.z)

    def __add__(self, a):
        return _new(self.x + a.x, self.y + a.y, self.z + a.z)

    def __sub__(self, a):
        return _new(self.x - a.x, self.y - a.y, self.z - a.z)

    def __mul__(self, a):
        """``v * w``: dot product; ``v * k``: scale; ``p * M`` (a Matrix4x3): transform the point
        (dispatched directly to ``M._transform_point``, cheaper than Python's reflected ``__rmul__``)."""
        if type(a) is Vector3:
            return self.x * a.x + self.y * a.y + self.z * a.z
        if type(a) is float or type(a) is int:
            return _new(self.x * a, self.y * a, self.z * a)
        transform = getattr(a, "_transform_point", None)
        if transform is None:
            return NotImplemented
        return transform(self)

    def __rmul__(self, k):
        if type(k) is float or type(k) is int:
            return _new(self.x * k, self.y * k, self.z * k)
        return NotImplemented

    def __truediv__(self, a):
        k = 1.0 / a  # ZeroDivisionError for a == 0 (documented choice)
        return _new(self.x * k, self.y * k, self.z * k)

    def __iadd__(self, a):
        self.x += a.x
        self.y += a.y
        self.z += a.z
        return self

    def __isub__(self, a):
        self.x -= a.x
        self.y -= a.y
        self.z -= a.z
        return self

    def __imul__(self, a):
        if type(a) is float or type(a) is int:
            self.x *= a
            self.y *= a
            self.z *= a
            return self
        return NotImplemented

    def __itruediv__(self, a):
        k = 1.0 / a
        self.x *= k
        self.y *= k
        self.z *= k
        return self

    def normalize(self):
        """Make unit length in place; the zero vector is left unchanged (Listing 6.1). Vectors
        whose squared length under- or overflows are rescaled first (the C++ would leave a tiny
        vector unchanged and zero a huge one)."""
        mag_sq = self.x * self.x + self.y * self.y + self.z * self.z
        if not 1e-300 < mag_sq < 1e300:
            s = max(abs(self.x), abs(self.y), abs(self.z))
            if s == 0.0 or s != s or s == math.inf:
                return
            self.x /= s
            self.y /= s
            self.z /= s
            mag_sq = self.x * self.x + self.y * self.y + self.z * self.z
        k = 1.0 / math.sqrt(mag_sq)
        self.x *= k
        self.y *= k
        self.z *= k


_object_new = object.__new__


def _new(x, y, z):
    """Build a Vector3 from floats without the __init__ conversions (the fast path)."""
    v = _object_new(Vector3)
    v.x = x
    v.y = y
    v.z = z
    return v


def vector_mag(a):
    """||a|| (vectorMag), without overflow or underflow (math.hypot)."""
    return math.hypot(a.x, a.y, a.z)


def cross_product(a, b):
    """a x b (Eq 5.20, crossProduct)."""
    return _new(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x)


def distance(a, b):
    """||a - b|| (distance)."""
    return math.hypot(a.x - b.x, a.y - b.y, a.z - b.z)


K_ZERO_VECTOR = Vector3(0.0, 0.0, 0.0)
