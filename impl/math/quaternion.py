"""Batched quaternions (10.4, 10.6): ``(..., 4)`` arrays ``[w, x, y, z]``.

Products come in the book's order (Eq 10.13, ``book_product(a, b)`` = "a, then b", so
``to_matrix(book_product(a, b)) == to_matrix(a) @ to_matrix(b)``) and in Hamilton's order
(10.4.8, ``hamilton_product(a, b) == book_product(b, a)``). ``to_matrix(q)`` is Eq 10.23:
``v @ to_matrix(q)`` rotates the row vector v by q (= Hamilton ``q v q*`` = book ``q^-1 v q``).
Unit quaternions are assumed wherever a rotation is meant (``to_matrix``, ``rotate``, ``slerp``).
"""

import numpy as np

from . import _kernels, vector as _vector
from ._arrays import as_float, check_trailing, flatten_batch

__all__ = [
    "identity", "negate", "magnitude", "normalize", "conjugate", "inverse",
    "book_product", "hamilton_product", "difference", "dot", "scale", "log", "exp", "pow",
    "from_axis_angle", "to_axis_angle", "rotation_angle", "rotation_axis", "from_rotate_about",
    "to_matrix", "from_matrix", "rotate", "slerp", "align_hemispheres", "squad_control_points",
    "squad", "angle_between",
]


def _q(q, name="q"):
    return check_trailing(as_float(q), (4,), name)


def _pair(a, b):
    a, b = as_float(a, b)
    return check_trailing(a, (4,), "a"), check_trailing(b, (4,), "b")


def identity(shape=(), dtype=np.float64):
    """The identity quaternion [1, (0, 0, 0)] (10.4.5), of leading ``shape``."""
    shape = (shape,) if isinstance(shape, (int, np.integer)) else tuple(shape)
    out = np.zeros(shape + (4,), dtype=dtype)
    out[..., 0] = 1
    return out


def negate(q):
    """-q (Eq 10.5): the same angular displacement."""
    return -_q(q)


def magnitude(q):
    """||q|| = sqrt(w^2 + x^2 + y^2 + z^2) (Eq 10.6), shape (...); overflow/underflow-safe."""
    return _vector.magnitude(_q(q))


def normalize(q):
    """q / ||q|| (safe for tiny and huge q); the zero quaternion has no direction: ValueError."""
    q = _q(q)
    if np.any(np.all(q == 0, axis=-1)):
        bad = np.argwhere(np.atleast_1d(np.all(q == 0, axis=-1)))[:3].tolist()
        raise ValueError(f"normalize: got zero quaternion(s) at index {bad}; a quaternion of "
                         f"magnitude 0 has no direction (use identity() instead)")
    return _vector.normalize(q)


def conjugate(q):
    """q* = [w, -v] (Eq 10.7): the opposite rotation."""
    q = _q(q)
    out = -q
    out[..., 0] = q[..., 0]
    return out


def inverse(q):
    """q^-1 = q* / ||q||^2 (Eq 10.8 corrected: the printed form divides by ||q||)."""
    q = _q(q)
    n2 = np.einsum("...i,...i->...", q, q)
    if np.any(n2 == 0):
        raise ValueError("inverse: got a zero quaternion; it has no inverse (check the input)")
    return conjugate(q) / n2[..., None]


def _product(a, b):
    a, b = _pair(a, b)
    lead, (fa, fb) = flatten_batch([a, b], [1, 1])
    out = np.empty((fa.shape[0], 4), dtype=a.dtype)
    _kernels.book_product(fa, fb, out)
    return out.reshape(lead + (4,))


def book_product(a, b):
    """The book's product a*b (Eq 10.13, cross term v2 x v1): rotate by a, then by b."""
    return _product(a, b)


def hamilton_product(a, b):
    """Hamilton's product ab (10.4.8, cross term v1 x v2) = ``book_product(b, a)``."""
    return _product(b, a)


def difference(a, b):
    """The angular displacement d from a to b: book ``a d = b`` so ``d = a^-1 b`` (10.4.9)."""
    return book_product(inverse(a), b)


def dot(a, b):
    """q1 . q2 = w1 w2 + v1 . v2 (Eq 10.14), shape (...)."""
    a, b = _pair(a, b)
    return np.einsum("...i,...i->...", a, b)


def scale(q, k):
    """kq = [kw, kv] (Eq 10.17)."""
    q, k = as_float(q, k)
    return check_trailing(q, (4,), "q") * k[..., None]


