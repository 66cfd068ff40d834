"""The shared stage cache: an action cache of entries over a content-addressed store of blobs,
as Bazel keeps them, and shared by every machine that builds the same project.

- ``cas/<sha256>``: a file a task wrote, named by the sha256 of its bytes (zstd-compressed when
  the project asks; the digest is always that of the uncompressed bytes). Verified on every read.
- ``ac/<key>.json``: what the task with that key (:mod:`tactilemake.engine.cachekey`) wrote (each
  file's name, sha256 and size), what it said, and how many seconds it took. Written last, and
  only if no entry of that key exists: the first writer wins. A later writer with other bytes is
  told so (non-determinism), keeps the entry and takes its files, so every machine ends with the
  same bytes.
- ``times/<spec>.json``: the seconds an exhibit's tasks took, for balancing CI shards.

An entry whose blobs are missing (evicted) or damaged is a miss: the task runs, and publishing
its result restores the blobs. A damaged entry or blob is deleted by a build that may write.
No locks anywhere. A task runs through the cache in :func:`tactilemake.engine.execute.run_job`.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from typing import Any

from tactilemake import __version__
from tactilemake.engine.cachekey import SCHEMA
from tactilemake.engine.config import CacheConfig
from tactilemake.engine.store import LocalStore, Store, open_store

ZSTD_MAGIC = b"\x28\xb5\x2f\xfd"


@dataclass(frozen=True)
class Entry:
    key: str
    stage: str
    task: str
    files: tuple[tuple[str, str, int], ...]  # (name relative to the task's folder, sha256, size)
    remarks: tuple[tuple[str, str], ...]  # ("warning" | "note", text)
    seconds: float

    def as_json(self) -> dict[str, Any]:
        return {
            "schema": SCHEMA,
            "key": self.key,
            "stage": self.stage,
            "task": self.task,
            "files": [{"name": n, "sha256": s, "size": z} for n, s, z in self.files],
            "remarks": [list(r) for r in self.remarks],
            "seconds": round(self.seconds, 3),
            "tactilemake": __version__,
        }

    @classmethod
    def parse(cls, data: bytes, key: str) -> Entry | None:
        """The entry in ``data``, or None if it is damaged, of another schema or another key."""
        try:
            d = json.loads(data)
            if not isinstance(d, dict) or d.get("schema") != SCHEMA or d.get("key") != key:
                return None
            files = tuple((str(f["name"]), str(f["sha256"]), int(f["size"])) for f in d["files"])
            remarks = tuple((str(lv), str(text)) for lv, text in d["remarks"])
            if any(not _is_sha(s) or "/.." in f"/{n}" or n.startswith("/") for n, s, _ in files):
                return None
            return cls(key, str(d["stage"]), str(d["task"]), files, remarks, float(d["seconds"]))
        except (ValueError, KeyError, TypeError):
            return None


def _is_sha(text: str) -> bool:
    return len(text) == 64 and all(c in "0123456789abcdef" for c in text)


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


class Miss(Exception):
    """Why a lookup found nothing usable (said in the task's line under ``build -v``; counted)."""


class StageCache:
    """One project's view of the shared cache (made once per process and configuration)."""

    def __init__(self, config: CacheConfig, store: Store | None = None):
        self.config = config
        self.store = store or open_store(config.url, config.storage_options)

    # -- reading --------------------------------------------------------------------------------------
    def blob(self, sha: str, size: int) -> bytes:
        """The verified bytes of blob ``sha``; :class:`Miss` if it is gone or damaged."""
        name = f"cas/{sha}"
        raw = self.store.get(name)
        if raw is None:
            raise Miss(f"blob {sha[:12]} is missing (evicted?)")
        data = raw if sha256(raw) == sha else _decompress(raw, size)
        if data is None or len(data) != size or sha256(data) != sha:
            if self.config.write:  # a later publish writes it again
                self.store.delete(name)
            raise Miss(f"blob {sha[:12]} is damaged")
        self.store.touch(name)
        return data

    def entry(self, key: str) -> Entry | None:
        name = f"ac/{key}.json"
        raw = self.store.get(name)
        if raw is None:
            return None
        entry = Entry.parse(raw, key)
        if entry is None and self.config.write:
            self.store.delete(name)  # damaged: the next publish writes a good one
        return entry

    def lookup(self, key: str) -> tuple[Entry, list[tuple[str, bytes]]] | None:
        """The entry of ``key`` and its files' verified bytes, or None (a miss)."""
        entry = self.entry(key)
        if entry is None:
            return None
        try:
            files = self.fetch(entry)
        except Miss:
            return None
        self.store.touch(f"ac/{key}.json")
        return entry, files

    def fetch(self, entry: Entry) -> list[tuple[str, bytes]]:
        """The verified bytes of an entry's files; :class:`Miss` if a blob is gone or damaged."""
        return [(name, self.blob(sha, size)) for name, sha, size in entry.files]

    # -- writing --------------------------------------------------------------------------------------
    def publish(
        self,
        key: str,
        stage: str,
        task: str,
        files: list[tuple[str, bytes]],
        remarks: list[tuple[str, str]],
        seconds: float,
    ) -> Entry:
        """Store a task's result under ``key``; return the entry that holds for the key now: this
        one, or the one another build published first (compare its files to see)."""
        for name, data in files:
            problem = output_problem(name, data)
            if problem:
                raise ValueError(problem)
        listed = tuple((name, sha256(data), len(data)) for name, data in files)
        for (_, sha, _), (_, data) in zip(listed, files, strict=True):
            if not self.store.exists(f"cas/{sha}"):  # blobs are shared: most are there already
                self.store.create(f"cas/{sha}", self._encode(data))
        mine = Entry(key, stage, task, listed, tuple(remarks), seconds)
        text = (json.dumps(mine.as_json(), indent=1, sort_keys=True) + "\n").encode()
        for _ in range(2):
            if self.store.create(f"ac/{key}.json", text):
                return mine
            there = self.entry(key)  # a damaged one is deleted (writable), and the loop retries
            if there is not None:
                if there.files != mine.files:
                    self._record_disagreement(key, mine)
                return there
        return mine

    def _encode(self, data: bytes) -> bytes:
        if self.config.compression != "zstd" or not data:
            return data
        import zstandard

        packed = zstandard.ZstdCompressor(level=3).compress(data)
        return packed if len(packed) < len(data) else data

    def _record_disagreement(self, key: str, mine: Entry) -> None:
        """Keep the other result's listing beside the entry, for whoever hunts the cause."""
        listing = json.dumps(mine.as_json(), indent=1, sort_keys=True).encode()
        self.store.create(f"nondeterministic/{key}/{sha256(listing)}.json", listing)

    def record_times(self, seconds: dict[str, float]) -> None:
        """The seconds each exhibit's tasks took (spec name -> seconds), for ``build --shard``."""
        for spec, total in sorted(seconds.items()):
            self.store.put(f"times/{spec}.json", json.dumps({"seconds": round(total, 3)}).encode())

    def times(self, specs: list[str]) -> dict[str, float]:
        """The recorded seconds of those ``specs`` that have any."""
        out = {}
        for spec in specs:
            raw = self.store.get(f"times/{spec}.json")
            try:
                value = json.loads(raw)["seconds"] if raw is not None else None
            except (ValueError, KeyError, TypeError):
                value = None
            if isinstance(value, int | float) and value >= 0:
                out[spec] = float(value)
        return out


def _decompress(raw: bytes, size: int) -> bytes | None:
    if not raw.startswith(ZSTD_MAGIC):
        return None
    try:
        import zstandard
    except ImportError:
        return None  # a miss: the task runs (install tactilemake[zstd] to read compressed blobs)
    try:
        return zstandard.ZstdDecompressor().decompress(raw, max_output_size=max(size, 1))
    except zstandard.ZstdError:
        return None


def output_problem(name: str, data: bytes) -> str:
    """Why a file must not be published ("" if it may): empty, or not parsing as its suffix says."""
    if not data:
        return f"{name} is empty"
    from tactilemake.io.verify import check_file

    try:
        check_file(name, data)
    except ValueError as exc:
        return str(exc)
    suffix = name.rsplit(".", 1)[-1].lower()
    if suffix == "npy":
        import io

        import numpy as np

        try:
            np.load(io.BytesIO(data), allow_pickle=False)
        except (ValueError, OSError, EOFError) as exc:
            return f"{name} is not a readable .npy array ({exc})"
    return ""


_CACHES: dict[str, StageCache] = {}


def stage_cache(config: CacheConfig) -> StageCache:
    """The cache for ``config``, made once per process."""
    from dataclasses import asdict

    from tactilemake.core.digest import digest

    ident = digest([os.getpid(), asdict(config)])  # per process, as engine.store opens them
    if ident not in _CACHES:
        _CACHES[ident] = StageCache(config)
    return _CACHES[ident]


def gc(config: CacheConfig, max_bytes: int) -> tuple[int, int, int]:
    """Delete the least recently used objects of a local cache until it holds at most
    ``max_bytes``; return (objects deleted, bytes freed, bytes left). Entries whose blobs go
    become misses; the next build that publishes them heals them."""
    from tactilemake.core.errors import TactileError

    if not config.local:
        raise TactileError(
            f"cache gc works on a local cache folder; {config.url} keeps its own lifecycle rules "
            "(expire objects there, e.g. an S3 lifecycle rule on cas/ and ac/)"
        )
    store = LocalStore(config.url)
    found = []
    for folder in ("ac", "cas", "nondeterministic"):
        top = store.root / folder
        if top.is_dir():
            for path in top.rglob("*"):
                if path.is_file() and not path.is_symlink():
                    st = path.stat()
                    found.append((st.st_mtime_ns, str(path), st.st_size))
    total = sum(size for _, _, size in found)
    deleted = freed = 0
    for _, name, size in sorted(found):  # oldest use first
        if total - freed <= max_bytes:
            break
        try:
            os.unlink(name)
        except FileNotFoundError:
            continue
        deleted += 1
        freed += size
    return deleted, freed, total - freed
