"""Source kind ``edges``: an edge drawing (PNG: black borders on white; SVG: black strokes or fills),
optionally with the painting it outlines, rasterised at ``pixel_mm`` (or to ``width_mm``)."""

from __future__ import annotations

from typing import Any

from tactilemake.speclang import rasterscale
from tactilemake.speclang.model import Frozen

KEY = "edges"
DRAWING = "edges"
FILES = {"edges": (".png", ".svg"), "image": (".png", ".jpg", ".jpeg", ".tif", ".tiff")}


class Model(Frozen):
    """``source: {edges: drawing.svg, image: painting.jpg}``."""

    edges: str
    image: str | None = None


SPEC_FIELDS = rasterscale.SPEC_FIELDS
check = rasterscale.check


def values(spec: Any) -> dict[str, Any]:
    return {"edges": spec.source.edges, "width_mm": spec.width_mm, "pixel_mm": spec.pixel_mm}
