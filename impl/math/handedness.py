"""Axis orientations and handedness of coordinate frames (2.2, 2.3, fig. 2.7 and 2.14).

A frame is given by its axes as rows, written in the book's coordinates: in 2D (right, up) of the
standard form (+x right, +y up); in 3D (right, up, forward) of the book's left-handed frame.
2.2: there are 8 axis orientations of a 2D frame, 4 rotations of the standard form and 4 flips
(mirror images), and every one can be rotated or flipped into the standard form.
2.3: frames of the same handedness rotate into each other, frames of opposite handedness do not;
det > 0 means the handedness of the reference frame (exercise 2's rule), so a 3D frame with
det > 0 is left-handed like the book's and one with det < 0 is right-handed.
"""
from __future__ import annotations

import numpy as np

from ._arrays import as_float
from .matrix import determinant, inverse, product
from .transform import rotate_axis, rotation_2d

__all__ = ["axis_orientations_2d", "to_standard_form_2d", "handedness", "clockwise_cycle"]

_MIRROR_2D = np.array([[-1.0, 0.0], [0.0, 1.0]])      # flip the x axis


def axis_orientations_2d() -> list[tuple[str, int, np.ndarray]]:
    """The 8 axis orientations of fig. 2.7 as (kind, quarter_turns, frame): ``("rotation", k,
    R(k 90 deg))`` for k = 0..3 and ``("flip", k, F R(k 90 deg))`` with F the mirror in the
    y axis. Entries are exactly 0 or +-1."""
    out = []
    for kind, base in (("rotation", np.eye(2)), ("flip", _MIRROR_2D)):
        for k in range(4):
            out.append((kind, k, np.rint(product(base, rotation_2d(k * np.pi / 2)))))
    return out


def to_standard_form_2d(frame) -> tuple[str, int]:
    """How a 2D frame with perpendicular unit axes (rows) is brought to the standard form: its
    (kind, quarter_turns) in :func:`axis_orientations_2d` ("rotation" = rotate it back by k quarter
    turns; "flip" = mirror it, then rotate)."""
    f = as_float(frame)
    if f.shape != (2, 2):
        raise ValueError(f"to_standard_form_2d: expected a 2x2 frame (axes as rows), got shape {f.shape}")
    for kind, k, m in axis_orientations_2d():
        if np.allclose(f, m, atol=1e-9):
            return kind, k
    raise ValueError("to_standard_form_2d: the frame's axes must be perpendicular unit vectors along "
                     f"the standard axes (entries 0 or +-1), got {f.tolist()}")


def handedness(frame) -> str:
    """Handedness of a frame (axes as rows, any lengths, need not be perpendicular).

    3D: "left" (det > 0, the book's, 2.3.4) or "right" (det < 0). 2D: "standard" (det > 0: a
    rotation of +x right, +y up) or "flipped" (det < 0: a mirror image). Axes that span less
    than the space (det 0) have no handedness: ValueError."""
    f = as_float(frame)
    if f.shape not in ((2, 2), (3, 3)):
        raise ValueError(f"handedness: expected a 2x2 or 3x3 frame (axes as rows), got shape {f.shape}")
    det = float(determinant(f))
    scale = float(np.prod(np.linalg.norm(f, axis=1)))
    if scale == 0.0 or abs(det) <= 1e-12 * scale:
        raise ValueError(f"handedness: the axes {f.tolist()} are linearly dependent (det {det:.3g}); "
                         "a frame needs independent axes")
    if f.shape == (2, 2):
        return "standard" if det > 0 else "flipped"
    return "left" if det > 0 else "right"


def clockwise_cycle(frame, axis: int) -> list[str]:
    """Fig. 2.14: the axes a clockwise rotation visits, looking from the +axis end toward the
    origin, written in the frame's own axis names, e.g. ``["+y", "+z", "-y", "-z", "+y"]``.

    Computed physically: "clockwise seen from the positive end" is a positive rotation under the
    left-hand rule (8.2.2) in the book's (left-handed) space, about the direction the frame's
    axis points; each image is expressed back in the frame's coordinates."""
    f = as_float(frame)
    if f.shape != (3, 3) or axis not in (0, 1, 2):
        raise ValueError(f"clockwise_cycle: expected a 3x3 frame and axis 0, 1 or 2, got shape {f.shape}, "
                         f"axis {axis!r}")
    f = f / np.linalg.norm(f, axis=1, keepdims=True)
    turn = rotate_axis(f[axis], np.pi / 2)
    to_frame = inverse(f)
    names = "xyz"
    start = f[1 if axis == 0 else 0]          # the figure starts at +y for x, else at +x
    out, v = [], start
    for _ in range(5):
        c = v @ to_frame
        i = int(np.argmax(np.abs(c)))
        if abs(abs(c[i]) - 1) > 1e-9:
            raise ValueError("clockwise_cycle: the frame's axes must be perpendicular")
        out.append(("+" if c[i] > 0 else "-") + names[i])
        v = v @ turn
    return out
