"""The classic triangle BSP tree (16.5.1).

Each node's splitting plane is the plane of one of its triangles (``p . n = d`` with the front
normal ``n = cross(p1 - p0, p2 - p0)``, 12.5.2); triangles coplanar with it are stored at the
node, the others go to the front or back child, and straddling triangles are **split** along the
plane (their pieces keep the winding and remember their source triangle).

Root choice: ``candidates`` triangles are drawn at random (seeded) and scored by
``-(w_split * splits + w_balance * |front - back|)``; the best one splits. ``candidates=1`` is the
book's plain random choice; ``candidates >= n`` scores every triangle (greedy per level).
Degenerate (zero-area) triangles cannot define a plane and are dropped (they are invisible).

Traversal: back-to-front (painter's order) and front-to-back from an eye point, point location,
and a ray cast that visits the near side first and stops once a hit is nearer than the plane.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from impl.geometry import intersect_rays_triangles

__all__ = ["TriangleBSP", "build_triangle_bsp", "split_triangles"]


def split_triangles(tris: np.ndarray, dist: np.ndarray, eps: float):
    """Split triangles ``(m, 3, 3)`` with signed vertex distances ``dist`` ``(m, 3)`` along the
    plane (Sutherland-Hodgman on each side, then a fan): ``(front, front_owner, back,
    back_owner)``, the pieces ``(p, 3, 3)`` with the row of the triangle each came from. Pieces
    keep the winding; vertices within ``eps`` of the plane go to both sides."""
    tris, dist = np.asarray(tris, float).reshape(-1, 3, 3), np.asarray(dist, float).reshape(-1, 3)
    nxt = [1, 2, 0]
    da, db = dist, dist[:, nxt]
    crossing = ((da > eps) & (db < -eps)) | ((da < -eps) & (db > eps))
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(crossing, da / (da - db), 0.0)
    cuts = tris + s[..., None] * (tris[:, nxt] - tris)                  # (m, 3, 3) edge points
    out = []
    for keep in (da >= -eps, da <= eps):                               # front side, back side
        pts = np.stack([tris, cuts], axis=2).reshape(-1, 6, 3)          # v0, cut01, v1, cut12, ...
        valid = np.stack([keep, crossing], axis=2).reshape(-1, 6)
        order = np.argsort(~valid, axis=1, kind="stable")               # valid points first
        pts = np.take_along_axis(pts, order[..., None], axis=1)
        count = valid.sum(axis=1)
        first = count >= 3
        second = count >= 4
        pieces = np.concatenate([pts[first][:, [0, 1, 2]], pts[second][:, [0, 2, 3]]])
        owner = np.concatenate([np.flatnonzero(first), np.flatnonzero(second)])
        out += [pieces, owner]
    return tuple(out)


@dataclass(frozen=True)
class TriangleBSP:
    normal: np.ndarray          # (M, 3) unit plane normals
    d: np.ndarray               # (M,)
    front: np.ndarray           # (M,) child index, -1 = empty (a leaf region)
    back: np.ndarray            # (M,)
    node_start: np.ndarray      # (M + 1,) CSR into node_fragments
    node_fragments: np.ndarray  # fragments stored (coplanar) at each node
    fragments: np.ndarray       # (F, 3, 3) the stored triangles after splitting
    source: np.ndarray          # (F,) index of the input triangle each fragment came from
    triangles: np.ndarray       # (T, 3, 3) the input triangles
    splits: int                 # triangles split during construction
    dropped: np.ndarray         # input triangles dropped as degenerate

    @property
    def node_count(self) -> int:
        return len(self.d)

    def depth(self) -> int:
        best, stack = 0, [(0, 1)] if self.node_count else []
        while stack:
            k, lv = stack.pop()
            best = max(best, lv)
            stack += [(c, lv + 1) for c in (self.front[k], self.back[k]) if c >= 0]
        return best

    def fragments_at(self, node: int) -> np.ndarray:
        return self.node_fragments[self.node_start[node]:self.node_start[node + 1]]

    def side(self, node: int, point) -> float:
        """Signed distance of ``point`` to the node's plane (positive in front, 12.5.4)."""
        return float(np.asarray(point, float) @ self.normal[node] - self.d[node])

    def back_to_front(self, eye) -> np.ndarray:
        """Fragment indices in painter's order from ``eye``: at each node, the far side, then the
        node's own triangles, then the near side (16.5)."""
        order, stack = [], [("node", 0)] if self.node_count else []
        while stack:
            kind, k = stack.pop()
            if kind == "emit":
                order.extend(self.fragments_at(k).tolist())
                continue
            near, far = (self.front[k], self.back[k]) if self.side(k, eye) >= 0 \
                else (self.back[k], self.front[k])
            for item in (("node", near), ("emit", k), ("node", far)):   # popped in reverse
                if item[0] == "emit" or item[1] >= 0:
                    stack.append(item)
        return np.array(order, int)

    def front_to_back(self, eye) -> np.ndarray:
        """Fragment indices nearest-first (the reverse of painter's order)."""
        return self.back_to_front(eye)[::-1]

    def locate(self, point) -> list[tuple[int, str]]:
        """Point location: the path of (node, "front" | "back") from the root to the leaf region
        holding ``point`` (on a plane counts as front)."""
        path, k = [], 0 if self.node_count else -1
        while k >= 0:
            side = "front" if self.side(k, point) >= 0 else "back"
            path.append((k, side))
            k = self.front[k] if side == "front" else self.back[k]
        return path

    def ray_cast(self, org, delta, min_t: float = 1.0) -> tuple[float, int, int]:
        """Nearest hit of ``org + t delta, t in [0, min_t]``: ``(t, source triangle, nodes
        visited)``, ``(min_t, -1, n)`` on a miss. Node triangles are tested as their source
        triangles (split seams cannot leak rays)."""
        org, delta = np.asarray(org, float), np.asarray(delta, float)
        best = [float(min_t), -1, 0]

        def test_node(k):
            src = np.unique(self.source[self.fragments_at(k)])
            tris = self.triangles[src]
            t = intersect_rays_triangles(org, delta, tris[:, 0], tris[:, 1], tris[:, 2],
                                         t_max=best[0], cull="none").t
            if len(t) and t.min() < best[0]:
                best[0], best[1] = float(t.min()), int(src[np.argmin(t)])

        # Depth-first with an explicit stack (trees of curved meshes can be hundreds deep):
        # ("visit", node, t0, t1) and ("plane", node, t_plane, t1) = "after the near side".
        stack = [("visit", 0, 0.0, float(min_t))] if self.node_count else []
        while stack:
            kind, k, t0, t1 = stack.pop()
            if kind == "plane":
                if best[0] < t0:
                    continue                  # a hit nearer than the plane: skip the far side
                test_node(k)
                entered = self.front[k] if float(delta @ self.normal[k]) > 0 else self.back[k]
                stack.append(("visit", entered, t0, min(t1, best[0])))
                continue
            if k < 0 or t0 > t1:
                continue
            best[2] += 1
            n, d = self.normal[k], self.d[k]
            denom = float(delta @ n)
            start = float(org @ n - d) + t0 * denom
            if denom == 0.0:                  # parallel: stays on its side (both if in the plane)
                if start >= 0:
                    stack.append(("visit", self.front[k], t0, t1))
                if start <= 0:
                    stack.append(("visit", self.back[k], t0, t1))
                continue
            t_plane = (d - float(org @ n)) / denom
            entered, left = (self.front[k], self.back[k]) if denom > 0 else (self.back[k], self.front[k])
            if t_plane < t0:                  # crossed before the segment starts
                stack.append(("visit", entered, t0, t1))
            elif t_plane > t1:                # crosses after it ends
                stack.append(("visit", left, t0, t1))
            else:                             # near side, then the plane's triangles, far side
                stack.append(("plane", k, t_plane, t1))
                stack.append(("visit", left, t0, t_plane))
        return best[0], best[1], best[2]


