"""Run one job where doit runs it (this process or a worker): load its inputs, call the stage,
save what it made, record a receipt, and turn every failure into one clear line."""

from __future__ import annotations

import dataclasses
import os
import time
import traceback
from pathlib import Path
from typing import Any

from tactilemake.core.artifact import Artifact, ArtifactError
from tactilemake.core.digest import digest
from tactilemake.core.errors import InputProblem, SpecError, StageError, TactileError
from tactilemake.core.files import write_bytes
from tactilemake.engine import paths, receipts
from tactilemake.engine.config import CacheConfig
from tactilemake.speclang.yamlfile import nearest_line
from tactilemake.tasks.base import Job, TaskContext, spec_field
from tactilemake.tasks.catalog import catalog

#: Where the traceback of an unexpected error goes (under out/), for a bug report.
ERROR_LOG = ".tactilemake-errors.log"


def run_job(job: Job, cache: CacheConfig | None = None) -> Any:
    """doit action: run one stage, through the shared ``cache`` if the project has one; every
    failure becomes a doit TaskFailed with one clear message."""
    from doit.exceptions import TaskFailed

    try:
        return _run(job, cache)
    except InputProblem as exc:
        where = spec_field(exc, job.drawing_field)
        error = SpecError(job.spec_file, [(nearest_line(job.lines, where), where, exc.message)])
        failed = TaskFailed(str(error))
        failed.problems = error.problems  # type: ignore[attr-defined]  # for build --json (engine.runner)
        return failed
    except StageError as exc:
        return TaskFailed(str(exc))
    except TactileError as exc:
        return TaskFailed(f"{job.task}: {exc}")
    except ArtifactError as exc:
        return TaskFailed(f"{job.task}: an intermediate result is damaged ({exc}); build again to redo it")
    except OSError as exc:
        return TaskFailed(f"{job.task}: {describe_os_error(exc)}")
    except Exception as exc:  # a bug: one line for the user, the traceback in the log
        log = paths.out_root(Path(job.project)) / ERROR_LOG
        try:
            fd = os.open(log, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o644)
            with os.fdopen(fd, "a", encoding="utf-8") as f:
                f.write(f"--- {job.task}\n{traceback.format_exc()}\n")
        except OSError:
            log = Path("(log not writable)")
        return TaskFailed(
            f"{job.task}: internal error ({type(exc).__name__}: {exc}); this is a bug, please report it "
            f"with the traceback in {log}"
        )


def _run(job: Job, cache: CacheConfig | None = None) -> dict[str, Any] | None:
    stage = catalog()[job.stage]
    project, out = Path(job.project), Path(job.out)
    # The digests of the very files read, taken before loading them: a file changed in between
    # makes the receipt disagree with it, and the next build runs the task again.
    read = receipts.input_digests(project, job.reads)
    shared = _Shared(job, stage, read, cache) if cache is not None else None
    hit = shared.lookup() if shared is not None else None
    inputs = (
        [] if hit else [kind.load(Path(folder)) for kind, folder in zip(stage.READS, job.inputs, strict=True)]
    )
    key = job.key(read)
    receipt = Path(job.receipt)
    before = receipts.read(receipt)
    pending: list[Path] = [out / f for f in stage.MAKES.files()] if stage.MAKES is not None else []
    receipts.write_pending(receipt, before, pending, project)

    def record(rel: str) -> None:  # written to the receipt before the file, for a kill in between
        pending.append(out / rel)
        receipts.write_pending(receipt, before, pending, project)

    if hit is not None:  # the cache holds this very task's result: take its files
        written = _take(out, hit[1], record)
        remarks = list(hit[0].remarks)
        assert shared is not None
        shared.seconds = hit[0].seconds
    else:
        ctx = TaskContext(job, key, before_write=record)
        start = time.perf_counter()
        made = stage.run(ctx, job.params, *inputs)
        if made is not None:
            # The artifact records its content key, not the inputs hash: the same data saves the
            # same bytes, whatever configuration upstream made it, so the tasks after it can be
            # up to date (early cutoff). The inputs hash is in the receipt.
            dataclasses.replace(made, key=content_key(made)).save(out)
            written = [out / f for f in made.files()]
        else:
            written = [out / f for f in ctx.written]
        remarks = list(ctx.remarks)
        if shared is not None:
            shared.seconds = time.perf_counter() - start
            written = shared.publish(out, written, remarks, record)
    if before is not None:  # fewer layers or sheets now: what this task wrote before goes
        receipts.forget_files(project, before, keep=set(written))
    receipts.write(receipt, project, job.task, job.config_key, key, written, read)
    for folder in (t for t in stage.TARGETS if t.endswith("/")):
        strays = sorted(p.name for p in (out / folder).glob("*") if p not in written and not p.is_dir())
        if strays:
            shown = ", ".join(strays[:5]) + (f" and {len(strays) - 5} more" if len(strays) > 5 else "")
            remarks.append(
                (
                    "warning",
                    f"{(out / folder).relative_to(project)} holds files this build did not write, left "
                    f"alone: {shown}; delete them if they are old",
                )
            )
    said = {"warnings": [f"{kind}: {job.spec_file}: {text}" for kind, text in remarks]} if remarks else None
    if shared is not None:  # how the cache served the task (the reporter counts it)
        return {**(said or {}), "cache": shared.status, "stage_seconds": round(shared.seconds, 3)}
    return said


def _take(out: Path, files: list[tuple[str, bytes]], record: Any) -> list[Path]:
    """Write a cache entry's files into the task's folder, each recorded before it is written."""
    written = []
    for name, data in files:
        record(name)
        write_bytes(out / name, data)
        written.append(out / name)
    return written


