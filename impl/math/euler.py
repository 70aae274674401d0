"""Batched heading-pitch-bank Euler angles (10.3) and their conversions (10.6).

Angles are radians; heading about y, then pitch about the object's x, then bank about the
object's z (intrinsic Y-X-Z). Functions that take Euler angles accept ``(heading, pitch, bank)``
(broadcast) or one ``(..., 3)`` array as the first argument; functions that return them give a
``(..., 3)`` array ``[heading, pitch, bank]`` in canonical form: heading, bank in (-pi, pi],
pitch in [-pi/2, pi/2], and bank = 0 at gimbal lock (pitch = +-pi/2 to working precision).

Matrix convention (row vectors): ``v_inertial = v_object @ object_to_inertial_matrix(e)``.
Numerically ``inertial_to_object_matrix(e)`` equals scipy's
``Rotation.from_euler("YXZ", e).as_matrix()`` (column vectors) and ``object_to_inertial_quaternion``
equals its quaternion (tests/chapters/test_ch10_scipy_oracle.py).
"""

import numpy as np

from . import _kernels
from ._arrays import as_float, check_trailing, flatten_batch
from .mathutil import wrap_canonical, wrap_pi

__all__ = [
    "object_to_inertial_matrix", "inertial_to_object_matrix",
    "from_object_to_inertial_matrix", "from_inertial_to_object_matrix",
    "object_to_inertial_quaternion", "inertial_to_object_quaternion",
    "from_object_to_inertial_quaternion", "from_inertial_to_object_quaternion",
    "canonize", "is_canonical", "interpolate", "default_gimbal_tolerance",
]


def _hpb(heading, pitch, bank):
    if pitch is None and bank is None:
        e = check_trailing(as_float(heading), (3,), "euler")
        return e[..., 0], e[..., 1], e[..., 2]
    if pitch is None or bank is None:
        raise ValueError("Euler angles: pass heading, pitch and bank, or one (..., 3) array alone; "
                         f"got pitch={pitch!r}, bank={bank!r}")
    return as_float(heading, pitch, bank)


def default_gimbal_tolerance(dtype):
    """64 machine epsilons of ``dtype``: |pitch| within this of pi/2 (or cos(pitch) below it) is
    treated as gimbal lock; the orientation then changes by at most about this angle."""
    return 64 * float(np.finfo(dtype).eps)


def _euler_matrix(heading, pitch, bank, object_to_inertial):
    h, p, b = _hpb(heading, pitch, bank)
    lead, (fh, fp, fb) = flatten_batch([h, p, b], [0, 0, 0])
    out = np.empty((fh.shape[0], 3, 3), dtype=h.dtype)
    _kernels.euler_to_matrix(fh, fp, fb, object_to_inertial, out)
    return out.reshape(lead + (3, 3))


def inertial_to_object_matrix(heading, pitch=None, bank=None):
    """Eq 10.21, M = H P B = Ry(-h) Rx(-p) Rz(-b): ``v_object = v_inertial @ M`` (..., 3, 3)."""
    return _euler_matrix(heading, pitch, bank, False)


def object_to_inertial_matrix(heading, pitch=None, bank=None):
    """Eq 10.22, M = Rz(b) Rx(p) Ry(h) (the transpose of 10.21): ``v_inertial = v_object @ M``."""
    return _euler_matrix(heading, pitch, bank, True)


