"""Exhibits built elsewhere: a Dask LocalCluster of 2 single-thread worker processes (one per
test module) and the local pool, both passing every result through the shared cache."""

from __future__ import annotations

import io
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from conftest import SPEC, TASKS, make_project, tree_bytes
from test_cache import configure

from tactilemake import __version__, api
from tactilemake.core.errors import TactileError
from tactilemake.engine.config import CacheConfig
from tactilemake.engine.distribute import ExhibitJob, VersionMismatch, build_exhibit, run_exhibits

distributed = pytest.importorskip("distributed")

BOTH = TASKS + [n.replace("t:", "u:") for n in TASKS]


def museum(root: Path, cache: Path, *, write: bool = True) -> Path:
    """Two exhibits, t and u (u another title on the same drawing), sharing ``cache``."""
    project = make_project(root)
    (root / "specs" / "u.yaml").write_text(SPEC.replace("title: Test", "title: Other"), encoding="utf-8")
    configure(root, cache, write=write, extra='[dask]\nmemory_per_exhibit = "1GiB"\n')
    return project.root


@pytest.fixture(scope="module")
def cluster():
    import logging

    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        resources={"MEMORY": 2**30},
        dashboard_address=None,
        silence_logs=logging.ERROR,
    ) as c:
        yield c.scheduler_address


def build(root: Path, **options) -> tuple[dict[str, str], str]:
    said = io.StringIO()
    report = api.build(root, stream=said, **options)
    assert report.ok, said.getvalue()
    return {t.name: t.status for t in report.tasks}, said.getvalue()


def exhibit_lines(said: str) -> list[str]:
    return sorted(
        line.split(" on ")[0] + ": " + line.split(": ", 1)[1]
        for line in said.splitlines()
        if line.startswith("exhibit ")
    )


@pytest.mark.slow
def test_dask_builds_the_exhibits_and_this_machine_takes_them_from_the_cache(cluster, tmp_path, tiny_build):
    cache = tmp_path / "cache"
    root = museum(tmp_path / "ci-1", cache)
    statuses, said = build(root, executor="dask", address=cluster, jobs=2)
    assert exhibit_lines(said) == [
        "exhibit specs/t.yaml: built 11, up to date 0, failed 0",
        "exhibit specs/u.yaml: built 11, up to date 0, failed 0",
    ]
    # Nothing ran here: a build that bypassed the cache would show "run" for every task.
    assert statuses == dict.fromkeys(BOTH, "cached")
    # A fresh clone on another CI machine: the workers find every stage in the cache too.
    again = museum(tmp_path / "ci-2", cache)
    statuses, said = build(again, executor="dask", address=cluster, jobs=2)
    assert exhibit_lines(said) == [
        "exhibit specs/t.yaml: built 0, from cache 11, up to date 0, failed 0",
        "exhibit specs/u.yaml: built 0, from cache 11, up to date 0, failed 0",
    ]
    assert statuses == dict.fromkeys(BOTH, "cached")
    # and the bytes are those of a plain local build (the session's build of the tiny project)
    assert tree_bytes(again / "out" / "t") == tree_bytes(tiny_build[1] / "out" / "t")


@pytest.mark.slow
def test_the_local_pool_runs_the_same_loop(tmp_path):
    root = make_project(tmp_path / "p").root
    configure(root, tmp_path / "cache")
    statuses, said = build(root, executor="local", jobs=2)
    assert exhibit_lines(said) == ["exhibit specs/t.yaml: built 11, up to date 0, failed 0"]
    assert statuses == dict.fromkeys(TASKS, "cached")


def test_an_executor_needs_a_cache_it_may_write(tmp_path):
    root = museum(tmp_path / "p", tmp_path / "cache", write=False)
    with pytest.raises(TactileError) as err:
        api.build(root, executor="local", stream=io.StringIO())
    assert str(err.value) == (
        "--executor local needs a shared cache that this build may write ([tool.tactilemake.cache] url, with "
        "write = true): the exhibits' results come back through it (docs/cache.md)"
    )


def test_workers_of_other_code_are_refused(tmp_path):
    job = ExhibitJob("specs/t.yaml", {}, CacheConfig(str(tmp_path)), __version__, "0" * 64)
    result = build_exhibit(job)
    assert result["mismatch"].startswith(
        f"the worker on {result['worker']} runs tactilemake {__version__} (code "
    )
    assert result["mismatch"].endswith(
        f"this build {__version__} (code 000000000000); install the same tactilemake on the workers"
    )
    with ThreadPoolExecutor(1) as pool, pytest.raises(VersionMismatch) as err:
        run_exhibits(pool, [job], io.StringIO())
    assert str(err.value) == result["mismatch"]