class _Shared:
    """One task's use of the shared cache: its key, the lookup, the publishing of its result.

    A cache that cannot be reached or written never fails the task: it runs, and says so."""

    def __init__(self, job: Job, stage: Any, read: dict[str, str], config: CacheConfig):
        from tactilemake.engine.cache import stage_cache

        self.job, self.stage, self.config = job, stage, config
        self.cache = stage_cache(config)
        self.key = task_cache_key(job, stage, read, config.salt)
        self.status = "miss"  # "hit" | "miss" | "published" | "adopted" | "error"
        self.seconds = 0.0
        self.said: list[tuple[str, str]] = []

    def lookup(self) -> Any:
        try:
            hit = self.cache.lookup(self.key)
        except Exception as exc:  # the network, credentials, a full disk: build without it
            self._trouble("read", exc)
            return None
        if hit is not None:
            self.status = "hit"
        return hit

    def _trouble(self, what: str, exc: Exception) -> None:
        self.status = "error"
        self.said.append(("warning", f"the shared cache could not be {what} ({type(exc).__name__}: {exc})"))

    def publish(
        self, out: Path, written: list[Path], remarks: list[tuple[str, str]], record: Any
    ) -> list[Path]:
        """Publish the result (if this build may write); return the files the task now has."""
        from tactilemake.engine.cache import Miss, output_problem, sha256

        own = list(remarks)  # what the stage said, published with its result
        remarks.extend(self.said)
        if not self.config.write:
            return written
        files = [(str(p.relative_to(out)), p.read_bytes()) for p in written]
        bad = [problem for name, data in files if (problem := output_problem(name, data))]
        if bad:
            remarks.append(("note", f"{self.job.task}: not published to the shared cache: {bad[0]}"))
            return written
        try:
            entry = self.cache.publish(self.key, self.job.stage, self.job.task, files, own, self.seconds)
            mine = tuple((name, sha256(data), len(data)) for name, data in files)
            if entry.files == mine:
                self.status = "published"
                return written
            try:
                theirs: list[tuple[str, bytes]] | None = self.cache.fetch(entry)
            except Miss:
                theirs = None
        except Exception as exc:
            self._trouble("written", exc)
            remarks.append(self.said[-1])
            return written
        self.status = "adopted"
        remarks.append(
            (
                "warning",
                f"{self.job.task} made other bytes than the shared cache holds for the same key "
                f"{self.key[:12]}: the stage is not deterministic; this build takes the cached files, "
                "as every machine does (run tactilemake verify-determinism)",
            )
        )
        if theirs is None:  # its blobs are gone: keep this build's files
            return written
        taken = _take(out, theirs, record)
        for stale in set(written) - set(taken):
            stale.unlink(missing_ok=True)
        return taken


def task_cache_key(job: Job, stage: Any, read: dict[str, str], salt: str = "") -> str:
    """The shared-cache key of ``job`` given the digests of what it reads (see engine.cachekey)."""
    from tactilemake import __version__
    from tactilemake.engine.cachekey import KeyParts, cache_key, library_versions
    from tactilemake.engine.codekeys import code_key
    from tactilemake.tasks.catalog import module_name

    project = Path(job.project)
    module = module_name(stage)

    def rel(path: str) -> str:
        return os.path.relpath(path, project)

    upstream = [
        [kind.__name__, {f: read[rel(str(Path(folder) / f))] for f in kind.files()}]
        for kind, folder in zip(stage.READS, job.inputs, strict=True)
    ]
    parts = KeyParts(
        stage=job.stage,
        task=job.task,
        code=code_key(module),
        version=__version__,
        libraries=dict(library_versions(module)),
        params=job.params.model_dump(mode="json"),
        config=job.config_key,
        inputs={rel(f): read[rel(f)] for f in job.files},
        upstream=upstream,
        outputs=list(stage.MAKES.files()) if stage.MAKES is not None else list(stage.TARGETS),
        salt=salt,
    )
    return cache_key(parts)


def content_key(made: Artifact) -> str:
    """sha256 of what an artifact holds: its type, schema, JSON fields and arrays (dtype, shape
    and bytes). Equal keys, equal data."""
    import hashlib

    import numpy as np

    arrays = {}
    for name in made.arrays:
        a = np.ascontiguousarray(getattr(made, name))
        arrays[name] = [a.dtype.str, list(a.shape), hashlib.sha256(a.data).hexdigest()]
    return digest([type(made).__name__, made.schema, made.to_json(), arrays])


def describe_os_error(exc: OSError) -> str:
    """An OSError as a user can act on it."""
    import errno

    where = f" {exc.filename}" if exc.filename else ""
    hint = {
        errno.ENOSPC: "the disk is full; free some space and build again",
        errno.EDQUOT: "the disk quota is used up; free some space and build again",
        errno.EACCES: "permission denied; tactilemake must be able to read the specs and write out/",
        errno.EPERM: "permission denied; tactilemake must be able to read the specs and write out/",
        errno.EROFS: "the file system is read-only; build in a writable copy of the project",
        errno.ENAMETOOLONG: "a file name is too long for this file system; use a shorter spec or output name",
    }.get(exc.errno or 0, "")
    return f"{exc.strerror or exc}{':' + where if where else ''}" + (f"; {hint}" if hint else "")


_PARENT = [os.getpid()]


def remember_parent() -> None:
    _PARENT[0] = os.getpid()


def die_with_parent() -> None:
    """In a forked worker, ask the kernel to end it when the build's main process dies, so a
    killed build leaves no worker writing into out/ (Linux; elsewhere a no-op). Installed with
    ``os.register_at_fork`` before doit starts its workers (see engine.runner)."""
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG
        if os.getppid() != _PARENT[0]:  # the parent died before the call took effect
            os._exit(1)
    except (OSError, AttributeError):
        pass
