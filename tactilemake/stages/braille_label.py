"""Braille labels as raised dots: text to UEB cells (``core.braille``), cells to dot discs at the
standard sizes of swell-paper braille (BANA: dots 1.5 mm across, 2.5 mm apart within a cell,
cells 6.2 mm apart)."""

from __future__ import annotations

from typing import Any

from tactilemake.core.braille import dots_of, translate

DOT_MM = 1.5
DOT_PITCH_MM = 2.5
CELL_PITCH_MM = 6.2
#: Height of a line of braille (three dot rows).
LINE_MM = 2 * DOT_PITCH_MM + DOT_MM

#: Dot positions in a cell, (column, row), for dots 1-6.
_PLACE = {1: (0, 0), 2: (0, 1), 3: (0, 2), 4: (1, 0), 5: (1, 1), 6: (1, 2)}


def braille_width_mm(text: str) -> float:
    """Width of ``text`` set in braille, from the first dot's left edge to the last's right edge."""
    cells = translate(text)
    return max(0, len(cells) - 1) * CELL_PITCH_MM + DOT_PITCH_MM + DOT_MM


def braille_dots(text: str, x_mm: float, y_mm: float) -> Any:
    """The raised dots of ``text`` (UEB grade 1), its top left dot's edge at (x, y), page mm, y
    down, as one shapely MultiPolygon."""
    import shapely

    r = DOT_MM / 2
    centres = []
    for k, ch in enumerate(translate(text)):
        for d in dots_of(ch):
            if d > 6:
                continue
            c, row = _PLACE[d]
            centres.append((x_mm + r + k * CELL_PITCH_MM + c * DOT_PITCH_MM, y_mm + r + row * DOT_PITCH_MM))
    if not centres:
        return shapely.MultiPolygon()
    return shapely.multipolygons(shapely.buffer(shapely.points(centres), r, quad_segs=8))
