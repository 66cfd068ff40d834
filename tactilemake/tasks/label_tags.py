"""Stage ``label-tags``: where each labelled area's braille tag goes on the layered depth
diagram (inline on the area's top piece with the clearance, else a key tag and the key plate)."""

from __future__ import annotations

from typing import Annotated

from tactilemake.core.artifacts import AreaMap, LayerSet
from tactilemake.core.labelset import LabelSet
from tactilemake.core.tags import TagSet
from tactilemake.speclang.model import PositiveCount, PositiveMM, StageParams, at_most

NAME = "label-tags"
DOC = "braille label tags on the top pieces (inline, else a key tag) and the key plate's lines"
READS = (LayerSet, AreaMap, LabelSet)
MAKES = TagSet


class Params(StageParams):
    #: A tag stays this far from its piece's edges, the pieces above and other tags (BANA: 3 mm).
    clearance_mm: PositiveMM = 3.0
    #: Plate edge to the braille block.
    pad_mm: Annotated[PositiveMM, at_most(20.0)] = 2.0
    corner_mm: Annotated[PositiveMM, at_most(10.0)] = 1.5
    #: Thickness of a printed tag's plate (under its dots).
    plate_mm: Annotated[PositiveMM, at_most(10.0)] = 1.5
    #: Longest braille line on a tag.
    max_cells: Annotated[PositiveCount, at_most(40)] = 16


def run(ctx, params: Params, layers: LayerSet, areas: AreaMap, labels: LabelSet) -> TagSet:  # type: ignore[no-untyped-def]
    from tactilemake.stages.laser_tags import place_tags

    tags = place_tags(
        layers,
        areas,
        labels.labels,
        clearance_mm=params.clearance_mm,
        pad_mm=params.pad_mm,
        corner_mm=params.corner_mm,
        plate_mm=params.plate_mm,
        max_cells=params.max_cells,
    )
    lost = [t.name for t in tags.tags if not t.piece]
    if tags.tags:
        ctx.note(
            f"{len(tags.inline)} labels on tags inline, {len(tags.keyed)} keyed (the key plate lists them)"
        )
    if lost:
        ctx.warn(f"no room for the key tag of {', '.join(lost)} on its piece; glue it beside the diagram")
    return tags