def _angles_from(sp, a21, a22, a11, a12, a31, a32, tol):
    """Shared body of 10.6.2 and 10.6.6, written for the inertial->object layout (pass the
    transposed entries for object->inertial): pitch = atan2(sp, cos p) with cos p =
    hypot(m21, m22) (no asin, no clamp); bank = atan2(m21, m22), or 0 where cos p <= tol
    (gimbal lock); then the heading from the full-size entries given that bank,
    cos h = cb m11 - sb m12 and sin h = -(cb m31 - sb m32), so h and b stay consistent near
    gimbal lock (at b = 0 this is the book's gimbal formula h = atan2(-m31, m11))."""
    cp = np.hypot(a21, a22)
    lock = cp <= tol
    pitch = np.where(lock, np.copysign(np.pi / 2, sp), np.arctan2(sp, cp))
    bank = np.where(lock, 0.0, np.arctan2(a21, a22))
    sb, cb = np.sin(bank), np.cos(bank)
    heading = np.arctan2(sb * a32 - cb * a31, cb * a11 - sb * a12)
    out = np.stack([wrap_canonical(heading), pitch, wrap_canonical(bank)], axis=-1)
    return out.astype(sp.dtype, copy=False)


def _tol(x, tol):
    return default_gimbal_tolerance(x.dtype) if tol is None else tol


def from_inertial_to_object_matrix(m, gimbal_tolerance=None):
    """Canonical Euler angles of an inertial->object rotation matrix (10.6.2; Listing 10.3
    fixed: its gimbal test lacks fabs, here the test is cos p <= tolerance). Orthogonality is
    assumed; near gimbal lock the orientation is kept to rounding (h follows from b)."""
    m = check_trailing(as_float(m), (3, 3), "m")
    g = lambda i, j: m[..., i - 1, j - 1]
    return _angles_from(-g(2, 3), g(2, 1), g(2, 2), g(1, 1), g(1, 2), g(3, 1), g(3, 2),
                        _tol(m, gimbal_tolerance))


def from_object_to_inertial_matrix(m, gimbal_tolerance=None):
    """Canonical Euler angles of an object->inertial rotation matrix (exercise 10.7(5)):
    p = asin(-m32), h = atan2(m31, m33), b = atan2(m12, m22); gimbal: h = atan2(-m13, m11)."""
    m = check_trailing(as_float(m), (3, 3), "m")
    g = lambda i, j: m[..., i - 1, j - 1]
    return _angles_from(-g(3, 2), g(1, 2), g(2, 2), g(1, 1), g(2, 1), g(1, 3), g(2, 3),
                        _tol(m, gimbal_tolerance))


def _half(heading, pitch, bank):
    h, p, b = _hpb(heading, pitch, bank)
    return (np.cos(h / 2), np.sin(h / 2), np.cos(p / 2), np.sin(p / 2),
            np.cos(b / 2), np.sin(b / 2))


def object_to_inertial_quaternion(heading, pitch=None, bank=None):
    """Eq 10.25: q_object->inertial = conj(q_inertial->object), half angles, (..., 4)."""
    ch, sh, cp, sp, cb, sb = _half(heading, pitch, bank)
    return np.stack([ch * cp * cb + sh * sp * sb, ch * sp * cb + sh * cp * sb,
                     -ch * sp * sb + sh * cp * cb, -sh * sp * cb + ch * cp * sb], axis=-1)


def inertial_to_object_quaternion(heading, pitch=None, bank=None):
    """Eq 10.24: q_inertial->object = h p b (book product of the negated-angle axis rotations)."""
    ch, sh, cp, sp, cb, sb = _half(heading, pitch, bank)
    return np.stack([ch * cp * cb + sh * sp * sb, -ch * sp * cb - sh * cp * sb,
                     ch * sp * sb - sh * cp * cb, sh * sp * cb - ch * cp * sb], axis=-1)


def _matrix_entries(q, conjugate):
    """The Eq 10.23 entries m11, m12, m21, m22, m23, m31, m32 of q (of q* when conjugate)."""
    q = check_trailing(as_float(q), (4,), "q")
    w, x, y, z = (q[..., i] for i in range(4))
    if conjugate:
        w = -w                       # q* rotates like [-w, v]: flips the signs of the w terms
    return (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * y - w * z),
            1 - 2 * (x * x + z * z), 2 * (y * z + w * x), 2 * (x * z + w * y), 2 * (y * z - w * x)), q


