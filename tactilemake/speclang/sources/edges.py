"""Source kind ``edges``: an edge drawing (PNG: black borders on white; SVG: black strokes or fills),
optionally with the painting it outlines, rasterised at ``pixel_mm`` (or to ``width_mm``)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.speclang.model import Frozen, Number, PositiveMM, at_least, at_most

KEY = "edges"
DRAWING = "edges"
FILES = {"edges": (".png", ".svg"), "image": (".png", ".jpg", ".jpeg", ".tif", ".tiff")}


class Model(Frozen):
    """``source: {edges: drawing.svg, image: painting.jpg}``."""

    edges: str
    image: str | None = None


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


def values(spec: Any) -> dict[str, Any]:
    return {"edges": spec.source.edges, "width_mm": spec.width_mm, "pixel_mm": spec.pixel_mm}
