"""The spec language as frozen pydantic models (see docs/spec.md)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Union

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    Tag,
    model_validator,
)

from tactilemake.spec.relations import NAME, Relation
from tactilemake.spec.yamlfile import nearest_line


def _area_name(name: str) -> str:
    if not re.fullmatch(NAME, name):
        raise ValueError(
            f"area name {name!r} is not an identifier; use letters, digits and _, not starting with a digit"
        )
    return name


def _year(value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, int | str):
        raise ValueError(f"expected a year such as 1506 or 'c. 1505', got {value!r}")
    return value


AreaName = Annotated[str, AfterValidator(_area_name)]


class Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


def _no_coercion(value: Any) -> Any:
    """Numbers must be written as numbers: ``"2"`` or ``true`` is a mistake, not a 2 or a 1."""
    if isinstance(value, (bool, str)):
        raise ValueError(f"expected a number, got {value!r}")
    return value


#: A number as written in YAML (an int is fine where a float is wanted; text and booleans are not).
Number = Annotated[float, BeforeValidator(_no_coercion)]
Count = Annotated[int, BeforeValidator(_no_coercion)]


class Bend(Frozen):
    """How a bend area interpolates between its neighbours (Reichinger et al. 2011, 4.3)."""

    #: Inverse-distance power: 1 linear (the default), > 1 C1-continuous seams.
    t: Number | None = Field(None, gt=0)
    #: Fit one plane through the surrounding pixels instead.
    planar: bool | None = None

    @model_validator(mode="before")
    @classmethod
    def _short_form(cls, data: Any) -> Any:
        return {} if data is True else data


class Area(Frozen):
    """A named area: the 4-connected interior that holds its seed point."""

    seed: tuple[Number, Number]  # (x, y) in the edge drawing's own units
    min_layer: Count = Field(0, ge=0)
    #: Makes the area a bend area (or sets how a bend drawn in cyan interpolates).
    bend: Bend | None = None

    @model_validator(mode="before")
    @classmethod
    def _short_form(cls, data: Any) -> Any:
        return {"seed": data} if isinstance(data, list | tuple) else data


class EdgeSource(Frozen):
    """An edge drawing (PNG: black borders on white; SVG: stroked paths) and the painting."""

    edges: str
    image: str | None = None


def source_kind(data: Any) -> str | None:
    """Tell source kinds apart by their main key."""
    if isinstance(data, dict):
        for key in SOURCE_KINDS:
            if key in data:
                return key
    elif isinstance(data, BaseModel):
        return type(data).__name__
    return None


SOURCE_KINDS = {"edges": EdgeSource}
Source = Annotated[
    Union[tuple(Annotated[m, Tag(k)] for k, m in SOURCE_KINDS.items())],  # noqa: UP007
    Discriminator(
        source_kind,
        custom_error_type="source_kind",
        custom_error_message="source needs one of: " + ", ".join(SOURCE_KINDS),
    ),
]


class OutputBase(Frozen):
    """One output wanted from a spec: a recipe (``kind``) and overrides of its parameters.

    Subclasses are made per recipe, with one field per recipe parameter.
    """

    kind: str
    name: str | None = Field(None, pattern=r"^[a-z0-9][a-z0-9_-]*$")

    @property
    def folder(self) -> str:
        return self.name or self.kind

    def params(self) -> dict[str, Any]:
        return self.model_dump(exclude={"kind", "name"})


class SpecBase(Frozen):
    """Fields common to every spec; ``outputs`` is added per recipe set."""

    name: str = Field(pattern=r"^[a-z0-9][a-z0-9_-]*$")
    title: str
    artist: str | None = None
    year: Annotated[int | str | None, PlainValidator(lambda v: v if v is None else _year(v))] = None
    source: Source
    width_mm: Annotated[Number, Field(gt=0)] | None = None
    pixel_mm: Annotated[Number, Field(gt=0)] | None = None
    areas: dict[AreaName, Area] = Field(min_length=1)
    depth: tuple[str, ...] = ()


@dataclass(frozen=True)
class SpecFile:
    """A validated spec and where it came from."""

    model: Any  # a SpecBase subclass instance with ``outputs``
    path: Path  # absolute
    shown: str  # as printed in messages, relative to the project
    project: Path  # absolute project directory
    lines: dict[str, int]  # "depth[3]" -> line
    relations: tuple[tuple[int, Relation], ...]  # (index in depth, relation)

    @property
    def name(self) -> str:
        return self.model.name

    def resolve(self, rel: str) -> Path:
        """A path written in the spec, as an absolute path."""
        return (self.path.parent / rel).resolve()

    def line(self, field: str) -> int | None:
        """Line of ``field`` or of the nearest enclosing field."""
        return nearest_line(self.lines, field)
