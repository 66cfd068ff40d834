"""Stage ``nest``: pieces -> placements on sheets of material."""

from __future__ import annotations

import dataclasses
from typing import Annotated

from tactilemake.core.artifacts import LayerSet, Nesting
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext

NAME = "nest"
DOC = "pieces -> placements on sheets of material (rotating where that saves sheets)"
READS = (LayerSet,)
MAKES = Nesting


class Params(StageParams):
    #: The laser's sheet of material.
    sheet_width_mm: PositiveMM = 600.0
    sheet_height_mm: PositiveMM = 400.0
    #: Width the beam burns away.
    kerf_mm: NonNegativeMM = 0.2
    #: Material left between two pieces, on top of the kerf.
    spacing_mm: NonNegativeMM = 2.0
    #: Free border around each sheet.
    margin_mm: NonNegativeMM = 5.0
    #: Turn pieces by quarter turns where that saves sheets.
    rotate: Flag = True
    #: Grid of the nesting search (the result is checked exactly).
    resolution_mm: Annotated[PositiveMM, at_most(10.0)] = 1.0


def run(ctx: TaskContext, params: Params, layers: LayerSet) -> Nesting:
    from tactilemake.stages.nesting import nest_pieces

    p = params
    result = nest_pieces(
        layers.pieces,
        sheet_width_mm=p.sheet_width_mm,
        sheet_height_mm=p.sheet_height_mm,
        gap_mm=p.kerf_mm + p.spacing_mm,
        margin_mm=p.margin_mm,
        rotations=(0, 90, 180, 270) if p.rotate else (0,),
        resolution_mm=p.resolution_mm,
    )
    if result.oversized:
        ids = list(result.oversized)
        shown = ", ".join(ids[:8]) + (f" and {len(ids) - 8} more" if len(ids) > 8 else "")
        ctx.warn(
            f"{shown} fit{'s' * (len(ids) == 1)} no {p.sheet_width_mm:g} x {p.sheet_height_mm:g} mm sheet "
            "and got a sheet of its own; cut them from larger stock or split their areas"
        )
    return dataclasses.replace(result, sheet_mm=(p.sheet_width_mm, p.sheet_height_mm))
