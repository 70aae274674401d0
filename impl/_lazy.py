"""Lazy package attributes (PEP 562): a package names what it exports, and a submodule is
imported only when one of its names is first used, so ``python -m impl render`` does not pay
for modules the command never touches (issue 14 §2)."""
from __future__ import annotations

import importlib


def lazy_exports(package: str, exports: dict[str, tuple[str, ...]], submodules: tuple[str, ...] = ()):
    """``(__getattr__, __dir__)`` for ``package``: ``exports`` maps a submodule (``".name"``)
    to the names it provides; ``submodules`` are offered as attributes themselves."""
    owner = {name: module for module, names in exports.items() for name in names}
    for module in submodules:
        owner[module] = None

    def __getattr__(name: str):
        if name not in owner:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        if owner[name] is None:
            return importlib.import_module(f"{package}.{name}")
        value = getattr(importlib.import_module(owner[name], package), name)
        globals_ = importlib.import_module(package).__dict__
        globals_[name] = value          # later lookups skip __getattr__
        return value

    def __dir__():
        return sorted(set(importlib.import_module(package).__dict__) | set(owner))

    return __getattr__, __dir__
