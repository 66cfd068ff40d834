"""Stage ``texture``: the relief height field + the painting -> the relief surface, the
painting's brightness added as texture (Reichinger et al. 2011, 5.1)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from pydantic import Field

from tactilemake.core.heightfield import ReliefHeights
from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import NonNegativeMM, Number, PositiveMM, StageParams, at_most
from tactilemake.speclang.painting import PAINTING_FIELD, PAINTING_SUFFIXES
from tactilemake.tasks.base import TaskContext

NAME = "texture"
DOC = "relief height field + painting -> relief surface with the painting's texture (8 DoG bands)"
READS = (ReliefHeights,)
MAKES = ReliefSurface
SPEC_FIELDS = {"painting": PAINTING_FIELD}
#: The painting's aspect ratio may differ from the drawing's by this much (it is resampled).
ASPECT_TOLERANCE = 0.01

Gain = Annotated[Number, Field(ge=0, le=10)]


class Params(StageParams):
    #: Height of one band at its clip level with gain 1 (band k adds at most gains[k] times it).
    texture_mm: Annotated[NonNegativeMM, at_most(20.0)] = 0.3
    #: Gaussian sigma of the finest band; each of the 8 bands doubles it.
    finest_mm: Annotated[PositiveMM, at_most(50.0)] = 0.25
    #: Gain of each band, finest first: the finest and coarsest are damped.
    gains: Annotated[tuple[Gain, ...], Field(min_length=8, max_length=8)] = (
        0.25, 0.5, 1.0, 1.0, 1.0, 0.75, 0.5, 0.25,
    )  # fmt: skip
    #: Luminance contrast (0..1) at which each band is soft-clipped.
    clip: Annotated[Number, Field(gt=0, le=1)] = 0.1
    #: Range sigma of the height-guided blur, in layers (the paper: half a layer).
    range_layers: Annotated[Number, Field(gt=0, le=10)] = 0.5


def _painting(spec: Any) -> tuple[str, str | None]:
    """The field that names the painting (``painting``, else the edge source's ``image``) and its path."""
    m = spec.model
    if m.painting is not None:
        return "painting", str(m.painting)
    return "source.image", getattr(m.source, "image", None)


def values(spec: Any) -> dict[str, Any]:
    field, rel = _painting(spec)
    return {"painting": rel, "field": field}


def files(spec: Any) -> list[Path]:
    rel = _painting(spec)[1]
    return [spec.resolve(rel)] if rel else []


def check(spec: Any) -> list[tuple[str, str, str]]:
    from tactilemake.tasks.inputs import file_problem

    field, rel = _painting(spec)
    if rel is None:
        message = (
            "required field is missing: the textured relief takes its texture from the painting's "
            "brightness; give painting: <image file>"
        )
        return [("painting", "", message)]
    problem = file_problem(spec, rel, PAINTING_SUFFIXES)
    return [(field, field, problem)] if problem else []


def painting_luminance(path: Path, shown: str, shape: tuple[int, int]) -> Any:
    """The painting's luminance resampled onto the (rows, cols) grid; ValueError if it has
    another aspect ratio than the grid (a DrawingProblem if it cannot be read)."""
    import numpy as np
    from PIL import Image

    from tactilemake.io.painting import read_painting
    from tactilemake.stages.texture import luminance

    lum = luminance(read_painting(path, shown))
    rows, cols = shape
    h, w = lum.shape
    ratio = (w / h) / (cols / rows)
    if abs(ratio - 1) > ASPECT_TOLERANCE:
        raise ValueError(
            f"{shown} is {w} x {h} pixels (aspect {w / h:.4f}) but the drawing's grid is {cols} x {rows} "
            f"(aspect {cols / rows:.4f}); crop the painting to the drawing's frame (they may differ by "
            f"{ASPECT_TOLERANCE:.0%})"
        )
    if (h, w) != (rows, cols):
        lum = np.asarray(Image.fromarray(lum, mode="F").resize((cols, rows), Image.Resampling.BILINEAR))
    return np.clip(lum, 0, 1).astype(np.float32)


def run(ctx: TaskContext, params: Params, heights: ReliefHeights) -> ReliefSurface:
    import numpy as np

    from tactilemake.core.errors import DrawingProblem
    from tactilemake.stages.texture import texture_mm
    from tactilemake.tasks.inputs import field_error, shown

    path, field = ctx.job.files[0], ctx.values["field"]
    try:
        lum = painting_luminance(Path(path), shown(ctx.job, path), heights.shape)
    except (ValueError, DrawingProblem) as exc:
        raise field_error(ctx.job, field, str(exc)) from None
    relief = heights.height_mm
    texture = texture_mm(
        lum,
        relief,
        pixel_mm=heights.pixel_mm,
        sigma_r_mm=params.range_layers * heights.layer_mm,
        finest_mm=params.finest_mm,
        gains=params.gains,
        clip=params.clip,
        amplitude_mm=params.texture_mm,
    )
    top = relief + texture
    # Where the texture dips below the back of the relief, lift the whole relief by the deepest
    # dip rather than cut the texture off: the base stays base_mm thick and flat.
    lift = max(0.0, -float(top.min()))
    if lift > 0:
        ctx.note(f"the texture dips {lift:.2f} mm below the back of the relief; the relief is raised by that")
    z = (heights.base_mm + lift + top).astype(np.float32)
    return ReliefSurface(z, heights.pixel_mm, heights.base_mm)
