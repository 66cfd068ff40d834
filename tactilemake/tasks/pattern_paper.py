"""Writer ``pattern-paper``: the texturised pattern as swell-paper pages, the picture and its key."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.texturemap import TextureMap
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.tactile_common import GapMM, LineMM, Page

NAME = "pattern-paper"
DOC = "swell-paper pages of the texturised pattern (black = raised): the picture, then a key"
READS = (AreaMap, TextureMap)
TARGETS = ("pattern.svg", "key.svg", "pattern.pdf")
FORMATS = ("svg+pdf",)


class Params(StageParams):
    #: Paper: a4, a3 or braille (11 x 11.5 in); turned to landscape where the picture fits larger.
    page: Page = "a4"
    margin_mm: Annotated[NonNegativeMM, at_most(100.0)] = 15.0
    #: Width of the raised outlines on the page.
    line_mm: LineMM = 1.0
    #: Free distance between a texture and the outlines, on the page.
    gap_mm: GapMM = 2.0
    #: Texture elements cut thinner than this by an area's edge are left out.
    min_width_mm: Annotated[PositiveMM, at_most(5.0)] = 0.5
    frame: Flag = True
    simplify_mm: Annotated[PositiveMM, at_most(5.0)] = 0.05


values = identity_values


def run(ctx: TaskContext, params: Params, areas: AreaMap, textures: TextureMap) -> None:
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.boundaries import area_shapes
    from tactilemake.stages.swell_page import key_layout, outline_page, pattern_shapes

    fit, outline = outline_page(
        areas.labels,
        areas.pixel_mm,
        page=params.page,
        margin_mm=params.margin_mm,
        line_mm=params.line_mm,
        frame=params.frame,
        simplify_mm=params.simplify_mm,
    )
    filled = pattern_shapes(
        area_shapes(areas.labels, areas.pixel_mm, tolerance_mm=params.simplify_mm),
        textures.textures,
        outline,
        fit,
        gap_mm=params.gap_mm,
        min_width_mm=params.min_width_mm,
    )
    names = areas.names
    bare = [names[k - 1] for k in range(1, len(names) + 1) if k not in filled]
    if bare:
        ctx.warn(
            f"{len(bare)} area{'s' * (len(bare) > 1)} too narrow for a texture {params.gap_mm:g} mm clear of "
            f"the outlines on the page: {', '.join(bare[:10])}{' ...' if len(bare) > 10 else ''}"
        )
    title = ctx.values["title"]
    meta = {**ctx.metadata(), "scale": f"{fit.scale:.4f}", "page": params.page}
    shapes = [("outline", outline), *((f"area-{k}", filled[k]) for k in sorted(filled))]
    picture = swell_svg(
        page_mm=fit.page_mm, title=f"{title}: texturised pattern", metadata=meta, shapes=shapes
    )
    used: dict[str, list[str]] = {}
    for k, tex in enumerate(textures.textures, start=1):
        used.setdefault(tex, []).append(names[k - 1])
    key_shapes, key_texts = key_layout(
        sorted(used.items()),
        fit.page_mm,
        margin_mm=params.margin_mm,
        line_mm=params.line_mm,
        gap_mm=params.gap_mm,
        min_width_mm=params.min_width_mm,
    )
    key = swell_svg(
        page_mm=fit.page_mm, title=f"{title}: key", metadata=meta, shapes=key_shapes, texts=key_texts
    )
    ctx.write_text("pattern.svg", picture)
    ctx.write_text("key.svg", key)
    ctx.write_bytes(
        "pattern.pdf",
        pages_pdf(
            [picture, key],
            title=f"{title}: texturised pattern",
            author=ctx.values.get("artist") or "",
            subject=ctx.key,
        ),
    )
