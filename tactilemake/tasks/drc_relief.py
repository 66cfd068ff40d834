"""Writer ``drc-relief``: the design-rule check of a relief surface (every solid kind).

Rules (docs/design-rules-solid.md): height steps too low to feel, raised features thinner than
the nozzle or tool, tall vertical walls, the relief's depth, the solid against the printer's
bed. Each rule's level (error, warning, off) and numbers are parameters. Writes ``drc-relief.json`` and
``drc-relief.png`` (the violations on a hillshade of the surface) through
:func:`tactilemake.tasks.drc_common.finish`.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, Field

from tactilemake.core.surface import ReliefSurface
from tactilemake.speclang.model import NonNegativeMM, PositiveCount, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.drc_common import Level, targets

NAME = "drc-relief"
DOC = "design-rule check of a relief: height steps, thin features, walls, depth, bed -> JSON + PNG"
READS = (ReliefSurface,)
TARGETS = targets(NAME)

Degrees = Annotated[float, Field(gt=0, lt=90)]


def _unquoted_off(value: Any) -> Any:
    return "off" if value is False else value  # YAML 1.1 reads a bare off as false


#: A rule's level; a bare ``off`` in YAML (read as false) means "off".
RuleLevel = Annotated[Level, BeforeValidator(_unquoted_off)]


class Params(StageParams):
    #: height-step: a step between two plateaus lower than min_step_mm is not felt.
    step_level: RuleLevel = "warning"
    min_step_mm: Annotated[PositiveMM, at_most(10.0)] = 0.25
    #: Differences up to this are one level (no step at all).
    same_level_mm: NonNegativeMM = 0.05
    #: Plateaus: flat (at most flat_deg, after a median filter of median_mm) regions that hold a
    #: disk of plateau_mm; walls up to 2 * band_mm wide join two of them; a wall counts as a
    #: step where it is at least step_deg steep; stretches shorter than min_border_mm are left out.
    median_mm: NonNegativeMM = 1.0
    flat_deg: Degrees = 10.0
    plateau_mm: PositiveMM = 2.0
    band_mm: PositiveMM = 2.0
    step_deg: Degrees = 20.0
    min_border_mm: PositiveMM = 2.0
    #: thin-feature: raised features narrower than the nozzle or tool, where the surface loses
    #: more than feature_height_mm.
    feature_level: RuleLevel = "warning"
    min_feature_mm: Annotated[PositiveMM, at_most(20.0)] = 0.5
    feature_height_mm: PositiveMM = 0.25
    #: wall-height: walls steeper than wall_deg rising more than max_wall_mm.
    wall_level: RuleLevel = "off"
    wall_deg: Degrees = 80.0
    max_wall_mm: PositiveMM = 5.0
    #: relief-depth: the relief above its base within these bounds.
    depth_level: RuleLevel = "error"
    min_relief_mm: NonNegativeMM = 0.5
    max_relief_mm: PositiveMM = 30.0
    #: bed-size: the solid fits the printer's (or mill's) bed, turned by 90 degrees if needed.
    bed_level: RuleLevel = "warning"
    bed_x_mm: PositiveMM = 250.0
    bed_y_mm: PositiveMM = 210.0
    bed_z_mm: PositiveMM = 210.0
    #: Long side of drc-relief.png.
    drc_px: Annotated[PositiveCount, at_most(20000)] = 2000


values = identity_values


def check_relief(params: Params, surface: ReliefSurface) -> Any:
    """The :class:`~tactilemake.core.drc.Result` of every rule not turned off."""
    import numpy as np

    from tactilemake.core.drc import Result, Rule, Violation
    from tactilemake.stages import relief_rules as rr

    z, p = surface.z_mm, surface.pixel_mm
    rules: list[Rule] = []
    found: list[Violation] = []
    slope = rr.slope_deg(z, p)
    width, depth = surface.size_mm
    top = float(z.max())
    relief = top - surface.base_mm
    measured: dict[str, float] = {
        "width_mm": width,
        "depth_mm": depth,
        "height_mm": top,
        "relief_mm": relief,
        "base_mm": surface.base_mm,
        "max_slope_deg": float(slope.max()),
        "slope_p99_deg": float(np.percentile(slope, 99)),
        "overhangs": 0.0,  # a height field has none: every wall is at most vertical
    }

    if params.step_level != "off":
        level = params.step_level
        steps, figures = rr.height_steps(
            z,
            p,
            median_mm=params.median_mm,
            flat_deg=params.flat_deg,
            plateau_mm=params.plateau_mm,
            band_mm=params.band_mm,
            min_border_mm=params.min_border_mm,
            same_level_mm=params.same_level_mm,
            min_step_mm=params.min_step_mm,
            step_deg=params.step_deg,
        )
        measured |= figures
        rules.append(Rule("height-step", params.min_step_mm, "mm", level))
        found += [
            Violation(
                "height-step",
                level,
                f"the step between two plateaus is {s.step_mm:.2f} mm along {s.length_mm:.1f} mm, "
                f"lower than the {params.min_step_mm:g} mm a finger feels; "
                "make the layers differ more",
                s.at_mm,
                value=round(s.step_mm, 4),
                limit=params.min_step_mm,
            )
            for s in steps
        ]

    if params.feature_level != "off":
        level = params.feature_level
        thin = rr.thin_features(
            z, p, min_feature_mm=params.min_feature_mm, height_mm=params.feature_height_mm
        )
        measured["thin_features"] = float(len(thin))
        rules.append(Rule("thin-feature", params.min_feature_mm, "mm", level))
        found += [
            Violation(
                "thin-feature",
                level,
                f"a raised feature {b.value:.1f} mm wide ({b.area_mm2:.1f} mm²) is narrower than the "
                f"{params.min_feature_mm:g} mm the nozzle or tool forms; widen it or leave it out",
                b.at_mm,
                value=round(b.value, 4),
                limit=params.min_feature_mm,
            )
            for b in thin
        ]

    if params.wall_level != "off":
        level = params.wall_level
        walls = rr.steep_walls(z, p, wall_deg=params.wall_deg, max_wall_mm=params.max_wall_mm)
        rules.append(Rule("wall-height", params.max_wall_mm, "mm", level))
        found += [
            Violation(
                "wall-height",
                level,
                f"a wall steeper than {params.wall_deg:g}° rises {b.value:.1f} mm, more than "
                f"{params.max_wall_mm:g} mm; lower the step or let it slope",
                b.at_mm,
                value=round(b.value, 4),
                limit=params.max_wall_mm,
            )
            for b in walls
        ]

    if params.depth_level != "off":
        level = params.depth_level
        rules.append(Rule("relief-depth", params.max_relief_mm, "mm", level))
        at = rr.highest_at(z, p)
        if relief > params.max_relief_mm:
            found.append(
                Violation(
                    "relief-depth",
                    level,
                    f"the relief rises {relief:.2f} mm above its base, more than {params.max_relief_mm:g} mm",
                    at,
                    value=round(relief, 4),
                    limit=params.max_relief_mm,
                )
            )
        elif relief < params.min_relief_mm:
            found.append(
                Violation(
                    "relief-depth",
                    level,
                    f"the relief rises only {relief:.2f} mm above its base, "
                    f"less than {params.min_relief_mm:g} mm",
                    at,
                    value=round(relief, 4),
                    limit=params.min_relief_mm,
                )
            )

    if params.bed_level != "off":
        level = params.bed_level
        bed = (params.bed_x_mm, params.bed_y_mm, params.bed_z_mm)
        rules.append(Rule("bed-size", max(bed), "mm", level))
        if not rr.fits_bed((width, depth, top), bed):
            found.append(
                Violation(
                    "bed-size",
                    level,
                    f"the solid, {width:.1f} x {depth:.1f} x {top:.1f} mm, does not fit the "
                    f"{bed[0]:g} x {bed[1]:g} x {bed[2]:g} mm bed; print it in parts or scale it",
                    (round(width, 3), round(depth, 3)),
                    value=round(max(width, depth), 4),
                    limit=max(bed[:2]),
                )
            )
    return Result("relief", tuple(rules), tuple(found), measured)


def hillshade_grey(surface: ReliefSurface, drc_px: int) -> tuple[Any, float]:
    """The surface hillshaded (as ``shade`` draws it), (H, W) uint8, shrunk by a whole factor
    to at most ``drc_px`` on its long side, and its mm per pixel."""
    import math

    import numpy as np

    from tactilemake.stages.hillshade import hillshade

    image = np.round(30 + 225 * hillshade(surface.z_mm, surface.pixel_mm)).astype(np.uint8)
    f = max(1, math.ceil(max(image.shape) / drc_px))
    if f > 1:
        rows, cols = (image.shape[0] // f) * f, (image.shape[1] // f) * f
        image = (
            image[:rows, :cols].reshape(rows // f, f, cols // f, f).mean(axis=(1, 3)).round().astype(np.uint8)
        )
    return image, surface.pixel_mm * f


def run(ctx: TaskContext, params: Params, surface: ReliefSurface) -> None:
    from tactilemake.tasks.drc_common import finish

    result = check_relief(params, surface)
    grey, mm_per_px = hillshade_grey(surface, params.drc_px)
    finish(ctx, result, grey, mm_per_px)
