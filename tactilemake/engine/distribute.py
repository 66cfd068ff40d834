"""Exhibits built elsewhere: one task per exhibit on a ``concurrent.futures`` executor, either a
pool of this machine (``--executor local``) or a Dask cluster (``--executor dask``).

The shared cache is the only way files travel. This machine puts each exhibit's inputs (its
spec, the files it names, the project's recipes) into the cache's blob store and submits one
small :class:`ExhibitJob` per exhibit, longest first. The task materialises those files in a
scratch folder, runs the exhibit's doit plan there (``python -m tactilemake build``: its own
process, state file and hash seed), which reads and publishes every stage through the cache,
and returns a small manifest: which tasks ran, which came from the cache, and how it ended. No
file's bytes pass through the scheduler. The build on this machine then takes every result from
the cache (:func:`tactilemake.api.build`), so ``out/`` and its receipts are what a local build
writes.

On Dask every exhibit asks for one ``MEMORY`` resource of ``memory_per_exhibit`` bytes, workers
run one thread each, a task that dies with its worker is retried once, and the workers must run
the very tactilemake code this machine runs (compared by the digest of its sources).
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from concurrent.futures import Executor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import IO, Any

from tactilemake import __version__
from tactilemake.core.errors import TactileError
from tactilemake.engine.config import CONFIG_ENV, CacheConfig, DaskConfig

#: What one exhibit asks of a Dask worker's memory when the project names no figure: a few GB
#: (docs/benchmarks.md: 1.74 GB at 3000 x 4000 pixels).
DEFAULT_MEMORY = 2 << 30
EXECUTORS = ("doit", "local", "dask")


@dataclass(frozen=True)
class ExhibitJob:
    spec: str  # project-relative spec file
    files: dict[str, tuple[str, int]]  # project-relative path -> (sha256, size), in the cache
    cache: CacheConfig
    version: str  # tactilemake's version on the submitting machine
    code: str  # digest of its sources (engine.stamp.code_digest)


class VersionMismatch(TactileError):
    pass


def bundle(project: Path, spec_file: Path, inputs: list[str]) -> dict[str, Path]:
    """The files an exhibit's build reads, project-relative: its spec, the files the spec names
    and the project's recipes."""
    from tactilemake.core.constants import RECIPES_DIR

    files = {spec_file, *(Path(f) for f in inputs)}
    recipes = project / RECIPES_DIR
    if recipes.is_dir():
        files.update(p for p in recipes.glob("*.yaml") if p.is_file())
    return {os.path.relpath(f, project): f for f in sorted(files)}


def upload(cache: Any, files: dict[str, Path]) -> dict[str, tuple[str, int]]:
    """Put the files into the cache's blob store; project-relative path -> (sha256, size)."""
    from tactilemake.engine.cache import sha256

    out = {}
    for rel, path in sorted(files.items()):
        data = path.read_bytes()
        sha = sha256(data)
        cache.store.create(f"cas/{sha}", cache._encode(data))
        out[rel] = (sha, len(data))
    return out


def build_exhibit(job: ExhibitJob) -> dict[str, Any]:
    """Build one exhibit in a scratch folder, through the shared cache (runs on a worker)."""
    from tactilemake.engine.cache import Miss, StageCache
    from tactilemake.engine.stamp import code_digest

    worker = socket.gethostname()
    if (job.version, job.code) != (__version__, code_digest()):
        return {
            "spec": job.spec,
            "ok": False,
            "worker": worker,
            "mismatch": f"the worker on {worker} runs tactilemake {__version__} (code {code_digest()[:12]}), "
            f"this build {job.version} (code {job.code[:12]}); install the same tactilemake on the workers",
        }
    cache = StageCache(job.cache)
    scratch = Path(tempfile.mkdtemp(prefix="tactilemake-exhibit-"))
    try:
        for rel, (sha, size) in sorted(job.files.items()):
            dest = (scratch / rel).resolve()
            if not dest.is_relative_to(scratch.resolve()):
                raise TactileError(f"{rel}: outside the project")
            try:
                data = cache.blob(sha, size)
            except Miss as exc:
                raise TactileError(f"{rel}: the input is not in the shared cache ({exc})") from None
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(data)
        env = {**os.environ, CONFIG_ENV: json.dumps(asdict(job.cache))}
        cmd = [sys.executable, "-m", "tactilemake", "-C", str(scratch), "build", job.spec, "--json"]
        done = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
        try:
            report = json.loads(done.stdout)
        except ValueError:
            raise RuntimeError(
                f"{job.spec}: the build on {worker} said no report: {done.stderr[-2000:]}"
            ) from None
        return {
            "spec": job.spec,
            "ok": bool(report.get("ok")),
            "worker": worker,
            "summary": report.get("summary"),
            "tasks": {t["name"]: t["status"] for t in report.get("tasks", [])},
            "errors": [t.get("message", "") for t in report.get("tasks", []) if t["status"] == "failed"]
            + [e.get("message", "") for e in report.get("errors", [])],
        }
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def run_exhibits(executor: Executor, jobs: list[ExhibitJob], stream: IO[str]) -> list[dict[str, Any]]:
    """Submit every exhibit (in the order given), say each as it finishes; the manifests, by spec."""
    futures = {executor.submit(build_exhibit, job): job for job in jobs}
    results = []
    for future in as_completed(futures):
        job = futures[future]
        try:
            result = future.result()
        except Exception as exc:  # the worker died twice, or the task raised
            result = {"spec": job.spec, "ok": False, "errors": [f"{type(exc).__name__}: {exc}"]}
        if result.get("mismatch"):
            for other in futures:
                other.cancel()
            raise VersionMismatch(result["mismatch"])
        where = f" on {result['worker']}" if result.get("worker") else ""
        state = result.get("summary") or "; ".join(result.get("errors", [])[:1]) or "failed"
        stream.write(f"exhibit {job.spec}{where}: {state}\n")
        stream.flush()
        results.append(result)
    return sorted(results, key=lambda r: r["spec"])


