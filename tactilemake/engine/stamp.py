"""A no-op build in milliseconds: the record of the last complete, successful build.

After a build in which every task succeeded, the sizes and modification times of
everything it read (specs, recipes, input files, tactilemake's own code) and the files
it wrote are recorded. When nothing of that changed and every output is still there,
the next build of the same specs is a no-op without loading pydantic or doit.
Anything else falls through to the full, doit-checked build. Standard library only.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path

from tactilemake.core.constants import OUT_DIR, RECIPES_DIR

STAMP = ".tactilemake-noop.json"


@lru_cache(maxsize=1)
def code_digest() -> str:
    """Hash of tactilemake's own source: a changed stage must not leave stale outputs."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")) + sorted(root.rglob("*.yaml")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _signature(path: str) -> list[int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return [st.st_size, st.st_mtime_ns]


def _recipe_files(project: Path) -> list[str]:
    folder = project / RECIPES_DIR
    return sorted(str(p) for p in folder.glob("*.yaml")) if folder.is_dir() else []


def _key(specs: list[Path]) -> str:
    return "\n".join(sorted(str(p) for p in specs))


def _path(project: Path) -> Path:
    return project / OUT_DIR / STAMP


def still_built(project: Path, specs: list[Path]) -> list[str] | None:
    """Task names of the last successful build of ``specs`` if nothing changed since; else None."""
    try:
        entry = json.loads(_path(project).read_text(encoding="utf-8"))[_key(specs)]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if entry.get("code") != code_digest() or entry.get("recipes") != _recipe_files(project):
        return None
    for path, sig in entry["read"].items():
        if _signature(path) != sig:
            return None
    if not all(os.path.isfile(p) for p in entry["wrote"]):
        return None
    return entry["tasks"]


def snapshot(project: Path, specs: list[Path], read: list[str]) -> dict[str, list[int] | None]:
    """Sizes and times of everything a build reads, taken before it reads them: a file saved
    while the build runs then differs from the record, and the next build picks it up."""
    files = sorted(set(read) | {str(p) for p in specs} | set(_recipe_files(project)))
    return {p: _signature(p) for p in files}


def record(
    project: Path,
    specs: list[Path],
    before: dict[str, list[int] | None],
    after: list[str],
    wrote: list[str],
    tasks: list[str],
) -> None:
    """Remember a complete, successful build of ``specs``.

    ``before`` is the :func:`snapshot` taken before the build; ``after`` are files (doit's
    state) whose signature is taken now.
    """
    from tactilemake.core.files import write_text

    path = _path(project)
    try:
        stamps = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        stamps = {}
    stamps[_key(specs)] = {
        "code": code_digest(),
        "recipes": _recipe_files(project),
        "read": {**before, **{p: _signature(p) for p in after}},
        "wrote": sorted(wrote),
        "tasks": tasks,
    }
    write_text(path, json.dumps(stamps, indent=0, sort_keys=True))


def forget(project: Path) -> None:
    _path(project).unlink(missing_ok=True)
