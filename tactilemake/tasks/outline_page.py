"""Stage ``outline-page``: the tactile outline laid out on a swell-paper page (``core.drawing``)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.drawing import TactileDrawing
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.tactile_common import LineMM, Page

NAME = "outline-page"
DOC = "labelled areas -> the raised outlines on a swell-paper page, the picture scaled to fit"
READS = (AreaMap,)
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


def values(spec: Any) -> dict[str, Any]:
    return {"title": spec.model.title}


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> TactileDrawing:
    from tactilemake.stages.swell_page import outline_page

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
    return TactileDrawing.from_geometry(
        fit.page_mm,
        [("outline", outline)],
        [],
        f"{ctx.values['title']}: tactile outline",
        {"scale": f"{fit.scale:.4f}", "page": params.page},
    )
