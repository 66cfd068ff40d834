"""Receipts: what each task last wrote, by content digest, and the only files a build deletes.

When a task succeeds it writes ``out/<spec>/.build/receipts/<task>.json`` last: its
configuration key, its inputs hash, the sha256 of every file it read and of every file it
wrote. A task is up to date only if its receipt names its current configuration, every file
it reads has the digest recorded (so an upstream task that reran and wrote the same bytes
leaves it up to date: early cutoff) and every file it wrote still has the digest recorded; so a
build killed after some tasks ran, a hand-edited manifest, a truncated PDF or a damaged
intermediate is rebuilt, never called up to date. A build deletes only files that a receipt
lists, never through a symbolic link, and refuses to write into a linked folder.
"""

from __future__ import annotations

import json
import os
from collections.abc import Collection
from pathlib import Path
from typing import Any

from tactilemake.core.artifact import ArtifactError
from tactilemake.core.digest import file_digest
from tactilemake.core.errors import TactileError
from tactilemake.core.files import write_text
from tactilemake.engine import paths

FOLDER = "receipts"


def receipt_path(project: Path, spec: str, task: str) -> Path:
    """out/<spec>/.build/receipts/<stage>[@<output>].json for task ``<spec>:<stage>[@<output>]``."""
    return paths.spec_dir(project, spec) / ".build" / FOLDER / f"{task.split(':', 1)[1]}.json"


def read(path: Path) -> dict[str, Any] | None:
    """A receipt, or None if it is missing or damaged."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    ok = (
        isinstance(data, dict)
        and isinstance(data.get("files"), dict)
        and isinstance(data.get("config"), str)
        and isinstance(data.get("pending", []), list)
        and isinstance(data.get("inputs", {}), dict)
    )
    return data if ok else None


def write(
    path: Path, project: Path, task: str, config: str, key: str, files: list[Path], inputs: dict[str, str]
) -> None:
    """The receipt of a task that succeeded; ``inputs`` are the digests of the files it read."""
    digests = {str(f.relative_to(project)): file_digest(f) for f in sorted(set(files))}
    data = {"task": task, "config": config, "key": key, "inputs": inputs, "files": digests}
    write_text(path, json.dumps(data, indent=1) + "\n")


def write_pending(path: Path, before: dict[str, Any] | None, pending: list[Path], project: Path) -> None:
    """The receipt of a task that is running: no configuration (so it is not up to date), the
    files an earlier run wrote and those this run is about to write (so they stay its own)."""
    files = dict(before["files"]) if before else {}
    old = list(before.get("pending", [])) if before else []
    new = [str(p.relative_to(project)) for p in pending]
    text = json.dumps({"task": "", "config": "", "key": "", "files": files, "pending": old + new}, indent=1)
    write_text(path, text + "\n")


def input_digests(
    project: Path, reads: Collection[tuple[str, str]], *, from_receipts: bool = False
) -> dict[str, str]:
    """Project-relative path -> sha256 of every file a task reads (``Job.reads``).

    Every file is hashed, unless ``from_receipts``: then a file that an upstream task wrote is
    given the digest its receipt lists. That is what the up-to-date check does, which doit runs
    once the upstream tasks are done in this build: each upstream receipt has just been checked
    against its files (:func:`holds`) or written from them. Files the spec names, and files no
    finished receipt lists, are hashed. A missing artifact file is an :class:`ArtifactError`,
    as when it is loaded.
    """
    made: dict[str, dict[str, Any] | None] = {}
    out = {}
    for name, receipt in reads:
        rel = os.path.relpath(name, project)
        if from_receipts and receipt and receipt not in made:
            data = read(Path(receipt))
            made[receipt] = data if data is not None and data["config"] and not data.get("pending") else None
        data = made.get(receipt) if from_receipts else None
        if data is not None and isinstance(data["files"].get(rel), str):
            out[rel] = data["files"][rel]
            continue
        try:
            out[rel] = file_digest(Path(name))
        except FileNotFoundError:
            if not receipt:
                raise
            raise ArtifactError(f"{name} is missing") from None
    return out


def holds(path: Path, project: Path, config: str, inputs: dict[str, str] | None = None) -> bool:
    """Whether the receipt at ``path`` is for ``config`` and, if given, ``inputs`` (the digests of
    what the task reads now), and every file it lists is unchanged."""
    data = read(path)
    if data is None or data["config"] != config or data.get("pending"):
        return False
    if inputs is not None and data.get("inputs") != inputs:
        return False
    for rel, digest in data["files"].items():
        f = project / rel
        try:
            if f.is_symlink() or not f.is_file() or file_digest(f) != digest:
                return False
        except OSError:
            return False
    return True


def _inside(project: Path, f: Path) -> bool:
    out = paths.out_root(project)
    try:
        return f.resolve().is_relative_to(out.resolve()) and not f.is_symlink()
    except OSError:
        return False


def forget_files(project: Path, data: dict[str, Any], keep: Collection[Path] = frozenset()) -> list[Path]:
    """Delete the files a receipt lists (except ``keep``): regular files under out/ only."""
    gone = []
    for rel in [*data["files"], *data.get("pending", [])]:
        f = project / rel
        if f in keep or not _inside(project, f) or not f.is_file():
            continue
        f.unlink()
        gone.append(f)
    return gone


def remove_empty_dirs(top: Path) -> None:
    """Remove empty real folders under ``top`` (and ``top``), deepest first; never follow links."""
    if top.is_symlink() or not top.is_dir():
        return
    for dirpath, dirnames, _ in sorted(os.walk(top, followlinks=False), key=lambda w: -len(w[0])):
        for name in dirnames:
            d = Path(dirpath) / name
            if not d.is_symlink() and d.is_dir() and not any(d.iterdir()):
                d.rmdir()
    if not any(top.iterdir()):
        top.rmdir()


def check_no_links(project: Path, folders: list[Path]) -> None:
    """Refuse to build when out/ or a folder under it that the build writes is a symbolic link."""
    out = paths.out_root(project)
    seen: set[Path] = set()
    for folder in folders:
        p = folder
        chain = []
        while p != project and p not in seen:
            chain.append(p)
            p = p.parent
        for p in chain:
            seen.add(p)
            if p.is_symlink():
                shown = p.relative_to(project)
                raise TactileError(
                    f"{shown} is a symbolic link (to {os.readlink(p)}); tactilemake writes and deletes "
                    "only inside real folders of the project, so it stops here: replace the link by a "
                    f"folder and copy the files out after the build"
                )
        if not folder.is_relative_to(out):
            raise TactileError(f"{folder}: not under {out}; this is a bug, please report it")
