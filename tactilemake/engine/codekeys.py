"""The code a task depends on: its stage module and everything that module imports inside
tactilemake, followed transitively (imports inside functions too), hashed with the version.

Editing the nesting code reruns ``nest`` and what reads its artifact, not segmentation.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
from functools import cache
from pathlib import Path

from tactilemake import __version__

PACKAGE = "tactilemake"
ROOT = Path(__file__).resolve().parents[1]


def _source(path: Path) -> bytes:
    return path.read_bytes()


def _file_of(module: str) -> Path | None:
    """The source file of a tactilemake module (a package's __init__.py), or None."""
    if module != PACKAGE and not module.startswith(PACKAGE + "."):
        return None
    base = ROOT.joinpath(*module.split(".")[1:])
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


@cache
def _imports(module: str, path: Path) -> frozenset[str]:
    """Modules ``module`` imports, anywhere in its file (relative imports resolved). Parsed once
    per process: every stage's closure shares most of its modules."""
    tree = ast.parse(_source(path), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[: len(parts) - node.level + 1])
                name = f"{base}.{node.module}" if node.module else base
            else:
                name = node.module or ""
            found.add(name)
            # ``from tactilemake.io import svg`` imports the module tactilemake.io.svg
            found.update(f"{name}.{alias.name}" for alias in node.names)
    # Importing a.b.c runs a/__init__ and a/b/__init__ first.
    for name in list(found):
        parts = name.split(".")
        found.update(".".join(parts[:i]) for i in range(1, len(parts)))
    return frozenset(found)


@cache
def closure(module: str) -> tuple[tuple[str, Path], ...]:
    """(module, file) of ``module`` and of every tactilemake module it reaches, sorted."""
    start = _file_of(module)
    if start is None:  # a stage module of another package: its own file
        spec = importlib.util.find_spec(module)
        start = Path(spec.origin) if spec and spec.origin else None
        if start is None:
            return ()
    seen = {module: start}
    todo = [module]
    while todo:
        name = todo.pop()
        for dep in _imports(name, seen[name]):
            path = _file_of(dep)
            if path is not None and dep not in seen:
                seen[dep] = path
                todo.append(dep)
    return tuple(sorted(seen.items()))


@cache
def code_key(module: str) -> str:
    """sha256 of tactilemake's version and the sources :func:`closure` finds."""
    h = hashlib.sha256(__version__.encode())
    for name, path in closure(module):
        h.update(b"\0" + name.encode() + b"\0")
        h.update(_source(path))
    return h.hexdigest()


#: The modules a file imports (engine.cachekey reads the libraries among them).
imports = _imports
