"""What every calibration sheet shares: its rows of samples, their print and braille labels, and
the ``calibration.md`` that says what to measure and which recipe field to change.

A sheet is rows of samples. A row is one property (line width, gap, step height, kerf ...) at a
series of values; its letter (a, b, c ...) is printed and set in braille at the row's left, and
each sample carries its number in the row (1, 2, 3 ...) in print and braille, and its value in
print. ``calibration.md`` lists every sample by row letter and number (``b6`` = the 3.175 mm gap).
Lengths are mm, (x, y) with y down (page coordinates), as in :mod:`tactilemake.stages.swell_page`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from tactilemake.core.braille import translate
from tactilemake.core.strokefont import ADVANCE, GRID_HEIGHT, text_strokes, text_width


@dataclass(frozen=True)
class Sample:
    """One test piece: its number in the row, its value as printed, and its box on the sheet."""

    number: int
    value: str  # printed under the sample ("0.75")
    box_mm: tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax)


@dataclass
class Row:
    """A series of samples of one property, and what a museum does with the one it prefers."""

    letter: str
    title: str  # "Line widths, mm"
    measure: str  # what to feel or measure on the sheet
    tunes: str  # the recipe fields this row tunes, as `stage.param`
    samples: list[Sample] = field(default_factory=list)

    def sample(self, number: int) -> Sample:
        return self.samples[number - 1]


def fmt_mm(value: float) -> str:
    """A length as printed on a sheet: up to 3 decimals, trailing zeros dropped (``0.25``, ``2``)."""
    s = f"{value:.3f}".rstrip("0").rstrip(".")
    return s or "0"


#: Row letters a-i for the engraving font, which holds digits only: single strokes on its grid
#: (4 wide, x-height 4, ascenders to 6, g's tail to -2).
ROW_GLYPHS: dict[str, list[list[tuple[float, float]]]] = {
    "a": [[(4, 4), (4, 0)], [(4, 3), (3, 4), (1, 4), (0, 3), (0, 1), (1, 0), (3, 0), (4, 1)]],
    "b": [[(0, 6), (0, 0)], [(0, 3), (1, 4), (3, 4), (4, 3), (4, 1), (3, 0), (1, 0), (0, 1)]],
    "c": [[(4, 3), (3, 4), (1, 4), (0, 3), (0, 1), (1, 0), (3, 0), (4, 1)]],
    "d": [[(4, 6), (4, 0)], [(4, 3), (3, 4), (1, 4), (0, 3), (0, 1), (1, 0), (3, 0), (4, 1)]],
    "e": [[(0, 2), (4, 2), (4, 3), (3, 4), (1, 4), (0, 3), (0, 1), (1, 0), (3, 0), (4, 1)]],
    "f": [[(3.5, 6), (2.5, 6), (1.5, 5), (1.5, 0)], [(0, 4), (3, 4)]],
    "g": [
        [(4, 4), (4, -1), (3, -2), (1, -2), (0, -1)],
        [(4, 3), (3, 4), (1, 4), (0, 3), (0, 1), (1, 0), (3, 0), (4, 1)],
    ],
    "h": [[(0, 6), (0, 0)], [(0, 3), (1, 4), (3, 4), (4, 3), (4, 0)]],
    "i": [[(2, 4), (2, 0)], [(2, 5.5), (2, 6)]],
}


def print_strokes(
    text: str, centre: tuple[float, float], height_mm: float
) -> list[list[tuple[float, float]]]:
    """Polylines (y down) of ``text`` centred on ``centre``, cap height ``height_mm``: digits, ``.``
    and ``-`` from the engraving font (:mod:`tactilemake.core.strokefont`), row letters a-i
    from :data:`ROW_GLYPHS`."""
    if not any(ch in ROW_GLYPHS for ch in text):
        return text_strokes(text, centre, height_mm)
    k = height_mm / GRID_HEIGHT
    x0 = centre[0] - text_width(text, height_mm) / 2
    y0 = centre[1] + height_mm / 2
    out: list[list[tuple[float, float]]] = []
    for i, ch in enumerate(text):
        x = x0 + i * ADVANCE * k
        if ch in ROW_GLYPHS:
            out += [[(x + gx * k, y0 - gy * k) for gx, gy in line] for line in ROW_GLYPHS[ch]]
        else:
            out += text_strokes(ch, (x + text_width(ch, height_mm) / 2, centre[1]), height_mm)
    return out


def print_width(text: str, height_mm: float) -> float:
    return text_width(text, height_mm)


def braille_of(text: str) -> str:
    """``text`` in UEB grade 1 braille cells (a row letter, or a sample number)."""
    return translate(text)


def stroke_shapes(strokes: Sequence[Sequence[tuple[float, float]]], width_mm: float) -> Any:
    """The engraving font's strokes as filled shapes ``width_mm`` wide (for swell paper and reliefs)."""
    import shapely

    if not strokes:
        return shapely.MultiPolygon()
    lines = [shapely.linestrings(line) for line in strokes]
    return shapely.union_all(shapely.buffer(lines, width_mm / 2, quad_segs=4))


#: How the samples are labelled, for ``calibration.md``: in print and braille (paper, relief).
LABELS_BOTH = (
    "Every row has a letter, printed and in braille at its left; every sample its number in the "
    "row in braille and its value in print. `b6` is row b, sample 6."
)


def calibration_md(
    medium: str, intro: str, rows: Sequence[Row], files: Sequence[str], labels: str = LABELS_BOTH
) -> str:
    """The sheet's instructions: what each sample is, what to measure, which recipe field to change."""
    out = [f"# Calibration sheet: {medium}", "", intro, ""]
    out += ["Files: " + ", ".join(f"`{f}`" for f in files), "", labels, ""]
    for row in rows:
        out += [
            f"## Row {row.letter}: {row.title}",
            "",
            f"Measure: {row.measure}",
            "",
            f"Tunes: {row.tunes}",
            "",
        ]
        out += ["| sample | value | where on the sheet (mm, x from left, y from top) |", "|---|---|---|"]
        for s in row.samples:
            x0, y0, x1, y1 = s.box_mm
            out.append(
                f"| {row.letter}{s.number} | {s.value} | "
                f"x {fmt_mm(x0)}-{fmt_mm(x1)}, y {fmt_mm(y0)}-{fmt_mm(y1)} |"
            )
        out.append("")
    return "\n".join(out)
