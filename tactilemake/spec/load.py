"""Load a spec file: YAML with line numbers -> validated SpecFile, or one SpecError."""

from __future__ import annotations

import difflib
from functools import lru_cache
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import AfterValidator, Discriminator, Field, Strict, Tag, ValidationError, create_model

from tactilemake.constants import MAX_LAYERS, MAX_STEP
from tactilemake.errors import SpecError
from tactilemake.recipes import Recipe, RecipeSet
from tactilemake.spec.model import SOURCE_KINDS, Area, OutputBase, SpecBase, SpecFile
from tactilemake.spec.relations import parse_relation
from tactilemake.spec.yamlfile import Loc, YamlDoc, format_loc, read_yaml

EDGE_SUFFIXES = (".png", ".svg")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff")
_PY = {"float": float, "int": int, "bool": bool, "str": str}


def _output_model(recipe: Recipe) -> type[OutputBase]:
    from tactilemake.build.registry import STAGES, param_problem
    from tactilemake.spec.model import Count, Number

    def bounded(name: str):
        def check(value: Any) -> Any:
            problem = param_problem(name, value)
            if problem:
                raise ValueError(problem)
            return value

        return AfterValidator(check)

    fields: dict[str, Any] = {"kind": (Literal[recipe.name], ...)}  # type: ignore[valid-type]
    for key, default in recipe.defaults().items():
        want = next(STAGES[s.stage].params[key] for s in recipe.stages if key in s.params)
        typ = {float: Number, int: Count}.get(want, Annotated[want, Strict()])
        fields[key] = (Annotated[typ, bounded(key)], want(default))
    return create_model(
        f"Output_{recipe.name.replace('-', '_')}",
        __base__=OutputBase,
        __config__=None,
        **fields,
    )


@lru_cache(maxsize=8)
def _spec_model(recipes: RecipeSet) -> tuple[type[SpecBase], dict[str, type]]:
    models = {r.name: _output_model(r) for r in recipes.recipes.values()}
    union = Annotated[
        Union[tuple(Annotated[m, Tag(k)] for k, m in models.items())],  # noqa: UP007
        Discriminator(
            lambda v: v.get("kind") if isinstance(v, dict) else getattr(v, "kind", None),
            custom_error_type="output_kind",
            custom_error_message="unknown output kind",
        ),
    ]
    spec = create_model(
        "Spec",
        __base__=SpecBase,
        outputs=(tuple[union, ...], Field(min_length=1)),  # type: ignore[valid-type]
    )
    return spec, models


def _model_at(loc: Loc, data: Any, spec: type, outputs: dict[str, type]) -> type | None:
    """The model whose field set applies at ``loc`` (for 'allowed keys' hints)."""
    if len(loc) == 1:
        return spec
    try:
        if loc[0] == "source" and len(loc) == 2:
            return SOURCE_KINDS.get(next(k for k in SOURCE_KINDS if k in data["source"]))
        if loc[0] == "areas" and len(loc) == 3:
            return Area
        if loc[0] == "outputs" and len(loc) == 3:
            return outputs.get(data["outputs"][loc[1]]["kind"])
    except (KeyError, IndexError, TypeError, StopIteration):
        return None
    return None


def _message(err: dict[str, Any], allowed: list[str] | None, known_kinds: list[str]) -> str:
    kind, got = err["type"], err.get("input")
    if kind == "extra_forbidden":
        key = err["loc"][-1]
        hint = ""
        if allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            hint += f" (allowed: {', '.join(allowed)})"
        return f"unknown key {key!r}{hint}"
    if kind == "missing":
        return "required field is missing"
    if kind == "output_kind":
        have = got.get("kind") if isinstance(got, dict) else None
        what = f"unknown output kind {have!r}" if have else "an output needs a 'kind'"
        return f"{what} (known: {', '.join(known_kinds)})"
    if kind == "source_kind":
        return f"source needs one of: {', '.join(SOURCE_KINDS)}"
    msg = err["msg"]
    msg = msg.removeprefix("Value error, ")
    msg = msg[:1].lower() + msg[1:]
    if kind.startswith("value_error"):
        return msg
    return f"{msg} (got {got!r})"


