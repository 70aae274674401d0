"""Benchmark of impl.math (chapters 10-11) against scipy's Rotation and a plain numpy reference.

Usage: ``python tests/benchmarks/bench_math.py [--n 1000000] [--repeat 5]``. Prints a markdown
table and writes ``tests/benchmarks/results/math.md``. Batched kernels at N items (median of
``repeat`` runs, after a warm-up call that also compiles the numba kernels); single-object class
operations per call in microseconds (best of 15 timeit runs). Report ratios: the machine is shared.
"""

import argparse
import platform
import sys
import timeit
from pathlib import Path

import numba
import numpy as np
import scipy
from scipy.spatial.transform import Rotation as R

from _timing import median_of
from impl.math import Matrix4x3, Quaternion, Vector3, euler, quaternion as Q
from impl.math.vector_class import cross_product

OUT = Path(__file__).resolve().parent / "results" / "math.md"


# ---- the plain numpy references (w, x, y, z; row vectors, the book's Eq 10.23) ---------------------
def np_q2m(q):
    w, x, y, z = np.moveaxis(q, -1, 0)
    m = np.empty(q.shape[:-1] + (3, 3))
    m[..., 0, 0] = 1 - 2 * (y * y + z * z)
    m[..., 0, 1] = 2 * (x * y + w * z)
    m[..., 0, 2] = 2 * (x * z - w * y)
    m[..., 1, 0] = 2 * (x * y - w * z)
    m[..., 1, 1] = 1 - 2 * (x * x + z * z)
    m[..., 1, 2] = 2 * (y * z + w * x)
    m[..., 2, 0] = 2 * (x * z + w * y)
    m[..., 2, 1] = 2 * (y * z - w * x)
    m[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return m


def np_m2q(m):
    """Largest of 4w^2, 4x^2, 4y^2, 4z^2 (Listing 10.4), vectorized with take_along_axis."""
    d0, d1, d2 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    c = np.stack([1 + d0 + d1 + d2, 1 + d0 - d1 - d2, 1 - d0 + d1 - d2, 1 - d0 - d1 + d2], -1)
    s0, s1, s2 = m[..., 1, 2] - m[..., 2, 1], m[..., 2, 0] - m[..., 0, 2], m[..., 0, 1] - m[..., 1, 0]
    a01, a02, a12 = m[..., 0, 1] + m[..., 1, 0], m[..., 0, 2] + m[..., 2, 0], m[..., 1, 2] + m[..., 2, 1]
    rows = np.stack([np.stack([c[..., 0], s0, s1, s2], -1), np.stack([s0, c[..., 1], a01, a02], -1),
                     np.stack([s1, a01, c[..., 2], a12], -1), np.stack([s2, a02, a12, c[..., 3]], -1)], -2)
    q = np.take_along_axis(rows, c.argmax(-1)[..., None, None], -2)[..., 0, :]
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def np_qmul(a, b):
    """The book's product (Eq 10.13)."""
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + z1 * y2 - y1 * z2,
                     w1 * y2 + y1 * w2 + x1 * z2 - z1 * x2, w1 * z2 + z1 * w2 + y1 * x2 - x1 * y2], -1)


def np_slerp(p, q, t):
    d = np.einsum("...i,...i->...", p, q)
    q = np.where(d[..., None] < 0, -q, q)
    d = np.abs(d)
    th = np.arccos(np.minimum(d, 1.0))
    s = np.sin(th)
    small = s < 1e-9
    s = np.where(small, 1.0, s)
    a = np.where(small, 1 - t, np.sin((1 - t) * th) / s)
    b = np.where(small, t, np.sin(t * th) / s)
    r = a[..., None] * p + b[..., None] * q
    return r / np.linalg.norm(r, axis=-1, keepdims=True)


def np_rotate(q, v):
    return np.einsum("...i,...ij->...j", v, np_q2m(q))


