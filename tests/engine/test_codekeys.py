"""A task's key carries the code it runs: its stage module and what that imports, and no more."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import TASKS, restore_build

from tactilemake.engine import codekeys


def closure(module: str) -> set[str]:
    return {name for name, _ in codekeys.closure(module)}


def test_a_stage_depends_on_its_algorithm_and_what_that_imports():
    nest = closure("tactilemake.tasks.nest")
    assert {"tactilemake.tasks.nest", "tactilemake.stages.nesting", "tactilemake.core.artifacts"} <= nest
    assert not nest & {"tactilemake.stages.areas", "tactilemake.io.edges", "tactilemake.engine.plan"}
    # Imports inside functions count: the areas stage reads the drawing through io.edges.
    assert {"tactilemake.io.edges", "tactilemake.stages.areas"} <= closure("tactilemake.tasks.areas")


@pytest.fixture
def edited(monkeypatch):
    """Pretend the source of one tactilemake file changed (a comment added)."""

    def edit(relative: str) -> None:
        target = codekeys.ROOT / relative
        real = codekeys._source

        def source(path: Path) -> bytes:
            return real(path) + (b"\n# edited\n" if path == target else b"")

        monkeypatch.setattr(codekeys, "_source", source)
        codekeys.closure.cache_clear()
        codekeys.code_key.cache_clear()

    yield edit
    codekeys.closure.cache_clear()
    codekeys.code_key.cache_clear()


def rebuilt(cli, project) -> list[str]:
    (project.root / "out" / ".tactilemake-noop.json").unlink()  # the no-op record hashes all code
    result = cli("-C", str(project.root), "build", "--json")
    assert result.code == 0, result.err
    return [name for name, status in result.statuses().items() if status == "run"]


@pytest.mark.parametrize(
    ("file", "reruns"),
    [
        ("stages/nesting.py", ["t:nest"]),
        ("io/guide_layout.py", ["t:guide"]),
        ("stages/areas.py", ["t:areas"]),
        ("core/artifacts.py", [t for t in TASKS if t != "t:labels"]),  # labels reads the spec only
    ],
)
def test_editing_code_reruns_exactly_the_tasks_that_run_it(cli, tiny_build, edited, file, reruns):
    """A comment changes no output: the tasks after the ones that reran read the same bytes and
    stay up to date (early cutoff)."""
    project = restore_build(tiny_build)  # as built; rebuilt() drops its no-op record
    edited(file)
    assert rebuilt(cli, project) == reruns
