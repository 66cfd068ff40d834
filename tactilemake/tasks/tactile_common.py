"""What the tactile-diagram stages share: the guideline bounds of their parameters, the spec's
per-area mappings checked against the areas it names, and the warning about coarse pixels."""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal

from pydantic import AfterValidator

from tactilemake.speclang.model import PositiveMM, at_least, at_most

#: A raised line at least 0.5 mm wide (Furferi et al. 2014, section 2, criterion 4).
LineMM = Annotated[PositiveMM, at_least(0.5), at_most(20.0)]
#: Raised elements at least 2 mm apart (criterion 5).
GapMM = Annotated[PositiveMM, at_least(2.0), at_most(50.0)]
#: The paper sizes a swell-paper page may have (tactilemake.stages.swell_page.PAGES).
Page = Literal["a4", "a3", "braille"]


def _texture_name(value: str) -> str:
    from tactilemake.stages.textures import TEXTURES

    if value not in TEXTURES:
        raise ValueError(f"unknown texture {value!r} (known: {', '.join(TEXTURES)})")
    return value


#: A texture of the library, by name (checked when the spec loads).
TextureName = Annotated[str, AfterValidator(_texture_name)]


def unknown_areas(spec: Any, field: str) -> list[tuple[str, str, str]]:
    """Problems of a mapping ``field`` (area name -> setting) naming areas the spec does not have."""
    m = spec.model
    given = getattr(m, field) or {}
    known = list(getattr(m, "areas", None) or {})
    problems = []
    for name in given:
        if name in known:
            continue
        where = f"{field}.{name}"
        if not known:
            message = (
                f"names area {name!r}, but the spec names no areas; name it under 'areas' with a seed point"
            )
        else:
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            message = f"unknown area {name!r} ({hint}known: {', '.join(known)})"
        problems.append((where, where, message))
    return problems


def coarse_warning(pixel_mm: float, line_mm: float) -> str | None:
    """A warning when the areas' pixels are too coarse to draw a line ``line_mm`` wide truly."""
    if pixel_mm * 3 <= line_mm:
        return None
    return (
        f"the areas' pixels are {pixel_mm:g} mm, too coarse for raised lines {line_mm:g} mm wide "
        f"(3 pixels or more across a line keep its width); give a smaller pixel_mm"
    )
