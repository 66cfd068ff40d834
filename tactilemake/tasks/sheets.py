"""Writer ``sheets``: the nested cut sheets for the laser, as SVG and/or DXF."""

from __future__ import annotations

from tactilemake.core.artifacts import LayerSet, Nesting
from tactilemake.speclang.model import PositiveMM, StageParams
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "sheets"
DOC = "nested cut sheets for the laser: SVG and DXF, red hairline cuts, blue engraving"
READS = (LayerSet, Nesting)
TARGETS = ("sheets/",)
FORMATS = ("svg+dxf", "svg", "dxf")


class Params(StageParams):
    #: Hairline: lasers read it as a vector cut.
    cut_stroke_mm: PositiveMM = 0.01
    engrave_stroke_mm: PositiveMM = 0.2


values = identity_values


def run(ctx: TaskContext, params: Params, layers: LayerSet, nesting: Nesting) -> None:
    import numpy as np

    from tactilemake.core.strokefont import label_strokes
    from tactilemake.io.sheets import sheet_dxf, sheet_svg
    from tactilemake.stages.cutorder import offset_cuts, sheet_paths

    # Cut where the nesting placed the cuts: half the kerf outside outlines with offset_kerf.
    pieces = [offset_cuts(p, nesting.cut_offset_mm) for p in layers.pieces]
    engravings = {p.id: [np.asarray(s) for s in label_strokes(p.label)] for p in layers.pieces if p.label}
    slits = {p.id: list(p.slits) for p in layers.pieces if p.slits}
    formats = (ctx.job.format or FORMATS[0]).split("+")
    for sheet in nesting.sheets:
        stem = f"sheets/sheet-{sheet.index + 1:02d}"
        drawing = sheet_paths(pieces, nesting, sheet.index, engravings=engravings, slits=slits)
        if "svg" in formats:
            svg = sheet_svg(
                drawing,
                title=f"{ctx.values['title']}: sheet {sheet.index + 1} of {len(nesting.sheets)}",
                metadata=ctx.metadata(),
                cut_stroke_mm=params.cut_stroke_mm,
                engrave_stroke_mm=params.engrave_stroke_mm,
            )
            ctx.write_text(f"{stem}.svg", svg)
        if "dxf" in formats:
            ctx.write_bytes(f"{stem}.dxf", sheet_dxf(drawing, metadata=ctx.metadata()))
