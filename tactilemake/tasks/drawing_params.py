"""Parameter types the swell-paper drawing stages share (``line-drawing``, ``bana-views``), with
the guideline bounds: BANA's 2-3 mm between raised elements, lines at least 0.5 mm wide."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field

from tactilemake.speclang.model import NonNegativeMM, PositiveMM, at_least, at_most

#: Paper: ISO A4, US letter, or 11 x 11.5 inch braille paper (tactilemake.stages.page_layout.PAGES).
Page = Literal["a4", "letter", "braille"]
#: The free border around the drawing on the page.
MarginMM = Annotated[NonNegativeMM, at_most(60.0)]
#: A raised line: at least 0.5 mm wide to be felt.
LineMM = Annotated[PositiveMM, at_least(0.5), at_most(5.0)]
#: Flat paper between two raised elements: BANA's 2-3 mm at least.
GapMM = Annotated[PositiveMM, at_least(2.0), at_most(20.0)]
#: Free paper between a braille label and any line: BANA's 3 mm at least.
LabelClearanceMM = Annotated[PositiveMM, at_least(3.0), at_most(20.0)]
#: A braille dot's base (on swell paper: the printed disc); BANA 1.44 mm, swell paper up to 1.6.
DotBaseMM = Annotated[PositiveMM, at_least(1.0), at_most(2.0)]

#: The spec's own layering of the parts, farthest first (every part once), instead of the master
#: camera's depth order: ``part_order: [back, seat, leg_back_left, ...]``.
PART_ORDER_FIELD: tuple[Any, Any] = (
    list[Annotated[str, Field(min_length=1)]] | None,
    Field(None, min_length=1),
)


def check_part_order(spec: Any) -> list[tuple[str, str, str]]:
    """``part_order`` against the parts a CAD scene names (a mesh file's parts are only known once
    it is read: the stage checks them then)."""
    order = getattr(spec.model, "part_order", None)
    cad = getattr(spec.model.source, "cad", None)
    if order is None or cad is None:
        return []
    names = [n for n, p in cad.items() if not p.tool]
    problems = []
    for k, name in enumerate(order):
        if name not in names:
            problems.append(
                (f"part_order[{k}]", f"part_order[{k}]", f"unknown part {name!r} (parts: {', '.join(names)})")
            )
        elif order.index(name) != k:
            problems.append((f"part_order[{k}]", f"part_order[{k}]", f"{name!r} is listed twice"))
    missing = [n for n in names if n not in order]
    if missing and not problems:
        problems.append(
            (
                "part_order",
                "part_order",
                f"leaves out {', '.join(map(repr, missing))}; list every part once, farthest first",
            )
        )
    return problems
