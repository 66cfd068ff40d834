"""A project's specs, loaded: each validated by the spec language, then against its recipes
and by the checks of the stages its outputs use. Every problem of a file is reported at once."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING

from tactilemake.core.errors import InputProblem, SpecError, SpecErrors
from tactilemake.engine.report import Remark
from tactilemake.recipes import RecipeSet, load_recipes, resolve_output
from tactilemake.speclang.load import load_spec
from tactilemake.speclang.model import SpecFile
from tactilemake.speclang.problems import Problem
from tactilemake.speclang.sources import kind_of
from tactilemake.speclang.yamlfile import format_loc
from tactilemake.tasks.base import Stage, spec_field
from tactilemake.tasks.catalog import catalog

if TYPE_CHECKING:
    from tactilemake.engine.plan import PlannedTask


def load_one(path: Path, project: Path, recipes: RecipeSet) -> SpecFile:
    """Load and check one spec.

    Raises
    ------
    SpecError
        With one line per problem, each naming the line and the field.
    """
    spec, doc, problems = load_spec(path, project, recipes.language)
    model = spec.model
    stages = catalog()
    source = kind_of(model.source).KEY
    outputs = []
    seen: dict[str, int] = {}
    used: dict[str, Stage] = {}
    for i, out in enumerate(model.outputs):
        loc = ("outputs", i)
        if out.folder in seen:
            problems.append(
                (
                    doc.line(loc),
                    format_loc(loc),
                    f"two outputs write to {out.folder!r} (outputs[{seen[out.folder]}] too); "
                    "give each a distinct 'name'",
                )
            )
        seen[out.folder] = i
        recipe = recipes.recipes[out.kind]
        if recipe.accepts and source not in recipe.accepts:
            want = " or ".join(repr(k) for k in recipe.accepts)
            problems.append(
                (
                    doc.line((*loc, "kind")),
                    format_loc((*loc, "kind")),
                    f"output kind {out.kind!r} needs a source with {want}",
                )
            )
        resolved, found = resolve_output(recipe, out, i, doc.line, source)
        problems += found
        outputs.append(resolved)
        used.update({s.stage: stages[s.stage] for s in recipe.steps_for(source)})
    missing = sorted(
        {f for stage in used.values() for f in stage.REQUIRES if getattr(model, f, None) is None}
    )
    problems += [
        (
            doc.line((f,)),
            f,
            "is empty; give at least one entry" if f in spec.lines else "required field is missing",
        )
        for f in missing
    ]
    if not missing:
        for stage in used.values():
            problems += [
                (doc.line(_loc(where)), field, message) for field, where, message in stage.check(spec)
            ]
    if problems:
        raise SpecError(spec.shown, problems)
    return dataclasses.replace(spec, outputs=tuple(outputs))


def _loc(field: str) -> tuple[str | int, ...]:
    """``depth[3]`` -> ``('depth', 3)``; ``areas.sky`` -> ``('areas', 'sky')``."""
    out: list[str | int] = []
    for part in field.replace("]", "").replace("[", ".").split("."):
        out.append(int(part) if part.isdigit() else part)
    return tuple(out)


def load_specs(project: Path, paths: list[Path]) -> tuple[list[SpecFile], RecipeSet]:
    """Every spec of ``paths``; all problems of all files in one error."""
    recipes = load_recipes(project)
    specs: list[SpecFile] = []
    errors: list[SpecError] = []
    for path in paths:
        try:
            specs.append(load_one(path, project, recipes))
        except SpecError as exc:
            errors.append(exc)
    by_name: dict[str, str] = {}
    for spec in specs:
        if spec.name in by_name:
            message = (
                f"spec name {spec.name!r} is used by {by_name[spec.name]} too; "
                "names must be unique (they name the out/ folder)"
            )
            errors.append(SpecError(spec.shown, [(None, "name", message)]))
        by_name.setdefault(spec.name, spec.shown)
    if errors:
        raise SpecErrors(errors)
    return specs, recipes


def input_problems(spec: SpecFile, recipes: RecipeSet) -> list[Problem]:
    """The checks that read the input files (``tactilemake validate``), of every stage in use."""
    stages = catalog()
    kind = kind_of(spec.model.source).KEY
    used = {
        s.stage: stages[s.stage] for out in spec.outputs for s in recipes.recipes[out.kind].steps_for(kind)
    }
    drawing = f"source.{kind_of(spec.model.source).DRAWING}"
    problems: list[Problem] = []
    for stage in used.values():
        try:
            found = stage.validate(spec)  # type: ignore[attr-defined]
        except InputProblem as exc:
            found = [exc]
        for p in found:
            where = spec_field(p, drawing)
            problems.append((spec.line(where), where, p.message))
    return problems


def source_remarks(project: Path, tasks: list[PlannedTask]) -> list[Remark]:
    """What the tasks that read only input files (``areas``) say about their spec, in plan order.

    For ``tactilemake validate``: a task's remarks are those its last build recorded if that run
    had the same configuration and input contents (see :mod:`tactilemake.engine.remarks`);
    otherwise the stage runs here, in memory, and what it makes is dropped. Nothing is written.
    A problem only the run finds is raised as the :class:`SpecError` a build would report.
    """
    from tactilemake.engine.receipts import input_digests
    from tactilemake.engine.remarks import Records
    from tactilemake.speclang.yamlfile import nearest_line
    from tactilemake.tasks.base import TaskContext

    stages = catalog()
    records = Records(project)
    found: list[Remark] = []
    for task in tasks:
        job, stage = task.job, stages[task.job.stage]
        if stage.READS or stage.MAKES is None:
            continue
        key = job.key(input_digests(project, job.reads))  # as run_job computes it
        said = records.said(job.spec, task.name, [job.config_key, key])
        if said is None:
            ctx = TaskContext(job, key)
            try:
                stage.run(ctx, job.params)
            except InputProblem as exc:
                where = spec_field(exc, job.drawing_field)
                raise SpecError(
                    job.spec_file, [(nearest_line(job.lines, where), where, exc.message)]
                ) from None
            said = ctx.remarks
        found += [Remark(task.name, level, job.spec_file, text) for level, text in said]
    return found
