"""Stage ``layers``: the height map -> main and support layers as pieces to cut (Algorithm 1),
their gluing order, and the check that the layers stacked again give back the relief."""

from __future__ import annotations

import dataclasses
from typing import Annotated, Any

from tactilemake.core.artifacts import (
    AreaMap,
    BendGroup,
    FragileFeature,
    Heights,
    LayerSet,
    Relief,
    UnnamedArea,
)
from tactilemake.core.constants import STACK_EPS
from tactilemake.core.errors import StageError
from tactilemake.speclang.model import NonNegativeMM, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext

NAME = "layers"
DOC = "height map -> main and support layers, cut outlines in mm, gluing order"
READS = (AreaMap, Heights, Relief)
MAKES = LayerSet

#: Pieces smaller than this (mm2) are hard to pick up, glue and tell apart.
SMALL_PIECE_MM2 = 10.0


class Params(StageParams):
    #: Cut paths stay within this of the smoothed outline.
    simplify_mm: Annotated[PositiveMM, at_most(5.0)] = 0.05
    #: Height of engraved piece numbers (smaller in narrow pieces).
    label_mm: Annotated[PositiveMM, at_most(50.0)] = 4.0
    #: Sheet thickness = height of one layer.
    layer_mm: Annotated[PositiveMM, at_most(50.0)] = 1.0
    #: Parts of a piece narrower than this are cut off (they would break); unset: the larger of
    #: 1.5 mm and the sheet thickness; 0 keeps every feature.
    min_feature_mm: Annotated[NonNegativeMM, at_most(20.0)] | None = None

    def feature_mm(self) -> float:
        """The smallest feature width in force."""
        return max(1.5, self.layer_mm) if self.min_feature_mm is None else self.min_feature_mm


def check(spec: Any) -> list[tuple[str, str, str]]:
    """Layers are whole sheets: a fractional step (``dress >0.5 foot``) cannot be cut, so it is
    refused rather than rounded, which would silently change the order the spec asks for."""
    problems = []
    for i, entry in enumerate(getattr(spec.model, "depth", ())):
        for rel in entry.relations:
            if not rel.whole:
                problems.append(
                    (
                        f"depth[{i}]",
                        f"depth[{i}]",
                        f"relation '{entry.text}' steps {rel.d:g} layers; a layered depth diagram is cut "
                        "from whole sheets, so write a whole number of layers (fractional steps are for "
                        "textured reliefs: give them a spec of their own)",
                    )
                )
    return problems


def _ids(ids: list[str], most: int = 8) -> str:
    return ", ".join(ids[:most]) + (f" and {len(ids) - most} more" if len(ids) > most else "")


def _bend_ranges(areas: AreaMap, surface, bend_px) -> dict[str, tuple[float, float]]:
    """Lowest and highest top-surface height (layers) over each bend area's pixels."""
    import numpy as np
    from scipy import ndimage

    labels = areas.labels
    ids = np.unique(labels[bend_px])
    if not len(ids):
        return {}
    lows = ndimage.minimum(surface, labels, ids)
    highs = ndimage.maximum(surface, labels, ids)
    names = ["(border)", *areas.names]
    return {
        (names[k] if k < len(names) else str(k)): (round(float(lo), 3), round(float(hi), 3))
        for k, lo, hi in zip(ids.tolist(), np.atleast_1d(lows), np.atleast_1d(highs), strict=True)
    }