def log(q):
    """log q (Eq 10.15): for q = [cos a, n sin a] it is [0, a n].

    General q: [ln ||q||, a v/||v||] with a = atan2(||v||, w); the identity gives [0, 0].
    q = [-1, 0] has no defined axis and gives [0, 0] too (exp(log q) = q needs w > -||q||).
    """
    q = _q(q)
    w, v = q[..., 0], q[..., 1:]
    vn = np.sqrt(np.einsum("...i,...i->...", v, v))
    alpha = np.arctan2(vn, w)
    safe = np.where(vn > 0, vn, 1)
    k = np.where(vn > 0, alpha / safe, 0)
    out = np.empty_like(q)
    out[..., 0] = np.log(np.sqrt(w * w + vn * vn))
    out[..., 1:] = v * k[..., None]
    return out


def exp(q):
    """exp([w, a n]) = e^w [cos a, n sin a] (Eq 10.16; the book's case has w = 0)."""
    q = _q(q)
    v = q[..., 1:]
    a = np.sqrt(np.einsum("...i,...i->...", v, v))
    ew = np.exp(q[..., 0])
    out = np.empty_like(q)
    out[..., 0] = ew * np.cos(a)
    out[..., 1:] = v * (ew * np.sinc(a / np.pi))[..., None]
    return out


def pow(q, t):
    """q^t = exp(t log q) (Eq 10.18): for unit q the fraction t of its rotation (shortest arc)."""
    q, t = as_float(q, t)
    check_trailing(q, (4,), "q")
    return exp(log(q) * t[..., None])


def from_axis_angle(axis, theta):
    """q = [cos(theta/2), sin(theta/2) n] (Eq 10.4) for a unit axis n: ValueError unless
    | |n| - 1 | <= 1e-3, stricter than Listing 11.4's 0.01 (kept by ``Quaternion``) for the reason
    given in ``impl.math.transform``'s docstring (a deliberate departure)."""
    axis, theta = as_float(axis, theta)
    check_trailing(axis, (3,), "axis")
    n = np.sqrt(np.einsum("...i,...i->...", axis, axis))
    if np.any(np.abs(n - 1) > 1e-3):
        raise ValueError(f"from_axis_angle: axis must be unit length (|1 - |n|| <= 1e-3), got "
                         f"lengths as far off as {np.max(np.abs(n - 1)):.3g}; normalize the axis first")
    half = theta / 2
    lead = np.broadcast_shapes(axis.shape[:-1], theta.shape)
    out = np.empty(lead + (4,), dtype=axis.dtype)
    out[..., 0] = np.cos(half)
    out[..., 1:] = axis * np.sin(half)[..., None]
    return out


def from_rotate_about(axis_index, theta):
    """Rotation about a cardinal axis (axis_index 0 = x, 1 = y, 2 = z), Listing 11.5."""
    if axis_index not in (0, 1, 2):
        raise ValueError(f"from_rotate_about: axis_index must be 0 (x), 1 (y) or 2 (z), got {axis_index!r}")
    theta = as_float(theta)
    out = np.zeros(theta.shape + (4,), dtype=theta.dtype)
    out[..., 0] = np.cos(theta / 2)
    out[..., 1 + axis_index] = np.sin(theta / 2)
    return out


def rotation_angle(q):
    """theta = 2 atan2(||v||, w) in [0, 2 pi] (the book's 2 safeAcos(w), robust for non-unit q)."""
    q = _q(q)
    vn = np.sqrt(np.einsum("...i,...i->...", q[..., 1:], q[..., 1:]))
    return 2 * np.arctan2(vn, q[..., 0])


def rotation_axis(q):
    """The unit axis v/||v||; (1, 0, 0) for the identity, as getRotationAxis (Listing 11.5)."""
    q = _q(q)
    v = q[..., 1:]
    vn = np.sqrt(np.einsum("...i,...i->...", v, v))
    ok = vn > 0
    out = np.where(ok[..., None], v / np.where(ok, vn, 1)[..., None], 0)
    out[..., 0] = np.where(ok, out[..., 0], 1)
    return out


def to_axis_angle(q):
    """(axis (..., 3), angle (...)) with q = [cos(angle/2), sin(angle/2) axis]."""
    return rotation_axis(q), rotation_angle(q)


def angle_between(a, b):
    """The rotation angle (radians, [0, pi]) of the shortest displacement between the unit
    orientations a and b: twice the 4D angle, 4 atan2(|a - b'|, |a + b'|) with b' = +-b on a's
    side (accurate for nearly equal inputs, unlike 2 acos |a . b|)."""
    a, b = _pair(a, b)
    b = np.where((dot(a, b) < 0)[..., None], -b, b)
    return 4 * np.arctan2(_vector.magnitude(a - b), _vector.magnitude(a + b))


