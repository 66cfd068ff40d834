"""Deeper checks of a spec's input files, for ``tactilemake validate``."""

from __future__ import annotations

import math

from tactilemake.errors import InputError, SpecError
from tactilemake.spec.model import SpecFile


def check_inputs(spec: SpecFile) -> None:
    """Read the edge drawing and check every seed names an area of its own.

    The checks are those of the areas stage, but every problem is reported at once.
    """
    from tactilemake.io.edges import read_edges
    from tactilemake.stages.areas import interiors, seed_problem

    m = spec.model
    src = m.source.edges
    try:
        drawing = read_edges(spec.resolve(src), src, width_mm=m.width_mm, pixel_mm=m.pixel_mm)
    except InputError as exc:
        raise SpecError(spec.shown, [(spec.line(exc.field), exc.field, exc.message)]) from None
    scale, x0, y0 = drawing.to_pixels
    comp, _, _ = interiors(drawing.state)
    owner: dict[int, str] = {}
    problems = []
    for name, area in m.areas.items():
        x, y = area.seed
        r, c = math.floor((y - y0) * scale), math.floor((x - x0) * scale)
        field = f"areas.{name}"
        problem = seed_problem(drawing.state, comp, r, c, owner)
        if problem:
            problems.append((spec.line(field), field, problem))
        else:
            owner[int(comp[r, c])] = name
    if problems:
        raise SpecError(spec.shown, problems)
