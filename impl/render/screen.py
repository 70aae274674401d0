"""Clip -> screen mapping (15.3.4, eq. 15.6 with the sign the OCR lost): screen y points down.

``x_s = x_clip * W / (2 w) + cx``, ``y_s = -y_clip * H / (2 w) + cy``, with the window centre
``c = winPos + winRes / 2``; pixel (i, j) covers [i, i+1) x [j, j+1), its centre is (i+0.5, j+0.5).
"""
from __future__ import annotations

import numpy as np


def clip_to_screen(clip, width: float, height: float, win_pos=(0.0, 0.0)) -> np.ndarray:
    """(..., 4) clip-space points -> (..., 3) screen (x, y, 1/w); w is kept (as 1/w) for the
    depth buffer and perspective-correct interpolation (15.3.4)."""
    clip = np.asarray(clip, dtype=np.float64)
    inv_w = 1.0 / clip[..., 3]
    x = clip[..., 0] * inv_w * (width / 2.0) + (win_pos[0] + width / 2.0)
    y = -clip[..., 1] * inv_w * (height / 2.0) + (win_pos[1] + height / 2.0)
    return np.stack([x, y, inv_w], axis=-1)
