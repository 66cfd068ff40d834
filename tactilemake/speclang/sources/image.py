"""Source kind ``image``: a painting alone, segmented automatically (stages ``clusters`` and
``segment``), with the corrections a person writes after looking at the segmentation preview.

Seeds and contour points are (x, y) in the painting's pixels, y down: pixel (row, col) covers
[col, col + 1) x [row, row + 1). The painting's size on the object is ``width_mm`` or
``pixel_mm``, as for an edge PNG.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator

from tactilemake.speclang import rasterscale
from tactilemake.speclang.model import Frozen, Number

KEY = "image"
DRAWING = "image"
FILES = {"image": (".png", ".jpg", ".jpeg", ".tif", ".tiff"), "contours_svg": (".svg",)}

#: (x, y) in the painting's pixels.
Point = tuple[Number, Number]


def _at_least_two(what: str):
    def check(points: tuple[Point, ...]) -> tuple[Point, ...]:
        if len(points) < 2:
            raise ValueError(f"{what} needs at least 2 points, got {len(points)}")
        return points

    return AfterValidator(check)


class Model(Frozen):
    """``source: {image: painting.jpg, merge: [...], contours: [...], contours_svg: more.svg}``."""

    image: str
    #: Groups of seed points: the clusters under the seeds of one group become one area.
    merge: tuple[Annotated[tuple[Point, ...], _at_least_two("a merge group")], ...] = ()
    #: Extra borders, each a polyline of at least two points.
    contours: tuple[Annotated[tuple[Point, ...], _at_least_two("a contour")], ...] = ()
    #: More extra borders: every shape of this SVG, in the painting's pixels as user units.
    contours_svg: str | None = None


SPEC_FIELDS = rasterscale.SPEC_FIELDS
check = rasterscale.check


def values(spec: Any) -> dict[str, Any]:
    """What reading the painting depends on."""
    return {"image": spec.source.image, "width_mm": spec.width_mm, "pixel_mm": spec.pixel_mm}


def corrections(spec: Any) -> dict[str, Any]:
    """The corrections as plain data."""
    src = spec.source
    return {
        "merge": [[list(p) for p in group] for group in src.merge],
        "contours": [[list(p) for p in line] for line in src.contours],
        "contours_svg": src.contours_svg,
    }
