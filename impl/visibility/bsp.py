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

__all__ = ["TriangleBSP", "build_triangle_bsp", "split_triangle"]


def split_triangle(tri: np.ndarray, dist: np.ndarray, eps: float):
    """Split triangle ``(3, 3)`` with signed vertex distances ``dist`` into its front and back
    pieces (lists of ``(3, 3)`` triangles, fan-triangulated, winding kept)."""
    front, back = [], []
    for i in range(3):
        j = (i + 1) % 3
        a, da, b, db = tri[i], dist[i], tri[j], dist[j]
        if da >= -eps:
            front.append(a)
        if da <= eps:
            back.append(a)
        if (da > eps and db < -eps) or (da < -eps and db > eps):
            p = a + (da / (da - db)) * (b - a)
            front.append(p)
            back.append(p)

    def fan(poly):
        return [np.array([poly[0], poly[k], poly[k + 1]]) for k in range(1, len(poly) - 1)]

    return fan(front), fan(back)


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

        def visit(k, t0, t1):
            if k < 0 or t0 > t1:
                return
            best[2] += 1
            n, d = self.normal[k], self.d[k]
            denom = float(delta @ n)
            start = float(org @ n - d) + t0 * denom
            if denom == 0.0:                  # parallel: stays on its side (both if in the plane)
                if start >= 0:
                    visit(self.front[k], t0, t1)
                if start <= 0:
                    visit(self.back[k], t0, t1)
                return
            t_plane = (d - float(org @ n)) / denom
            entered, left = (self.front[k], self.back[k]) if denom > 0 else (self.back[k], self.front[k])
            if t_plane < t0:                  # crossed before the segment starts
                visit(entered, t0, t1)
            elif t_plane > t1:                # crosses after it ends
                visit(left, t0, t1)
            else:                             # near side, the plane's triangles, far side
                visit(left, t0, t_plane)
                if best[0] < t_plane:
                    return
                test_node(k)
                visit(entered, t_plane, min(t1, best[0]))

        if self.node_count:
            visit(0, 0.0, float(min_t))
        return best[0], best[1], best[2]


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
    frags = [t for t in tris[good]]
    source = list(np.flatnonzero(good))
    frag_n = [n for n in normals[good] / length[good, None]]
    node_n, node_d, front, back, node_frags = [], [], [], [], []
    splits = 0
    stack = [(np.arange(len(frags)), -1, "")] if frags else []
    while stack:
        items, parent, side = stack.pop()
        if len(items) == 0:
            continue
        k = len(node_d)
        if parent >= 0:
            (front if side == "front" else back)[parent] = k
        cand = items if len(items) <= candidates else rng.choice(items, candidates, replace=False)
        verts = np.array([frags[i] for i in items])                       # (n, 3, 3)
        cn = np.array([frag_n[i] for i in cand])                           # (c, 3)
        cd = np.einsum("cj,cj->c", cn, np.array([frags[i][0] for i in cand]))
        dist = np.einsum("nvj,cj->cnv", verts, cn) - cd[:, None, None]     # (c, n, 3)
        is_front = np.all(dist >= -eps, 2) & np.any(dist > eps, 2)
        is_back = np.all(dist <= eps, 2) & np.any(dist < -eps, 2)
        is_on = np.all(np.abs(dist) <= eps, 2)
        n_split = (~(is_front | is_back | is_on)).sum(1)
        score = -(w_split * n_split + w_balance * np.abs(is_front.sum(1) - is_back.sum(1)))
        best = int(np.argmax(score))
        node_n.append(cn[best]), node_d.append(cd[best]), front.append(-1), back.append(-1)
        node_frags.append(items[is_on[best]])
        front_items, back_items = list(items[is_front[best]]), list(items[is_back[best]])
        for pos in np.flatnonzero(~(is_front[best] | is_back[best] | is_on[best])):
            i = items[pos]
            splits += 1
            pieces_f, pieces_b = split_triangle(frags[i], dist[best, pos], eps)
            for pieces, out in ((pieces_f, front_items), (pieces_b, back_items)):
                for piece in pieces:
                    pn = np.cross(piece[1] - piece[0], piece[2] - piece[0])
                    if np.linalg.norm(pn) <= eps * eps:
                        continue                                         # sliver: invisible
                    out.append(len(frags))
                    frags.append(piece), source.append(source[i]), frag_n.append(frag_n[i])
        stack.append((np.array(back_items, int), k, "back"))
        stack.append((np.array(front_items, int), k, "front"))
    # Keep only the fragments stored at nodes (split triangles were replaced by their pieces).
    stored = np.concatenate(node_frags).astype(int) if node_frags else np.zeros(0, int)
    counts = [len(f) for f in node_frags]
    return TriangleBSP(
        normal=np.array(node_n).reshape(-1, 3), d=np.array(node_d, float),
        front=np.array(front, int), back=np.array(back, int),
        node_start=np.concatenate([[0], np.cumsum(counts)]).astype(int),
        node_fragments=np.arange(len(stored)),
        fragments=np.array([frags[i] for i in stored]).reshape(-1, 3, 3),
        source=np.array(source, int)[stored] if len(stored) else np.zeros(0, int),
        triangles=tris, splits=splits, dropped=np.flatnonzero(~good))
