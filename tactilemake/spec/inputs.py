"""Deeper checks of a spec's input files, for ``tactilemake validate``."""

from __future__ import annotations

import math

from tactilemake.errors import InputError, SpecError
from tactilemake.spec.model import SpecFile


def check_inputs(spec: SpecFile) -> None:
    """Read the edge drawing and check every seed lies inside it; raise SpecError if not."""
    from tactilemake.io.edges import read_edges

    m = spec.model
    src = m.source.edges
    try:
        drawing = read_edges(spec.resolve(src), src, width_mm=m.width_mm, pixel_mm=m.pixel_mm)
    except InputError as exc:
        raise SpecError(spec.shown, [(spec.line(exc.field), exc.field, exc.message)]) from None
    from scipy import ndimage

    from tactilemake.stages.areas import FOUR

    rows, cols = drawing.border.shape
    scale, x0, y0 = drawing.to_pixels
    comp, _ = ndimage.label(~drawing.border, structure=FOUR)  # the areas stage's components
    owner: dict[int, str] = {}
    problems = []
    for name, area in m.areas.items():
        x, y = area.seed
        r, c = math.floor((y - y0) * scale), math.floor((x - x0) * scale)
        field = f"areas.{name}"
        if not (0 <= r < rows and 0 <= c < cols):
            problems.append(
                (
                    spec.line(field),
                    field,
                    f"seed lies outside the edge image ({cols} x {rows} pixels); move it inside",
                )
            )
        elif drawing.border[r, c]:
            problems.append(
                (
                    spec.line(field),
                    field,
                    "seed lies on a border pixel; move it into the interior of the area",
                )
            )
        elif int(comp[r, c]) in owner:
            problems.append(
                (
                    spec.line(field),
                    field,
                    f"seed lies in the same area as {owner[int(comp[r, c])]!r}; "
                    "an unbroken border must separate them",
                )
            )
        else:
            owner[int(comp[r, c])] = name
    if problems:
        raise SpecError(spec.shown, problems)
