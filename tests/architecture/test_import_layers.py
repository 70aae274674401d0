"""The import graph of ``impl`` and ``reference``, derived from the code (every ``import`` and
``from ... import`` statement, including those inside functions), has no cycle and respects the
layer order of docs/ARCHITECTURE.md:

    impl (the package), impl.atomic, impl.optional, impl._lazy, impl._kernel_cache < impl.math < impl.mesh < impl.geometry < impl.scene
        < impl.render < impl.visibility < impl.__main__

A package may import only itself and packages before it; ``impl`` never imports ``reference``;
``reference`` reaches ``impl`` only through ``impl.scene`` (and the atomic writes of
``impl.atomic``, which import nothing of impl).
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: impl's layers, bottom first: a package imports only itself and the packages before it.
IMPL_LAYERS = (("impl", "impl.atomic", "impl.optional", "impl._lazy", "impl._kernel_cache"), "impl.math", "impl.mesh", "impl.geometry", "impl.scene", "impl.render",
               "impl.visibility", "impl.__main__")
#: the only impl packages reference may import.
REFERENCE_MAY_IMPORT = ("impl.scene", "impl.atomic")


def module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for top in ("impl", "reference") for p in sorted((ROOT / top).rglob("*.py"))}


def imports_of(name: str, path: Path, known: set[str]) -> set[str]:
    """The project modules ``name`` imports anywhere in its file (``from pkg import sub`` counts
    as importing ``pkg.sub`` when that is a module)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module
            targets = [f"{module}.{a.name}" if f"{module}.{a.name}" in known else module for a in node.names]
        else:
            continue
        found.update(t for t in targets if t.split(".")[0] in ("impl", "reference"))
    found.discard(name)
    return found


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods)
    return {name: imports_of(name, path, known) for name, path in mods.items()}


def find_cycle(edges: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules (first == last), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                cycle = visit(nxt)
                if cycle:
                    return cycle
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(edges):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def layer_of(module: str) -> str:
    parts = module.split(".")
    return ".".join(parts[:2]) if parts[0] == "impl" and len(parts) > 1 else parts[0]


def level(package: str) -> int | None:
    """The index of ``package``'s layer in IMPL_LAYERS (an entry may be a tuple of packages)."""
    for k, layer in enumerate(IMPL_LAYERS):
        if package == layer or (isinstance(layer, tuple) and package in layer):
            return k
    return None


def violations(edges: dict[str, set[str]]) -> list[str]:
    """Every import against the layer order (as 'a -> b: why')."""
    bad = []
    for src, targets in sorted(edges.items()):
        for dst in sorted(targets):
            s, d = layer_of(src), layer_of(dst)
            if src.startswith("reference") and dst.startswith("impl") and d not in REFERENCE_MAY_IMPORT:
                bad.append(f"{src} -> {dst}: reference reaches impl only through {REFERENCE_MAY_IMPORT}")
            elif src.startswith("impl") and dst.startswith("reference"):
                bad.append(f"{src} -> {dst}: impl never imports reference")
            elif src.startswith("impl") and s != d:
                if level(s) is None or level(d) is None:
                    bad.append(f"{src} -> {dst}: {s if level(s) is None else d} is in no layer of IMPL_LAYERS")
                elif level(d) > level(s):
                    bad.append(f"{src} -> {dst}: {s} sits below {d} in IMPL_LAYERS")
    return bad


def test_no_import_cycle_in_impl_or_reference():
    assert find_cycle(graph()) is None, f"import cycle: {' -> '.join(find_cycle(graph()))}"


def test_imports_follow_the_layer_order():
    assert violations(graph()) == []


def test_the_graph_sees_imports_inside_functions(tmp_path):
    # the old cycle: impl.render.pipeline imported impl.visibility inside a function
    src = tmp_path / "pipeline.py"
    src.write_text("def f():\n    from impl.visibility import select_objects\n")
    found = imports_of("impl.render.pipeline", src, {"impl.visibility"})
    assert found == {"impl.visibility"}
    assert violations({"impl.render.pipeline": found}) == [
        "impl.render.pipeline -> impl.visibility: impl.render sits below impl.visibility in IMPL_LAYERS"]


@pytest.mark.parametrize("edges, expected", [
    ({"a": {"b"}, "b": {"c"}, "c": {"a"}}, ["a", "b", "c", "a"]),
    ({"a": {"b"}, "b": {"c"}, "c": set()}, None),
])
def test_cycle_finder(edges, expected):
    assert find_cycle(edges) == expected


def test_reference_reaches_impl_only_through_impl_scene():
    assert violations({"reference.cli": {"impl.render.pipeline"}}) == [
        "reference.cli -> impl.render.pipeline: reference reaches impl only through ('impl.scene', 'impl.atomic')"]
    assert violations({"reference.cli": {"impl.scene.loader"}}) == []
