"""Writer ``drc-cnc``: the design-rule check of a CNC job against its target relief.

Rules (docs/design-rules-solid.md): concave places tighter than the finishing ball (material the
tools cannot reach, beyond the fillet a ball leaves at the foot of any wall), cuts deeper than a
tool's flutes, the stock against the relief, and the finishing stepover's scallops. Writes
``drc-cnc.json`` and ``drc-cnc.png`` (the violations on a hillshade of the target surface) through
:func:`tactilemake.tasks.drc_common.finish`.
"""

from __future__ import annotations

from typing import Annotated, Any

from tactilemake.core.surface import ReliefSurface
from tactilemake.core.toolpath import Toolpaths
from tactilemake.speclang.model import PositiveCount, PositiveMM, StageParams, at_most
from tactilemake.tasks.base import TaskContext, identity_values
from tactilemake.tasks.drc_common import targets
from tactilemake.tasks.drc_relief import RuleLevel

NAME = "drc-cnc"
DOC = "design-rule check of a CNC job: unreachable concave places, flute length, stock -> JSON + PNG"
READS = (ReliefSurface, Toolpaths)
TARGETS = targets(NAME)


class Params(StageParams):
    #: concave-radius: material the finishing tools leave above the target, beyond the fillet of
    #: their smallest ball, higher than concave_height_mm over at least concave_area_mm2.
    concave_level: RuleLevel = "warning"
    concave_height_mm: Annotated[PositiveMM, at_most(10.0)] = 0.25
    concave_area_mm2: PositiveMM = 1.0
    #: flute-length: a cut deeper below the stock top than the tool's flute_mm.
    flute_level: RuleLevel = "error"
    #: stock: the block holds the relief, and rapids clear it.
    stock_level: RuleLevel = "error"
    #: scallop: the cusp a finishing ball leaves between its raster lines on a flat floor.
    scallop_level: RuleLevel = "warning"
    max_scallop_mm: PositiveMM = 0.05
    #: Long side of drc-cnc.png.
    drc_px: Annotated[PositiveCount, at_most(20000)] = 2000


values = identity_values


def _tool(meta: dict[str, Any]) -> Any:
    from tactilemake.tasks.cam import ToolParams, make_tool

    return make_tool(meta["name"], ToolParams.model_validate({k: v for k, v in meta.items() if k != "name"}))


