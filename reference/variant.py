"""Choosing the Mitsuba variant, once per process.

``llvm_ad_rgb`` (vectorised, fast) needs LLVM >= 16: Debian's stock LLVM 15 crashes drjit
("Cannot select fminimum"). :func:`mitsuba` points drjit at a ``libLLVM-1[6-9]`` found under
``/usr/lib`` (unless ``DRJIT_LIBLLVM_PATH`` is already set), checks that a tiny render works
and otherwise falls back to ``scalar_rgb`` with a warning naming the fix.
"""
from __future__ import annotations

import glob
import os
import re
import warnings

VARIANTS = ("llvm_ad_rgb", "scalar_rgb")
FAST_PATH_HINT = ("apt-get install libllvm19 gives the fast path (Mitsuba's llvm_ad_rgb variant "
                  "needs LLVM >= 16)")
_chosen: str | None = None


def find_libllvm() -> str | None:
    """Path of a libLLVM >= 16 shared library under /usr/lib, or None."""
    names = ["libLLVM-1[6-9]*.so*", "libLLVM.so.1[6-9]*", "libLLVM-2[0-9]*.so*", "libLLVM.so.2[0-9]*"]
    folders = ["/usr/lib", "/usr/lib/*-linux-gnu", "/usr/lib/llvm-*/lib", "/usr/lib64"]
    found = {p for d in folders for n in names for p in glob.glob(f"{d}/{n}")}

    def version(path: str) -> int:
        return int(re.search(r"libLLVM[-.]?(?:so\.)?(\d+)", os.path.basename(path)).group(1))
    return max(found, key=lambda p: (version(p), -len(p))) if found else None


def _llvm_works(mi) -> bool:
    try:
        mi.set_variant("llvm_ad_rgb")
        import drjit as dr
        x = mi.Float([0.25, 0.5]) * 2.0 + dr.minimum(mi.Float([1.0, 0.0]), 0.5)
        return [round(v, 6) for v in x.numpy().tolist()] == [1.0, 1.0]
    except Exception:  # noqa: BLE001 - any failure of the JIT means: use the fallback
        return False


def mitsuba(variant: str | None = None):
    """Import Mitsuba with the process's variant set and return the module.

    ``variant``: "llvm_ad_rgb", "scalar_rgb" or None (llvm when it works, else scalar). The
    first call fixes the variant for the process; a later call asking for another raises.
    The environment variable ``REFERENCE_VARIANT`` is the default for ``variant``.
    """
    global _chosen
    variant = variant or os.environ.get("REFERENCE_VARIANT") or None
    if variant is not None and variant not in VARIANTS:
        raise ValueError(f"Mitsuba variant: expected one of {VARIANTS}, got {variant!r}")
    if _chosen is not None:
        if variant is not None and variant != _chosen:
            raise ValueError(f"Mitsuba variant: this process already uses {_chosen!r}, got a request "
                             f"for {variant!r}; run a separate process (e.g. python -m reference "
                             f"render --variant {variant}) to use another variant")
        import mitsuba as mi
        return mi
    if variant != "scalar_rgb":
        lib = find_libllvm()
        if lib:
            os.environ.setdefault("DRJIT_LIBLLVM_PATH", lib)
    import mitsuba as mi
    if variant != "scalar_rgb":
        if os.environ.get("DRJIT_LIBLLVM_PATH") and _llvm_works(mi):
            _chosen = "llvm_ad_rgb"
            return mi
        if variant == "llvm_ad_rgb":
            raise ValueError(f"Mitsuba variant llvm_ad_rgb does not work on this machine: {FAST_PATH_HINT}")
        warnings.warn(f"reference: falling back to Mitsuba's slow scalar_rgb variant; {FAST_PATH_HINT}",
                      RuntimeWarning, stacklevel=2)
    mi.set_variant("scalar_rgb")
    _chosen = "scalar_rgb"
    return mi


def chosen_variant() -> str | None:
    return _chosen


def is_jit() -> bool:
    return _chosen == "llvm_ad_rgb"