def from_inertial_to_object_quaternion(q, gimbal_tolerance=None):
    """Canonical Euler angles of q_inertial->object (10.6.6, Listing 10.5 made exact):
    sin p = -2(yz + wx), and the angles as for its matrix (Eq 10.23). The listing's
    ``|sp| > 0.9999`` branch with p = (pi/2) sp is off by up to 0.013 rad; not used."""
    (m11, m12, m21, m22, m23, m31, m32), q = _matrix_entries(q, False)
    return _angles_from(-m23, m21, m22, m11, m12, m31, m32, _tol(q, gimbal_tolerance))


def from_object_to_inertial_quaternion(q, gimbal_tolerance=None):
    """Canonical Euler angles of q_object->inertial (10.6.6, Listing 10.6 made exact):
    q_inertial->object = q*, so sin p = -2(yz - wx)."""
    (m11, m12, m21, m22, m23, m31, m32), q = _matrix_entries(q, True)
    return _angles_from(-m23, m21, m22, m11, m12, m31, m32, _tol(q, gimbal_tolerance))


def canonize(heading, pitch=None, bank=None, gimbal_tolerance=None):
    """The canonical Euler angles of the same orientation (10.3.4, EulerAngles::canonize fixed).

    Pitch is wrapped and folded into [-pi/2, pi/2] (heading and bank += pi when folded); at
    gimbal lock (|pitch| > pi/2 - tolerance) the bank is moved into the heading with the
    correct sign, (h, +90, b) = (h - b, +90, 0) and (h, -90, b) = (h + b, -90, 0) (the book adds
    the bank in both cases). The book's class uses tolerance 1e-4; the default here is
    ``default_gimbal_tolerance`` so the orientation is kept to working precision.
    Deliberate departure: heading and bank are wrapped into (-pi, pi], the range of the atan2 in
    every matrix/quaternion -> Euler conversion, so that canonize(e) equals the angles converted
    back from e's matrix; Listing 11.3 wraps with wrapPi into [-pi, pi) (heading pi -> -pi), a range
    its own conversions do not return. ``mathutil.wrap_pi`` keeps the book's [-pi, pi).
    """
    h, p, b = _hpb(heading, pitch, bank)
    dtype = np.result_type(h, p, b)
    tol = _tol(h, gimbal_tolerance)
    p = wrap_canonical(p)
    up = p > np.pi / 2
    down = p < -np.pi / 2
    folded = up | down
    p = np.where(up, np.pi - p, np.where(down, -np.pi - p, p))
    h = h + np.where(folded, np.pi, 0)
    b = b + np.where(folded, np.pi, 0)
    lock = np.abs(p) > np.pi / 2 - tol
    h = np.where(lock, h - np.sign(p) * b, h)
    b = np.where(lock, 0, b)
    out = np.stack(np.broadcast_arrays(wrap_canonical(h), p, wrap_canonical(b)), axis=-1)
    return out.astype(dtype, copy=False)


def is_canonical(heading, pitch=None, bank=None, gimbal_tolerance=None):
    """Mask: heading, bank in (-pi, pi], pitch in [-pi/2, pi/2], bank = 0 at gimbal lock."""
    h, p, b = _hpb(heading, pitch, bank)
    tol = _tol(h, gimbal_tolerance)
    pi = np.asarray(np.pi, dtype=h.dtype)
    ok = (h > -pi) & (h <= pi) & (b > -pi) & (b <= pi) & (np.abs(p) <= pi / 2)
    return ok & ((np.abs(p) <= np.pi / 2 - tol) | (b == 0))


def interpolate(e0, e1, t):
    """Naive Euler interpolation on the shortest arc per angle (10.3.4): both ends canonized,
    delta wrapped into [-pi, pi) by ``wrap_pi`` (Listing 11.1), then e0 + t delta."""
    e0, e1, t = as_float(e0, e1, t)
    a = canonize(e0)
    return a + t[..., None] * wrap_pi(canonize(e1) - a)
