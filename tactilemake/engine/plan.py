"""Spec + recipes -> doit tasks. Nothing runs while planning.

One task per stage instance: a stage that two outputs of a spec share (same parameters, same
upstream) is planned once. Each read of a stage is wired to the step of the recipe before it
that makes that artifact type. A task's up-to-date key hashes only the spec values and the
parameters that stage reads, its own code (see :mod:`tactilemake.engine.codekeys`) and its
upstream keys.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tactilemake.core.digest import digest
from tactilemake.engine import paths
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
    drawing_field = f"source.{kind_of(spec.model.source).DRAWING}"
    by_config: dict[str, PlannedTask] = {}
    names: set[str] = set()
    tasks: list[PlannedTask] = []
    for output in spec.outputs:
        recipe = recipes.recipes[output.kind]
        made: list[tuple[type, PlannedTask]] = []  # artifact type -> its task, in recipe order
        for step in recipe.stages:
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
                "upstream": [t.job.config_key for t in upstream],
                "output": output.folder if writer else None,
            }
            key = digest(config)
            if key in by_config:
                if info.MAKES is not None:
                    made.append((info.MAKES, by_config[key]))
                continue
            name = f"{spec.name}:{info.NAME}"
            variant = None
            if name in names:
                variant = output.folder
                name = f"{name}@{variant}"
            names.add(name)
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
            by_config[key] = task
            if info.MAKES is not None:
                made.append((info.MAKES, task))
            tasks.append(task)
    return tasks


def run_job(job: Job) -> Any:
    """doit action: run one stage; a user error becomes a clean task failure."""
    from doit.exceptions import TaskFailed

    from tactilemake.core.digest import file_digest
    from tactilemake.core.errors import InputProblem, SpecError, StageError, TactileError
    from tactilemake.tasks.base import TaskContext, spec_field

    stage = catalog()[job.stage]
    try:
        inputs = [kind.load(Path(folder)) for kind, folder in zip(stage.READS, job.inputs, strict=True)]
        key = job.key([a.key for a in inputs], [file_digest(Path(f)) for f in job.files])
        ctx = TaskContext(job, key)
        made = stage.run(ctx, job.params, *inputs)
        if made is not None:
            dataclasses.replace(made, key=key).save(ctx.out)
    except InputProblem as exc:
        where = spec_field(exc, job.drawing_field)
        line = SpecError(job.spec_file, [(_line(job, where), where, exc.message)])
        return TaskFailed(str(line))
    except StageError as exc:
        return TaskFailed(str(exc))
    except TactileError as exc:
        return TaskFailed(f"{job.task}: {exc}")
    # doit only checks that a folder target exists; record the files written, so deleting
    # one (say layers/layer-03.svg) makes the task run again (see _written_exist).
    values: dict[str, Any] = {}
    if ctx.written:
        values["written"] = sorted(ctx.written)
    if ctx.remarks:
        values["warnings"] = [f"{kind}: {job.spec_file}: {text}" for kind, text in ctx.remarks]
    return values or None


def _line(job: Job, field: str) -> int | None:
    from tactilemake.speclang.yamlfile import nearest_line

    return nearest_line(job.lines, field)


def _written_exist(task: Any, values: dict[str, Any], out: str) -> bool:
    """doit uptodate check: every file the task last wrote into its folder targets is there."""
    return all(os.path.isfile(os.path.join(out, f)) for f in values.get("written", ()))


def to_doit(task: PlannedTask) -> dict[str, Any]:
    """The doit task dict for a planned task."""
    from doit.tools import config_changed

    return {
        "basename": task.name,
        "actions": [(run_job, [task.job])],
        "file_dep": list(task.file_dep),
        "targets": [t.rstrip("/") for t in task.targets],
        "uptodate": [config_changed(task.job.config_key), (_written_exist, [task.job.out])],
        "doc": task.doc,
        "verbosity": 0,
    }