def run(ctx: TaskContext, params: Params, areas: AreaMap, heights: Heights, relief: Relief) -> LayerSet:
    import numpy as np

    from tactilemake.stages.assembly import plan_assembly
    from tactilemake.stages.layers import extract_layers

    surface = relief.surface
    labels = areas.labels
    is_bend, group = areas.bend_arrays()
    result = extract_layers(
        labels,
        surface,
        areas.height_table(heights.heights),
        is_bend=is_bend,
        group=group,
        cut=areas.cut,
        pixel_mm=areas.pixel_mm,
        simplify_mm=params.simplify_mm,
        label_mm=params.label_mm,
        min_feature_mm=params.feature_mm(),
        names=areas.names,
    )
    assembly = plan_assembly(result.pieces, result.stacks)
    # Built-in verification: the stacked layers must give back the solved relief.
    # Where fragile features were cut off, the top is lower than the relief, never higher.
    trimmed = result.trimmed if result.trimmed is not None else np.zeros(labels.shape, dtype=bool)
    err = np.abs(result.top - (surface + 1))
    err[trimmed] = np.maximum(result.top[trimmed] - (surface[trimmed] + 1), 0)
    bend_px = is_bend[labels]
    flat_err = float(err[~bend_px].max()) if (~bend_px).any() else 0.0
    bend_err = float(err[bend_px].max()) if bend_px.any() else 0.0
    stretch = result.stretch
    if flat_err > 0 or bend_err > 1 or assembly.max_overlap > STACK_EPS or assembly.max_gap >= 1:
        raise StageError(
            ctx.job.task,
            f"re-stacking the layers does not reproduce the relief (flat error "
            f"{flat_err}, bend error {bend_err:.3f}, overlap {assembly.max_overlap:.4g} (at most "
            f"{STACK_EPS:g}), gap {assembly.max_gap:.4f} (under 1) layers); "
            "this is a bug, please report it",
        )
    if stretch > 0:
        # Not (yet) an error: the drawing may hold a black border whose middle the cut rule
        # does not find; the workshop must know before cutting.
        ctx.warn(
            f"a piece keeps a black border joined whose two sides lie up to {stretch:.3f} layers "
            "apart: the sheet would have to stretch there; close the border, or report it "
            "(manifest: verify.max_stretch_layers)"
        )
    names = ["(border)", *areas.names]
    pieces = tuple(dataclasses.replace(p, supports=assembly.supports.get(p.id, ())) for p in result.pieces)
    small = [p.id for p in pieces if p.area_mm2 < SMALL_PIECE_MM2]
    if small:
        ctx.warn(
            f"{len(small)} piece{'s' * (len(small) > 1)} smaller than "
            f"{SMALL_PIECE_MM2:g} mm2, hard to handle: {_ids(small)}; merge or enlarge their areas"
        )
    if result.trims:
        whole = [t for t in result.trims if not t.piece]
        total = sum(t.area_mm2 for t in result.trims)
        ctx.note(
            f"{len(result.trims)} feature{'s' * (len(result.trims) > 1)} narrower than "
            f"{params.feature_mm():g} mm cut off ({total:.1f} mm2 in all), where the sheet would break: "
            + _ids([f"{t.piece or t.layer} ({t.area_mm2:g} mm2)" for t in result.trims])
            + (f"; {len(whole)} of them whole pieces" if whole else "")
            + "; the manifest lists them (fragile_features)"
        )
    under = [p.id for p in pieces if p.label is not None and p.label.underside]
    if under:
        ctx.note(
            f"{len(under)} of {len(pieces)} pieces carry their number on the face that is glued down, "
            f"because nothing above would hide it on top: {_ids(under)}; they are cut mirrored, "
            "turn them over before gluing (the guide says so)"
        )
    bare = [p.id for p in pieces if p.label is None]
    if bare:
        ctx.warn(
            f"{len(bare)} piece{'s' * (len(bare) > 1)} too small for an engraved number on either "
            f"face: {_ids(bare)}; the sheet files and the guide's sheet maps name them by position"
        )
    return LayerSet(
        width_mm=areas.width_mm,
        height_mm=areas.height_mm,
        pieces=pieces,
        order=tuple(assembly.order),
        bend_groups=tuple(
            BendGroup(tuple(names[k] for k in g.labels), g.base, tuple(g.candidates)) for g in result.groups
        ),
        verify={
            "flat_max_error_layers": flat_err,
            "bend_max_error_layers": round(bend_err, 6),
            "max_gap_layers": round(assembly.max_gap, 4),
            "max_overlap_layers": round(assembly.max_overlap, 6),
            "max_stretch_layers": round(stretch, 6),
        },
        bend_ranges=_bend_ranges(areas, surface, bend_px),
        trims=tuple(FragileFeature(t.piece, t.layer, t.role, t.areas, t.area_mm2) for t in result.trims),
        top_layers=round(float(result.top.max()), 6),
        unnamed=tuple(UnnamedArea(a.name, a.at_mm, a.area_mm2) for a in areas.table if a.at_mm is not None),
    )