@contextlib.contextmanager
def executor_for(
    kind: str, *, workers: int, address: str = "", dask: DaskConfig | None = None
) -> Iterator[Executor]:
    """A concurrent.futures executor of ``kind`` ("local" or "dask")."""
    if kind == "local":
        from concurrent.futures import ThreadPoolExecutor

        # Each exhibit builds in a process of its own; the pool's threads only wait for them.
        with ThreadPoolExecutor(max_workers=max(1, workers)) as pool:
            yield pool
        return
    with _dask_executor(dask or DaskConfig(), address, workers) as pool:
        yield pool


@contextlib.contextmanager
def _dask_executor(config: DaskConfig, address: str, workers: int) -> Iterator[Executor]:
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise TactileError(
            "--executor dask needs dask's distributed: pip install 'tactilemake[dask]'"
        ) from None
    import logging

    address = address or config.address
    memory = config.memory_per_exhibit
    with contextlib.ExitStack() as stack:
        if address:
            client = stack.enter_context(Client(address, timeout="30s"))
        elif config.cluster:
            import importlib

            module, _, name = config.cluster.rpartition(".")
            try:
                cls = getattr(importlib.import_module(module), name)
            except (ImportError, AttributeError, ValueError) as exc:
                raise TactileError(f"dask.cluster = {config.cluster!r} cannot be imported ({exc})") from None
            cluster = stack.enter_context(cls(**config.cluster_options))
            cluster.scale(config.scale or workers or 1)
            client = stack.enter_context(Client(cluster))
        else:
            memory = memory or DEFAULT_MEMORY
            cluster = stack.enter_context(
                LocalCluster(
                    n_workers=workers or config.workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=True,
                    resources={"MEMORY": memory},
                    dashboard_address=None,
                    silence_logs=logging.ERROR,
                )
            )
            client = stack.enter_context(Client(cluster))
        try:
            client.get_versions(check=True)
        except ValueError as exc:
            raise VersionMismatch(f"the Dask workers run other versions than this machine: {exc}") from None
        resources = {"MEMORY": memory} if memory else None
        yield client.get_executor(retries=1, resources=resources, pure=False)


def distributed_build(
    project: Path,
    specs: list[Any],
    tasks: list[Any],
    cache: CacheConfig | None,
    *,
    executor: str,
    workers: int,
    address: str,
    dask: DaskConfig,
    stream: IO[str],
) -> list[dict[str, Any]]:
    """Build every spec on ``executor`` through the shared cache; the exhibits' manifests."""
    from tactilemake.engine.cache import stage_cache
    from tactilemake.engine.stamp import code_digest

    if cache is None or not cache.write:
        raise TactileError(
            f"--executor {executor} needs a shared cache that this build may write ([tool.tactilemake.cache] "
            "url, with write = true): the exhibits' results come back through it (docs/cache.md)"
        )
    shared = stage_cache(cache)
    times = shared.times([s.shown for s in specs])
    jobs = []
    for spec in sorted(specs, key=lambda s: (-times.get(s.shown, 0.0), s.shown)):
        inputs = [f for t in tasks if t.job.spec == spec.name for f in t.job.files]
        files = upload(shared, bundle(project, spec.path, inputs))
        jobs.append(ExhibitJob(spec.shown, files, cache, __version__, code_digest()))
    with executor_for(executor, workers=workers, address=address, dask=dask) as pool:
        return run_exhibits(pool, jobs, stream)