class _Fragments:
    """Growable arrays of fragments: vertices, unit normals, source triangle ids."""

    def __init__(self, tris, normals, source):
        self.tri, self.normal, self.source = tris.copy(), normals.copy(), source.copy()
        self.count = len(tris)

    def add(self, tris, normal, source) -> np.ndarray:
        if self.count + len(tris) > len(self.tri):
            cap = max(2 * len(self.tri), self.count + len(tris))
            for name in ("tri", "normal", "source"):
                old = getattr(self, name)
                grown = np.empty((cap,) + old.shape[1:], old.dtype)
                grown[:self.count] = old[:self.count]
                setattr(self, name, grown)
        new = np.arange(self.count, self.count + len(tris))
        self.tri[new], self.normal[new], self.source[new] = tris, normal, source
        self.count += len(tris)
        return new


def build_triangle_bsp(triangles, *, candidates: int = 8, seed: int = 0, w_split: float = 3.0,
                       w_balance: float = 1.0, eps: float | None = None) -> TriangleBSP:
    """Build the classic BSP of triangles ``(T, 3, 3)`` (16.5.1; see the module docstring).
    ``eps``: plane thickness for "on the plane" (default 1e-9 x the scene extent)."""
    tris = np.asarray(triangles, float).reshape(-1, 3, 3)
    if candidates < 1:
        raise ValueError(f"build_triangle_bsp: expected candidates >= 1, got {candidates}. Use 1 "
                         f"for the book's random choice or more to score that many planes.")
    if eps is None:
        eps = 1e-9 * max(1.0, float(np.abs(tris).max(initial=0.0)))
    normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    length = np.linalg.norm(normals, axis=1)
    good = length > eps * eps
    rng = np.random.default_rng(seed)
    frags = _Fragments(tris[good], normals[good] / length[good, None], np.flatnonzero(good))
    node_n, node_d, front, back, node_frags = [], [], [], [], []
    splits = 0
    stack = [(np.arange(frags.count), -1, "")] if frags.count else []
    while stack:
        items, parent, side = stack.pop()
        if len(items) == 0:
            continue
        k = len(node_d)
        if parent >= 0:
            (front if side == "front" else back)[parent] = k
        cand = items if len(items) <= candidates else rng.choice(items, candidates, replace=False)
        verts = frags.tri[items]                                           # (n, 3, 3)
        cn = frags.normal[cand]                                            # (c, 3)
        cd = np.einsum("cj,cj->c", cn, frags.tri[cand, 0])
        dist = np.einsum("nvj,cj->cnv", verts, cn) - cd[:, None, None]     # (c, n, 3)
        lo, hi = dist.min(axis=2), dist.max(axis=2)
        is_front = (lo >= -eps) & (hi > eps)
        is_back = (hi <= eps) & (lo < -eps)
        is_on = (lo >= -eps) & (hi <= eps)
        n_split = (~(is_front | is_back | is_on)).sum(1)
        score = -(w_split * n_split + w_balance * np.abs(is_front.sum(1) - is_back.sum(1)))
        best = int(np.argmax(score))
        node_n.append(cn[best]), node_d.append(cd[best]), front.append(-1), back.append(-1)
        node_frags.append(items[is_on[best]])
        straddle = np.flatnonzero(~(is_front[best] | is_back[best] | is_on[best]))
        sides = {"front": [items[is_front[best]]], "back": [items[is_back[best]]]}
        if len(straddle):
            splits += len(straddle)
            parents = items[straddle]
            front_p, front_o, back_p, back_o = split_triangles(frags.tri[parents], dist[best, straddle], eps)
            for name, pieces, owner in (("front", front_p, front_o), ("back", back_p, back_o)):
                area2 = np.linalg.norm(np.cross(pieces[:, 1] - pieces[:, 0], pieces[:, 2] - pieces[:, 0]), axis=1)
                keep = area2 > eps * eps                               # drop invisible slivers
                src = parents[owner[keep]]
                sides[name].append(frags.add(pieces[keep], frags.normal[src], frags.source[src]))
        stack.append((np.concatenate(sides["back"]), k, "back"))
        stack.append((np.concatenate(sides["front"]), k, "front"))
    # Keep only the fragments stored at nodes (split triangles were replaced by their pieces).
    stored = np.concatenate(node_frags).astype(int) if node_frags else np.zeros(0, int)
    counts = [len(f) for f in node_frags]
    return TriangleBSP(
        normal=np.array(node_n).reshape(-1, 3), d=np.array(node_d, float),
        front=np.array(front, int), back=np.array(back, int),
        node_start=np.concatenate([[0], np.cumsum(counts)]).astype(int),
        node_fragments=np.arange(len(stored)),
        fragments=frags.tri[stored].reshape(-1, 3, 3),
        source=frags.source[stored].astype(int),
        triangles=tris, splits=splits, dropped=np.flatnonzero(~good))
