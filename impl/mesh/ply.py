"""PLY reading (ascii, binary_little_endian, binary_big_endian) in numpy, validated before it
allocates: every count the header declares is checked against the bytes that follow it and
against the caller's limits (:func:`impl.mesh.mesh_files.check_declared`).

Read: vertex ``x y z`` (any numeric type, kept exactly: a double stays a double, a float is
its float32 value), optional normals ``nx ny nz`` and uvs ``u v`` / ``s t`` / ``texture_u
texture_v``; the face list ``vertex_indices`` (or ``vertex_index``) with any integer count and
index types. Other elements and properties are skipped.
"""
from __future__ import annotations

import mmap
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .mesh_files import MeshFileError, assemble, check_declared
from .trimesh import TriMesh

PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
             "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
             "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
MAX_HEADER_BYTES = 1 << 20
UV_NAMES = (("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t"))
FACE_LISTS = ("vertex_indices", "vertex_index")
FIX_HEADER = "Re-export the mesh as a standard PLY file."


@dataclass
class Property:
    name: str
    dtype: np.dtype                  # the value type (with the file's byte order)
    count_dtype: np.dtype | None     # list properties: the type of the length prefix


@dataclass
class Element:
    name: str
    count: int
    properties: list[Property]

    def min_bytes(self, ascii_: bool, min_list: int = 0) -> int:
        """The least bytes one row takes (lists of ``min_list`` entries; ascii: 2 per token)."""
        if ascii_:
            return 2 * sum(1 if p.count_dtype is None else 1 + min_list for p in self.properties)
        return sum(p.dtype.itemsize if p.count_dtype is None
                   else p.count_dtype.itemsize + min_list * p.dtype.itemsize for p in self.properties)


def read_ply(path: Path, max_vertices: int | None = None, max_faces: int | None = None) -> TriMesh:
    """Read the PLY file at ``path``; raises :class:`MeshFileError` for anything malformed."""
    with open(path, "rb") as file:
        size = file.seek(0, 2)
        if size == 0:
            raise MeshFileError(path, "the file is empty", "Re-export the mesh.")
        buf = mmap.mmap(file.fileno(), 0, access=mmap.ACCESS_READ)
    fmt, elements, body = _header(path, buf)
    ascii_ = fmt is None
    limits = {"vertex": (max_vertices, "vertices"), "face": (max_faces, "faces")}
    needs = 0
    for e in elements:
        needs += e.count * e.min_bytes(ascii_, 3 if e.name == "face" else 0)
        limit, what = limits.get(e.name, (None, f"{e.name} elements"))
        check_declared(path, what, e.count, limit, needs=needs, available=size - body)
    reader = _AsciiRows(path, buf, body) if ascii_ else _BinaryRows(path, buf, body, fmt)
    vertex = face = None
    for e in elements:
        if e.name == "vertex":
            vertex = reader.fixed(e, "vertex")
        elif e.name == "face":
            face = reader.faces(e)
        else:
            reader.skip(e)
        if vertex is not None and face is not None:
            break
    if vertex is None:
        raise MeshFileError(path, "the header declares no vertex element", FIX_HEADER)
    if face is None:
        raise MeshFileError(path, "the header declares no face element", "Export the surface with its faces.")
    return _mesh(path, vertex, *face)


def _mesh(path, vertex: dict, counts, flat) -> TriMesh:
    missing = [n for n in "xyz" if n not in vertex]
    if missing:
        raise MeshFileError(path, f"the vertex element has no {', '.join(missing)} property", FIX_HEADER)
    column = lambda names: np.stack([vertex[n].astype(np.float64) for n in names], 1)  # noqa: E731
    positions = column("xyz")
    normals = column(("nx", "ny", "nz")) if all(n in vertex for n in ("nx", "ny", "nz")) else None
    uv_names = next((pair for pair in UV_NAMES if all(n in vertex for n in pair)), None)
    uvs = column(uv_names) if uv_names else None
    return assemble(path, positions, counts, flat, normals, uvs)


