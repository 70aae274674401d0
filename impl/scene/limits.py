"""Every size limit of a scene fixture, in one place.

The loader predicts what a fixture asks for *before* building it (triangles after tessellation,
array copies, strip and fan triangles, texture pixels from the image header, vertices and faces
a mesh file declares) and rejects more than a limit with a :class:`SceneError` naming the limit,
the value asked for and how to change it. The limits a user may need to raise are read from
environment variables ``IMPL_LIMIT_<NAME>`` (e.g. ``IMPL_LIMIT_OBJECT_TRIANGLES=20000000``) at
each load; the others are fixed by the renderers' design. The table is documented in
tests/scenes/README.md.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

from .errors import SceneError

MAX_RESOLUTION = 4096             # image.width / image.height
MAX_SSAA = 8                      # image.ssaa (and render(ssaa=...), --ssaa): N x N samples per pixel
MAX_SAMPLES = 1 << 27             # width x height x ssaa^2 (~134 M samples, about 4 GB of sample buffers)
MAX_ARRAY_COPIES = 10000          # objects[].array: nx * ny * nz
MAX_NESTING = 64                  # nested arrays / tables in a fixture
MAX_MAGNITUDE = 1e12              # |x| of every number in a fixture (squares and products stay finite)
MAX_TREE_DEPTH = {"quadtree": 12, "octree": 8}   # visibility.max_depth: a fixed tree has 4^d / 8^d leaves (~16 M)
MAX_BSP_DEPTH = 64                # visibility.max_depth of method = "bsp"
MAX_PVS_RESOLUTION = 1024         # visibility.resolution: cube face size of the PVS id renders
MAX_GRID_RING = 16                # visibility.ring
MAX_GRID_CELLS = 1 << 24          # cells a visibility grid's cell_size may ask for over the objects


@dataclass(frozen=True)
class Limit:
    """A size limit a user may raise with the environment variable :attr:`env`."""
    name: str
    default: int
    what: str

    @property
    def env(self) -> str:
        return f"IMPL_LIMIT_{self.name.upper()}"

    def value(self) -> int:
        raw = os.environ.get(self.env)
        if raw is None:
            return self.default
        try:
            value = int(float(raw)) if raw.strip().lower() not in ("nan", "inf", "-inf") else -1
        except ValueError:
            value = -1
        if value < 1:
            raise SceneError(f"environment variable {self.env}", "(limit)", "a whole number >= 1",
                             repr(raw), f"Set {self.env} to the largest {self.what} you want to allow, "
                             f"or unset it for the default {self.default}.")
        return value

    def check(self, file, key: str, asked: int, detail: str = "") -> None:
        """Raise a SceneError when ``asked`` exceeds the limit."""
        limit = self.value()
        if asked > limit:
            raise SceneError(file, key, f"at most {limit} {self.what} (limit {self.name})",
                             f"{asked}{f' ({detail})' if detail else ''}",
                             f"Ask for less, or raise the limit for this run with "
                             f"{self.env}={asked} (memory and time grow with it).")


OBJECT_TRIANGLES = Limit("object_triangles", 4_000_000, "triangles in one object")
SCENE_TRIANGLES = Limit("scene_triangles", 16_000_000, "triangles in the scene (array copies counted)")
MESH_VERTICES = Limit("mesh_vertices", 4_000_000, "vertices in a mesh file")
MESH_FACES = Limit("mesh_faces", 4_000_000, "faces in a mesh file")
TEXTURE_PIXELS = Limit("texture_pixels", 4096 * 4096, "pixels in a texture image")
FIXTURE_BYTES = Limit("fixture_bytes", 16 << 20, "bytes in a fixture file")

LIMITS = (OBJECT_TRIANGLES, SCENE_TRIANGLES, MESH_VERTICES, MESH_FACES, TEXTURE_PIXELS, FIXTURE_BYTES)
