"""Stage ``heightfield``: the height map in layers -> the relief in millimetres above its base,
thinned toward the back by an optional biased gamma, correction layers mixed in (Reichinger et
al. 2011, 5 and 5.2)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from tactilemake.core.artifacts import AreaMap, Relief
from tactilemake.core.heightfield import ReliefHeights
from tactilemake.speclang.model import Frozen, NonNegativeMM, Number, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext

NAME = "heightfield"
DOC = "height map in layers -> relief in mm above the base, biased gamma, correction layers"
READS = (AreaMap, Relief)
MAKES = ReliefHeights

DEPTH_SUFFIXES = (".png", ".tif", ".tiff", ".npy")


class CorrectionSpec(Frozen):
    """One correction layer: an external depth map mixed into the relief (section 5.2)."""

    #: The depth map: 16-bit (or 8-bit) PNG or TIFF, or a .npy array; full scale = depth_mm.
    depth: str
    #: Where it goes: x, y, width, height in the edge drawing's own units, as seeds are given
    #: (pixels of a PNG drawing, user units of an SVG), x right and y down from the top left.
    box: tuple[Number, Number, Annotated[Number, Field(gt=0)], Annotated[Number, Field(gt=0)]]
    #: Height of the map's full-scale value above the relief.
    depth_mm: Annotated[PositiveMM, at_most(200.0)]
    #: Which of it counts (same kinds of file, 0..1); default: all of the box.
    mask: str | None = None
    #: How much of it is mixed in.
    weight: Annotated[Number, Field(ge=0, le=1)] = 1.0
    #: Width of the seam over which the mask fades in from its edge.
    blend_mm: Annotated[NonNegativeMM, at_most(100.0)] = 2.0


SPEC_FIELDS = {"corrections": (tuple[CorrectionSpec, ...], ())}
REQUIRES = ("areas",)


class Params(StageParams):
    #: Height of the highest layer above the base.
    relief_mm: Annotated[PositiveMM, at_most(200.0)] = 10.0
    #: Thickness of the flat base under the relief.
    base_mm: Annotated[PositiveMM, at_most(200.0)] = 5.0
    #: Biased gamma on the layers: 1 keeps them equally thick, > 1 thins the back ones.
    gamma: Annotated[Number, Field(gt=0, le=10)] = 1.0
    #: Bias of the gamma: the larger, the less the backmost layers thin.
    gamma_bias: Annotated[Number, Field(ge=0, le=10)] = 0.25


def values(spec: Any) -> dict[str, Any]:
    m = spec.model
    return {
        "edges": m.source.edges if m.corrections else None,
        "corrections": [c.model_dump(mode="json") for c in m.corrections],
    }


def files(spec: Any) -> list[Path]:
    """The edge drawing (it places the boxes) and each correction's depth map and mask."""
    m = spec.model
    if not m.corrections:
        return []
    out = [spec.resolve(m.source.edges)]
    for c in m.corrections:
        out += [spec.resolve(c.depth)] + ([spec.resolve(c.mask)] if c.mask else [])
    return out


def check(spec: Any) -> list[tuple[str, str, str]]:
    from tactilemake.tasks.inputs import file_problem

    problems = []
    for i, c in enumerate(spec.model.corrections):
        for key in ("depth", "mask"):
            rel = getattr(c, key)
            problem = None if rel is None else file_problem(spec, rel, DEPTH_SUFFIXES)
            if problem:
                problems.append((f"corrections[{i}].{key}", f"corrections[{i}].{key}", problem))
    return problems


def _to_pixels(path: Path, shown: str, cols: int) -> tuple[float, float, float]:
    """(scale, x0, y0) from the drawing's own units to grid pixels, ``col = (x - x0) * scale``,
    as the areas stage rasterised it (an SVG's width spans the grid's ``cols``)."""
    if path.suffix.lower() != ".svg":
        return (1.0, 0.0, 0.0)
    from tactilemake.io.svgdrawing import read_svg

    svg = read_svg(path, shown)
    unit, x0, y0 = svg.user
    return (unit * cols / svg.width, x0, y0)


def run(ctx: TaskContext, params: Params, areas: AreaMap, relief: Relief) -> ReliefHeights:
    import numpy as np

    from tactilemake.io.depthmap import read_depth
    from tactilemake.stages.heightfield import Correction, correction_layer, scale_layers
    from tactilemake.tasks.inputs import field_error, shown

    height, layer_mm = scale_layers(
        relief.surface, relief_mm=params.relief_mm, gamma=params.gamma, bias=params.gamma_bias
    )
    corrections = ctx.values["corrections"]
    if corrections:
        files = iter(ctx.job.files)
        drawing = next(files)
        scale, x0, y0 = _to_pixels(Path(drawing), shown(ctx.job, drawing), areas.shape[1])
        for i, c in enumerate(corrections):
            maps = {}
            for key in ("depth", "mask"):
                if c[key] is None:
                    continue
                path = next(files)
                try:
                    maps[key] = read_depth(Path(path), shown(ctx.job, path))
                except ValueError as exc:
                    raise field_error(ctx.job, f"corrections[{i}].{key}", str(exc)) from None
            if "mask" in maps and maps["mask"].shape != maps["depth"].shape:
                raise field_error(
                    ctx.job,
                    f"corrections[{i}].mask",
                    f"the mask is {maps['mask'].shape[1]} x {maps['mask'].shape[0]} pixels and the depth map "
                    f"{maps['depth'].shape[1]} x {maps['depth'].shape[0]}; give them one size",
                )
            x, y, w, h = c["box"]
            box = ((y - y0) * scale, (x - x0) * scale, h * scale, w * scale)
            layer = Correction(
                maps["depth"],
                maps.get("mask"),
                box,
                c["depth_mm"],
                c["weight"],
                c["blend_mm"] / areas.pixel_mm,
            )
            height = height + correction_layer(layer, areas.shape)
    height = np.maximum(height, 0).astype(np.float32)
    return ReliefHeights(height, areas.pixel_mm, params.base_mm, layer_mm)