def to_matrix(q):
    """Eq 10.23 as (..., 3, 3): ``v @ to_matrix(q)`` rotates v by q (q unit, [w, x, y, z])."""
    q = _q(q)
    lead, (fq,) = flatten_batch([q], [1])
    out = np.empty((fq.shape[0], 3, 3), dtype=q.dtype)
    _kernels.quat_to_matrix(fq, out)
    return out.reshape(lead + (3, 3))


def from_matrix(m):
    """The rotation matrix m (row vectors, Eq 10.23 layout) as a unit quaternion (Listing 10.4).

    Builds from the largest of 4w^2-1, 4x^2-1, 4y^2-1, 4z^2-1 (that component positive), then
    normalizes; m is assumed orthogonal with det +1 (use ``matrix.orthogonalize`` first if not).
    """
    m = check_trailing(as_float(m), (3, 3), "m")
    lead, (fm,) = flatten_batch([m], [2])
    out = np.empty((fm.shape[0], 4), dtype=m.dtype)
    _kernels.matrix_to_quat(fm, out)
    return out.reshape(lead + (4,))


def rotate(q, v):
    """Rotate row vectors v (..., 3) by unit q: ``v @ to_matrix(q)`` (= book q^-1 [0, v] q)."""
    q, v = as_float(q, v)
    check_trailing(q, (4,), "q")
    check_trailing(v, (3,), "v")
    lead, (fq, fv) = flatten_batch([q, v], [1, 1])
    out = np.empty((fv.shape[0], 3), dtype=v.dtype)
    _kernels.rotate_vectors(fq, fv, out)
    return out.reshape(lead + (3,))


def slerp(q0, q1, t, shortest=True):
    """Spherical linear interpolation (Eq 10.19, Listing 10.2), broadcasting q0, q1 and t.

    ``shortest`` negates q1 where q0 . q1 < 0 (the shortest 4D arc, 10.4.13). t is not clamped:
    t outside [0, 1] extrapolates along the same great circle. Nearly parallel inputs use the
    normalized lerp (no NaN).
    """
    q0, q1, t = as_float(q0, q1, t)
    check_trailing(q0, (4,), "q0")
    check_trailing(q1, (4,), "q1")
    lead, (f0, f1, ft) = flatten_batch([q0, q1, t], [1, 1, 0])
    out = np.empty((f0.shape[0], 4), dtype=q0.dtype)
    _kernels.slerp(f0, f1, ft, bool(shortest), out)
    return out.reshape(lead + (4,))


def align_hemispheres(keys):
    """Negate keys (..., n, 4) along axis -2 so consecutive keys have a non-negative dot."""
    keys = check_trailing(as_float(keys), (4,), "keys").copy()
    for i in range(1, keys.shape[-2]):
        flip = dot(keys[..., i - 1, :], keys[..., i, :]) < 0
        keys[..., i, :] = np.where(flip[..., None], -keys[..., i, :], keys[..., i, :])
    return keys


def squad_control_points(keys):
    """The squad helper s_i for keys (..., n, 4), n >= 3 (Eq 10.20, corrected).

    s_i = exp(-(log(q_{i+1} q_i^-1) + log(q_{i-1} q_i^-1)) / 4) q_i in the book's product order
    (the printed second term log(q_i q_{i-1}^-1) is wrong). The end keys have no neighbour on
    one side; they are duplicated (s_1 = q_1, s_n = q_n). Keys are hemisphere-aligned first.
    """
    q = align_hemispheres(keys)
    n = q.shape[-2]
    if n < 2:
        raise ValueError(f"squad_control_points: need at least 2 keys along axis -2, got {n}")
    s = q.copy()
    if n > 2:
        mid, nxt, prv = q[..., 1:-1, :], q[..., 2:, :], q[..., :-2, :]
        inv = conjugate(mid)
        a = log(book_product(nxt, inv))
        b = log(book_product(prv, inv))
        s[..., 1:-1, :] = book_product(exp(-(a + b) / 4), mid)
    return s


def squad(q0, q1, s0, s1, h):
    """squad(q_i, q_{i+1}, s_i, s_{i+1}, h) = slerp(slerp(q_i, q_{i+1}, h), slerp(s_i, s_{i+1}, h),
    2h(1 - h)) (10.4.14); the inner slerps do not flip signs (keys come from
    ``squad_control_points``), so the curve is continuous across segments."""
    h = as_float(h)
    a = slerp(q0, q1, h, shortest=False)
    b = slerp(s0, s1, h, shortest=False)
    return slerp(a, b, 2 * h * (1 - h), shortest=False)
