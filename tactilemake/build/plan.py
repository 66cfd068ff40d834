"""Spec + recipes -> doit tasks. Nothing runs while planning.

One task per stage instance: a stage that two outputs of a spec share (same
parameters, same upstream) is planned once. A task's up-to-date check hashes only
the spec values and parameters that stage reads, plus its upstream configuration.
"""

from __future__ import annotations

import glob
import importlib
import os
from dataclasses import dataclass
from typing import Any

from tactilemake.build import paths
from tactilemake.build.job import Job, digest
from tactilemake.build.registry import STAGES
from tactilemake.build.stamp import code_digest
from tactilemake.errors import InputError, SpecError, StageError, TactileError
from tactilemake.recipes import RecipeSet
from tactilemake.spec.model import SpecFile
from tactilemake.spec.yamlfile import nearest_line


@dataclass(frozen=True)
class PlannedTask:
    name: str
    job: Job
    file_dep: tuple[str, ...]
    targets: tuple[str, ...]
    upstream: tuple[str, ...]  # task names
    doc: str


def plan_spec(spec: SpecFile, recipes: RecipeSet) -> list[PlannedTask]:
    """The tasks that build every output of ``spec``, upstream first."""
    project = spec.project
    by_config: dict[str, PlannedTask] = {}
    names: set[str] = set()
    tasks: list[PlannedTask] = []
    for output in spec.model.outputs:
        recipe = recipes.recipes[output.kind]
        params = output.params()
        chain: dict[str, PlannedTask] = {}  # stage -> task, within this output
        for step in recipe.stages:
            info = STAGES[step.stage]
            stage_params = {k: params[k] for k in info.params}
            values = info.spec_values(spec)
            files = tuple(info.spec_files(spec))
            upstream = [chain[s] for s in info.reads]
            config = {
                "stage": info.name,
                "code": code_digest(),
                "format": step.format,
                "params": stage_params,
                "values": values,
                # Project-relative, so a moved or cloned project keeps its keys (contents are hashed).
                "files": [os.path.relpath(p, project) for p in files],
                "upstream": [t.job.config_key for t in upstream],
                "output": output.folder if info.writer else None,
            }
            key = digest(config)
            if key in by_config:
                chain[step.stage] = by_config[key]
                continue
            name = f"{spec.name}:{info.name}"
            variant = None
            if name in names:
                variant = output.folder
                name = f"{name}@{variant}"
            names.add(name)
            folder = (
                paths.output_dir(project, spec.name, output.folder)
                if info.writer
                else paths.cache_dir(project, spec.name, info.name, variant)
            )
            job = Job(
                task=name,
                stage=info.name,
                spec=spec.name,
                spec_file=spec.shown,
                lines=spec.lines,
                params=stage_params,
                values=values,
                files=files,
                inputs={t.job.stage: t.job.out for t in upstream},
                out=str(folder),
                config_key=key,
                format=step.format,
                kind=output.kind,
            )
            upstream_files = [f for t in upstream for f in t.targets if not f.endswith("/")]
            task = PlannedTask(
                name=name,
                job=job,
                file_dep=files + tuple(upstream_files),
                targets=tuple(str(folder / t) + ("/" if t.endswith("/") else "") for t in info.targets),
                upstream=tuple(t.name for t in upstream),
                doc=info.doc,
            )
            by_config[key] = chain[step.stage] = task
            tasks.append(task)
    return tasks


def run_job(job: Job) -> Any:
    """doit action: run one stage; a user error becomes a clean task failure."""
    from doit.exceptions import TaskFailed

    module, func = STAGES[job.stage].action.split(":")
    try:
        warnings = getattr(importlib.import_module(module), func)(job) or []
    except InputError as exc:
        return TaskFailed(
            str(SpecError(job.spec_file, [(nearest_line(job.lines, exc.field), exc.field, exc.message)]))
        )
    except StageError as exc:
        return TaskFailed(str(exc))
    except TactileError as exc:
        return TaskFailed(f"{job.task}: {exc}")
    # doit only checks that a folder target exists; record the files written into it, so
    # deleting one (say layers/layer-03.svg) makes the task run again (see _written_exist).
    written = sorted(
        os.path.relpath(f, job.out)
        for t in STAGES[job.stage].targets
        if t.endswith("/")
        for f in glob.glob(os.path.join(job.out, t, "**", "*"), recursive=True)
        if os.path.isfile(f)
    )
    values: dict[str, Any] = {}
    if written:
        values["written"] = written
    if warnings:
        values["warnings"] = [f"{kind}: {job.spec_file}: {text}" for kind, text in warnings]
    return values or None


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
