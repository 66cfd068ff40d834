"""Stage ``line-drawing``: the part-segmented object -> its tactile line drawing on one page
(Panotopoulou et al. 2020): each part from its own camera, composed at its connections, textured
with its flattened cross sections, outlined, the parts apart by a gap (``core.drawing``)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.drawing import TactileDrawing
from tactilemake.core.errors import InputProblem
from tactilemake.core.labelset import LabelSet
from tactilemake.core.parts import PartedObject
from tactilemake.speclang.model import PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.drawing_labels import label_parts
from tactilemake.tasks.drawing_params import (
    PART_ORDER_FIELD,
    DotBaseMM,
    GapMM,
    LabelClearanceMM,
    LineMM,
    MarginMM,
    Page,
    check_part_order,
)

NAME = "line-drawing"
DOC = "part meshes -> multi-projection tactile line drawing with cross-section textures, on a page"
READS = (PartedObject, LabelSet)
MAKES = TactileDrawing
SPEC_FIELDS = {"part_order": PART_ORDER_FIELD}


class Params(StageParams):
    #: Paper: a4, letter or braille (11 x 11.5 in); turned to landscape where the drawing fits larger.
    page: Page = "a4"
    #: Free border around the drawing.
    margin_mm: MarginMM = 15.0
    #: Width of the raised outline around each part.
    outline_mm: LineMM = 1.0
    #: Flat paper between the raised lines of two parts (the part behind is cut back).
    gap_mm: GapMM = 3.0
    #: Width of a cross-section texture line.
    line_mm: LineMM = 0.5
    #: Distance between neighbouring cross sections along a part's skeleton, on the page.
    section_spacing_mm: Annotated[PositiveMM, at_least(2.5), at_most(50.0)] = 5.0
    #: Least free space between two texture lines (BANA: 2-3 mm).
    texture_gap_mm: Annotated[PositiveMM, at_least(2.5), at_most(20.0)] = 2.5
    #: Surfaces of two parts closer than this touch (object mm); default 1 % of the object's size.
    contact_mm: Annotated[PositiveMM, at_most(1000.0)] | None = None
    #: Free paper between a part's braille label and any line (BANA: 3 mm), else a key.
    label_clearance_mm: LabelClearanceMM = 3.0
    #: Diameter of a braille dot's printed disc (BANA dot base: 1.44 mm).
    dot_base_mm: DotBaseMM = 1.44


def values(spec: Any) -> dict[str, Any]:
    m = spec.model
    return {"title": m.title, "part_order": m.part_order}


check = check_part_order


def run(ctx: TaskContext, params: Params, obj: PartedObject, labels: LabelSet) -> TactileDrawing:
    from tactilemake.stages.line_drawing import draw_parts, measures
    from tactilemake.stages.page_rules import close_slits, drop_slivers

    names = list(obj.names)
    order = ctx.values["part_order"]
    try:
        drawing = draw_parts(
            names,
            [obj.part(n) for n in names],
            page=params.page,
            margin_mm=params.margin_mm,
            outline_mm=params.outline_mm,
            gap_mm=params.gap_mm,
            line_mm=params.line_mm,
            section_spacing_mm=params.section_spacing_mm,
            texture_gap_mm=params.texture_gap_mm,
            contact_mm=params.contact_mm,
            order=order,
        )
    except ValueError as exc:
        if order is not None and "part" in str(exc):
            raise InputProblem(f"part_order: {exc}") from None
        raise
    figures = measures(drawing, gap_mm=params.gap_mm, texture_gap_mm=params.texture_gap_mm)
    for text in drawing.notes:
        ctx.note(text)
    low = figures["below_goal"]["visible_outline"]
    if low:
        ctx.note(
            f"{len(low)} part(s) keep less than 90 % of their outline where parts in front cover them: "
            + ", ".join(f"{n} ({figures['parts'][n]['visible_outline_fraction']:.0%})" for n in low)
            + "; part_order changes the layering"
        )
    shapes = []
    # Cutting parts back against each other leaves slivers thinner than any line drawn, and a
    # section line can run along its outline a hair apart: both are too thin to feel (drc-paper's
    # line-width rule rejects them). Close the slits and drop the slivers.
    narrowest = min(params.outline_mm, params.line_mm)
    for p in drawing.parts:
        outline = drop_slivers(p.outline, narrowest)
        texture = drop_slivers(close_slits(outline, p.texture, narrowest), narrowest)
        shapes.append((f"{p.name}-outline", outline))
        shapes.append((f"texture:{p.name}", texture))
    # One texture on the page, whatever the part: its cross sections (for drc-paper's count).
    figures["texture_patterns"] = {f"texture:{p.name}": "cross-sections" for p in drawing.parts}
    placed = label_parts(
        ctx,
        labels,
        drawing.page_mm,
        [(p.name, p.region) for p in drawing.parts],
        shapes,
        [],
        margin_mm=params.margin_mm,
        clearance_mm=params.label_clearance_mm,
        dot_base_mm=params.dot_base_mm,
    )
    figures["labels"] = placed.figures()
    title = ctx.values["title"]
    return TactileDrawing.from_geometry(
        drawing.page_mm,
        placed.shapes,
        placed.texts,
        f"{title}: tactile line drawing, {len(names)} parts, each from its own view, cross-section textures",
        figures,
        placed.key_shapes,
        placed.key_texts,
    )