def _clean_loc(err: dict[str, Any], data: Any) -> Loc:
    """Drop union tags pydantic puts into locations, and the implicit 'seed' key."""
    loc = tuple(err["loc"])
    if err["type"] in ("output_kind", "source_kind"):
        return loc
    if len(loc) > 1 and loc[0] == "source":
        loc = loc[:1] + loc[2:]
    if len(loc) > 2 and loc[0] == "outputs":
        loc = loc[:2] + loc[3:]
    if len(loc) > 2 and loc[0] == "areas" and loc[2] == "seed":
        try:
            if isinstance(data["areas"][loc[1]], list):
                loc = loc[:2] + loc[3:]
        except (KeyError, TypeError):
            pass
    return loc


def pydantic_problems(
    exc: ValidationError,
    doc: YamlDoc,
    spec: type | None = None,
    outputs: dict[str, type] | None = None,
) -> list[tuple[int | None, str, str]]:
    """One (line, field, message) per pydantic error."""
    problems = []
    errors = exc.errors()
    for err in errors:
        # pydantic counts only the valid items of a sequence, so one bad output also reads
        # "should have at least 1 item ... not 0"; the item's own error is the real one.
        n = len(err["loc"])
        if err["type"] == "too_short" and any(
            len(o["loc"]) > n and o["loc"][:n] == err["loc"] for o in errors
        ):
            continue
        loc = _clean_loc(err, doc.data)
        allowed = None
        if err["type"] == "extra_forbidden":
            model = _model_at(loc, doc.data, spec, outputs or {}) if spec else None
            if model is not None:
                allowed = sorted(model.model_fields)
        message = _message(err, allowed, sorted(outputs or {}))
        problems.append((doc.line(loc), format_loc(loc), message))
    return problems


def _flat_lines(doc: YamlDoc) -> dict[str, int]:
    return {format_loc(loc): line for loc, line in doc.lines.items() if loc}


def _check_paths(model: Any, path: Path, project: Path, doc: YamlDoc) -> list:
    problems = []
    src = model.source
    for key, suffixes in (("edges", EDGE_SUFFIXES), ("image", IMAGE_SUFFIXES)):
        rel = getattr(src, key, None)
        if rel is None:
            continue
        loc = ("source", key)
        line, field = doc.line(loc), format_loc(loc)
        if Path(rel).is_absolute():
            problems.append((line, field, f"{rel!r} is absolute; write it relative to the spec file"))
            continue
        full = (path.parent / rel).resolve()
        if not full.is_relative_to(project):
            problems.append(
                (
                    line,
                    field,
                    f"{rel!r} escapes the project directory {str(project)!r}; keep inputs inside the project",
                )
            )
            continue
        shown = str(full.relative_to(project))
        if not full.is_file():
            problems.append((line, field, f"file not found: {shown}"))
        elif full.suffix.lower() not in suffixes:
            problems.append(
                (
                    line,
                    field,
                    f"{shown} is a {full.suffix or 'file without extension'}; "
                    f"expected one of: {', '.join(suffixes)}",
                )
            )
    if model.width_mm is None and model.pixel_mm is None:
        problems.append((doc.line(()), "pixel_mm", "give pixel_mm, width_mm or both"))
    return problems


