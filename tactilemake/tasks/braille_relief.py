"""Stage ``braille-relief``: the relief surface with domed braille labels on flat pads.

Each label goes inside its area where its block fits on flat enough ground with the clearance
(``place_labels``); otherwise a short key goes there (or beside it, with a raised lead line) and
the full label goes on the key plate (``key-plate``). The made surface is a ``ReliefSurface``
(``LabelledSurface``), so ``mesh``, ``shade`` and ``cam`` after it read the labelled one. This
module reads areas (an ``AreaMap``); ``braille-relief-parts`` is the same for a DepthView's parts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Annotated

import numpy as np

from tactilemake.core.artifacts import AreaMap
from tactilemake.core.labelledsurface import LabelledSurface
from tactilemake.core.labelset import LabelSet
from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import Flag, PositiveCount, PositiveMM, StageParams, at_least, at_most
from tactilemake.tasks.base import TaskContext

NAME = "braille-relief"
DOC = "relief surface + labels + areas -> domed braille labels on flat pads, keys with lead lines"
READS = (ReliefSurface, LabelSet, AreaMap)
MAKES = LabelledSurface


class Params(StageParams):
    #: False: no dots on the surface, every label on the key plate (a mill cannot cut them).
    dots: Flag = True
    #: A label's block keeps this far from lines, steps, textures and other labels (BANA: >= 3).
    label_clearance_mm: Annotated[PositiveMM, at_least(3.0), at_most(50.0)] = 3.0
    #: Braille cells per line of a label before it wraps.
    max_cells: Annotated[PositiveCount, at_most(60)] = 20
    #: Ground whose heights span more than this within window_mm is not flat enough for braille.
    bump_mm: Annotated[PositiveMM, at_most(10.0)] = 0.5
    window_mm: Annotated[PositiveMM, at_most(20.0)] = 1.5
    #: The flat pad reaches this far beyond the dots, then blends into the ground over pad_blend_mm.
    pad_mm: Annotated[PositiveMM, at_most(10.0)] = 0.75
    pad_blend_mm: Annotated[PositiveMM, at_most(10.0)] = 0.75
    #: A key's raised lead line to its area: width at half height (>= 0.5) and height.
    lead_mm: Annotated[PositiveMM, at_least(0.5), at_most(5.0)] = 0.8
    lead_height_mm: Annotated[PositiveMM, at_least(0.3), at_most(5.0)] = 0.5


def label_relief(
    ctx: TaskContext,
    params: Params,
    surface: ReliefSurface,
    labels: LabelSet,
    regions: np.ndarray,
    names: Mapping[int, str],
) -> LabelledSurface:
    """Place and render the labels of the areas or parts ``names`` (region id -> name) of the
    ``regions`` grid (the surface's grid, row 0 first) on ``surface``."""
    from tactilemake.core.labelledsurface import ReliefLabel
    from tactilemake.stages.braille_cells import Cells, wrap
    from tactilemake.stages.label_place import place_labels
    from tactilemake.stages.relief_labels import COARSEST_DOT_MM, Block, label_surface, rough_ground

    if regions.shape != surface.shape:
        raise ValueError(f"the area grid {regions.shape} is not the surface's {surface.shape}")
    cells = Cells()
    # An area or part with no sample on the grid (a part the view does not see) has nowhere to go
    # on the relief: its label goes on the key plate.
    present = np.flatnonzero(np.bincount(np.asarray(regions, dtype=np.int64).ravel().clip(0)))
    seen = {k: name for k, name in names.items() if k in set(present.tolist())}
    known = set(names.values())
    wanted = [t for t in labels.labels if t.name in known]
    unseen = [t for t in wanted if t.name not in set(seen.values())]

    def plate_only(reason: str) -> LabelledSurface:
        if wanted:
            ctx.note(f"{len(wanted)} labels on the key plate only: {reason}")
        plate = tuple(
            ReliefLabel(t.name, t.text, tuple(wrap(t.braille, params.max_cells)), "plate") for t in wanted
        )
        return LabelledSurface(surface.z_mm, surface.pixel_mm, surface.base_mm, plate, labels.show)

    if not wanted:
        return LabelledSurface(surface.z_mm, surface.pixel_mm, surface.base_mm, (), labels.show)
    if not params.dots:
        return plate_only("this relief carries no dots (dots: false)")
    if labels.show == "print":
        return plate_only("show is 'print', and a relief carries braille only")
    if surface.pixel_mm > COARSEST_DOT_MM:
        across = cells.dot_base_mm / surface.pixel_mm
        ctx.warn(
            f"the relief's grid of {surface.pixel_mm:g} mm per sample is coarser than "
            f"{COARSEST_DOT_MM} mm: a {cells.dot_base_mm} mm braille dot would be {across:.1f} samples "
            f"across and cannot be felt as a dome; all {len(wanted)} labels go on the key plate "
            f"(give pixel_mm 0.2 or finer to put them on the relief)"
        )
        return plate_only("the relief's grid is too coarse for domed dots")
    if unseen:
        ctx.note(
            f"not seen on the relief (hidden in this view), so on the key plate only: "
            f"{', '.join(t.name for t in unseen)}"
        )
    blocked = rough_ground(surface.z_mm, surface.pixel_mm, bump_mm=params.bump_mm, window_mm=params.window_mm)
    placed = place_labels(
        regions,
        seen,
        [t for t in wanted if t not in unseen],
        surface.pixel_mm,
        blocked,
        cells=cells,
        clearance_mm=params.label_clearance_mm,
        max_cells=params.max_cells,
    )
    by_name = {p.name: p for p in placed}
    record: list[ReliefLabel] = []
    blocks: list[Block] = []
    for t in wanted:
        p = by_name.get(t.name)
        if p is None or not p.drawn:  # no free place at all: the label is on the key plate only
            record.append(ReliefLabel(t.name, t.text, tuple(wrap(t.braille, params.max_cells)), "plate"))
            continue
        label = ReliefLabel(
            t.name,
            t.text,
            tuple(p.full),
            "inline" if p.inline else "key",
            p.key,
            "" if p.inline else "".join(p.braille),
            _mm(p.at_mm),
            _mm(p.size_mm),
            tuple(_mm(point) for point in p.lead_mm),
        )
        record.append(label)  # what the files say, to 0.1 micrometre, is what is drawn
        blocks.append(Block(tuple(p.braille), label.at_mm, label.size_mm, label.lead_mm))
    z = label_surface(
        surface.z_mm,
        surface.pixel_mm,
        surface.base_mm,
        blocks,
        cells=cells,
        pad_mm=params.pad_mm,
        blend_mm=params.pad_blend_mm,
        lead_width_mm=params.lead_mm,
        lead_height_mm=params.lead_height_mm,
    )
    out = LabelledSurface(z, surface.pixel_mm, surface.base_mm, tuple(record), labels.show)
    inline, keyed, plate = out.count("inline"), out.count("key"), out.count("plate")
    ctx.note(
        f"labels: {inline} inline, {keyed} keyed on the relief, {plate} on the key plate only"
        if plate
        else f"labels: {inline} inline, {keyed} keyed"
    )
    return out


def _mm(point: Sequence[float]) -> tuple[float, float]:
    return (round(float(point[0]), 4), round(float(point[1]), 4))


def run(
    ctx: TaskContext, params: Params, surface: ReliefSurface, labels: LabelSet, areas: AreaMap
) -> LabelledSurface:
    names = {k: a.name for k, a in enumerate(areas.table, start=1) if a.named}
    return label_relief(ctx, params, surface, labels, areas.labels, names)
