"""impl's optional dependencies: the file formats (``pip install "mathprimer3d[io]"``).

impl's math, geometry, meshes and rendering need only numpy and numba. Writing PNG/EXR files
and reading image textures need OpenImageIO; pyvista's bundled example meshes need pyvista
(OBJ and PLY files are read and written by impl.mesh itself).
:func:`require` imports one of them or raises :class:`MissingDependency`, whose one-line
message names what needed it and the ``pip install`` that fixes it.
"""
from __future__ import annotations

import importlib

#: module -> the extra that installs it
EXTRAS = {"OpenImageIO": "io", "pyvista": "io"}


class MissingDependency(ImportError):
    """An optional dependency is not installed; the message names the fix."""


def require(module: str, purpose: str):
    """Import ``module`` (a key of :data:`EXTRAS`) for ``purpose`` ("writing PNG files")."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependency(
            f"{purpose} needs the Python package {module}, which is not installed "
            f"({exc}); install it with: pip install \"mathprimer3d[{EXTRAS[module]}]\"") from None
