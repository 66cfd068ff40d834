"""Writer ``shade``: a shaded picture of the relief surface (hillshade), as a PNG."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import PositiveCount, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "shade"
DOC = "shaded preview PNG of the relief surface, lit from the far left"
READS = (ReliefSurface,)
TARGETS = ("shaded.png",)
FORMATS = ("png",)


class Params(StageParams):
    #: Long side of the picture.
    preview_px: Annotated[PositiveCount, at_most(20000)] = 2000
    #: Where the light comes from: degrees clockwise from the far edge, and above the horizon.
    light_azimuth_deg: Annotated[float, Field(ge=0, le=360)] = 315.0
    light_altitude_deg: Annotated[float, Field(gt=0, le=90)] = 45.0


values = identity_values


def run(ctx: TaskContext, params: Params, surface: ReliefSurface) -> None:
    import numpy as np
    from PIL import Image

    from tactilemake.io.png import png_bytes
    from tactilemake.stages.hillshade import hillshade

    lit = hillshade(surface.z_mm, surface.pixel_mm, params.light_azimuth_deg, params.light_altitude_deg)
    image = np.round(30 + 225 * lit).astype(np.uint8)
    longest = max(image.shape)
    if longest > params.preview_px:
        f = params.preview_px / longest
        size = (max(1, round(image.shape[1] * f)), max(1, round(image.shape[0] * f)))
        image = np.asarray(Image.fromarray(image).resize(size, Image.Resampling.BOX))
    width, depth = surface.size_mm
    what = f"shaded relief, {width:.0f} x {depth:.0f} mm, up to {float(surface.z_mm.max()):.1f} mm high"
    ctx.write_bytes("shaded.png", png_bytes(image, ctx.metadata(), description=what))