def _header(path, buf) -> tuple[str | None, list[Element], int]:
    """-> (byte order or None for ascii, elements, offset of the body)."""
    end = buf.find(b"end_header", 0, MAX_HEADER_BYTES)
    if not buf[:3] == b"ply" or end < 0:
        raise MeshFileError(path, "not a PLY file (no 'ply' ... 'end_header' header in the first "
                            f"{MAX_HEADER_BYTES} bytes)", FIX_HEADER)
    newline = buf.find(b"\n", end)
    body = len(buf) if newline < 0 else newline + 1
    try:
        lines = buf[:end].decode("ascii").splitlines()
    except UnicodeDecodeError:
        raise MeshFileError(path, "the PLY header is not ASCII text", FIX_HEADER) from None
    fmt, elements = "missing", []
    for number, line in enumerate(lines[1:], start=2):
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        bad = lambda what: MeshFileError(path, f"header line {number} ({line.strip()[:60]!r}): {what}",  # noqa: E731
                                         FIX_HEADER)
        if words[0] == "format":
            if len(words) != 3 or words[1] not in FORMATS:
                raise bad(f"expected 'format {'|'.join(FORMATS)} 1.0'")
            fmt = FORMATS[words[1]]
        elif words[0] == "element":
            if len(words) != 3 or not words[2].lstrip("-").isdigit():
                raise bad("expected 'element NAME COUNT' with a whole-number count")
            elements.append(Element(words[1], int(words[2]), []))
        elif words[0] == "property":
            if not elements:
                raise bad("a property before any element")
            order = "<" if fmt in (None, "missing") else fmt
            if len(words) == 5 and words[1] == "list" and words[2] in PLY_TYPES and words[3] in PLY_TYPES:
                count_type = np.dtype(order + PLY_TYPES[words[2]])
                if count_type.kind == "f":
                    raise bad("a list's length type must be an integer type")
                elements[-1].properties.append(Property(words[4], np.dtype(order + PLY_TYPES[words[3]]), count_type))
            elif len(words) == 3 and words[1] in PLY_TYPES:
                elements[-1].properties.append(Property(words[2], np.dtype(order + PLY_TYPES[words[1]]), None))
            else:
                raise bad(f"expected 'property TYPE NAME' or 'property list TYPE TYPE NAME', TYPE one of "
                          f"{', '.join(PLY_TYPES)}")
        else:
            raise bad(f"unknown keyword {words[0]!r}")
    if fmt == "missing":
        raise MeshFileError(path, "the PLY header has no format line", FIX_HEADER)
    return fmt, elements, body


