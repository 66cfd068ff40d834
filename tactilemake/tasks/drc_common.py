"""What every design-rule stage does with its result: ``<stage>.json`` (``drc-paper.json``...),
the overlay ``<stage>.png``, the warnings, and a failed task when a rule marked as an error is
broken (see tactilemake.core.drc). Files are named by the stage, so an output with a page and a
solid (the tactile outline) keeps both checks side by side."""

from __future__ import annotations

from typing import Literal

import numpy as np

from tactilemake.core.drc import Result, dumps, summary
from tactilemake.core.errors import StageError
from tactilemake.tasks.base import TaskContext

#: How a recipe marks a rule: an error fails the build, a warning is listed (``build --strict``
#: fails on it too), off skips it.
Level = Literal["error", "warning", "off"]


def targets(stage: str) -> tuple[str, str]:
    """The files a design-rule stage writes: ``<stage>.json`` and ``<stage>.png``."""
    return (f"{stage}.json", f"{stage}.png")


def finish(ctx: TaskContext, result: Result, grey: np.ndarray, mm_per_px: float) -> None:
    """Write ``<stage>.json`` and the overlay ``<stage>.png`` (``grey``: the output drawn in
    grey, (H, W) uint8 at ``mm_per_px``), warn of each warning, and fail the task if there are
    errors."""
    from tactilemake.io.png import png_bytes
    from tactilemake.stages.drc_overlay import overlay

    report, picture = targets(ctx.job.stage)
    ctx.write_text(report, dumps(result))
    image = overlay(grey, mm_per_px, result.violations)
    errors, warnings = len(result.errors), len(result.warnings)
    text = f"design-rule check ({result.medium}): {errors} errors, {warnings} warnings"
    ctx.write_bytes(picture, png_bytes(image, ctx.metadata(), description=text))
    if result.errors:
        lines = summary(Result(result.medium, result.rules, result.errors))
        raise StageError(
            ctx.job.task,
            f"{text}:\n  " + "\n  ".join(lines) + f"\n  see {picture} and {report} in " + ctx.job.out,
        )
    for line in summary(Result(result.medium, result.rules, result.warnings)):
        ctx.warn(f"design rule {line}")
    ctx.note(text)
