"""Writer ``segment-preview``: the automatic segmentation, to look at and correct.

``segments.png`` shows the painting with the areas' contours in red and each area's label
number (the ``unnamed_<k>`` of the segment stage's note); ``contours.png`` is the contour image
C as an edge drawing (black borders on white, one pixel per painting pixel: a person may edit
it and use it as ``source: {edges: contours.png}``); ``labels.png`` the label image L, 16-bit.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.speclang.model import PositiveCount, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values

NAME = "segment-preview"
DOC = "segmentation preview PNGs: contours and label numbers over the painting, contour and label images"
READS = (AreaMap,)
TARGETS = ("segments.png", "contours.png", "labels.png")
FORMATS = ("png",)


class Params(StageParams):
    #: Long side of segments.png, pixels (the painting is scaled up or down to it).
    overlay_px: Annotated[PositiveCount, at_most(20000)] = 1600


def values(spec: Any) -> dict[str, Any]:
    return {**identity_values(spec), "image": spec.model.source.image}


def files(spec: Any) -> list[Path]:
    return [spec.resolve(spec.model.source.image)]


def run(ctx: TaskContext, params: Params, areas: AreaMap) -> None:
    import numpy as np

    from tactilemake.core.errors import DrawingProblem
    from tactilemake.io.painting import read_painting
    from tactilemake.io.png import png_bytes
    from tactilemake.io.segments import segments_image

    painting = read_painting(Path(ctx.job.files[0]), ctx.values["image"])
    if painting.shape[:2] != areas.shape:
        raise DrawingProblem(f"{ctx.values['image']} changed size since it was segmented; build again")
    meta = ctx.metadata()
    overlay = segments_image(painting, areas.labels, long_px=params.overlay_px)
    what = "automatic segmentation: contours in red, each area's label number on it"
    ctx.write_bytes("segments.png", png_bytes(overlay, meta, description=what))
    contours = np.where(areas.cut, 0, 255).astype(np.uint8)
    what = "contour image of the segmentation: black borders on white, one pixel per painting pixel"
    ctx.write_bytes("contours.png", png_bytes(contours, meta, description=what))
    labels = areas.labels.astype(np.uint16) if len(areas.table) < 2**16 else None
    if labels is None:
        raise DrawingProblem(f"{len(areas.table)} areas do not fit a 16-bit label image; merge some")
    what = "label image of the segmentation: label k (16-bit grey value) is the area numbered k"
    ctx.write_bytes("labels.png", png_bytes(labels, meta, description=what))