class _BinaryRows:
    """Rows of binary elements, read in order from the body."""

    def __init__(self, path, buf, offset, order):
        self.path, self.buf, self.offset, self.order = path, buf, offset, order

    def _truncated(self, e):
        return MeshFileError(self.path, f"the {e.name} element ends past the end of the file "
                             "(truncated file or wrong count)", "Re-export the mesh.")

    def fixed(self, e: Element, what: str) -> dict:
        """An element of scalar properties -> {name: (count,) array}."""
        if any(p.count_dtype is not None for p in e.properties):
            raise MeshFileError(self.path, f"the {what} element has a list property", FIX_HEADER)
        dtype = np.dtype([(f"p{k}", p.dtype) for k, p in enumerate(e.properties)])
        if self.offset + e.count * dtype.itemsize > len(self.buf):
            raise self._truncated(e)
        rows = np.frombuffer(self.buf, dtype, e.count, self.offset)
        self.offset += e.count * dtype.itemsize
        return {p.name: rows[f"p{k}"].copy() for k, p in enumerate(e.properties)}

    def skip(self, e: Element) -> None:
        if all(p.count_dtype is None for p in e.properties):
            self.offset += e.count * sum(p.dtype.itemsize for p in e.properties)
        else:
            self._walk(e, keep=None)

    def faces(self, e: Element):
        """-> (corner counts, concatenated corner indices) of the face element."""
        keep = _face_list(self.path, e)
        if e.count == 0:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        lengths = iter(self._row_lengths(e))
        fields = []
        for j, p in enumerate(e.properties):            # guess: every row has the first row's lengths
            if p.count_dtype is None:
                fields.append((f"p{j}", p.dtype))
            else:
                fields += [(f"n{j}", p.count_dtype), (f"p{j}", p.dtype, (next(lengths),))]
        dtype = np.dtype(fields)
        if self.offset + e.count * dtype.itemsize <= len(self.buf):
            rows = np.frombuffer(self.buf, dtype, e.count, self.offset)
            lists = [j for j, p in enumerate(e.properties) if p.count_dtype is not None]
            if all(np.all(rows[f"n{j}"] == dtype[f"p{j}"].shape[0]) for j in lists):
                self.offset += e.count * dtype.itemsize
                corners = rows[f"p{keep}"].reshape(e.count, dtype[f"p{keep}"].shape[0]).astype(np.int64)
                return np.full(e.count, corners.shape[1]), corners.ravel()
        return self._walk(e, keep)

    def _row_lengths(self, e: Element) -> list[int]:
        """The list lengths of the row at the current offset."""
        lengths, offset = [], self.offset
        for p in e.properties:
            if p.count_dtype is None:
                offset += p.dtype.itemsize
                continue
            n = self._value(p.count_dtype, offset)
            lengths.append(n)
            offset += p.count_dtype.itemsize + n * p.dtype.itemsize
        return lengths

    def _value(self, dtype, offset) -> int:
        if offset + dtype.itemsize > len(self.buf):
            raise MeshFileError(self.path, "a list length lies past the end of the file (truncated file)",
                                "Re-export the mesh.")
        n = int(np.frombuffer(self.buf, dtype, 1, offset)[0])
        if n < 0:
            raise MeshFileError(self.path, f"a list has the negative length {n}", "Re-export the mesh.")
        return n

    def _walk(self, e: Element, keep):
        """Row by row (lists of varying lengths); ``keep`` = index of the list to return."""
        counts, parts = np.zeros(e.count, np.int64), []
        for row in range(e.count):
            for j, p in enumerate(e.properties):
                if p.count_dtype is None:
                    self.offset += p.dtype.itemsize
                    continue
                n = self._value(p.count_dtype, self.offset)
                self.offset += p.count_dtype.itemsize
                if self.offset + n * p.dtype.itemsize > len(self.buf):
                    raise self._truncated(e)
                if j == keep:
                    counts[row] = n
                    parts.append(np.frombuffer(self.buf, p.dtype, n, self.offset).astype(np.int64))
                self.offset += n * p.dtype.itemsize
        if self.offset > len(self.buf):
            raise self._truncated(e)
        return counts, (np.concatenate(parts) if parts else np.zeros(0, np.int64))


