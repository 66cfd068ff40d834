"""Writer ``pattern-paper``: the texturised pattern page (``pattern-page``) and its key page as
swell paper, SVG and PDF at true size."""

from __future__ import annotations

from tactilemake.core.drawing import TactileDrawing
from tactilemake.speclang.model import StageParams
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "pattern-paper"
DOC = "swell-paper pages of the texturised pattern (black = raised): the picture, then a key"
READS = (TactileDrawing,)
TARGETS = ("pattern.svg", "key.svg", "pattern.pdf")
FORMATS = ("svg+pdf",)


class Params(StageParams):
    pass


values = identity_values


def run(ctx: TaskContext, params: Params, drawing: TactileDrawing) -> None:
    from tactilemake.tasks.paper_files import write_pages

    write_pages(ctx, drawing, "pattern", title=drawing.description)
