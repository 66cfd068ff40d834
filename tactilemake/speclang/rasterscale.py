"""The physical size of a source that is a raster (an edge drawing, a painting): ``width_mm``
and ``pixel_mm``, shared by the source kinds that read one, so a spec reads alike whatever its
source is."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.speclang.model import Number, PositiveMM, at_least, at_most

#: Bounds that keep the raster and every length derived from it finite and sane.
SPEC_FIELDS = {
    "width_mm": (Annotated[PositiveMM, at_most(10_000.0)] | None, None),
    "pixel_mm": (Annotated[Number, at_least(0.01), at_most(10.0)] | None, None),
}


def check(spec: Any) -> list[tuple[tuple[str | int, ...], str]]:
    """(location, message) of each problem."""
    if spec.width_mm is None and spec.pixel_mm is None:
        return [(("pixel_mm",), "give pixel_mm, width_mm or both")]
    return []
