"""Stage ``bana-views``: the part-segmented object -> the BANA-style baseline page: front and side
views, each part filled with a standard texture, outlined, apart by a gap, labelled in print and
braille (``core.drawing``)."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from tactilemake.core.drawing import TactileDrawing
from tactilemake.core.parts import PartedObject
from tactilemake.speclang.model import PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.drawing_params import GapMM, LineMM, MarginMM, Page
from tactilemake.tasks.tactile_common import TextureName

NAME = "bana-views"
DOC = "part meshes -> front and side views, a standard texture per part, outlines and gaps, labelled"
READS = (PartedObject,)
MAKES = TactileDrawing


class Params(StageParams):
    #: Paper: a4, letter or braille (11 x 11.5 in); landscape where the views fit larger.
    page: Page = "a4"
    #: Free border around the views.
    margin_mm: MarginMM = 15.0
    #: Width of the raised outline around each part.
    outline_mm: LineMM = 1.0
    #: Flat paper between two parts (the nearer keeps its outline).
    gap_mm: GapMM = 3.0
    #: The textures handed out, touching parts differing (the paper used five).
    textures: Annotated[tuple[TextureName, ...], Field(min_length=1, max_length=9)] = (
        "dots",
        "lines_45",
        "grid",
        "basket",
        "waves",
    )
    #: Free space between a part's outline and its texture.
    texture_clearance_mm: Annotated[PositiveMM, at_least(0.5), at_most(10.0)] = 1.5


def values(spec: Any) -> dict[str, Any]:
    return {"title": spec.model.title}


def run(ctx: TaskContext, params: Params, obj: PartedObject) -> TactileDrawing:
    from tactilemake.stages.bana_views import bana_views

    names = list(obj.names)
    page = bana_views(
        names,
        [obj.part(n) for n in names],
        page=params.page,
        margin_mm=params.margin_mm,
        outline_mm=params.outline_mm,
        gap_mm=params.gap_mm,
        textures=list(params.textures),
        texture_clearance_mm=params.texture_clearance_mm,
    )
    for text in page.notes:
        ctx.note(text)
    return TactileDrawing.from_geometry(
        page.page_mm,
        page.shapes,
        page.texts,
        f"{ctx.values['title']}: BANA-style front and side views, a texture per part",
        page.measures,
    )
