"""Stage ``outline-relief``: areas -> the tactile outline's height map (Furferi et al. 2014, 3.1)."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.tactile_common import LineMM, coarse_warning

NAME = "outline-relief"
DOC = "areas -> tactile outline height map: every border a raised line over a base plate"
READS = (AreaMap,)
MAKES = ReliefSurface


class Params(StageParams):
    #: Width of a raised line, at half its height (at least 0.5 mm to be felt).
    line_mm: LineMM = 1.0
    #: Height of the lines above the base (at least 0.6 mm to be felt).
    relief_mm: Annotated[PositiveMM, at_least(0.6), at_most(20.0)] = 0.8
    #: Thickness of the plate under the lines.
    base_mm: Annotated[PositiveMM, at_most(50.0)] = 2.0
    #: Sigma of the Gaussian that rounds the lines' edges.
    smooth_mm: Annotated[NonNegativeMM, at_most(2.0)] = 0.15
    #: Also raise a frame along the inside of the picture's edge.
    frame: Flag = True


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> ReliefSurface:
    from tactilemake.stages.tactile_relief import outline_surface

    warning = coarse_warning(areas.pixel_mm, params.line_mm)
    if warning:
        ctx.warn(warning)
    z = outline_surface(
        areas.labels,
        areas.pixel_mm,
        line_mm=params.line_mm,
        relief_mm=params.relief_mm,
        base_mm=params.base_mm,
        smooth_mm=params.smooth_mm,
        frame=params.frame,
    )
    return ReliefSurface(z, areas.pixel_mm, params.base_mm)
