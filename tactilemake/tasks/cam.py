"""Stage ``cam``: the relief surface -> toolpaths (roughing levels, finishing rasters) in mm.

The tool library and the passes are parameters (a recipe's defaults, a spec's overrides); the
tool-offset surface is exact for ball ends against the triangulated surface (section 5.3 of
Reichinger et al. 2011: a grayscale dilation with the tool's height map, in floating point).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import model_validator

from tactilemake.core.errors import StageError
from tactilemake.core.surface import ReliefSurface
from tactilemake.core.toolpath import Toolpaths
from tactilemake.speclang.model import NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext

NAME = "cam"
DOC = "relief surface -> roughing and finishing toolpaths, gouge-free against the surface"
READS = (ReliefSurface,)
MAKES = Toolpaths


class ToolParams(StageParams):
    """One tool of the library."""

    #: ball (ball end), flat (flat end), tapered (tapered ball: tip ball + cone).
    shape: Literal["ball", "flat", "tapered"]
    diameter_mm: Annotated[PositiveMM, at_most(50.0)]
    #: Cutting length: the deepest the tool may go below the stock top.
    flute_mm: PositiveMM
    #: Distance between raster lines (10-15 % of the diameter for finishing a ball).
    stepover_mm: PositiveMM
    #: Depth of one roughing level.
    stepdown_mm: PositiveMM = 1.0
    feed_mm_min: PositiveMM
    plunge_mm_min: PositiveMM
    spindle_rpm: Annotated[PositiveMM, at_most(100000.0)]
    #: Tapered ball only: diameter of the ball at its tip and half-angle of its cone.
    tip_diameter_mm: NonNegativeMM = 0.0
    taper_deg: Annotated[NonNegativeMM, at_most(89.0)] = 0.0

    @model_validator(mode="after")
    def _shape(self) -> ToolParams:
        if self.shape == "tapered" and not (
            0 < self.tip_diameter_mm < self.diameter_mm and self.taper_deg > 0
        ):
            raise ValueError("a tapered tool needs 0 < tip_diameter_mm < diameter_mm and taper_deg > 0")
        return self


class Roughing(StageParams):
    tool: str  # a flat end of the library
    #: Material left on the surface for the finishing tool, up and sideways.
    allowance_mm: Annotated[NonNegativeMM, at_most(10.0)] = 0.5


class Finishing(StageParams):
    tool: str  # a ball or tapered ball of the library
    #: Raster along x, along y, or alternate: along x, then once more along y.
    direction: Literal["x", "y", "alternate"] = "x"


class Params(StageParams):
    tools: dict[str, ToolParams]
    roughing: Roughing
    finishing: tuple[Finishing, ...]
    #: Height of rapids above the top of the stock.
    clearance_mm: Annotated[PositiveMM, at_most(100.0)] = 5.0
    #: Block height; by default the relief's highest point.
    stock_mm: PositiveMM | None = None
    #: The machine's rapid rate, for the estimated machining time.
    rapid_mm_min: PositiveMM = 5000.0

    @model_validator(mode="after")
    def _tools(self) -> Params:
        known = ", ".join(sorted(self.tools)) or "none"
        if self.roughing.tool not in self.tools:
            raise ValueError(f"roughing.tool: unknown tool {self.roughing.tool!r} (the tools: {known})")
        if self.tools[self.roughing.tool].shape != "flat":
            raise ValueError(f"roughing.tool: {self.roughing.tool!r} is not a flat end mill")
        if not self.finishing:
            raise ValueError("finishing: give at least one finishing pass")
        for i, f in enumerate(self.finishing):
            if f.tool not in self.tools:
                raise ValueError(f"finishing[{i}].tool: unknown tool {f.tool!r} (the tools: {known})")
            if self.tools[f.tool].shape == "flat":
                raise ValueError(f"finishing[{i}].tool: {f.tool!r} is a flat end; finish with a ball")
        return self


def make_tool(name: str, t: ToolParams) -> Any:
    from tactilemake.stages.cutter import Tool

    return Tool(name=name, **t.model_dump())


def _up32(a: Any) -> Any:
    import numpy as np

    f = a.astype(np.float32)
    return np.where(f < a, np.nextafter(f, np.float32(np.inf)), f)


def run(ctx: TaskContext, params: Params, surface: ReliefSurface) -> Toolpaths:
    import math

    import numpy as np

    from tactilemake.stages.toolpaths import (
        ToolProblem,
        check_reach,
        finishing_pass,
        machining_minutes,
        roughing_pass,
    )

    z = surface.z_mm.astype(np.float64)
    p = surface.pixel_mm
    highest = math.ceil(float(z.max()) * 1000 - 1e-6) / 1000  # whole micrometres, as the moves
    top = highest if params.stock_mm is None else params.stock_mm
    if top < highest:
        raise StageError(
            ctx.job.task,
            f"stock_mm {top:g} is lower than the relief, whose highest point is {highest:.3f} mm",
        )
    safe = top + params.clearance_mm
    tools = {n: make_tool(n, t) for n, t in params.tools.items()}
    passes = [
        roughing_pass(
            z,
            p,
            tools[params.roughing.tool],
            allowance_mm=params.roughing.allowance_mm,
            top_mm=top,
            safe_z_mm=safe,
        )
    ]
    for i, f in enumerate(params.finishing):
        name = "finishing" if len(params.finishing) == 1 else f"finishing-{i + 1}"
        passes.append(finishing_pass(z, p, tools[f.tool], direction=f.direction, safe_z_mm=safe, name=name))
    try:
        for one in passes:
            check_reach(one, top)
    except ToolProblem as exc:
        raise StageError(ctx.job.task, f"tools.{exc.tool}.{exc.part}: {exc.message}") from None
    minutes = [machining_minutes(one, params.rapid_mm_min) for one in passes]
    starts = np.cumsum([0, *(len(one.points) for one in passes)]).astype(np.int64)
    meta = tuple(
        {
            "name": one.name,
            "tool": params.tools[one.tool.name].model_dump() | {"name": one.tool.name},
            "minutes": m,
        }
        for one, m in zip(passes, minutes, strict=True)
    )
    for one, m in zip(passes, minutes, strict=True):
        ctx.note(f"{one.name}: {one.tool.name}, {len(one.points)} points, about {m:.0f} min at the feeds")
    names = list(dict.fromkeys(one.tool.name for one in passes))
    clear = np.full((len(names), 3, *z.shape), -np.inf, dtype=np.float32)
    for one in passes:
        layer = clear[names.index(one.tool.name)]
        for along, (cl, seg) in one.clear.items():
            # float32 rounded up: the check then never asks for less than the plan kept
            np.maximum(layer[0], _up32(cl), out=layer[0])
            if along == "x":
                np.maximum(layer[1, :, :-1], _up32(seg), out=layer[1, :, :-1])
            else:
                np.maximum(layer[2, :-1, :], _up32(seg), out=layer[2, :-1, :])
    w, h = surface.size_mm
    return Toolpaths(
        np.concatenate([one.points for one in passes]),
        np.concatenate([one.moves for one in passes]),
        starts,
        clear,
        tuple(names),
        meta,
        (w, h, top),
        safe,
    )
