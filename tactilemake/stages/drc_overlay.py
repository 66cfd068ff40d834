"""The overlay of a design-rule check: each violation marked on a grey picture of the output.

Errors are drawn as a ring with a cross, warnings as a square, each with its number in the
list of the stage's JSON report, so the marks read without colour (red and orange only repeat it).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactilemake.core.drc import Violation

ERROR_RGB = (220, 30, 30)
WARNING_RGB = (230, 140, 0)


def overlay(
    grey: np.ndarray, mm_per_px: float, violations: Sequence[Violation], *, radius_px: int = 14
) -> np.ndarray:
    """(H, W, 3) uint8: ``grey`` (H, W) uint8, lightened, with a mark at each violation's
    ``at_mm`` (x right, y down; pixel = mm / ``mm_per_px``)."""
    from PIL import Image, ImageDraw

    base = (128 + np.asarray(grey, dtype=np.uint16) // 2).astype(np.uint8)
    image = Image.fromarray(np.stack([base] * 3, axis=-1))
    draw = ImageDraw.Draw(image)
    r = radius_px
    for number, v in enumerate(violations, 1):
        x, y = v.at_mm[0] / mm_per_px, v.at_mm[1] / mm_per_px
        if v.severity == "error":
            draw.ellipse((x - r, y - r, x + r, y + r), outline=ERROR_RGB, width=3)
            draw.line((x - r * 0.7, y - r * 0.7, x + r * 0.7, y + r * 0.7), fill=ERROR_RGB, width=2)
            draw.line((x - r * 0.7, y + r * 0.7, x + r * 0.7, y - r * 0.7), fill=ERROR_RGB, width=2)
            colour = ERROR_RGB
        else:
            draw.rectangle((x - r, y - r, x + r, y + r), outline=WARNING_RGB, width=3)
            colour = WARNING_RGB
        draw.text((x + r + 3, y - r), str(number), fill=colour)
    return np.asarray(image)
