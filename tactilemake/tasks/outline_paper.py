"""Writer ``outline-paper``: the tactile outline as a swell-paper page, SVG and PDF at true size."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import AreaMap
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.tactile_common import LineMM, Page

NAME = "outline-paper"
DOC = "swell-paper page of the outlines (black = raised), scaled to fit the page: SVG and PDF"
READS = (AreaMap,)
TARGETS = ("outline.svg", "outline.pdf")
FORMATS = ("svg+pdf",)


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


values = identity_values


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> None:
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.swell_page import outline_page

    fit, shapes = outline_page(
        areas.labels,
        areas.pixel_mm,
        page=params.page,
        margin_mm=params.margin_mm,
        line_mm=params.line_mm,
        frame=params.frame,
        simplify_mm=params.simplify_mm,
    )
    title = f"{ctx.values['title']}: tactile outline"
    meta = {**ctx.metadata(), "scale": f"{fit.scale:.4f}", "page": params.page}
    svg = swell_svg(page_mm=fit.page_mm, title=title, metadata=meta, shapes=[("outline", shapes)])
    ctx.write_text("outline.svg", svg)
    ctx.write_bytes(
        "outline.pdf", pages_pdf([svg], title=title, author=ctx.values.get("artist") or "", subject=ctx.key)
    )
    ctx.note(f"outline page: the picture at {fit.scale:.3g} x on {params.page} paper")
