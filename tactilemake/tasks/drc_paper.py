"""Writer ``drc-paper``: the design-rule check of a swell-paper page (any TactileDrawing): line
width, gaps, texture count and spacing, label clearance, smallest feature and margins, with the
numbers and levels from the recipe (rules in ``stages.page_rules``, docs/design-rules-paper.md).
Writes ``drc-paper.json`` and the overlay ``drc-paper.png``; an error fails the task, a warning is listed."""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.drawing import TactileDrawing
from tactilemake.speclang.model import PositiveCount, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext
from tactilemake.tasks.drc_common import Level, targets

NAME = "drc-paper"
DOC = "tactile drawing -> design-rule check of the swell-paper page: drc-paper.json, drc-paper.png overlay"
READS = (TactileDrawing,)
TARGETS = targets(NAME)
#: Page mm per pixel of the overlay drc-paper.png.
OVERLAY_MM = 0.2


class Params(StageParams):
    #: Raster spacing the line width is measured on (page mm per pixel).
    raster_mm: Annotated[PositiveMM, at_least(0.05), at_most(0.1)] = 0.1
    #: Narrowest raised line a finger follows (BANA: 0.5 mm).
    min_line_mm: Annotated[PositiveMM, at_most(5.0)] = 0.5
    line_width_level: Level = "error"
    #: Least free paper between separate raised lines: below it the gap level applies...
    min_gap_mm: Annotated[PositiveMM, at_most(20.0)] = 3.0
    #: ...and below this (1/8 in, BANA) a warning.
    preferred_gap_mm: Annotated[PositiveMM, at_most(20.0)] = 3.175
    gap_level: Level = "error"
    #: Most distinct area textures on one page (BANA: 5).
    max_textures: Annotated[PositiveCount, at_most(20)] = 5
    texture_count_level: Level = "error"
    #: Least free paper between the elements of a texture, and between a texture and a line.
    min_texture_spacing_mm: Annotated[PositiveMM, at_most(20.0)] = 1.5
    texture_spacing_level: Level = "warning"
    #: Least free paper between a braille label or key and any line (BANA: 3 mm).
    min_label_clearance_mm: Annotated[PositiveMM, at_most(20.0)] = 3.0
    label_clearance_level: Level = "error"
    #: A separate raised line that fits in a square this wide is too small to feel as a shape.
    min_feature_mm: Annotated[PositiveMM, at_most(50.0)] = 3.0
    smallest_feature_level: Level = "warning"
    #: Free border every raised shape and braille dot keeps from the page's edges.
    min_margin_mm: Annotated[PositiveMM, at_most(60.0)] = 10.0
    margin_level: Level = "error"


def rules_of(params: Params) -> Any:
    """The ``stages.page_rules.PageRules`` a recipe's parameters give."""
    from tactilemake.stages.page_rules import PageRules

    return PageRules(
        min_line_mm=params.min_line_mm,
        line_width=params.line_width_level,
        min_gap_mm=params.min_gap_mm,
        preferred_gap_mm=max(params.preferred_gap_mm, params.min_gap_mm),
        gap=params.gap_level,
        max_textures=params.max_textures,
        texture_count=params.texture_count_level,
        min_texture_spacing_mm=params.min_texture_spacing_mm,
        texture_spacing=params.texture_spacing_level,
        min_label_clearance_mm=params.min_label_clearance_mm,
        label_clearance=params.label_clearance_level,
        min_feature_mm=params.min_feature_mm,
        smallest_feature=params.smallest_feature_level,
        min_margin_mm=params.min_margin_mm,
        margin=params.margin_level,
    )


def check_drawing(drawing: TactileDrawing, params: Params) -> tuple[Any, Any, float]:
    """(Result, grey page (H, W) uint8 for the overlay, its mm per pixel): the page's rules, and
    those of its key page (frame ``key page``) when it has one."""
    import numpy as np

    from tactilemake.core.drc import Result, Rule
    from tactilemake.io.svg_raster import svg_grey
    from tactilemake.io.swell import swell_svg
    from tactilemake.stages.page_rules import check_page, shape_class

    rules = rules_of(params)
    w = drawing.page_mm[0]
    width_px = max(1, round(w / params.raster_mm))
    px = w / width_px
    shapes = drawing.geometries()
    lined = [(i, g) for i, g in shapes if shape_class(i) in ("line", "lead", "texture")]
    meta: dict[str, str] = {}
    raised = svg_grey(
        swell_svg(page_mm=drawing.page_mm, title="", metadata=meta, shapes=lined), width_px=width_px
    )
    patterns = drawing.measures.get("texture_patterns")
    result = check_page(
        shapes,
        drawing.page_mm,
        raised < 128,
        px,
        rules,
        patterns=dict(patterns) if isinstance(patterns, dict) else None,
    )
    if drawing.key_shapes:
        keyed = drawing.key_geometries()
        more = check_page(keyed, drawing.page_mm, None, px, rules, frame="key page")
        counts = {r.rule: r.violations for r in more.rules}
        result = Result(
            result.medium,
            tuple(
                Rule(r.rule, r.limit, r.unit, r.severity, r.violations + counts.get(r.rule, 0))
                for r in result.rules
            ),
            result.violations + more.violations,
            {**result.measured, **{f"key_page_{k}": v for k, v in more.measured.items()}},
        )
    page = swell_svg(page_mm=drawing.page_mm, title="", metadata=meta, shapes=shapes, texts=drawing.texts)
    # The overlay is for the eye: a coarser picture of the whole page, texts and dots included.
    overlay_px = max(1, round(w / OVERLAY_MM))
    grey = np.asarray(svg_grey(page, width_px=overlay_px))
    return result, grey, w / overlay_px


def run(ctx: TaskContext, params: Params, drawing: TactileDrawing) -> None:
    from tactilemake.tasks.drc_common import finish

    result, grey, px = check_drawing(drawing, params)
    finish(ctx, result, grey, px)
