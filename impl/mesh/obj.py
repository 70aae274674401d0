"""Wavefront OBJ reading: ``v x y z``, ``vt u v``, ``vn x y z`` and ``f`` lines with corners
``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` (1-based; negative = relative to the end so far).
Other statements (``o``, ``g``, ``s``, ``usemtl``, ``mtllib``, ``l``, ``p``) are ignored.

Positions are parsed as float64 (exactly as written). Where every corner of a vertex uses the
same texture coordinate and normal, vertex k is the file's k-th ``v``; otherwise each distinct
(v, vt, vn) corner becomes its own vertex, in order of first use. The usual layout is parsed in
bulk with numpy (a 518k-triangle OBJ in ~5x VTK's time, 2x faster than line by line); tabs,
leading blanks, mixed corner formats and every error go through the line parser, which names
the line.
"""
from __future__ import annotations

import io
import warnings
from array import array
from pathlib import Path

import numpy as np

from .mesh_files import MeshFileError, assemble
from .trimesh import TriMesh


def read_obj(path: Path, max_vertices: int | None = None, max_faces: int | None = None) -> TriMesh:
    """Read the OBJ file at ``path``; raises :class:`MeshFileError` for anything malformed.
    The usual layout is parsed in bulk (:func:`_tables_fast`); anything else, and every error,
    goes through the line-by-line parser (:func:`_tables_by_line`), which names the line."""
    data = path.read_bytes()
    tables = _tables_fast(path, data, max_vertices, max_faces)
    if tables is None:
        tables = _tables_by_line(path, data, max_vertices, max_faces)
    positions, uv_table, normal_table, corners, counts = tables
    _check_ranges(path, corners, (len(positions), len(uv_table), len(normal_table)))
    for k, name in ((1, "texture coordinate (vt)"), (2, "normal (vn)")):
        given = corners[:, k] >= 0
        if given.any() and not given.all():
            raise MeshFileError(path, f"some face corners name a {name} and others do not",
                                f"Give every corner a {name.split()[-1][1:-1]} index or none.")
    flat, rows = _vertices(corners)
    has_uv, has_normal = (bool(len(corners)) and corners[0, k] >= 0 for k in (1, 2))
    if rows is not None:                                  # split: one vertex per distinct corner
        positions = positions[corners[rows, 0]]
        uvs = uv_table[corners[rows, 1]] if has_uv else None
        normals = normal_table[corners[rows, 2]] if has_normal else None
    else:
        uvs = _per_vertex(uv_table, corners, 1, len(positions)) if has_uv else None
        normals = _per_vertex(normal_table, corners, 2, len(positions)) if has_normal else None
    return assemble(path, positions, counts, flat, normals, uvs)


