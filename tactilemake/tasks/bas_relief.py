"""Stage ``bas-relief``: a depth view -> the relief surface over a base, its depth compressed in
the gradient domain (Weyrich et al. 2007, Kerber et al. 2009) or scaled linearly."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from tactilemake.core.depthview import DepthView
from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import Number, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext

NAME = "bas-relief"
DOC = "depth view -> relief surface: depth compressed into relief_mm over a base"
READS = (DepthView,)
MAKES = ReliefSurface


class Params(StageParams):
    #: Height of the relief's highest point above the background.
    relief_mm: Annotated[PositiveMM, at_most(100.0)] = 6.0
    #: Thickness of the flat base under the relief.
    base_mm: Annotated[PositiveMM, at_least(0.2), at_most(100.0)] = 3.0
    #: The highest step allowed where the object meets the background.
    wall_mm: Annotated[Number, Field(ge=0, le=100)] = 0.8
    #: The steepest rise (mm per mm) of the relief just inside the outline, beyond wall_mm.
    outline_slope: Annotated[PositiveMM, at_most(100.0)] = 1.0
    #: gradient: attenuated slopes solved back (keeps small details); linear: plain scale.
    method: Literal["gradient", "linear"] = "gradient"
    #: Attenuation of steep slopes (Weyrich's a): larger flattens more.
    compression: Annotated[PositiveMM, at_most(1000.0)] = 5.0
    #: Slopes steeper than this are occluding contours, clipped to it first.
    max_slope: Annotated[PositiveMM, at_most(1000.0)] = 5.0
    #: Factor on the fine part of the slopes (1: no boost).
    detail_gain: Annotated[Number, Field(ge=0, le=20)] = 2.0
    #: Size of what counts as fine detail (Gaussian sigma of the smooth part).
    detail_mm: Annotated[Number, Field(ge=0, le=1000)] = 3.0


def run(ctx: TaskContext, params: Params, view: DepthView) -> ReliefSurface:
    import numpy as np

    from tactilemake.stages.basrelief import gradient_relief, linear_relief

    shape = dict(
        pixel_mm=view.pixel_mm,
        relief_mm=params.relief_mm,
        wall_mm=params.wall_mm,
        outline_slope=params.outline_slope,
    )
    if params.method == "linear":
        z = linear_relief(view.height_mm, view.covered, **shape)
    else:
        z = gradient_relief(
            view.height_mm,
            view.covered,
            **shape,
            compression=params.compression,
            max_slope=params.max_slope,
            detail_gain=params.detail_gain,
            detail_mm=params.detail_mm,
        )
    return ReliefSurface((z + params.base_mm).astype(np.float32), view.pixel_mm, params.base_mm)
