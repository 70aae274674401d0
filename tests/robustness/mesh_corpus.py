"""A corpus of malformed mesh files (PLY and OBJ), each generated in code: every class of
damage a reader must reject with one clear error (issue 11)."""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from impl.mesh.generators import box
from impl.mesh.io import write_mesh

HEADER = "ply\nformat {fmt} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n" \
         "element face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
TRIANGLE = "0 0 0\n1 0 0\n0 1 0\n"


def ascii_ply(nv="3", nf="1", vertices=TRIANGLE, faces="3 0 1 2\n") -> bytes:
    return (HEADER.format(fmt="ascii", nv=nv, nf=nf) + vertices + faces).encode()


def binary_ply() -> bytes:
    """A valid binary little-endian PLY of a box (doubles, normals, uvs)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "valid_box.ply"
        write_mesh(path, box())
        return path.read_bytes()


def corpus() -> dict[str, bytes]:
    """name -> file bytes (the suffix is in the name)."""
    good = binary_ply()
    header_end = good.index(b"end_header\n") + len(b"end_header\n")
    big_face = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n" \
               b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
    verts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], "<f4").tobytes()
    return {
        "truncated_binary.ply": good[: header_end + (len(good) - header_end) // 2],
        "truncated_in_header.ply": good[: header_end // 2],
        "binary_face_index_huge.ply": big_face + verts + b"\x03" + np.array([0, 1, 2000000000], "<i4").tobytes(),
        "binary_face_index_negative.ply": big_face + verts + b"\x03" + np.array([0, 1, -7], "<i4").tobytes(),
        "binary_face_length_huge.ply": big_face + verts + b"\xff" + np.array([0, 1, 2], "<i4").tobytes(),
        "ascii_face_index_huge.ply": ascii_ply(faces="3 0 1 2000000000\n"),
        "ascii_face_index_fraction.ply": ascii_ply(faces="3 0 1 1.5\n"),
        "vertex_count_4294967295.ply": ascii_ply(nv="4294967295"),
        "vertex_count_negative.ply": ascii_ply(nv="-5"),
        "vertex_count_1e9_ascii.ply": ascii_ply(nv="1000000000"),
        "vertex_count_1e9_binary.ply": good.replace(b"element vertex 24", b"element vertex 1000000000"),
        "face_count_huge.ply": ascii_ply(nf="2000000000"),
        "count_not_a_number.ply": ascii_ply(nv="three"),
        "nan_vertex.ply": ascii_ply(vertices="0 0 0\nnan 0 0\n0 1 0\n"),
        "inf_vertex.ply": ascii_ply(vertices="0 0 0\n1 inf 0\n0 1 0\n"),
        "text_in_vertex.ply": ascii_ply(vertices="0 0 0\n1 zero 0\n0 1 0\n"),
        "too_few_vertex_values.ply": ascii_ply(vertices="0 0 0\n1 0\n0 1 0\n"),
        "unknown_type.ply": ascii_ply().replace(b"property float x", b"property quad x"),
        "unknown_format.ply": ascii_ply().replace(b"format ascii", b"format binary_middle_endian"),
        "no_end_header.ply": b"ply\nformat ascii 1.0\nelement vertex 3\n" + b"0 0 0\n" * 100,
        "not_a_ply.ply": bytes(range(256)) * 8,
        "empty.ply": b"",
        "face_with_two_corners.ply": ascii_ply(faces="2 0 1\n"),
        "no_faces.ply": ascii_ply(nf="0", faces=""),
        "obj_vt_index_out_of_range.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/9 2/9 3/9\n",
        "obj_vn_index_out_of_range.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//5 2//1 3//1\n",
        "obj_v_index_huge.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2000000000\n",
        "obj_v_index_zero.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n",
        "obj_relative_before_start.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -5\n",
        "obj_nan_vertex.obj": b"v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n",
        "obj_inf_vertex.obj": b"v 0 0 0\nv 1 1e999 0\nv 0 1 0\nf 1 2 3\n",
        "obj_short_vertex.obj": b"v 0 0\nf 1 2 3\n",
        "obj_binary_garbage.obj": bytes(range(256)) * 12,
        "obj_no_faces.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n",
        "obj_face_two_corners.obj": b"v 0 0 0\nv 1 0 0\nf 1 2\n",
        "obj_mixed_vt.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n",
    }
