"""Input checks shared by the geometry modules (shapes and dtypes at the public boundary)."""

import numpy as np


def as_float(name, value):
    """``value`` as a floating array (float32 stays float32, everything else becomes float64)."""
    array = np.asarray(value)
    if array.dtype == np.float32 or array.dtype == np.float64:
        return array
    if array.dtype.kind not in "biuf":
        raise ValueError(f"Expected `{name}` to be numeric, got dtype {array.dtype}.")
    return array.astype(np.float64)


def as_vectors(name, value, dim=3):
    """``value`` as a float array of shape ``(..., dim)``; raises ValueError naming the shape."""
    array = as_float(name, value)
    if array.ndim == 0 or array.shape[-1] != dim:
        raise ValueError(
            f"Expected `{name}` to have shape (..., {dim}), got {array.shape}. "
            f"Pass {dim}-component vectors along the last axis."
        )
    return array


def as_point_list(name, value, dim=None, minimum=1):
    """``value`` as a float array of shape ``(..., N, dim)`` with ``N >= minimum``."""
    array = as_float(name, value)
    dims = (2, 3) if dim is None else (dim,)
    if array.ndim < 2 or array.shape[-1] not in dims or array.shape[-2] < minimum:
        wanted = " or ".join(str(d) for d in dims)
        raise ValueError(
            f"Expected `{name}` to have shape (..., N, {wanted}) with N >= {minimum}, "
            f"got {array.shape}."
        )
    return array


def dot(a, b):
    """Dot product over the last axis, broadcasting the leading ones."""
    return np.sum(a * b, axis=-1)


def safe_divide(numerator, denominator, fill=0.0):
    """``numerator / denominator`` where the denominator is nonzero, ``fill`` elsewhere (no warnings)."""
    numerator, denominator = np.broadcast_arrays(np.asarray(numerator), np.asarray(denominator))
    out = np.full(numerator.shape, fill, dtype=np.result_type(numerator, denominator, np.float32))
    np.divide(numerator, denominator, out=out, where=denominator != 0)
    return out


def pad_to_3d(points):
    """2D points (..., 2) become (..., 3) with z = 0; 3D points are returned unchanged."""
    if points.shape[-1] == 3:
        return points
    return np.concatenate([points, np.zeros(points.shape[:-1] + (1,), points.dtype)], axis=-1)
