"""The areas and depth relations of a spec: named areas with their seed points, floors and bend
settings, and the depth list (see docs/spec.md). Read by the stages of layered depth diagrams."""

from __future__ import annotations

import re
from typing import Annotated, Any

from pydantic import AfterValidator, BeforeValidator, Field, model_validator

from tactilemake.core.constants import MAX_LAYERS, MAX_STEP
from tactilemake.core.relations import NAME, DepthEntry
from tactilemake.speclang.model import Count, Frozen, Number, Text, at_least, at_most


def _area_name(name: str) -> str:
    if not re.fullmatch(NAME, name):
        raise ValueError(
            f"area name {name!r} is not an identifier; use letters, digits and _, not starting with a digit"
        )
    return name


AreaName = Annotated[str, AfterValidator(_area_name)]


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
    min_layer: Annotated[Count, at_least(0), at_most(MAX_LAYERS - 1)] = 0
    #: Makes the area a bend area (or sets how a bend drawn in cyan interpolates).
    bend: Bend | None = None
    #: What the area is called on the tactile graphic (in braille and/or print; see docs/labels.md).
    label: Annotated[Text, Field(min_length=1)] | None = None

    @model_validator(mode="before")
    @classmethod
    def _short_form(cls, data: Any) -> Any:
        return {"seed": data} if isinstance(data, list | tuple) else data


def _depth_entry(text: str) -> DepthEntry:
    """Parse one depth entry; the checks that need no other field are made here."""
    entry = DepthEntry.parse(text)
    for rel in entry.relations:
        if rel.d > MAX_STEP:
            raise ValueError(f"a step of {rel.d} layers is more than the {MAX_STEP} allowed")
        if rel.target == rel.source:
            raise ValueError(f"relation {text!r} relates an area to itself")
    return entry


#: One entry of ``depth``: written as text ("dress > foot"), parsed once, at load.
Depth = Annotated[str, AfterValidator(_depth_entry)]


def _none_is_empty(value: Any) -> Any:
    return () if value is None else value  # ``depth:`` with nothing under it


#: The spec fields this module declares, for the stages that read them (see SPEC_FIELDS there).
AREAS_FIELD = (dict[AreaName, Area], Field(None, min_length=1))
DEPTH_FIELD = (Annotated[tuple[Depth, ...], BeforeValidator(_none_is_empty)], ())
