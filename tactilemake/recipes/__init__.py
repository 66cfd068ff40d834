"""Recipes: declarative YAML naming the stages of one output kind and their defaults.

The standard recipes ship beside this file; a project's own ``recipes/`` folder
adds recipes or overrides standard ones of the same name. A recipe names
registered stages only: no code is loaded from a recipe.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from tactilemake.errors import SpecError
from tactilemake.spec.yamlfile import format_loc, read_yaml

Scalar = bool | int | float | str


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Step(_Frozen):
    """One stage of a recipe with its parameter defaults."""

    stage: str
    params: dict[str, Scalar] = Field(default_factory=dict)
    format: str | None = None


class Recipe(_Frozen):
    """An output kind: its stages in order and the parameters a spec may override."""

    name: str = Field(pattern=r"^[a-z][a-z0-9-]*$")
    description: str
    source: Literal["edges"]
    stages: tuple[Step, ...] = Field(min_length=1)

    def defaults(self) -> dict[str, Scalar]:
        """Every parameter of the recipe with its default (one value per name)."""
        out: dict[str, Scalar] = {}
        for step in self.stages:
            out.update(step.params)
        return out


@dataclass(frozen=True, eq=False)  # hashed by identity: specs cache their model per set
class RecipeSet:
    """The recipes in force for one project, by name, and the file each came from."""

    recipes: dict[str, Recipe]
    files: dict[str, str]


STANDARD_DIR = Path(__file__).parent


def _check(recipe: Recipe, shown: str, lines) -> None:
    """Cross-check a recipe against the stage registry."""
    from tactilemake.build.registry import STAGES, param_problem

    problems = []
    seen: set[str] = set()
    types: dict[str, type] = {}
    for i, step in enumerate(recipe.stages):
        loc = ("stages", i)
        info = STAGES.get(step.stage)
        if info is None:
            known = ", ".join(sorted(STAGES))
            problems.append(
                (
                    lines((*loc, "stage")),
                    format_loc((*loc, "stage")),
                    f"unknown stage {step.stage!r} (known: {known})",
                )
            )
            continue
        if step.stage in seen:
            problems.append((lines(loc), format_loc(loc), f"stage {step.stage!r} appears twice"))
        seen.add(step.stage)
        for up in info.reads:
            if up not in seen:
                problems.append(
                    (
                        lines(loc),
                        format_loc(loc),
                        f"stage {step.stage!r} reads {up!r}, which must come before it",
                    )
                )
        for key, value in step.params.items():
            ploc = (*loc, "params", key)
            want = info.params.get(key)
            if want is None:
                allowed = ", ".join(sorted(info.params)) or "none"
                problems.append(
                    (
                        lines(ploc),
                        format_loc(ploc),
                        f"stage {step.stage!r} has no parameter {key!r} (its parameters: {allowed})",
                    )
                )
            elif not _fits(value, want):
                problems.append((lines(ploc), format_loc(ploc), f"expected {want.__name__}, got {value!r}"))
            elif param_problem(key, value):
                problems.append((lines(ploc), format_loc(ploc), param_problem(key, value)))
            elif key in types and types[key] is not want:
                problems.append(
                    (lines(ploc), format_loc(ploc), f"parameter {key!r} has another type in an earlier stage")
                )
            types[key] = want
        missing = sorted(set(info.params) - set(step.params))
        if missing:
            problems.append(
                (
                    lines(loc),
                    format_loc(loc),
                    f"stage {step.stage!r} needs defaults for: {', '.join(missing)}",
                )
            )
        if step.format is not None and step.format not in info.formats:
            floc = (*loc, "format")
            allowed = ", ".join(info.formats) or "none"
            problems.append(
                (
                    lines(floc),
                    format_loc(floc),
                    f"stage {step.stage!r} cannot write {step.format!r} (it writes: {allowed})",
                )
            )
    defaults: dict[str, Scalar] = {}
    for i, step in enumerate(recipe.stages):
        for key, value in step.params.items():
            if key in defaults and defaults[key] != value:
                ploc = ("stages", i, "params", key)
                problems.append(
                    (
                        lines(ploc),
                        format_loc(ploc),
                        f"default {value!r} differs from {defaults[key]!r} given earlier; "
                        "a parameter has one default per recipe",
                    )
                )
            defaults[key] = value
    if problems:
        raise SpecError(shown, problems)


def _fits(value: Scalar, want: type) -> bool:
    if want is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    if want is int:
        return isinstance(value, int) and not isinstance(value, bool)
    return isinstance(value, want)


def load_recipe(path: Path, shown: str) -> Recipe:
    """Read and check one recipe file."""
    doc = read_yaml(path, shown)
    try:
        recipe = Recipe.model_validate(doc.data)
    except ValidationError as exc:
        from tactilemake.spec.load import pydantic_problems

        raise SpecError(shown, pydantic_problems(exc, doc)) from None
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
    _check(recipe, shown, doc.line)
    return recipe


def load_recipes(project_dir: Path | None = None) -> RecipeSet:
    """The standard recipes, then those in ``project_dir/recipes`` over them."""
    recipes: dict[str, Recipe] = {}
    files: dict[str, str] = {}
    folders = [(STANDARD_DIR, None)]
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
