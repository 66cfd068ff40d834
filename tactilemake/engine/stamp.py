"""A no-op build in milliseconds: the record of the last complete, successful build.

After a build in which every task succeeded, a signature of everything it read (specs,
recipes, input files, tactilemake's own code) and of every file it wrote is recorded: size,
modification and change times and inode, and for files up to 1 MB (specs, recipes, drawings)
the content digest too. ``touch -r``, ``cp -p`` or ``rsync -a`` can restore a modification
time but not the change time or the inode, and a same-size edit of a small file changes its
digest, so the record is never fooled into a stale no-op. When nothing changed, the next build
of the same specs is a no-op without loading pydantic or doit; anything else falls through to
the full build, where receipts check every file by content. Standard library only.
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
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


#: Files up to this size are also compared by content.
DIGEST_BYTES = 1 << 20


def _signature(path: str, digest: bool = True) -> list[int | str] | None:
    try:
        st = os.stat(path)
        sig: list[int | str] = [st.st_size, st.st_mtime_ns, st.st_ctime_ns, st.st_ino]
        if digest and st.st_size <= DIGEST_BYTES and stat.S_ISREG(st.st_mode):  # never a FIFO or a device
            with open(path, "rb") as f:
                sig.append(hashlib.sha256(f.read()).hexdigest())
    except OSError:
        return None
    return sig


def _recipe_files(project: Path) -> list[str]:
    folder = project / RECIPES_DIR
    return sorted(str(p) for p in folder.glob("*.yaml")) if folder.is_dir() else []


def _key(specs: list[Path]) -> str:
    return "\n".join(sorted(str(p) for p in specs))


def _path(project: Path) -> Path:
    return project / OUT_DIR / STAMP


def _read(path: Path) -> object:
    """The record file's JSON, or None: never a FIFO, a device, a link or a huge file."""
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode) or st.st_size > 64 << 20:
            return None
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


#: A remark the last build's tasks made: (task, level, spec file, text); see engine.report.Remark.
Said = tuple[str, str, str, str]


def still_built(project: Path, specs: list[Path]) -> tuple[list[str], list[Said]] | None:
    """Task names of the last successful build of ``specs``, and what its tasks said, if nothing
    changed since; else None."""
    try:
        return _still_built(project, specs)
    except (KeyError, TypeError, AttributeError, ValueError):  # a record of another shape
        return None


def _still_built(project: Path, specs: list[Path]) -> tuple[list[str], list[Said]] | None:
    record = _read(_path(project))
    if not isinstance(record, dict) or not isinstance(record.get(_key(specs)), dict):
        return None
    entry = record[_key(specs)]
    if entry.get("code") != code_digest() or entry.get("recipes") != _recipe_files(project):
        return None
    for path, sig in entry["read"].items():
        if _signature(path) != sig:
            return None
    wrote = entry["wrote"]
    if not isinstance(wrote, dict) or any(_signature(p, digest=False) != sig for p, sig in wrote.items()):
        return None
    tasks, said = entry["tasks"], entry["said"]
    if not isinstance(tasks, list) or not all(isinstance(t, str) for t in tasks):
        return None
    if not all(isinstance(r, list) and len(r) == 4 and all(isinstance(x, str) for x in r) for r in said):
        return None
    return tasks, [(r[0], r[1], r[2], r[3]) for r in said]


def snapshot(project: Path, specs: list[Path], read: list[str]) -> dict[str, list[int | str] | None]:
    """Sizes and times of everything a build reads, taken before it reads them: a file saved
    while the build runs then differs from the record, and the next build picks it up."""
    files = sorted(set(read) | {str(p) for p in specs} | set(_recipe_files(project)))
    return {p: _signature(p) for p in files}


def record(
    project: Path,
    specs: list[Path],
    before: dict[str, list[int | str] | None],
    after: list[str],
    wrote: list[str],
    tasks: list[str],
    said: list[Said] | None = None,
) -> None:
    """Remember a complete, successful build of ``specs``.

    ``before`` is the :func:`snapshot` taken before the build; ``after`` are files (doit's
    state) whose signature is taken now; ``said`` is what the tasks said, for a no-op build to
    say again.
    """
    from tactilemake.core.files import write_text

    path = _path(project)
    stamps = _read(path)
    if not isinstance(stamps, dict):  # damaged: start a new record
        stamps = {}
    stamps[_key(specs)] = {
        "code": code_digest(),
        "recipes": _recipe_files(project),
        "read": {**before, **{p: _signature(p) for p in after}},
        "wrote": {p: _signature(p, digest=False) for p in sorted(wrote)},
        "tasks": tasks,
        "said": [list(r) for r in said or ()],
    }
    write_text(path, json.dumps(stamps, indent=0, sort_keys=True))


def forget(project: Path) -> None:
    _path(project).unlink(missing_ok=True)