def check_cnc(params: Params, surface: ReliefSurface, paths: Toolpaths) -> Any:
    """The :class:`~tactilemake.core.drc.Result` of every rule not turned off."""
    import math

    import numpy as np

    from tactilemake.core.drc import Result, Rule, Violation
    from tactilemake.stages import cnc_rules as cr

    z, p = surface.z_mm.astype(np.float64), surface.pixel_mm
    width, depth = surface.size_mm
    x_len, y_len, top = paths.stock_mm
    rules: list[Rule] = []
    found: list[Violation] = []
    measured: dict[str, float] = {"stock_top_mm": top, "relief_top_mm": float(z.max())}

    def picture(x: float, y: float) -> tuple[float, float]:  # ReliefSurface frame -> picture frame
        return (round(x, 3), round(depth - y, 3))

    if params.stock_level != "off":
        level = params.stock_level
        rules.append(Rule("stock", top, "mm", level))
        problems = []
        if x_len < width - 1e-6 or y_len < depth - 1e-6:
            problems.append(
                f"the stock, {x_len:.1f} x {y_len:.1f} mm, is smaller than the relief, "
                f"{width:.1f} x {depth:.1f} mm"
            )
        if top < float(z.max()) - 1e-6:
            problems.append(
                f"the stock, {top:.3f} mm high, is lower than the relief's {float(z.max()):.3f} mm"
            )
        if paths.safe_z_mm <= top:
            problems.append(f"rapids at {paths.safe_z_mm:.3f} mm do not clear the stock top at {top:.3f} mm")
        found += [Violation("stock", level, text, (0.0, 0.0), value=top) for text in problems]

    finishing = []
    for k, meta in enumerate(paths.passes):
        tool = _tool(meta["tool"])
        pts, moves = paths.pass_points(k)
        cut, i = cr.deepest_cut(pts, moves, top)
        key = f"deepest_cut_{meta['name']}_mm"
        measured[key] = max(measured.get(key, 0.0), cut)
        if params.flute_level != "off" and cut > tool.flute_mm + 1e-9:
            found.append(
                Violation(
                    "flute-length",
                    params.flute_level,
                    f"the {meta['name']} pass cuts {cut:.2f} mm below the stock top with {tool.name!r}, "
                    f"deeper than its {tool.flute_mm:g} mm flutes; use a tool with longer flutes or a "
                    "shallower relief",
                    picture(float(pts[i, 0]), float(pts[i, 1])),
                    value=round(cut, 4),
                    limit=tool.flute_mm,
                    where=meta["name"],
                )
            )
        if tool.shape != "flat":
            finishing.append(tool)
            # the raster lines lie a whole number of samples apart (toolpaths._step_px)
            stepover = max(1, math.floor(tool.stepover_mm / p + 1e-9)) * p
            cusp = cr.scallop_mm(tool, stepover)
            measured[f"scallop_{tool.name}_mm"] = cusp
            if params.scallop_level != "off" and cusp > params.max_scallop_mm:
                found.append(
                    Violation(
                        "scallop",
                        params.scallop_level,
                        f"{tool.name!r} leaves cusps {cusp:.3f} mm high between raster lines {stepover:g} mm "
                        f"apart, more than {params.max_scallop_mm:g} mm; lower its stepover_mm",
                        (0.0, 0.0),
                        value=round(cusp, 4),
                        limit=params.max_scallop_mm,
                        where=meta["name"],
                    )
                )
    if params.flute_level != "off":
        rules.insert(
            0,
            Rule(
                "flute-length", min(_tool(m["tool"]).flute_mm for m in paths.passes), "mm", params.flute_level
            ),
        )
    if params.scallop_level != "off":
        rules.append(Rule("scallop", params.max_scallop_mm, "mm", params.scallop_level))

    if params.concave_level != "off" and finishing:
        level = params.concave_level
        carved = np.full(z.shape, top)
        for tool in dict.fromkeys(finishing):
            clear = paths.clear[paths.clear_tools.index(tool.name), 0]
            np.minimum(carved, cr.reach(clear, p, tool), out=carved)
        fillet = min(t.ball_mm for t in finishing)
        found_here, left = cr.residues(
            z, carved, p, tolerance_mm=fillet + params.concave_height_mm, min_area_mm2=params.concave_area_mm2
        )
        measured["left_max_mm"] = float(left.max())
        measured["left_p99_mm"] = float(np.percentile(left, 99))
        rules.append(Rule("concave-radius", params.concave_height_mm, "mm", level))
        ball = min(finishing, key=lambda t: t.ball_mm)
        found += [
            Violation(
                "concave-radius",
                level,
                f"a concave place tighter than the {ball.ball_mm:g} mm radius of {ball.name!r}: "
                f"the tools leave "
                f"{r.depth_mm:.2f} mm of material over {r.area_mm2:.1f} mm²; finish with a smaller ball or "
                "widen the place",
                r.at_mm,
                value=round(r.depth_mm, 4),
                limit=round(fillet + params.concave_height_mm, 4),
            )
            for r in found_here
        ]
    return Result("cnc", tuple(rules), tuple(found), measured)


def run(ctx: TaskContext, params: Params, surface: ReliefSurface, paths: Toolpaths) -> None:
    from tactilemake.tasks.drc_common import finish
    from tactilemake.tasks.drc_relief import hillshade_grey

    result = check_cnc(params, surface, paths)
    grey, mm_per_px = hillshade_grey(surface, params.drc_px)
    finish(ctx, result, grey, mm_per_px)
