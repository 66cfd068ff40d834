"""Writer ``drc-laser``: the design-rule check of the laser-cut layered depth diagram.

It measures the final pieces (smallest feature, smallest piece), what is engraved on them and
the tags glued on them (inside by a margin), the nested sheets (gap between cuts against kerf
plus spacing) and the braille dots of the tags, with the recipe's numbers (see
tactilemake.stages.laser_rules and docs/design-rules-laser.md). ``drc-laser.json`` lists what it
found, ``drc-laser.png`` marks each place on the picture.
"""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.artifacts import LayerSet, Nesting
from tactilemake.core.tags import TagSet
from tactilemake.speclang.model import NonNegativeMM, PositiveCount, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.drc_common import Level, targets

NAME = "drc-laser"
DOC = "design-rule check of the laser-cut layers: features, pieces, engraving, kerf gap, tag dots"
READS = (LayerSet, Nesting, TagSet)
TARGETS = targets(NAME)
FORMATS = ("json",)


class Params(StageParams):
    #: No part of a piece narrower than this (1 mm board breaks when handled).
    min_feature_mm: Annotated[PositiveMM, at_most(20.0)] = 1.5
    min_feature: Level = "error"
    #: Smallest piece worth cutting and gluing, area and width across.
    min_piece_mm2: NonNegativeMM = 4.0
    min_piece_width_mm: NonNegativeMM = 1.5
    min_piece: Level = "warning"
    #: Engraved numbers (their stroke width included) and tags stay this far inside their piece.
    engrave_margin_mm: NonNegativeMM = 0.3
    engrave_stroke_mm: PositiveMM = 0.2
    engraving_inside: Level = "error"
    #: Material between two pieces on top of the kerf, as the nest was asked for.
    spacing_mm: NonNegativeMM = 2.0
    kerf_gap: Level = "error"
    #: BANA / NLS braille: dot base, dot pitch within a cell, cell and line pitch (mm).
    dot_base_min_mm: PositiveMM = 1.44
    dot_base_max_mm: PositiveMM = 1.6
    dot_pitch_min_mm: PositiveMM = 2.34
    dot_pitch_max_mm: PositiveMM = 2.54
    cell_pitch_min_mm: PositiveMM = 6.0
    cell_pitch_max_mm: PositiveMM = 6.4
    line_pitch_min_mm: PositiveMM = 10.0
    line_pitch_max_mm: PositiveMM = 10.2
    #: A dot's edge stays this far from its tag's cut edge.
    dot_edge_mm: NonNegativeMM = 1.0
    tag_dots: Level = "error"
    #: Long side of drc-laser.png.
    overlay_px: Annotated[PositiveCount, at_most(8000)] = 1600


values = identity_values


def run(ctx: TaskContext, params: Params, layers: LayerSet, nesting: Nesting, tags: TagSet) -> None:
    from tactilemake.tasks.drc_common import finish

    result = measure(params, layers, nesting, tags)
    grey, mm_per_px = picture(layers, params.overlay_px)
    finish(ctx, result, grey, mm_per_px)


