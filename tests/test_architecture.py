"""The package's layers import one way, and no module imports another in a loop.

    core                      units, errors, pixel states, relations, artifacts
    stages | io | speclang    pure algorithms | readers and writers | the spec language
    tasks                     one module per stage: spec fields meet stages
    recipes                   recipe files checked against the stage catalog
    engine                    load, plan, run, record
    api -> cli -> __main__

A layer imports only the layers below it and itself; the three of the second row do not import
each other. ``tactilemake`` itself (the version) may be imported from anywhere. Every import
counts, inside functions too.
"""

from __future__ import annotations

import ast
import graphlib
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "tactilemake"
RANK = {
    "core": 0,
    "stages": 1,
    "io": 1,
    "speclang": 1,
    "tasks": 2,
    "recipes": 3,
    "engine": 4,
    "api": 5,
    "cli": 6,
}
RANK["__main__"] = 7


def modules() -> dict[str, Path]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def imports(name: str, path: Path) -> set[str]:
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
            found.add(target)
            found |= {f"{target}.{a.name}" for a in node.names}
    known = modules()
    return {m for m in found if m in known and m != name}


def layer(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


GRAPH = {name: imports(name, path) for name, path in modules().items()}


def test_every_top_level_module_has_a_layer():
    assert {layer(m) for m in GRAPH if layer(m)} <= set(RANK)


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_imports_run_down_the_layers(module):
    here = layer(module)
    if here is None:  # the package itself: only the version
        assert GRAPH[module] == set()
        return
    wrong = sorted(
        dep
        for dep in GRAPH[module]
        if layer(dep) is not None
        and layer(dep) != here
        and (RANK[layer(dep)] > RANK[here] or RANK[layer(dep)] == RANK[here])
    )
    assert wrong == [], f"{module} imports {wrong}, which are not below it"


def test_no_import_cycles():
    graphlib.TopologicalSorter(GRAPH).prepare()  # raises CycleError naming the loop
