"""Storage cost of the orientation forms (10.2, 10.5's comparison table), counted from the classes.

A class stores the float fields named in its ``__slots__`` (RotationMatrix: m11..m33, EulerAngles:
heading, pitch, bank, Quaternion: w, x, y, z); the book prices each at the 4 bytes of a 32-bit
``float`` (2.1). 10.2's example: 15 parts at 15 Hz store 225 orientations per second, 8100
bytes/s as matrices against 2700 as Euler angles; 10.5: Euler angles take 25 % less than
quaternions.
"""
from __future__ import annotations

__all__ = ["FLOAT_BYTES", "stored_floats", "orientation_bytes", "storage_rate"]

FLOAT_BYTES = 4     # the book's float (2.1: 32 bits)


def stored_floats(cls) -> int:
    """The number of float fields one instance of ``cls`` stores: its ``__slots__`` holding a
    float on a default-constructed (identity) instance."""
    slots = getattr(cls, "__slots__", None)
    if not slots:
        raise TypeError(f"stored_floats: {cls.__name__} declares no __slots__, so its stored fields are unknown")
    obj = cls()
    return sum(isinstance(getattr(obj, name, None), float) for name in slots)


def orientation_bytes(cls, float_bytes: int = FLOAT_BYTES) -> int:
    """Bytes one orientation of this class takes at ``float_bytes`` per float."""
    return stored_floats(cls) * float_bytes


def storage_rate(cls, parts: int, hz: float, float_bytes: int = FLOAT_BYTES) -> float:
    """Bytes per second to record ``parts`` orientations ``hz`` times a second (10.2's example)."""
    return parts * hz * orientation_bytes(cls, float_bytes)
