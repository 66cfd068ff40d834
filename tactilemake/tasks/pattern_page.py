"""Stage ``pattern-page``: the texturised pattern laid out on a swell-paper page, with the key
page of its textures (``core.drawing``)."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.drawing import TactileDrawing
from tactilemake.core.labelset import LabelSet
from tactilemake.core.texturemap import TextureMap
from tactilemake.speclang.model import Flag, NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.page_common import LabelClearanceMM
from tactilemake.tasks.tactile_common import GapMM, LineMM, Page

NAME = "pattern-page"
DOC = "areas, textures and labels -> raised outlines, textures and braille labels on a page, and a key page"
READS = (AreaMap, TextureMap, LabelSet)
MAKES = TactileDrawing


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
    #: Free paper between a label's braille block and any line or texture (BANA: at least 3 mm).
    label_clearance_mm: LabelClearanceMM = 3.0
    #: Width of the raised lead line from a key to its area.
    lead_mm: LineMM = 0.75


def values(spec: Any) -> dict[str, Any]:
    return {"title": spec.model.title}


def run(
    ctx: TaskContext, params: Params, areas: AreaMap, textures: TextureMap, labels: LabelSet
) -> TactileDrawing:
    from tactilemake.stages.boundaries import area_shapes
    from tactilemake.stages.page_labels import content_bottom
    from tactilemake.stages.swell_page import key_layout, outline_page, pattern_shapes
    from tactilemake.tasks.page_common import page_labels

    fit, outline = outline_page(
        areas.labels,
        areas.pixel_mm,
        page=params.page,
        margin_mm=params.margin_mm,
        line_mm=params.line_mm,
        frame=params.frame,
        simplify_mm=params.simplify_mm,
    )
    names = areas.names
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
    # The labels first, clear of the outlines; the textures then keep clear of the labels.
    placed = page_labels(
        areas,
        fit,
        outline,
        labels,
        margin_mm=params.margin_mm,
        clearance_mm=params.label_clearance_mm,
        lead_mm=params.lead_mm,
        gap_mm=params.gap_mm,
        key_top_mm=content_bottom(key_shapes, key_texts) + 8.0,
    )
    placed.say(ctx)
    filled = pattern_shapes(
        area_shapes(areas.labels, areas.pixel_mm, tolerance_mm=params.simplify_mm),
        textures.textures,
        outline,
        fit,
        gap_mm=params.gap_mm,
        min_width_mm=params.min_width_mm,
        keep_out=placed.keep_out,
    )
    bare = [names[k - 1] for k in range(1, len(names) + 1) if k not in filled]
    if bare:
        ctx.warn(
            f"{len(bare)} area{'s' * (len(bare) > 1)} too narrow for a texture {params.gap_mm:g} mm clear of "
            f"the outlines on the page: {', '.join(bare[:10])}{' ...' if len(bare) > 10 else ''}"
        )
    shapes = [
        ("outline", outline),
        *((f"texture:{names[k - 1]}", filled[k]) for k in sorted(filled)),
        *placed.marks,
    ]
    measures: dict[str, Any] = {
        "scale": f"{fit.scale:.4f}",
        "page": params.page,
        # which texture each texture shape is (the design-rule check counts distinct ones)
        "texture_patterns": {f"texture:{names[k - 1]}": textures.textures[k - 1] for k in sorted(filled)},
    }
    if placed.placed or placed.unplaced:
        measures["labels"] = placed.measures()
    return TactileDrawing.from_geometry(
        fit.page_mm,
        shapes,
        placed.texts,
        f"{ctx.values['title']}: texturised pattern",
        measures,
        [*key_shapes, *placed.key_shapes],
        [*key_texts, *placed.key_texts],
    )
