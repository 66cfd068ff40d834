"""Braille labels as raised dots on swell paper: text to UEB cells (``core.braille``), cells to
dot discs placed by :mod:`tactilemake.stages.braille_cells` at swell paper's dot size (1.5 mm
across; 2.5 mm apart within a cell, cells 6.2 mm apart)."""

from __future__ import annotations

from typing import Any

from tactilemake.core.braille import BLANK, translate
from tactilemake.stages.braille_cells import Cells, dot_centres

#: Swell paper's braille: BANA pitches, dots a little wider than embossed ones.
SWELL = Cells(dot_base_mm=1.5)
DOT_MM = SWELL.dot_base_mm
#: Height of a line of braille (three dot rows).
LINE_MM = SWELL.size([BLANK])[1]


def braille_width_mm(text: str) -> float:
    """Width of ``text`` set in braille, from the first dot's left edge to the last's right edge."""
    return SWELL.size([translate(text) or BLANK])[0]


def braille_dots(text: str, x_mm: float, y_mm: float) -> Any:
    """The raised dots of ``text`` (UEB grade 1), its top left dot's edge at (x, y), page mm, y
    down, as one shapely MultiPolygon."""
    import shapely

    centres = dot_centres([translate(text)], x_mm, y_mm, SWELL)
    if not len(centres):
        return shapely.MultiPolygon()
    return shapely.multipolygons(shapely.buffer(shapely.points(centres), DOT_MM / 2, quad_segs=8))