def _check_depth(model: Any, doc: YamlDoc) -> tuple[list, list]:
    from tactilemake.stages.heights import DepthCycleError, solve_heights

    problems, relations = [], []
    known = list(model.areas)
    for i, text in enumerate(model.depth):
        loc = ("depth", i)
        try:
            parsed = parse_relation(text)
        except ValueError as exc:
            problems.append((doc.line(loc), format_loc(loc), str(exc)))
            continue
        for rel in parsed:
            for name in (rel.target, rel.source):
                if name not in model.areas:
                    close = difflib.get_close_matches(name, known, n=1)
                    hint = f"did you mean {close[0]!r}? " if close else ""
                    problems.append(
                        (
                            doc.line(loc),
                            format_loc(loc),
                            f"unknown area {name!r} ({hint}known: {', '.join(known)})",
                        )
                    )
            if rel.d > MAX_STEP:
                problems.append(
                    (
                        doc.line(loc),
                        format_loc(loc),
                        f"a step of {rel.d} layers is more than the {MAX_STEP} allowed",
                    )
                )
            if rel.target == rel.source:
                problems.append(
                    (doc.line(loc), format_loc(loc), f"relation {text!r} relates an area to itself")
                )
            relations.append((i, rel))
    if problems:
        return problems, relations
    floors = {n: a.min_layer for n, a in model.areas.items()}
    try:
        solved = solve_heights(known, [r for _, r in relations], floors=floors)
    except DepthCycleError as exc:
        for cycle, comp in zip(exc.cycles, exc.components, strict=True):
            members = set(comp)
            idx = sorted({i for i, r in relations if r.target in members and r.source in members})
            where = ", ".join(f"depth[{i}]" for i in idx)
            extra = ""
            if len(comp) > len(cycle):
                extra = f" (all areas caught in it: {', '.join(comp)})"
            problems.append(
                (
                    doc.line(("depth", idx[0])),
                    "depth",
                    f"depth relations form a cycle through {', '.join(cycle)}{extra}; "
                    f"relations {where}; remove or reverse one of them",
                )
            )
    else:
        top = max(solved.values(), default=0)
        if top >= MAX_LAYERS:
            name = max(solved, key=solved.__getitem__)
            problems.append(
                (
                    doc.line(("depth",)),
                    "depth",
                    f"the relations stack {name!r} on layer {top}; "
                    f"a diagram may have at most {MAX_LAYERS} layers",
                )
            )
    return problems, relations


def _check_outputs(model: Any, doc: YamlDoc, recipes: RecipeSet) -> list:
    problems, seen = [], {}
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
        kind = next(k for k in SOURCE_KINDS if isinstance(model.source, SOURCE_KINDS[k]))
        if recipe.source != kind:
            problems.append(
                (
                    doc.line((*loc, "kind")),
                    format_loc((*loc, "kind")),
                    f"output kind {out.kind!r} needs a source with {recipe.source!r}",
                )
            )
    return problems


def load_spec(path: Path, project: Path, recipes: RecipeSet) -> SpecFile:
    """Read and validate one spec. All problems in the file are reported together.

    Raises
    ------
    SpecError
        With one line per problem, each naming the line and the field.
    """
    path = path.resolve()
    project = project.resolve()
    shown = str(path.relative_to(project)) if path.is_relative_to(project) else str(path)
    doc = read_yaml(path, shown)
    if not path.is_relative_to(project):
        raise SpecError(shown, [(None, "", f"spec is outside the project directory {str(project)!r}")])
    data = doc.data
    if not isinstance(data, dict):
        raise SpecError(
            shown, [(doc.line(()), "", "a spec is a YAML mapping of fields (name, title, source, ...)")]
        )
    data = {"name": path.stem, **data} if "name" not in data else data
    spec_cls, outputs = _spec_model(recipes)
    try:
        model = spec_cls.model_validate(data)
    except ValidationError as exc:
        raise SpecError(shown, pydantic_problems(exc, doc, spec_cls, outputs)) from None
    problems = _check_paths(model, path, project, doc)
    depth_problems, relations = _check_depth(model, doc)
    problems += depth_problems + _check_outputs(model, doc, recipes)
    if problems:
        raise SpecError(shown, problems)
    return SpecFile(model, path, shown, project, _flat_lines(doc), tuple(relations))


__all__ = ["load_spec", "pydantic_problems"]
