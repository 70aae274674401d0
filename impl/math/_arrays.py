"""Array plumbing shared by the batched math functions (dtype rule, shape checks, flattening).

Dtype rule (every batched function): the result has the common floating dtype of the array
inputs; Python scalars do not promote (float32 arrays stay float32), integer/bool input is
computed in float64.
"""

import math

import numpy as np

__all__ = ["float_dtype", "as_float", "check_trailing", "flatten_batch"]


def float_dtype(*xs):
    """Common floating dtype of ``xs`` (Python scalars are weak, ints become float64)."""
    parts = [x if isinstance(x, (int, float, np.ndarray, np.generic)) else np.asarray(x) for x in xs]
    dt = np.result_type(*parts)
    return dt if np.issubdtype(dt, np.floating) else np.dtype(np.float64)


def as_float(*xs):
    """Convert ``xs`` to arrays of their common floating dtype (a tuple, or one array for one input)."""
    first = xs[0]
    if type(first) is np.ndarray and first.dtype.kind == "f" and all(
            type(x) is np.ndarray and x.dtype == first.dtype for x in xs):
        return first if len(xs) == 1 else xs          # fast path: already one float dtype
    dt = float_dtype(*xs)
    out = tuple(np.asarray(x, dtype=dt) for x in xs)
    return out[0] if len(out) == 1 else out


def check_trailing(a, trailing, name):
    """Raise ValueError unless ``a.shape`` ends with ``trailing`` (a tuple of ints)."""
    k = len(trailing)
    if a.ndim < k or tuple(a.shape[a.ndim - k:]) != tuple(trailing):
        want = "(..., " + ", ".join(str(t) for t in trailing) + ")"
        raise ValueError(f"{name}: expected an array of shape {want}, got shape {a.shape}; "
                         f"pass {name} with its last axes sized {tuple(trailing)}")
    return a


def flatten_batch(arrays, cores):
    """Broadcast the leading shapes of ``arrays`` and flatten them to one batch axis.

    ``cores[i]`` is the number of trailing (per-item) axes of ``arrays[i]``. Returns
    ``(lead_shape, flat_arrays)`` where each flat array has shape ``(N, *core_shape)`` and may be a
    zero-stride view when an input is broadcast (the kernels accept any strides).
    """
    leads = [a.shape[:a.ndim - c] for a, c in zip(arrays, cores)]
    if all(lead == leads[0] for lead in leads):       # fast path: nothing to broadcast
        n = math.prod(leads[0])
        return leads[0], [a.reshape((n,) + a.shape[a.ndim - c:]) for a, c in zip(arrays, cores)]
    lead = np.broadcast_shapes(*leads)
    n = math.prod(lead)
    flat = []
    for a, c in zip(arrays, cores):
        core = a.shape[a.ndim - c:]
        b = np.broadcast_to(a, lead + core).reshape((n,) + core)
        flat.append(b)
    return lead, flat
