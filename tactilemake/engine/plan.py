"""Spec + recipes -> doit tasks. Nothing runs while planning.

One task per stage instance: a stage that two outputs of a spec share (same parameters, same
upstream tasks) is planned once. Each read of a stage is wired to the step of the recipe before
it that makes that artifact type. A task's configuration key hashes only what the task itself
is given: the spec values and the parameters that stage reads, its own code (see
:mod:`tactilemake.engine.codekeys`), the names of its input files and its output folder, and
never the configuration of the tasks upstream. What it reads enters by content, when doit asks
whether the task is up to date: the receipt of its last run must list the very digests of the
files it reads now. So an upstream task that reruns and writes the same bytes (a redundant depth
relation, a seed moved within its area) leaves everything after it up to date: early cutoff.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tactilemake.core.digest import digest
from tactilemake.engine import paths, receipts
from tactilemake.engine.codekeys import code_key
from tactilemake.recipes import RecipeSet
from tactilemake.speclang.model import SpecFile
from tactilemake.speclang.sources import kind_of
from tactilemake.tasks.base import Job
from tactilemake.tasks.catalog import catalog, module_name


@dataclass(frozen=True)
class PlannedTask:
    name: str
    job: Job
    file_dep: tuple[str, ...]
    targets: tuple[str, ...]  # absolute; a folder ends in "/"
    upstream: tuple[str, ...]  # task names
    doc: str


def plan_spec(spec: SpecFile, recipes: RecipeSet) -> list[PlannedTask]:
    """The tasks that build every output of ``spec``, upstream first."""
    stages = catalog()
    project = spec.project
    kind = kind_of(spec.model.source)
    drawing_field = f"source.{kind.DRAWING}"
    by_config: dict[str, PlannedTask] = {}
    names: set[str] = set()
    tasks: list[PlannedTask] = []
    for output in spec.outputs:
        recipe = recipes.recipes[output.kind]
        made: list[tuple[type, PlannedTask]] = []  # artifact type -> its task, in recipe order
        for step in recipe.steps_for(kind.KEY):
            info = stages[step.stage]
            params = output.params[step.stage]
            values = info.values(spec)
            files = tuple(str(f) for f in info.files(spec))
            upstream = [next(t for m, t in reversed(made) if issubclass(m, kind)) for kind in info.READS]
            writer = info.MAKES is None
            config = {
                "stage": info.NAME,
                "code": code_key(module_name(info)),
                "format": step.format,
                "params": params.model_dump(mode="json"),
                "values": values,
                # Project-relative, so a moved or cloned project keeps its keys (contents are hashed).
                "files": [os.path.relpath(p, project) for p in files],
                # A writer's files name its output and its kind (the manifest records it).
                "output": output.folder if writer else None,
                "kind": output.kind if writer else None,
            }
            key = digest(config)
            # Shared only if it also reads the same tasks' artifacts: one configuration reading
            # two different areas maps is two tasks.
            same = digest([key, [t.name for t in upstream]])
            if same in by_config:
                if info.MAKES is not None:
                    made.append((info.MAKES, by_config[same]))
                continue
            name = f"{spec.name}:{info.NAME}"
            variant = None
            if name in names:
                variant = output.folder
                name = f"{name}@{variant}"
            names.add(name)
            receipt = receipts.receipt_path(project, spec.name, name)
            folder = (
                paths.output_dir(project, spec.name, output.folder)
                if writer
                else paths.cache_dir(project, spec.name, info.NAME, variant)
            )
            job = Job(
                task=name,
                stage=info.NAME,
                spec=spec.name,
                spec_file=spec.shown,
                lines=spec.lines,
                params=params,
                values=values,
                files=files,
                inputs=tuple(t.job.out for t in upstream),
                out=str(folder),
                config_key=key,
                format=step.format,
                kind=output.kind,
                drawing_field=drawing_field,
                project=str(project),
                receipt=str(receipt),
                reads=tuple((f, "") for f in files)
                + tuple(
                    (str(Path(t.job.out) / f), t.job.receipt)
                    for kind, t in zip(info.READS, upstream, strict=True)
                    for f in kind.files()
                ),
            )
            targets = info.TARGETS if writer else info.MAKES.files()  # type: ignore[union-attr]
            upstream_files = [f for t in upstream for f in t.targets if not f.endswith("/")]
            task = PlannedTask(
                name=name,
                job=job,
                file_dep=files + tuple(upstream_files),
                targets=tuple(str(folder / t) + ("/" if t.endswith("/") else "") for t in targets),
                upstream=tuple(t.name for t in upstream),
                doc=info.DOC,
            )
            by_config[same] = task
            if info.MAKES is not None:
                made.append((info.MAKES, task))
            tasks.append(task)
    return tasks


def _receipt_holds(task: Any, values: dict[str, Any], job: Job) -> bool:
    """doit uptodate check: the task's last run had this configuration and read exactly the
    bytes it would read now, and what it wrote is there, unchanged.

    doit asks this only once the upstream tasks are done, so their artifacts are those of this
    build; their digests come from the upstream receipts (see ``receipts.input_digests``)."""
    from tactilemake.core.artifact import ArtifactError

    project = Path(job.project)
    try:
        inputs = receipts.input_digests(project, job.reads, from_receipts=True)
    except (OSError, ArtifactError):  # an input is gone: the run says which
        return False
    return receipts.holds(Path(job.receipt), project, job.config_key, inputs)


def to_doit(task: PlannedTask) -> dict[str, Any]:
    """The doit task dict for a planned task.

    doit's file dependencies are the spec's input files only; upstream artifacts are ordered by
    ``task_dep`` and compared by the receipt check, by content, whatever doit's own state (saved
    only when its run ends) says about them.
    """
    from doit.tools import config_changed

    from tactilemake.engine.execute import run_job

    return {
        "basename": task.name,
        "actions": [(run_job, [task.job])],
        "file_dep": list(task.job.files),
        "task_dep": list(task.upstream),
        "targets": [t.rstrip("/") for t in task.targets],
        "uptodate": [config_changed(task.job.config_key), (_receipt_holds, [task.job])],
        "doc": task.doc,
        "verbosity": 0,
    }
