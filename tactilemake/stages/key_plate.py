"""The key plate: a flat plate carrying each key and its full label in domed braille.

Each entry starts a new braille line with its key (when it has one) and a blank cell, then the
label's lines, the continuation lines indented under the first cell of the label, as a
transcriber sets a key. Lengths in mm; the plate's grid has row 0 at the far edge, as a
ReliefSurface, so the first entry is the one farthest from the reader and reads left to right.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactilemake.core.braille import BLANK
from tactilemake.stages.braille_cells import Cells, domes, dot_centres

#: The BANA cell the labels use (dot base 1.44 mm, height 0.48 mm, pitches 2.5 / 6.2 / 10 mm).
BANA = Cells()


def key_lines(entries: Sequence[tuple[str, Sequence[str]]]) -> list[str]:
    """Braille lines of the key: ``entries`` are (key braille, "" for none; label lines)."""
    lines: list[str] = []
    for key, label in entries:
        indent = len(key) + 1 if key else 0
        for i, line in enumerate(label):
            if i == 0:
                lines.append(f"{key}{BLANK}{line}" if key else line)
            else:
                lines.append(BLANK * indent + line)
    return lines


def plate_heights(
    lines: Sequence[str],
    *,
    pixel_mm: float,
    plate_mm: float,
    margin_mm: float,
    cells: Cells = BANA,
) -> np.ndarray:
    """(H, W) float32 heights, mm: a plate ``plate_mm`` thick with ``lines`` in domed braille,
    ``margin_mm`` of flat plate all round.

    Parameters
    ----------
    lines : braille lines (Unicode cells), top line first.
    pixel_mm : grid spacing, mm (0.25 or finer, or the dots are not domes).
    plate_mm : thickness of the plate under the dots, mm.
    margin_mm : flat border around the braille, mm.
    """
    if pixel_mm <= 0 or plate_mm <= 0 or margin_mm < 0:
        raise ValueError(
            f"pixel_mm and plate_mm must be positive and margin_mm not negative, got "
            f"{pixel_mm}, {plate_mm}, {margin_mm}"
        )
    width, height = cells.size(list(lines))
    # rounded first: 28.4 / 0.1 is 284.00000000000006 in floating point, and a plate 284 apart
    cols = int(np.ceil(round((width + 2 * margin_mm) / pixel_mm, 6))) + 1
    rows = int(np.ceil(round((height + 2 * margin_mm) / pixel_mm, 6))) + 1
    centres = dot_centres(list(lines), margin_mm, margin_mm, cells)
    return np.asarray(domes((rows, cols), pixel_mm, centres, cells) + np.float32(plate_mm))
