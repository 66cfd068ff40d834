"""Writer ``outline-paper``: the tactile outline page (``outline-page``) as swell paper, SVG and
PDF at true size; a key page, when the page has one, as key.svg and the PDF's second page."""

from __future__ import annotations

from tactilemake.core.drawing import TactileDrawing
from tactilemake.speclang.model import StageParams
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "outline-paper"
DOC = "swell-paper page of the outlines (black = raised) at true size: SVG and PDF, and the key page"
READS = (TactileDrawing,)
TARGETS = ("outline.svg", "outline.pdf")  # and key.svg when the page has a key page
FORMATS = ("svg+pdf",)


class Params(StageParams):
    pass


values = identity_values


def run(ctx: TaskContext, params: Params, drawing: TactileDrawing) -> None:
    from tactilemake.tasks.paper_files import write_pages

    write_pages(ctx, drawing, "outline", title=drawing.description)
