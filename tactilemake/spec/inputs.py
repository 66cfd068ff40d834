"""Deeper checks of a spec's input files, for ``tactilemake validate``."""

from __future__ import annotations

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
    comp, _, _ = interiors(drawing.state)
    owner: dict[int, str] = {}
    problems = []
    for name, area in m.areas.items():
        x, y = area.seed
        r, c = drawing.seed_pixel(x, y)
        field = f"areas.{name}"
        problem = seed_problem(drawing.state, comp, r, c, owner)
        if problem:
            problems.append((spec.line(field), field, problem))
        else:
            owner[int(comp[r, c])] = name
    if not problems:
        problems = _bend_problems(spec, drawing)
    if problems:
        raise SpecError(spec.shown, problems)


def _bend_problems(spec: SpecFile, drawing) -> list[tuple[int | None, str, str]]:
    """The checks of the heights stage that need the bends of the drawing."""
    from tactilemake.stages.areas import label_areas
    from tactilemake.stages.heights import bend_problems

    m = spec.model
    seeds = {n: drawing.seed_pixel(*a.seed) for n, a in m.areas.items()}
    found = label_areas(drawing.state, seeds, bend_names=[n for n, a in m.areas.items() if a.bend])
    group_of = {n: int(found.group[k]) if found.bend[k] else 0 for k, n in enumerate(found.names, start=1)}
    relations = list(enumerate(m.depth))
    floors = {n: a.min_layer for n, a in m.areas.items()}
    return [(spec.line(f), f, msg) for f, msg in bend_problems(relations, floors, group_of)]
