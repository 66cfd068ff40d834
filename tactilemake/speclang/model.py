"""The spec language's base: frozen models, numbers as written, the spec's identity and outputs.

The fields that only some output kinds read (areas, depth, pixel sizes) are declared by the
source kinds and stages that read them (see :mod:`tactilemake.speclang.load`)."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, PlainValidator

from tactilemake.speclang.yamlfile import nearest_line


def _year(value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, int | str):
        raise ValueError(f"expected a year such as 1506 or 'c. 1505', got {value!r}")
    return _text(value) if isinstance(value, str) else value


#: Longest title, artist or year text: it is printed on guide pages and written into every file.
MAX_TEXT = 300
#: Characters XML 1.0 cannot hold (SVG and PDF metadata would be unreadable).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def _text(value: str) -> str:
    bad = _NOT_XML.search(value)
    if bad:
        raise ValueError(
            f"holds the character U+{ord(bad.group()):04X} at position {bad.start() + 1}, "
            "which XML (SVG) and PDF metadata cannot hold; remove it"
        )
    if len(value) > MAX_TEXT:
        raise ValueError(f"is {len(value)} characters long; at most {MAX_TEXT} fit the files and pages")
    return value


#: Text that goes into the output files (titles, names of artists).
Text = Annotated[str, AfterValidator(_text)]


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


def _positive(value: Any) -> Any:
    if not value > 0:
        raise ValueError(f"must be greater than 0, got {value!r}")
    return value


def at_least(low: float) -> AfterValidator:
    """A bound on a parameter, reported as 'must be at least LOW, got VALUE'."""

    def check(value: Any) -> Any:
        if value < low:
            raise ValueError(f"must be at least {low:g}, got {value!r}")
        return value

    return AfterValidator(check)


def at_most(high: float) -> AfterValidator:
    def check(value: Any) -> Any:
        if value > high:
            raise ValueError(f"must be at most {high:g}, got {value!r}")
        return value

    return AfterValidator(check)


#: Parameter types: written as numbers, with their bounds in the message when broken.
PositiveMM = Annotated[float, BeforeValidator(_no_coercion), AfterValidator(_positive)]
PositiveCount = Annotated[int, BeforeValidator(_no_coercion), AfterValidator(_positive)]
NonNegativeMM = Annotated[float, BeforeValidator(_no_coercion), at_least(0.0)]
Flag = Annotated[bool, Field(strict=True)]


class StageParams(Frozen):
    """Base of a stage's parameter model: frozen, no unknown keys, no inf or nan."""


class OutputBase(BaseModel):
    """One output wanted from a spec: a recipe (``kind``), an optional folder ``name``, and
    overrides of the recipe's parameters (checked against the recipe's stages at load)."""

    model_config = ConfigDict(frozen=True, extra="allow", allow_inf_nan=False)

    kind: str
    name: str | None = Field(None, pattern=r"^[a-z0-9][a-z0-9_-]*$")

    @property
    def folder(self) -> str:
        return self.name or self.kind

    def overrides(self) -> dict[str, Any]:
        """The parameter overrides as written: ``layer_mm``, ``nest.kerf_mm``, ..."""
        return dict(self.model_extra or {})


class SpecBase(Frozen):
    """Fields of every spec: its identity and its outputs (``source`` and ``outputs`` are typed
    per project, from the source kinds and recipes in force)."""

    name: str = Field(pattern=r"^[a-z0-9][a-z0-9_-]*$")
    title: Text
    artist: Text | None = None
    year: Annotated[int | str | None, PlainValidator(lambda v: v if v is None else _year(v))] = None


@dataclass(frozen=True)
class Output:
    """An output with its parameters resolved: the recipe's values, then the spec's overrides."""

    kind: str
    folder: str
    params: dict[str, Any]  # stage name -> its Params model instance
    overridden: dict[str, str] = field(default_factory=dict)  # "stage.param" -> the spec key that set it


@dataclass(frozen=True)
class SpecFile:
    """A validated spec and where it came from."""

    model: Any  # a SpecBase subclass instance
    path: Path  # absolute
    shown: str  # as printed in messages, relative to the project
    project: Path  # absolute project directory
    lines: dict[str, int]  # "depth[3]" -> line
    outputs: tuple[Output, ...] = ()

    @property
    def name(self) -> str:
        return self.model.name

    def resolve(self, rel: str) -> Path:
        """A path written in the spec, as an absolute path."""
        return (self.path.parent / rel).resolve()

    def line(self, field: str) -> int | None:
        """Line of ``field`` or of the nearest enclosing field."""
        return nearest_line(self.lines, field)
