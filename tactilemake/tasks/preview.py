"""Writer ``preview``: the height map as a PNG, one grey level per layer (lighter is nearer)."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import Relief
from tactilemake.speclang.model import PositiveCount, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "preview"
DOC = "height map preview PNG, one grey level per layer"
READS = (Relief,)
TARGETS = ("preview.png",)
FORMATS = ("png",)


class Params(StageParams):
    #: Long side of the preview image.
    preview_px: Annotated[PositiveCount, at_most(20000)] = 2000


values = identity_values


def run(ctx: TaskContext, params: Params, relief: Relief) -> None:
    import numpy as np
    from PIL import Image

    from tactilemake.io.png import png_bytes

    surface = relief.surface
    top = max(float(surface.max()), 1.0)
    # Layer 0 dark grey, the top layer white: lighter is nearer, as in Reichinger's Fig. 1c.
    image = (40 + np.round(215 * surface / top)).astype(np.uint8)
    longest = max(image.shape)
    if longest > params.preview_px:
        f = params.preview_px / longest
        size = (max(1, round(image.shape[1] * f)), max(1, round(image.shape[0] * f)))
        image = np.asarray(Image.fromarray(image).resize(size, Image.Resampling.NEAREST))
    what = "height map of the layered depth diagram, one grey level per layer (lighter is nearer)"
    ctx.write_bytes("preview.png", png_bytes(image, ctx.metadata(), description=what))
