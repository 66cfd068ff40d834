"""Where the shared cache keeps its objects: a local folder, or any fsspec file system.

Names are ``cas/<sha256>`` (blobs), ``ac/<key>.json`` (entries) and ``times/<spec>.json``
(seconds per exhibit, for balancing CI shards). Blobs and entries are created, never changed:
:meth:`Store.create` writes an object only if no object of that name exists, atomically, and
says whether it did. There are no locks: two writers racing on one name leave exactly one of
them, whole.

A local folder needs nothing beyond the standard library: an object is written into a temporary
file beside it and hard-linked to its name (``link`` fails if the name exists, and the object
appears whole or not at all). Other URLs go through fsspec (``pip install 'tactilemake[s3]'``
for ``s3://``); where the file system supports create-only writes (S3's ``If-None-Match``, which
s3fs sends for ``mode="create"``) they are used, elsewhere an existence check comes first and a
race between two writers may leave the later one's object (both are whole; entries of one key
hold the same files when the stages are deterministic).
"""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path
from typing import Any, Protocol

from tactilemake.core.errors import TactileError
from tactilemake.core.files import NO_FSYNC_ENV


class Store(Protocol):
    url: str

    def get(self, name: str) -> bytes | None: ...
    def create(self, name: str, data: bytes) -> bool: ...
    def put(self, name: str, data: bytes) -> None: ...
    def exists(self, name: str) -> bool: ...
    def delete(self, name: str) -> None: ...
    def touch(self, name: str) -> None: ...


class LocalStore:
    """A cache folder on this machine (or a shared file system that supports hard links)."""

    def __init__(self, root: str):
        self.url = root
        self.root = Path(root)

    def _path(self, name: str) -> Path:
        return self.root / name

    def get(self, name: str) -> bytes | None:
        try:
            return self._path(name).read_bytes()
        except (FileNotFoundError, IsADirectoryError, NotADirectoryError):
            return None

    def _temporary(self, path: Path, data: bytes) -> Path:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
        with open(tmp, "xb") as f:
            f.write(data)
            f.flush()
            if os.environ.get(NO_FSYNC_ENV) != "1":
                os.fsync(f.fileno())
        return tmp

    def create(self, name: str, data: bytes) -> bool:
        path = self._path(name)
        if path.exists():
            return False
        tmp = self._temporary(path, data)
        try:
            os.link(tmp, path)
            return True
        except FileExistsError:
            return False
        finally:
            tmp.unlink(missing_ok=True)

    def put(self, name: str, data: bytes) -> None:
        path = self._path(name)
        tmp = self._temporary(path, data)
        try:
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)

    def exists(self, name: str) -> bool:
        return self._path(name).is_file()

    def delete(self, name: str) -> None:
        self._path(name).unlink(missing_ok=True)

    def touch(self, name: str) -> None:
        """Mark an object as just used (``cache gc`` deletes the least recently used first)."""
        with contextlib.suppress(OSError):
            os.utime(self._path(name))


class FsspecStore:
    """A cache at an fsspec URL (``s3://bucket/prefix``, ``gs://...``, ``memory://...``)."""

    def __init__(self, url: str, storage_options: dict[str, Any]):
        try:
            import fsspec
        except ImportError:
            scheme = url.split("://", 1)[0]
            raise TactileError(
                f"the cache at {url} needs fsspec: pip install 'tactilemake[{scheme}]'"
            ) from None
        self.url = url
        try:
            self.fs, root = fsspec.core.url_to_fs(url, **storage_options)
        except (ImportError, ValueError) as exc:
            scheme = url.split("://", 1)[0]
            raise TactileError(
                f"the cache at {url} cannot be opened ({exc}); for {scheme}:// install "
                f"'tactilemake[{scheme}]'"
            ) from None
        self.root = root.rstrip("/")

    def _path(self, name: str) -> str:
        return f"{self.root}/{name}"

    def get(self, name: str) -> bytes | None:
        try:
            return bytes(self.fs.cat_file(self._path(name)))
        except FileNotFoundError:
            return None

    def create(self, name: str, data: bytes) -> bool:
        path = self._path(name)
        try:
            self.fs.pipe_file(path, data, mode="create")
            return True
        except FileExistsError:
            return False
        except (NotImplementedError, TypeError, ValueError):
            pass  # no create-only writes here: check first
        except OSError as exc:  # s3fs raises PreconditionFailed (412) as an OSError of its own
            if "PreconditionFailed" in str(exc) or "412" in str(exc):
                return False
            raise
        if self.fs.exists(path):
            return False
        self.fs.pipe_file(path, data)
        return True

    def put(self, name: str, data: bytes) -> None:
        self.fs.pipe_file(self._path(name), data)

    def exists(self, name: str) -> bool:
        return bool(self.fs.exists(self._path(name)))

    def delete(self, name: str) -> None:
        with contextlib.suppress(FileNotFoundError):
            self.fs.rm_file(self._path(name))

    def touch(self, name: str) -> None:
        pass  # object stores keep their own lifecycle rules (expire unused objects there)


_OPEN: dict[tuple[int, str, str], Store] = {}


def open_store(url: str, storage_options: dict[str, Any] | None = None) -> Store:
    """The store at ``url`` (a local folder if it has no scheme); one per process and URL (a
    forked worker opens its own: an fsspec file system's event loop belongs to its process)."""
    from tactilemake.core.digest import digest

    ident = (os.getpid(), url, digest(storage_options or {}))
    if ident not in _OPEN:
        _OPEN[ident] = LocalStore(url) if "://" not in url else FsspecStore(url, storage_options or {})
    return _OPEN[ident]
