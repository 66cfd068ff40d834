"""One build of a project at a time: an exclusive lock on out/.tactilemake.lock."""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from pathlib import Path

from tactilemake.engine import paths

LOCK = ".tactilemake.lock"


@contextlib.contextmanager
def project_lock(project: Path) -> Iterator[None]:
    """Hold the project's build lock; wait, saying so, while another build holds it."""
    import fcntl

    from tactilemake.core.errors import TactileError

    out = paths.out_root(project)
    if out.is_symlink():
        raise TactileError(
            f"{out.relative_to(project)} is a symbolic link (to {os.readlink(out)}); tactilemake writes "
            "and deletes only inside real folders of the project: replace the link by a folder"
        )
    out.mkdir(parents=True, exist_ok=True)
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            other = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            print(f"waiting for another build of this project (pid {other}) to finish", file=sys.stderr)
            fcntl.flock(fd, fcntl.LOCK_EX)
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        yield
    finally:
        os.close(fd)  # closing releases the lock