class _AsciiRows:
    """Rows of ascii elements: one line per row, whitespace-separated numbers."""

    def __init__(self, path, buf, offset):
        self.path, self.buf, self.offset = path, buf, offset

    def _lines(self, e: Element) -> bytes:
        """The text of the element's ``count`` lines (found in chunks: memory stays bounded)."""
        start = pos = line_start = self.offset
        found, size = 0, len(self.buf)
        while found < e.count:
            if pos >= size:
                raise MeshFileError(self.path, f"the file ends after {found} of the {e.count} "
                                    f"{e.name} lines the header declares (truncated file or wrong count)",
                                    "Re-export the mesh or fix the element count in the header.")
            block = np.frombuffer(self.buf, np.uint8, min(1 << 24, size - pos), pos)
            newlines = np.flatnonzero(block == 10)
            need = e.count - found
            if len(newlines) >= need:
                pos += int(newlines[need - 1]) + 1
                break
            found += len(newlines)
            if len(newlines):
                line_start = pos + int(newlines[-1]) + 1
            pos += len(block)
            if pos >= size and found == e.count - 1 and line_start < size:   # no final newline
                break
        self.offset = pos
        return self.buf[start:pos]

    def _numbers(self, e: Element) -> np.ndarray:
        text = self._lines(e)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                values = np.fromstring(text, dtype=np.float64, sep=" ")
            except (ValueError, DeprecationWarning):
                raise MeshFileError(self.path, f"the {e.name} lines hold something that is not a number",
                                    "Fix the non-numeric value or re-export the mesh.") from None
        return values

    def fixed(self, e: Element, what: str) -> dict:
        if any(p.count_dtype is not None for p in e.properties):
            raise MeshFileError(self.path, f"the {what} element has a list property", FIX_HEADER)
        values = self._numbers(e)
        width = len(e.properties)
        if values.size != e.count * width:
            raise MeshFileError(self.path, f"the {e.count} {e.name} lines hold {values.size} numbers, "
                                f"expected {width} per line", "Give every line one value per declared property.")
        rows = values.reshape(e.count, width)
        return {p.name: _typed(self.path, rows[:, k], p.dtype) for k, p in enumerate(e.properties)}

    def skip(self, e: Element) -> None:
        self._lines(e)

    def faces(self, e: Element):
        keep = _face_list(self.path, e)
        values = self._numbers(e)
        width = len(e.properties)
        if width == 1 and values.size:                    # only the index list: try one polygon size
            n = values[0]
            if n == int(n) and values.size == e.count * (int(n) + 1):
                rows = values.reshape(e.count, -1)
                if np.all(rows[:, 0] == n):
                    return np.full(e.count, int(n)), _typed(self.path, rows[:, 1:].ravel(), e.properties[0].dtype)
        counts, parts, pos = np.zeros(e.count, np.int64), [], 0
        for row in range(e.count):
            for j, p in enumerate(e.properties):
                if pos >= values.size:
                    raise MeshFileError(self.path, f"face line {row} is incomplete", "Re-export the mesh.")
                if p.count_dtype is None:
                    pos += 1
                    continue
                n = values[pos]
                if n != int(n) or n < 0 or pos + 1 + n > values.size:
                    raise MeshFileError(self.path, f"face line {row} has the list length {n:g}, which does not "
                                        "match the numbers that follow", "Re-export the mesh.")
                if j == keep:
                    counts[row] = int(n)
                    parts.append(values[pos + 1:pos + 1 + int(n)])
                pos += 1 + int(n)
        if pos != values.size:
            raise MeshFileError(self.path, f"the face lines hold {values.size - pos} numbers more than their "
                                "declared properties", "Re-export the mesh.")
        flat = np.concatenate(parts) if parts else np.zeros(0)
        return counts, _typed(self.path, flat, e.properties[keep].dtype)


def _typed(path, values: np.ndarray, dtype: np.dtype) -> np.ndarray:
    """Ascii numbers as the declared type: floats rounded to it (a float is its float32 value),
    integers checked whole and in range."""
    if dtype.kind == "f":
        return values.astype(dtype.newbyteorder("="))
    info = np.iinfo(dtype)
    if values.size and (not np.all(np.mod(values, 1) == 0) or values.min() < info.min or values.max() > info.max):
        raise MeshFileError(path, f"an integer property holds a value outside {dtype.name} "
                            f"[{info.min}, {info.max}] or a fraction", "Fix the value or re-export the mesh.")
    return values.astype(np.int64)


def _face_list(path, e: Element) -> int:
    """Index of the face element's vertex-index list property."""
    for j, p in enumerate(e.properties):
        if p.name in FACE_LISTS and p.count_dtype is not None:
            if p.dtype.kind == "f":
                raise MeshFileError(path, f"the face list {p.name} has the non-integer type {p.dtype.name}",
                                    FIX_HEADER)
            return j
    raise MeshFileError(path, "the face element has no 'property list ... vertex_indices'", FIX_HEADER)

