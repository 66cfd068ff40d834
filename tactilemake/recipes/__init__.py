"""Recipes: declarative YAML naming the stages of one output kind and their parameter values.

The standard recipes ship beside this file; a project's own ``recipes/`` folder adds recipes
or overrides standard ones of the same name. A recipe names registered stages only: no code is
loaded from a recipe. A spec's output overrides a parameter as ``stage.param``, by a bare name
that one stage of the recipe has, or by one of the recipe's ``aliases``, which set a parameter
of several stages at once (``cut_stroke_mm: [sheets.cut_stroke_mm, layer-svgs.cut_stroke_mm]``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from tactilemake.core.errors import SpecError
from tactilemake.speclang.load import Language
from tactilemake.speclang.model import Output, OutputBase
from tactilemake.speclang.problems import Problem, pydantic_problems, unknown_key
from tactilemake.speclang.sources import KINDS
from tactilemake.speclang.yamlfile import Loc, YamlDoc, format_loc, read_yaml
from tactilemake.tasks.catalog import catalog, spec_fields


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Step(_Frozen):
    """One stage of a recipe with its parameter values."""

    stage: str
    params: dict[str, Any] = Field(default_factory=dict)
    format: str | None = None
    #: The source kinds the step runs for (``source:`` names one); naming neither: every kind.
    sources: tuple[str, ...] = ()
    source: str | None = None

    @property
    def accepts(self) -> tuple[str, ...]:
        return self.sources or ((self.source,) if self.source else ())

    def runs_for(self, kind: str | None) -> bool:
        """Whether the step runs for a spec with a source of ``kind`` (None: any)."""
        return kind is None or not self.accepts or kind in self.accepts


class Recipe(_Frozen):
    """An output kind: its stages in order and the parameters a spec may override."""

    name: str = Field(pattern=r"^[a-z][a-z0-9-]*$")
    description: str
    #: The source kinds it accepts (``source:`` names one).
    sources: tuple[str, ...] = ()
    source: str | None = None
    aliases: dict[str, tuple[str, ...]] = Field(default_factory=dict)
    stages: tuple[Step, ...] = Field(min_length=1)

    @property
    def accepts(self) -> tuple[str, ...]:
        return self.sources or ((self.source,) if self.source else ())

    def steps_for(self, kind: str | None) -> tuple[Step, ...]:
        """The steps that run for a spec whose source is of ``kind`` (None: all of them)."""
        return tuple(s for s in self.stages if s.runs_for(kind))

    def step(self, stage: str, kind: str | None = None) -> Step | None:
        return next((s for s in self.steps_for(kind) if s.stage == stage), None)

    def targets(self, name: str, kind: str | None = None) -> list[tuple[str, str]]:
        """(stage, parameter) pairs a bare name or an alias sets, for a source of ``kind``."""
        if name in self.aliases:
            pairs = [tuple(t.split(".", 1)) for t in self.aliases[name]]
            return [p for p in pairs if self.step(p[0], kind) is not None]  # type: ignore[misc]
        stages = catalog()
        return [(s.stage, name) for s in self.steps_for(kind) if name in stages[s.stage].Params.model_fields]

    def parameter_names(self, kind: str | None = None) -> list[str]:
        """The names a spec can override without naming a stage: aliases and unambiguous names."""
        stages = catalog()
        names = {p for s in self.steps_for(kind) for p in stages[s.stage].Params.model_fields}
        aliases = {a for a in self.aliases if self.targets(a, kind)}
        return sorted({n for n in names if len(self.targets(n, kind)) == 1} | aliases)


@dataclass(frozen=True, eq=False)  # hashed by identity
class RecipeSet:
    """The recipes in force for one project, by name, and the file each came from."""

    recipes: dict[str, Recipe]
    files: dict[str, str]

    @cached_property
    def language(self) -> Language:
        """What specs may say under these recipes."""
        return Language(fields=spec_fields(), outputs=tuple(self.recipes))


STANDARD_DIR = Path(__file__).parent


def _check(recipe: Recipe, doc: YamlDoc) -> list[Problem]:
    """Cross-check a recipe against the stage catalog."""
    stages = catalog()
    problems: list[Problem] = []

    def add(loc: Loc, message: str) -> None:
        problems.append((doc.line(loc), format_loc(loc), message))

    for kind in recipe.accepts:
        if kind not in KINDS:
            add(
                ("sources",) if recipe.sources else ("source",),
                f"unknown source kind {kind!r} (known: {', '.join(KINDS)})",
            )
    # What the steps before each one make, for each source kind the recipe accepts.
    kinds = [k for k in (recipe.accepts or tuple(KINDS)) if k in KINDS]
    made: dict[str, set[type]] = {k: set() for k in kinds}
    seen: set[str] = set()
    for i, step in enumerate(recipe.stages):
        loc: Loc = ("stages", i)
        for kind in step.accepts:
            if kind not in kinds:
                known = ", ".join(kinds) if recipe.accepts else ", ".join(KINDS)
                add(
                    ("stages", i, "sources") if step.sources else ("stages", i, "source"),
                    f"source kind {kind!r} is not one this recipe accepts ({known})",
                )
        info = stages.get(step.stage)
        if info is None:
            add((*loc, "stage"), f"unknown stage {step.stage!r} (known: {', '.join(sorted(stages))})")
            continue
        if step.stage in seen:
            add(loc, f"stage {step.stage!r} appears twice")
        seen.add(step.stage)
        mine = [k for k in kinds if step.runs_for(k)]
        for read in info.READS:
            missing = [k for k in mine if not any(issubclass(m, read) for m in made[k])]
            if missing:
                some = "" if missing == mine else " for a source with " + " or ".join(map(repr, missing))
                add(
                    loc,
                    f"stage {step.stage!r} reads {read.name} ({read.__name__}), "
                    f"which no stage before it makes{some}",
                )
        if info.MAKES is not None:
            for k in mine:
                made[k].add(info.MAKES)
        try:
            info.Params.model_validate(step.params)
        except ValidationError as exc:
            allowed = sorted(info.Params.model_fields)
            for line, where, message in pydantic_problems(exc, doc, prefix=(*loc, "params")):
                if message.startswith("unknown key"):
                    key = where.rsplit(".", 1)[-1]
                    known = ", ".join(allowed) or "none"
                    message = f"stage {step.stage!r} has no parameter {key!r} (its parameters: {known})"
                problems.append((line, where, message))
        if step.format is not None and step.format not in info.FORMATS:
            add(
                (*loc, "format"),
                f"stage {step.stage!r} cannot write {step.format!r} "
                f"(it writes: {', '.join(info.FORMATS) or 'none'})",
            )
    for alias, targets in recipe.aliases.items():
        for t in targets:
            stage, _, param = t.partition(".")
            if recipe.step(stage) is None or param not in stages[stage].Params.model_fields:
                add(
                    ("aliases", alias),
                    f"alias {alias!r} names {t!r}, which is no parameter of a stage of this recipe",
                )
    return problems


def load_recipe(path: Path, shown: str) -> Recipe:
    """Read and check one recipe file."""
    doc = read_yaml(path, shown)
    try:
        recipe = Recipe.model_validate(doc.data)
    except ValidationError as exc:
        raise SpecError(shown, pydantic_problems(exc, doc, Recipe)) from None
    if recipe.name != path.stem:
        raise SpecError(
            shown,
            [
                (
                    doc.line(("name",)),
                    "name",
                    f"recipe name {recipe.name!r} must match its file name {path.stem!r}",
                )
            ],
        )
    problems = _check(recipe, doc)
    if problems:
        raise SpecError(shown, problems)
    return recipe


def load_recipes(project_dir: Path | None = None) -> RecipeSet:
    """The standard recipes, then those in ``project_dir/recipes`` over them."""
    recipes: dict[str, Recipe] = {}
    files: dict[str, str] = {}
    folders: list[tuple[Path, Path | None]] = [(STANDARD_DIR, None)]
    if project_dir is not None:
        folders.append((project_dir / "recipes", project_dir))
    for folder, base in folders:
        if not folder.is_dir():
            continue
        for path in sorted(folder.glob("*.yaml")):
            shown = str(path.relative_to(base)) if base else f"<tactilemake>/recipes/{path.name}"
            recipe = load_recipe(path, shown)
            recipes[recipe.name] = recipe
            files[recipe.name] = shown
    return RecipeSet(recipes, files)


def resolve_output(
    recipe: Recipe, output: OutputBase, index: int, doc_line, kind: str | None = None
) -> tuple[Output, list[Problem]]:
    """The parameters of every stage of ``recipe`` that runs for a source of ``kind`` (None:
    every stage) for one output of a spec, and the problems.

    ``doc_line(loc)`` gives the spec line of a location.
    """
    stages = catalog()
    loc: Loc = ("outputs", index)
    problems: list[Problem] = []
    given: dict[tuple[str, str], tuple[str, Any]] = {}  # (stage, param) -> (spec key, value)
    for key, value in output.overrides().items():
        where = (*loc, key)
        if "." in key:
            stage, _, param = key.partition(".")
            targets = [(stage, param)]
            if recipe.step(stage, kind) is None or param not in stages[stage].Params.model_fields:
                targets = []
        else:
            targets = recipe.targets(key, kind)
        if len(targets) > 1 and key not in recipe.aliases:
            choices = " or ".join(f"{s}.{p}" for s, p in targets)
            problems.append(
                (
                    doc_line(where),
                    format_loc(where),
                    f"{key!r} is a parameter of several stages ({', '.join(s for s, _ in targets)}); "
                    f"write {choices}",
                )
            )
            continue
        if not targets:
            allowed = ["kind", "name", *recipe.parameter_names(kind)]
            problems.append((doc_line(where), format_loc(where), unknown_key(key, sorted(allowed))))
            continue
        for target in targets:
            given[target] = (key, value)
    params: dict[str, Any] = {}
    overridden: dict[str, str] = {}
    for step in recipe.steps_for(kind):
        mine = {p: kv for (s, p), kv in given.items() if s == step.stage}
        values = {**step.params, **{p: v for p, (_, v) in mine.items()}}
        try:
            params[step.stage] = stages[step.stage].Params.model_validate(values)
        except ValidationError as exc:
            for err in exc.errors():
                param = str(err["loc"][0]) if err["loc"] else ""
                key = mine[param][0] if param in mine else param
                where = (*loc, key, *err["loc"][1:]) if param else loc  # a rule between parameters
                message = err["msg"].removeprefix("Value error, ")
                message = message[:1].lower() + message[1:]
                if not err["type"].startswith("value_error"):
                    message = f"{message} (got {err.get('input')!r})"
                problems.append((doc_line(where), format_loc(where), message))
        overridden.update({f"{step.stage}.{p}": k for p, (k, _) in mine.items()})
    # An alias that fans out to several stages reports a bad value once.
    return Output(output.kind, output.folder, params, overridden), list(dict.fromkeys(problems))