def np_euler_o2i(e):
    h, p, b = np.moveaxis(e, -1, 0)
    ch, sh, cp, sp, cb, sb = np.cos(h), np.sin(h), np.cos(p), np.sin(p), np.cos(b), np.sin(b)
    m = np.empty(e.shape[:-1] + (3, 3))
    m[..., 0, 0] = ch * cb + sh * sp * sb
    m[..., 0, 1] = sb * cp
    m[..., 0, 2] = -sh * cb + ch * sp * sb
    m[..., 1, 0] = -ch * sb + sh * sp * cb
    m[..., 1, 1] = cb * cp
    m[..., 1, 2] = sb * sh + ch * sp * cb
    m[..., 2, 0] = sh * cp
    m[..., 2, 1] = -sp
    m[..., 2, 2] = ch * cp
    return m


def per_call_us(f, repeat=15, seconds=0.02):
    """Best of ``repeat`` runs of about ``seconds`` each (the minimum filters out the moments
    when other jobs hold the CPU)."""
    number = max(100, int(seconds / (timeit.timeit(f, number=100) / 100)))
    return min(timeit.repeat(f, number=number, repeat=repeat)) / number * 1e6


def quat_err(a, b):
    return float(np.max(np.minimum(np.abs(a - b).max(-1), np.abs(a + b).max(-1))))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args(argv)
    n, t = args.n, 0.3
    rng = np.random.default_rng(0)
    q1 = rng.normal(size=(n, 4))
    q1 /= np.linalg.norm(q1, axis=-1, keepdims=True)
    q2 = rng.normal(size=(n, 4))
    q2 /= np.linalg.norm(q2, axis=-1, keepdims=True)
    v = rng.normal(size=(n, 3))
    e = np.stack([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.5, 1.5, n), rng.uniform(-np.pi, np.pi, n)], -1)
    m = np_q2m(q1)
    m_t = np.ascontiguousarray(np.swapaxes(m, -1, -2))     # scipy's column-vector layout (untimed)
    r1, r2 = R.from_quat(q1, scalar_first=True), R.from_quat(q2, scalar_first=True)

    # correctness of everything timed, on the first 1000 items
    k = slice(0, 1000)
    checks = {
        "quaternion -> matrix": np.abs(Q.to_matrix(q1[k]) - np_q2m(q1[k])).max(),
        "matrix -> quaternion": quat_err(Q.from_matrix(m[k]), q1[k]),
        "quaternion product": np.abs(Q.book_product(q1[k], q2[k]) - np_qmul(q1[k], q2[k])).max(),
        "slerp": quat_err(Q.slerp(q1[k], q2[k], t), np_slerp(q1[k], q2[k], t)),
        "rotate vectors": np.abs(Q.rotate(q1[k], v[k]) - r1[k].apply(v[k])).max(),
        "Euler -> matrix": np.abs(euler.object_to_inertial_matrix(e[k]) - np_euler_o2i(e[k])).max(),
    }
    assert max(checks.values()) < 1e-12, checks

    cases = [
        ("quaternion -> matrix", lambda: Q.to_matrix(q1), lambda: np_q2m(q1), lambda: r1.as_matrix()),
        ("matrix -> quaternion", lambda: Q.from_matrix(m), lambda: np_m2q(m), lambda: R.from_matrix(m_t)),
        ("quaternion product", lambda: Q.book_product(q1, q2), lambda: np_qmul(q1, q2), lambda: r2 * r1),
        ("slerp", lambda: Q.slerp(q1, q2, t), lambda: np_slerp(q1, q2, t), lambda: r1 * (r1.inv() * r2) ** t),
        ("rotate vectors", lambda: Q.rotate(q1, v), lambda: np_rotate(q1, v), lambda: r1.apply(v)),
        ("Euler -> matrix", lambda: euler.object_to_inertial_matrix(e), lambda: np_euler_o2i(e),
         lambda: R.from_euler("YXZ", e).as_matrix()),
    ]
    batched = []
    for name, ours, ref, sp in cases:
        to, tn, ts = (median_of(f, args.repeat) for f in (ours, ref, sp))
        batched.append((name, to, tn, ts))
        print(f"{name:22s} ours {to * 1e3:8.2f} ms  numpy {tn * 1e3:8.2f} ms  scipy {ts * 1e3:8.2f} ms", flush=True)

    a, b = Vector3(1.0, 2.0, 3.0), Vector3(-4.0, 0.5, 2.0)
    na, nb = np.array([1.0, 2.0, 3.0]), np.array([-4.0, 0.5, 2.0])
    qa, qb = Quaternion(*q1[0]), Quaternion(*q2[0])
    nqa, nqb = q1[0].copy(), q2[0].copy()
    mat = Matrix4x3().setup_rotate(Vector3(0.0, 0.6, 0.8), 0.7).set_translation(Vector3(1.0, 2.0, 3.0))
    n43 = mat.to_matrix4()[:, :3].copy()
    lin, tr = n43[:3].copy(), n43[3].copy()
    single = [
        ("Vector3 add", lambda: a + b, lambda: na + nb),
        ("Vector3 dot", lambda: a * b, lambda: np.dot(na, nb)),
        ("Vector3 cross", lambda: cross_product(a, b), lambda: np.cross(na, nb)),
        ("Quaternion product", lambda: qa * qb, lambda: np_qmul(nqa, nqb)),
        ("Matrix4x3 * point", lambda: a * mat, lambda: na @ lin + tr),
    ]
    singles = []
    for name, ours, ref in single:
        uo, un = per_call_us(ours), per_call_us(ref)
        singles.append((name, uo, un))
        print(f"{name:22s} ours {uo:6.3f} us/call  numpy {un:6.3f} us/call", flush=True)
    ta, tb = (1.0, 2.0, 3.0), (-4.0, 0.5, 2.0)
    anchor = per_call_us(lambda: (ta[0] + tb[0], ta[1] + tb[1], ta[2] + tb[2]))
    print(f"{'anchor: tuple add':22s} {anchor:6.3f} us/call", flush=True)
    batched_single = ("batched Q.book_product on one (4,) pair", per_call_us(lambda: Q.book_product(nqa, nqb)))

    lines = [
        "# impl.math benchmark (tests/benchmarks/bench_math.py)", "",
        f"Python {sys.version.split()[0]}, numpy {np.__version__}, numba {numba.__version__}, "
        f"scipy {scipy.__version__}, {platform.machine()}, {platform.system()}; "
        f"N = {n:,}, median of {args.repeat} runs after a warm-up (numba compiled). "
        "The machine is shared with other jobs: read the ratios, not the absolute times.", "",
        "## Batched, N items (float64)", "",
        "| operation | impl.math (ms) | numpy ref (ms) | scipy Rotation (ms) | impl / numpy | impl / scipy |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for name, to, tn, ts in batched:
        lines.append(f"| {name} | {to * 1e3:.2f} | {tn * 1e3:.2f} | {ts * 1e3:.2f} | {to / tn:.2f} | {to / ts:.2f} |")
    lines += [
        "", "scipy forms: `as_matrix()`, `from_matrix()` (default, with its orthogonality checks), "
        "`r2 * r1`, `r1 * (r1.inv() * r2) ** t`, `apply(v)`, `from_euler('YXZ', e).as_matrix()`; "
        "the Rotation objects are built outside the timing. Ratios < 1 mean impl.math is faster.",
        "", "## Single-object class operations (float64)", "",
        "| operation | impl.math class (us/call) | numpy on one object (us/call) | numpy / impl |",
        "|---|---:|---:|---:|",
    ]
    for name, uo, un in singles:
        lines.append(f"| {name} | {uo:.3f} | {un:.3f} | {un / uo:.1f}x |")
    lines += ["", f"Load anchor measured in the same run: a plain-Python add of two 3-tuples costs {anchor:.3f} "
              "us/call, so the class operations cost "
              + ", ".join(f"{uo / anchor:.1f}x" for _, uo, _ in singles) + " of it (same order as the table).",
              "", f"For comparison, the {batched_single[0]}: {batched_single[1]:.2f} us/call "
              "(the batched API is for arrays; use the classes for single objects).",
              "", "Agreement of every timed kernel with the references on 1,000 items: max error "
              f"{max(checks.values()):.1e}.", ""]
    text = "\n".join(lines)
    print()
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)


if __name__ == "__main__":
    main()
