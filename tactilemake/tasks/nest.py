"""Stage ``nest``: pieces -> placements on sheets of material."""

from __future__ import annotations

import dataclasses
from typing import Annotated

from pydantic import Field, model_validator

from tactilemake.core.artifacts import LayerSet, Nesting
from tactilemake.core.errors import StageError
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext

NAME = "nest"
DOC = "pieces -> placements on sheets of material (rotating where that saves sheets)"
READS = (LayerSet,)
MAKES = Nesting


class Params(StageParams):
    #: The laser's sheet of material (no laser bed is larger than 5 m).
    sheet_width_mm: Annotated[PositiveMM, at_most(5000.0)] = 600.0
    sheet_height_mm: Annotated[PositiveMM, at_most(5000.0)] = 400.0
    #: Width the beam burns away.
    kerf_mm: NonNegativeMM = 0.2
    #: Material left between two pieces, on top of the kerf.
    spacing_mm: NonNegativeMM = 2.0
    #: Free border around each sheet, from the sheet edge to where the beam burns (the cut
    #: path runs half the kerf further in).
    margin_mm: NonNegativeMM = 5.0
    #: Turn pieces where that saves sheets, by multiples of rotation_step_deg.
    rotate: Flag = True
    #: Angle between the rotations tried (90: quarter turns; 45 or 30 try more, at a cost).
    rotation_step_deg: Annotated[float, Field(gt=0.0, le=180.0)] = 90.0
    #: Cut half the kerf outside outlines and inside holes (slits stay), so that the pieces
    #: come out at their drawn size.
    offset_kerf: Flag = False
    #: Grid of the nesting search (the result is checked exactly).
    resolution_mm: Annotated[PositiveMM, at_least(0.05), at_most(10.0)] = 1.0

    @model_validator(mode="after")
    def _room(self) -> Params:
        turns = 360.0 / self.rotation_step_deg
        if abs(turns - round(turns)) > 1e-9:
            raise ValueError(
                f"rotation_step_deg {self.rotation_step_deg:g} does not divide 360; use e.g. 90, 45, 30 or 15"
            )
        if 2 * self.margin_mm >= min(self.sheet_width_mm, self.sheet_height_mm):
            raise ValueError(
                f"margin_mm {self.margin_mm:g} leaves no room on a {self.sheet_width_mm:g} x "
                f"{self.sheet_height_mm:g} mm sheet; lower margin_mm or use a larger sheet"
            )
        return self


#: Most cells of one sheet's search grid (memory grows with it: about 40 bytes a cell).
MAX_GRID_CELLS = 60_000_000


def rotations(params: Params) -> tuple[float, ...]:
    """The angles a piece may be turned by, in degrees."""
    if not params.rotate:
        return (0.0,)
    return tuple(k * params.rotation_step_deg for k in range(round(360.0 / params.rotation_step_deg)))


def cut_offset_mm(params: Params) -> float:
    """How far the cut paths run outside the drawn outlines (inside the holes)."""
    return params.kerf_mm / 2 if params.offset_kerf else 0.0


def run(ctx: TaskContext, params: Params, layers: LayerSet) -> Nesting:
    from tactilemake.stages.cutorder import offset_cuts
    from tactilemake.stages.nesting import nest_pieces

    p = params
    big = max(
        [(p.sheet_width_mm, p.sheet_height_mm)] + [_size(piece, p.margin_mm) for piece in layers.pieces]
    )
    cells = (big[0] / p.resolution_mm) * (big[1] / p.resolution_mm)
    if cells > MAX_GRID_CELLS:
        raise StageError(
            ctx.job.task,
            f"nesting a {big[0]:.0f} x {big[1]:.0f} mm sheet at resolution_mm {p.resolution_mm:g} needs a "
            f"grid of {cells:,.0f} cells, more than the {MAX_GRID_CELLS:,} allowed; raise resolution_mm "
            "or use smaller sheets",
        )
    offset = cut_offset_mm(p)
    result = nest_pieces(
        # The pieces as the beam follows them: the gap and margin are measured to the cuts.
        [offset_cuts(piece, offset) for piece in layers.pieces],
        sheet_width_mm=p.sheet_width_mm,
        sheet_height_mm=p.sheet_height_mm,
        gap_mm=p.kerf_mm + p.spacing_mm,
        # The beam burns half the kerf beyond the cut path: the margin is to the burn.
        margin_mm=p.margin_mm + p.kerf_mm / 2,
        rotations=rotations(p),
        resolution_mm=p.resolution_mm,
    )
    if result.oversized:
        ids = list(result.oversized)
        shown = ", ".join(ids[:8]) + (f" and {len(ids) - 8} more" if len(ids) > 8 else "")
        ctx.warn(
            f"{shown} fit{'s' * (len(ids) == 1)} no {p.sheet_width_mm:g} x {p.sheet_height_mm:g} mm sheet "
            "and got a sheet of its own; cut them from larger stock or split their areas"
        )
    return dataclasses.replace(
        result, sheet_mm=(p.sheet_width_mm, p.sheet_height_mm), kerf_mm=p.kerf_mm, cut_offset_mm=offset
    )


def _size(piece, margin_mm: float) -> tuple[float, float]:
    """The made-to-measure sheet a piece would need: its longer side first, as a sheet's width."""
    lo, hi = piece.outer.min(axis=0), piece.outer.max(axis=0)
    w, h = float(hi[0] - lo[0]) + 2 * margin_mm, float(hi[1] - lo[1]) + 2 * margin_mm
    return (w, h)
