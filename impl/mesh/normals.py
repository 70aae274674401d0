"""Surface normals of a triangle mesh (12.5.2 per triangle, 14.2.2 per vertex).

Clockwise-from-outside winding in the left-handed frame: ``cross(p1 - p0, p2 - p0)``
points outward. A degenerate triangle has the normal 0 (never NaN); a vertex whose
neighbouring normals cancel (the billboard pitfall of 14.2.2) also gets 0.
"""

import numpy as np


def _normalize(vectors):
    length = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return np.divide(vectors, length, out=np.zeros_like(vectors), where=length > 1e-300)


def face_cross(positions, indices):
    """Unnormalised ``cross(p1 - p0, p2 - p0)`` per triangle ``(F, 3)``; its length is 2 * area."""
    positions = np.asarray(positions, dtype=np.float64)
    indices = np.asarray(indices).reshape(-1, 3)
    p0 = positions[indices[:, 0]]
    e1, e2 = positions[indices[:, 1]] - p0, positions[indices[:, 2]] - p0
    return np.stack([e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1],
                     e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2],
                     e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]], axis=1)


def face_normals(positions, indices):
    """Unit outward normal per triangle ``(F, 3)`` (12.5.2); 0 for zero-area triangles."""
    return _normalize(face_cross(positions, indices))


def corner_angles(positions, indices):
    """Interior angle ``(F, 3)`` of each triangle at each of its three corners (radians)."""
    p = np.asarray(positions, dtype=np.float64)[np.asarray(indices)]
    angles = np.zeros(p.shape[:2])
    for k in range(3):
        a = _normalize(p[:, (k + 1) % 3] - p[:, k])
        b = _normalize(p[:, (k + 2) % 3] - p[:, k])
        angles[:, k] = np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0))
    return angles


def vertex_normals(positions, indices, weighting="average"):
    """Unit vertex normals ``(V, 3)`` from the adjacent faces (14.2.2).

    ``weighting="average"``: the book's rule, the mean of the adjacent unit face normals
    (coplanar neighbours bias the result, as the book warns); ``"angle"``: each face normal
    weighted by the triangle's angle at the vertex (independent of how a face is split).
    Unused vertices and cancelling normals give 0.
    """
    positions = np.asarray(positions, dtype=np.float64)
    indices = np.asarray(indices)
    normals = face_normals(positions, indices)
    if weighting == "average":
        weights = np.ones(indices.shape)
    elif weighting == "angle":
        weights = corner_angles(positions, indices)
    else:
        raise ValueError(f"weighting: expected 'average' or 'angle', got {weighting!r}")
    corners = indices.reshape(-1)
    weighted = (normals[:, None, :] * weights[:, :, None]).reshape(-1, 3)
    total = np.stack([np.bincount(corners, weighted[:, c], minlength=len(positions)) for c in range(3)],
                     axis=1).astype(np.float64)        # bincount of no corners is int64
    return _normalize(total)