def _tables_by_line(path, data: bytes, max_vertices, max_faces):
    """-> (positions, uvs, normals, corners (N, 3) of (v, vt, vn) with -1 = absent, counts)."""
    store = {b"v": array("d"), b"vt": array("d"), b"vn": array("d")}
    width = {b"v": 3, b"vt": 2, b"vn": 3}
    counts, corners = array("q"), array("q")          # corners: (v, vt, vn) triples, -1 = absent
    for number, line in enumerate(data.split(b"\n"), start=1):
        words = line.split()
        if not words or words[0].startswith(b"#"):
            continue
        key = words[0]
        try:
            if key in store:
                values = [float(w) for w in words[1:1 + width[key]]]
                if len(values) < width[key] - (1 if key == b"vt" else 0):
                    raise ValueError(f"expected {width[key]} numbers")
                store[key].extend(values + [0.0] * (width[key] - len(values)))
                if key == b"v" and max_vertices is not None and len(store[key]) > 3 * max_vertices:
                    raise MeshFileError(path, f"the file has more than {max_vertices} vertices (the limit)",
                                        "Decimate the mesh or raise the limit.", limit="vertices",
                                        asked=len(store[key]) // 3)
            elif key == b"f":
                if len(words) < 4:
                    raise ValueError("a face needs at least 3 corners")
                for word in words[1:]:
                    corners.extend(_corner(word, len(store[b"v"]) // 3, len(store[b"vt"]) // 2,
                                           len(store[b"vn"]) // 3))
                counts.append(len(words) - 1)
                if max_faces is not None and len(counts) > max_faces:
                    raise MeshFileError(path, f"the file has more than {max_faces} faces (the limit)",
                                        "Decimate the mesh or raise the limit.", limit="faces",
                                        asked=len(counts))
        except (ValueError, OverflowError) as err:
            if isinstance(err, MeshFileError):
                raise
            text = line.decode("utf-8", "replace").strip()[:60]
            raise MeshFileError(path, f"line {number} ({text!r}): {err}",
                                "Fix that line or re-export the mesh.") from None
    return (np.frombuffer(store[b"v"], np.float64).reshape(-1, 3), np.frombuffer(store[b"vt"], np.float64).reshape(-1, 2),
            np.frombuffer(store[b"vn"], np.float64).reshape(-1, 3), np.frombuffer(corners, np.int64).reshape(-1, 3),
            np.frombuffer(counts, np.int64))


KINDS = {"v": 1, "vt": 2, "vn": 3, "f": 4}


def _tables_fast(path, data: bytes, max_vertices, max_faces):
    """The tables of a file in the usual layout (``key value ...`` lines, one corner format),
    parsed in bulk with numpy (lines classified by their first bytes, each kind's lines cut out
    with one mask); None when anything is unusual or wrong."""
    buf = np.frombuffer(data + b"\n", np.uint8)
    stops = np.flatnonzero(buf == 10)
    starts = np.concatenate([[0], stops[:-1] + 1])
    padded = np.concatenate([buf, np.zeros(3, np.uint8)])
    first, second, third = (np.where(starts + k < stops, padded[starts + k], 0) for k in range(3))
    if np.any(np.isin(first, (9, 32))) or np.any(np.isin(first, (ord("v"), ord("f"))) & (second == 9)):
        return None                                      # tabs or leading blanks: the line parser
    kind = np.zeros(len(starts), np.int8)
    v, f = first == ord("v"), first == ord("f")
    kind[v & (second == 32)] = KINDS["v"]
    kind[v & (second == ord("t")) & (third == 32)] = KINDS["vt"]
    kind[v & (second == ord("n")) & (third == 32)] = KINDS["vn"]
    kind[f & (second == 32)] = KINDS["f"]
    counts = {key: int(np.count_nonzero(kind == k)) for key, k in KINDS.items()}
    for key, limit, what in (("v", max_vertices, "vertices"), ("f", max_faces, "faces")):
        if limit is not None and counts[key] > limit:
            raise MeshFileError(path, f"the file has {counts[key]} {what}, more than the limit of {limit}",
                                "Decimate the mesh or raise the limit.", limit=what, asked=counts[key])
    work = buf.copy()
    for k, width in ((1, 1), (2, 2), (3, 2), (4, 1)):    # blank the keyword, keep the numbers
        for j in range(width):
            work[starts[kind == k] + j] = 32
    byte_kind = np.repeat(kind, stops - starts + 1)
    text = {key: work[byte_kind == k].tobytes().decode("latin-1") for key, k in KINDS.items()}
    tables = [_numbers(text[key], counts[key], width) for key, width in (("v", 3), ("vt", 2), ("vn", 3))]
    before = np.stack([np.cumsum(kind == k)[kind == KINDS["f"]] for k in (1, 2, 3)], 1)
    faces = _faces(text["f"], counts["f"], before)
    if faces is None or any(t is None for t in tables):
        return None
    return (*tables, *faces)


def _table(text: str, count: int):
    """``count`` lines of numbers as one 2D float array (every line the same count), or None."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            values = np.loadtxt(io.StringIO(text), dtype=np.float64, ndmin=2, comments=None)
    except ValueError:
        return None
    return values if values.shape[0] == count else None      # (empty lines are skipped)


def _numbers(text: str, count: int, width: int):
    """(count, width) floats from ``count`` lines of ``width`` (or ``width + 1``, the first kept)
    numbers."""
    if not count:
        return np.zeros((0, width))
    values = _table(text, count)
    return values[:, :width] if values is not None and values.shape[1] in (width, width + 1) else None


def _faces(text: str, count: int, before: np.ndarray):
    """``count`` face lines -> (corners (N, 3) as in :func:`_corner`, counts) or None;
    ``before`` (count, 3): the v, vt, vn lines above each face (for relative indices)."""
    if not count:
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    first = text[:text.find("\n")].split()
    corners, slashes, doubled = len(first), first[0].count("/") if first else 0, "//" in first[0] if first else False
    columns = {0: (0,), 1: (0, 1), 2: (0, 2) if doubled else (0, 1, 2)}.get(slashes)
    if columns is None or corners < 3 or not _uniform_corners(text, slashes, doubled):
        return None                                       # mixed corner formats: the line parser
    plain = text.replace("//", " ").replace("/", " ")
    values = _table(plain, count)
    if values is not None and values.shape[1] == corners * len(columns):
        counts = np.full(count, corners, np.int64)
    else:                                                 # polygons of several sizes
        counts = np.array([len(line.split()) for line in text.split("\n")[:count]], np.int64)
        try:
            values = np.array(plain.split(), dtype=np.float64)
        except ValueError:
            return None
        if counts.min() < 3 or values.size != counts.sum() * len(columns):
            return None
    values = values.reshape(-1, len(columns))
    if np.any(values == 0) or np.any(values % 1):
        return None
    values = values.astype(np.int64)
    so_far = np.repeat(before, counts, axis=0)
    out = np.full((len(values), 3), -1, np.int64)
    for j, c in enumerate(columns):
        out[:, c] = np.where(values[:, j] > 0, values[:, j] - 1, so_far[:, c] + values[:, j])
        if np.any(out[:, c] < 0):
            return None
    return out, counts


_BLANK = np.zeros(256, bool)
_BLANK[[ord(" "), ord("\t"), ord("\r"), ord("\n")]] = True


def _uniform_corners(text: str, slashes: int, doubled: bool) -> bool:
    """Whether every corner of every face line has the first corner's number of slashes (and
    of ``//``). Counting slashes over the whole text lets malformed corners cancel out
    (``1/2/3/1 2/3 1/2/3`` has 2 per corner on average); this counts them per corner."""
    chars = np.frombuffer(text.encode(), np.uint8)
    blank = _BLANK[chars]
    starts = ~blank
    starts[1:] &= blank[:-1]
    corner = np.cumsum(starts, dtype=np.int32) - 1
    tokens = int(corner[-1]) + 1 if len(corner) else 0
    slash = np.flatnonzero(chars == ord("/"))
    if np.any(np.bincount(corner[slash], minlength=tokens) != slashes):
        return False
    pairs = slash[:-1][np.diff(slash) == 1]
    return bool(np.all(np.bincount(corner[pairs], minlength=tokens) == (1 if doubled else 0)))


def _corner(word: bytes, nv: int, nvt: int, nvn: int) -> tuple[int, int, int]:
    """One face corner ``v[/vt[/vn]]`` -> 0-based (v, vt, vn), -1 where absent."""
    parts = word.split(b"/")
    if len(parts) > 3 or not parts[0]:
        raise ValueError(f"bad face corner {word.decode('utf-8', 'replace')!r}")
    out = []
    for k, (part, n) in enumerate(zip(parts + [b""] * (3 - len(parts)), (nv, nvt, nvn))):
        if not part:
            out.append(-1)
            continue
        i = int(part)
        if i == 0:
            raise ValueError("OBJ indices start at 1 (0 is not an index)")
        out.append(i - 1 if i > 0 else n + i)
        if out[-1] < 0:
            raise ValueError(f"the relative index {i} points before the first {('v', 'vt', 'vn')[k]}")
    return tuple(out)


def _check_ranges(path, corners: np.ndarray, sizes) -> None:
    for k, (name, size) in enumerate(zip(("vertex (v)", "texture coordinate (vt)", "normal (vn)"), sizes)):
        used = corners[:, k][corners[:, k] >= 0]
        if used.size and used.max() >= size:
            raise MeshFileError(path, f"a face refers to {name} {int(used.max()) + 1}, but the file has "
                                f"{size}", "Fix the face's indices or re-export the mesh.")


def _vertices(corners: np.ndarray):
    """-> (face corner vertex indices, None) when each v has one (vt, vn) pair; otherwise
    (indices into the distinct corners, the first corner row of each distinct corner)."""
    if not len(corners):
        return np.zeros(0, np.int64), None
    v = corners[:, 0]
    first = np.full(v.max() + 1, -1, np.int64)
    first[v[::-1]] = np.arange(len(v))[::-1]            # first corner of each used vertex
    if np.all(corners[first[v], 1:] == corners[:, 1:]):
        return v, None
    _, start, inverse = np.unique(corners, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(start, kind="stable")             # distinct corners in order of first use
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[inverse.ravel()], start[order]


def _per_vertex(table: np.ndarray, corners: np.ndarray, k: int, count: int) -> np.ndarray:
    """The table row each vertex's corners use (unused vertices: zeros)."""
    out = np.zeros((count, table.shape[1]))
    out[corners[:, 0]] = table[corners[:, k]]
    return out
