"""Stage ``pattern-relief``: areas and their textures -> the texturised pattern's height map
(Furferi et al. 2014, 3.2, eq. 2)."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.surface import ReliefSurface
from tactilemake.core.texturemap import TextureMap
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.tactile_common import GapMM, LineMM, coarse_warning

NAME = "pattern-relief"
DOC = "areas + textures -> texturised pattern height map: outlines 30% above the textures"
READS = (AreaMap, TextureMap)
MAKES = ReliefSurface


class Params(StageParams):
    #: Width of the raised outlines.
    line_mm: LineMM = 1.0
    #: Free distance between a texture and the outline around it.
    gap_mm: GapMM = 2.0
    #: Height of the outlines above the base (30% above the textures, as in the paper).
    outline_mm: Annotated[PositiveMM, at_least(0.6), at_most(20.0)] = 0.78
    #: Height of the textures above the base (at least 0.6 mm to be felt).
    texture_mm: Annotated[PositiveMM, at_least(0.6), at_most(20.0)] = 0.6
    base_mm: Annotated[PositiveMM, at_most(50.0)] = 2.0
    smooth_mm: Annotated[NonNegativeMM, at_most(2.0)] = 0.15
    frame: Flag = True


def run(ctx: TaskContext, params: Params, areas: AreaMap, textures: TextureMap) -> ReliefSurface:
    from tactilemake.stages.tactile_relief import pattern_surface

    warning = coarse_warning(areas.pixel_mm, params.line_mm)
    if warning:
        ctx.warn(warning)
    if params.outline_mm < 1.3 * params.texture_mm - 1e-9:
        ctx.warn(
            f"outline_mm {params.outline_mm:g} is less than 30% above texture_mm {params.texture_mm:g}: "
            f"the paper's outlines stand 30% higher than the textures ({1.3 * params.texture_mm:.2f} mm) "
            "so a finger tells them apart"
        )
    z = pattern_surface(
        areas.labels,
        textures.textures,
        areas.pixel_mm,
        line_mm=params.line_mm,
        gap_mm=params.gap_mm,
        outline_mm=params.outline_mm,
        texture_mm=params.texture_mm,
        base_mm=params.base_mm,
        smooth_mm=params.smooth_mm,
        frame=params.frame,
    )
    return ReliefSurface(z, areas.pixel_mm, params.base_mm)
