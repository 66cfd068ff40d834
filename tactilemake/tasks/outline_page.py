"""Stage ``outline-page``: the tactile outline laid out on a swell-paper page (``core.drawing``)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.drawing import TactileDrawing
from tactilemake.core.labelset import LabelSet
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.page_common import LabelClearanceMM
from tactilemake.tasks.tactile_common import LineMM, Page

NAME = "outline-page"
DOC = "areas and their labels -> raised outlines and braille labels on a swell-paper page, and a key page"
READS = (AreaMap, LabelSet)
MAKES = TactileDrawing


class Params(StageParams):
    #: Paper: a4, a3 or braille (11 x 11.5 in); turned to landscape where the picture fits larger.
    page: Page = "a4"
    #: Free border around the picture on the page.
    margin_mm: Annotated[NonNegativeMM, at_most(100.0)] = 15.0
    #: Width of a raised line on the page (the picture is scaled, the lines are not).
    line_mm: LineMM = 1.0
    #: Also draw a frame along the inside of the picture's edge.
    frame: Flag = True
    #: Border lines stay within this of the smoothed pixel border (picture mm).
    simplify_mm: Annotated[PositiveMM, at_most(5.0)] = 0.05
    #: Free paper between a label's braille block and any line (BANA: at least 3 mm).
    label_clearance_mm: LabelClearanceMM = 3.0
    #: Width of the raised lead line from a key to its area.
    lead_mm: LineMM = 0.75


def values(spec: Any) -> dict[str, Any]:
    return {"title": spec.model.title}


def run(ctx: TaskContext, params: Params, areas: AreaMap, labels: LabelSet) -> TactileDrawing:
    from tactilemake.stages.swell_page import outline_page
    from tactilemake.tasks.page_common import page_labels

    fit, outline = outline_page(
        areas.labels,
        areas.pixel_mm,
        page=params.page,
        margin_mm=params.margin_mm,
        line_mm=params.line_mm,
        frame=params.frame,
        simplify_mm=params.simplify_mm,
    )
    ctx.note(f"outline page: the picture at {fit.scale:.3g} x on {params.page} paper")
    placed = page_labels(
        areas,
        fit,
        outline,
        labels,
        margin_mm=params.margin_mm,
        clearance_mm=params.label_clearance_mm,
        lead_mm=params.lead_mm,
        gap_mm=params.label_clearance_mm,
        key_top_mm=params.margin_mm,
    )
    placed.say(ctx)
    measures: dict[str, Any] = {"scale": f"{fit.scale:.4f}", "page": params.page}
    if placed.placed or placed.unplaced:
        measures["labels"] = placed.measures()
    return TactileDrawing.from_geometry(
        fit.page_mm,
        [("outline", outline), *placed.marks],
        placed.texts,
        f"{ctx.values['title']}: tactile outline",
        measures,
        placed.key_shapes,
        placed.key_texts,
    )