def measure(params: Params, layers: LayerSet, nesting: Nesting, tags: TagSet) -> Any:
    """The :class:`~tactilemake.core.drc.Result` of every rule the recipe leaves on."""
    import numpy as np

    from tactilemake.core.drc import Result, Rule, Violation
    from tactilemake.core.strokefont import label_strokes
    from tactilemake.stages import laser_rules as lr
    from tactilemake.stages import laser_tags

    pieces = layers.pieces
    found: list[Violation] = []
    rules: list[Rule] = []
    measured: dict[str, float] = {
        "pieces": float(len(pieces)),
        "tags": float(len(tags.tags)),
        "tags_inline": float(len(tags.inline)),
        "tags_keyed": float(len(tags.keyed)),
    }

    def on(level: str) -> bool:
        return level != "off"

    if on(params.min_feature):
        sev = params.min_feature
        found += lr.min_feature(pieces, lr.Check(params.min_feature_mm, sev))  # type: ignore[arg-type]
        rules.append(Rule("min-feature", params.min_feature_mm, "mm", sev))  # type: ignore[arg-type]
    if on(params.min_piece):
        sev = params.min_piece
        more, figures = lr.min_piece(
            pieces,
            lr.Check(params.min_piece_mm2, sev),  # type: ignore[arg-type]
            lr.Check(params.min_piece_width_mm, sev),  # type: ignore[arg-type]
        )
        found += more
        measured.update(figures)
        rules.append(Rule("min-piece-area", params.min_piece_mm2, "mm²", sev))  # type: ignore[arg-type]
        rules.append(Rule("min-piece-width", params.min_piece_width_mm, "mm", sev))  # type: ignore[arg-type]
    if on(params.engraving_inside):
        sev = params.engraving_inside
        strokes = {p.id: [np.asarray(s) for s in label_strokes(p.label)] for p in pieces if p.label}
        outlines: dict[str, list[Any]] = {}
        for tag in tags.tags:
            if tag.piece:
                outlines.setdefault(tag.piece, []).append(laser_tags.outline(tag, tags.corner_mm))
        more, least = lr.engraving_inside(
            pieces,
            strokes,
            params.engrave_stroke_mm,
            lr.Check(params.engrave_margin_mm, sev),  # type: ignore[arg-type]
            tags=outlines,
        )
        found += more
        measured["least_engraving_clearance_mm"] = least
        rules.append(Rule("engraving-inside", params.engrave_margin_mm, "mm", sev))  # type: ignore[arg-type]
    if on(params.kerf_gap):
        sev = params.kerf_gap
        more, least = lr.kerf_gap(pieces, nesting, params.spacing_mm, lr.Check(0.0, sev))  # type: ignore[arg-type]
        found += more
        measured["least_gap_mm"] = least
        rules.append(Rule("kerf-gap", nesting.kerf_mm + params.spacing_mm, "mm", sev))  # type: ignore[arg-type]
    if on(params.tag_dots):
        sev = params.tag_dots
        more, figures = lr.tag_dots(
            [_dots(t, tags) for t in tags.tags],
            base=(params.dot_base_min_mm, params.dot_base_max_mm),
            dot_pitch=(params.dot_pitch_min_mm, params.dot_pitch_max_mm),
            cell_pitch=(params.cell_pitch_min_mm, params.cell_pitch_max_mm),
            line_pitch=(params.line_pitch_min_mm, params.line_pitch_max_mm),
            edge_mm=params.dot_edge_mm,
            severity=sev,  # type: ignore[arg-type]
        )
        found += more
        measured.update(figures)
        rules.append(Rule("tag-dots", params.dot_pitch_min_mm, "mm", sev))  # type: ignore[arg-type]
    return Result("laser", tuple(rules), tuple(found), measured)


def _dots(tag: Any, tags: TagSet) -> Any:
    from tactilemake.stages.laser_rules import TagCell, TagDots
    from tactilemake.stages.laser_tags import cells_of, outline, tag_cells

    cells = tuple(TagCell(*c) for c in tag_cells(tag, cells_of(tags), tags.pad_mm))
    return TagDots(tag.key or tag.name, outline(tag, tags.corner_mm), cells, tags.dot_base_mm)


def picture(layers: LayerSet, longest_px: int) -> tuple[Any, float]:
    """The pieces drawn in grey on the picture, one level per layer (lighter is higher), and
    its mm per pixel."""
    import numpy as np
    from PIL import Image, ImageDraw

    mm_per_px = max(layers.width_mm, layers.height_mm) / longest_px
    size = (max(1, round(layers.width_mm / mm_per_px)), max(1, round(layers.height_mm / mm_per_px)))
    image = Image.new("L", size, 0)
    draw = ImageDraw.Draw(image)
    top = max((p.layer for p in layers.pieces), default=0) or 1
    for piece in sorted(layers.pieces, key=lambda p: (p.layer, p.role != "support", p.id)):
        level = 60 + round(160 * piece.layer / top)
        draw.polygon([(x / mm_per_px, y / mm_per_px) for x, y in piece.outer], fill=level, outline=20)
        for hole in piece.holes:
            draw.polygon([(x / mm_per_px, y / mm_per_px) for x, y in hole], outline=20)
    return np.asarray(image), mm_per_px
