"""Load a spec file: YAML with line numbers -> validated SpecFile, or one SpecError.

The spec model of a project is put together from a :class:`Language`: the identity fields of
every spec, the source kinds, the fields that source kinds and stages declare, and one output
model per recipe. This module checks what the spec says on its own (types, files, the source's
own rules); what needs the recipes or the stages is checked above it, in the task layer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, Discriminator, Field, Tag, ValidationError, create_model

from tactilemake.core.errors import SpecError
from tactilemake.speclang.model import OutputBase, SpecBase, SpecFile
from tactilemake.speclang.problems import Problem, pydantic_problems
from tactilemake.speclang.sources import KINDS, kind_of
from tactilemake.speclang.yamlfile import YamlDoc, format_loc, read_yaml


@dataclass(frozen=True, eq=False)
class Language:
    """What a spec may say in one project."""

    #: Top-level fields declared by source kinds and stages: name -> (type, default).
    fields: dict[str, tuple[Any, Any]] = field(default_factory=dict)
    #: Known output kinds (recipe names).
    outputs: tuple[str, ...] = ()

    @cached_property
    def model(self) -> type[SpecBase]:
        outputs = tuple(
            Annotated[
                create_model(f"Output_{k.replace('-', '_')}", __base__=OutputBase, kind=(Literal[k], ...)),
                Tag(k),
            ]
            for k in self.outputs
        )
        output = Annotated[
            Union[outputs],  # type: ignore[valid-type]  # noqa: UP007
            Discriminator(
                lambda v: v.get("kind") if isinstance(v, dict) else getattr(v, "kind", None),
                custom_error_type="output_kind",
                custom_error_message="unknown output kind",
            ),
        ]
        source = Annotated[  # type: ignore[valid-type]
            Union[tuple(Annotated[m.Model, Tag(k)] for k, m in KINDS.items())],  # noqa: UP007
            Discriminator(
                _source_kind,
                custom_error_type="source_kind",
                custom_error_message="source needs one of: " + ", ".join(KINDS),
            ),
        ]
        fields: dict[str, Any] = {name: spec for m in KINDS.values() for name, spec in m.SPEC_FIELDS.items()}
        fields.update(self.fields)
        return create_model(
            "Spec",
            __base__=SpecBase,
            source=(source, ...),
            outputs=(tuple[output, ...], Field(min_length=1)),  # type: ignore[valid-type]
            **fields,
        )


def _source_kind(data: Any) -> str | None:
    """Tell source kinds apart by their main key."""
    if isinstance(data, dict):
        return next((k for k in KINDS if k in data), None)
    if isinstance(data, BaseModel):
        return kind_of(data).KEY
    return None


def _check_paths(model: Any, path: Path, project: Path, doc: YamlDoc) -> list[Problem]:
    """Every file the source names: relative, inside the project, there, of an accepted kind."""
    problems = []
    kind = kind_of(model.source)
    for key, suffixes in kind.FILES.items():
        rel = getattr(model.source, key, None)
        if rel is None:
            continue
        loc = ("source", key)
        line, where = doc.line(loc), format_loc(loc)
        if Path(rel).is_absolute():
            problems.append((line, where, f"{rel!r} is absolute; write it relative to the spec file"))
            continue
        full = (path.parent / rel).resolve()
        if not full.is_relative_to(project):
            problems.append(
                (
                    line,
                    where,
                    f"{rel!r} escapes the project directory {str(project)!r}; keep inputs inside the project",
                )
            )
            continue
        shown = str(full.relative_to(project))
        if not full.is_file():
            problems.append((line, where, f"file not found: {shown}"))
        elif full.suffix.lower() not in suffixes:
            problems.append(
                (
                    line,
                    where,
                    f"{shown} is a {full.suffix or 'file without extension'}; "
                    f"expected one of: {', '.join(suffixes)}",
                )
            )
    problems += [(doc.line(loc), format_loc(loc), message) for loc, message in kind.check(model)]
    return problems


def load_spec(path: Path, project: Path, language: Language) -> tuple[SpecFile, YamlDoc, list[Problem]]:
    """Read and validate one spec.

    Returns the spec, its YAML document (for line numbers) and the problems found after the
    model validated (files, source rules), for the caller to report with its own.

    Raises
    ------
    SpecError
        If the file is no valid YAML mapping or fails validation, one line per problem.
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
    model_cls = language.model
    try:
        model = model_cls.model_validate(data)
    except ValidationError as exc:
        sources = {k: m.Model for k, m in KINDS.items()}
        raise SpecError(
            shown, pydantic_problems(exc, doc, model_cls, sources, list(language.outputs))
        ) from None
    lines = {format_loc(loc): line for loc, line in doc.lines.items() if loc}
    spec = SpecFile(model, path, shown, project, lines)
    return spec, doc, _check_paths(model, path, project, doc)


__all__ = ["Language", "load_spec"]
