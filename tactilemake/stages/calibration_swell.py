"""The swell-paper calibration sheet: line widths, gaps, dot lines, braille dot sizes and the
project's area textures at a few spacings, each sample labelled in print and braille.

Two pages at true mm scale (black swells): page 1 holds rows a-d (lines, gaps, dot lines,
braille), page 2 rows e-i (one texture a row at four spacings). The layout is 180 mm wide,
centred on the page, so A4, A3 and braille paper carry the same samples at the same sizes;
a 100 mm scale bar on each page shows whether the printer scaled the page.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.stages.braille_label import SWELL, braille_dots
from tactilemake.stages.calibration_common import (
    Row,
    Sample,
    braille_of,
    fmt_mm,
    print_strokes,
    stroke_shapes,
)
from tactilemake.stages.swell_page import PAGES
from tactilemake.stages.textures import TEXTURES, texture_in

#: The sample values, mm.
LINE_WIDTHS_MM = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0)
GAPS_MM = (1.0, 1.5, 2.0, 2.5, 3.0, 3.175, 4.0, 5.0)  # 3.175 = 1/8 inch, BANA's least gap
GAP_LINE_MM = 1.0  # width of the two lines a gap sample lies between
DOT_LINES_MM = ((1.0, 2.0), (1.0, 3.0), (1.5, 2.5), (1.5, 3.5), (2.0, 3.0), (2.0, 4.0))  # (diameter, pitch)
BRAILLE_BASES_MM = (1.2, 1.44, 1.6, 1.8)
BRAILLE_PITCHES_MM = (2.3, 2.4, 2.5, 2.6)
BRAILLE_SAMPLE = "\u283f\u281b\u282d"  # a full cell, g and x: every dot place, and dots apart
SAMPLE_TEXTURES = ("dots", "lines_45", "grid", "basket", "waves")  # bana-views' five
TEXTURE_SCALES = (0.75, 1.0, 1.25, 1.5)  # of each texture's own pitch
TEXTURE_SQUARE_MM = 25.0

WIDTH_MM = 180.0  # the layout's width, centred on the page
TOP_MM = 15.0
LABEL_MM = 2.5  # cap height of the printed numbers
LABEL_STROKE_MM = 0.5  # their stroke width (raised, so >= 0.5 mm)
SCALE_BAR_MM = 100.0
HEADING_MM = 2.8


@dataclass
class SwellPage:
    """One page: raised shapes (id, shapely geometry in page mm) and print text for the helper."""

    page_mm: tuple[float, float]
    shapes: list[tuple[str, Any]] = field(default_factory=list)
    texts: list[tuple[float, float, float, str]] = field(default_factory=list)


@dataclass
class SwellSheet:
    pages: list[SwellPage]
    rows: list[Row]


class _Layout:
    """Places rows down a page: a heading, the row letter in braille, samples in equal slots."""

    def __init__(self, page: SwellPage, title: str) -> None:
        self.page = page
        self.x0 = round((page.page_mm[0] - WIDTH_MM) / 2, 1)  # on the 0.1 mm grid of the samples
        self.y = TOP_MM
        page.texts.append((self.x0, self.y + 4.0, 4.0, title))
        # Scale bar: two 5 mm ticks whose outer edges are SCALE_BAR_MM apart, joined by a bar.
        import shapely

        y = self.y + 8.0
        bar = shapely.union_all(
            [
                shapely.box(self.x0, y, self.x0 + 1.0, y + 5.0),
                shapely.box(self.x0 + SCALE_BAR_MM - 1.0, y, self.x0 + SCALE_BAR_MM, y + 5.0),
                shapely.box(self.x0, y + 2.0, self.x0 + SCALE_BAR_MM, y + 3.0),
            ]
        )
        page.shapes.append(("scale-100mm", bar))
        page.texts.append(
            (self.x0 + SCALE_BAR_MM + 4.0, y + 4.0, HEADING_MM, "100 mm: the page is printed at true scale")
        )
        self.y += 18.0

    def row(
        self, row: Row, count: int, height_mm: float, per_line: int | None = None
    ) -> list[tuple[float, float]]:
        """Slots for ``count`` samples ``height_mm`` high: their (centre x, top y). Sets the
        heading, row letter and every sample's print and braille number; advances down the page."""
        per_line = per_line or count
        self.page.texts.append((self.x0, self.y + HEADING_MM, HEADING_MM, f"{row.letter}   {row.title}"))
        self.page.shapes.append((f"row-{row.letter}", braille_dots(row.letter, self.x0, self.y + 6.0)))
        slot = (WIDTH_MM - 14.0) / per_line
        out = []
        y = self.y + 6.0
        for k in range(count):
            if k and k % per_line == 0:
                y += height_mm + 17.0
            # on a 0.1 mm grid, so that widths are exact in the file's 3 decimals
            cx = round(self.x0 + round(14.0 + (k % per_line + 0.5) * slot, 1), 1)
            out.append((cx, y))
            number = str(k + 1)
            cells = braille_of(number)
            bw = SWELL.size([cells])[0]
            self.page.shapes.append(
                (f"{row.letter}{number}-braille", braille_dots(number, cx - bw / 2, y + height_mm + 7.0))
            )
        self.y = y + height_mm + 19.0
        return out

    def label(self, row: Row, number: int, value: str, cx: float, top: float, height_mm: float) -> None:
        """The printed value under a sample (raised strokes of the engraving font)."""
        strokes = print_strokes(value, (cx, top + height_mm + 2.0 + LABEL_MM / 2), LABEL_MM)
        self.page.shapes.append((f"{row.letter}{number}-print", stroke_shapes(strokes, LABEL_STROKE_MM)))


def swell_sheet(page: str = "a4") -> SwellSheet:
    """The two calibration pages on ``page`` (a4, a3 or braille), and their rows."""
    import shapely

    if page not in PAGES:
        raise ValueError(f"unknown page {page!r} (known: {', '.join(PAGES)})")
    size = PAGES[page]
    first, second = SwellPage(size), SwellPage(size)
    rows: list[Row] = []

    lay = _Layout(first, "tactilemake calibration, swell paper: page 1 of 2")
    h = 15.0
    lines = Row(
        "a",
        "Line widths, mm",
        "the narrowest line that swells to a line you can follow with a fingertip; check widths "
        "with a loupe or calipers (the drawn width is the value)",
        "`outline-paper.line_mm`, `pattern-paper.line_mm`, `line-drawing.outline_mm`, "
        "`line-drawing.line_mm`, `bana-views.outline_mm`",
    )
    for k, ((cx, top), w) in enumerate(
        zip(lay.row(lines, len(LINE_WIDTHS_MM), h), LINE_WIDTHS_MM, strict=True)
    ):
        box = (cx - w / 2, top, cx + w / 2, top + h)
        first.shapes.append((f"a{k + 1}", shapely.box(*box)))
        lines.samples.append(Sample(k + 1, f"{fmt_mm(w)} mm", box))
        lay.label(lines, k + 1, fmt_mm(w), cx, top, h)
    rows.append(lines)

    gaps = Row(
        "b",
        "Gaps between two 1 mm lines, mm (6 = 1/8 inch)",
        "the smallest gap still felt as two lines after swelling (BANA: at least 1/8 inch, "
        "3.175 mm; 3 mm preferred)",
        "`pattern-paper.gap_mm`, `line-drawing.gap_mm`, `line-drawing.texture_gap_mm`, "
        "`bana-views.gap_mm`, `bana-views.texture_clearance_mm`",
    )
    for k, ((cx, top), g) in enumerate(zip(lay.row(gaps, len(GAPS_MM), h), GAPS_MM, strict=True)):
        x = round(cx - g / 2, 2)  # the gap's left edge; x + g then has the file's 3 decimals
        a = shapely.box(x - GAP_LINE_MM, top, x, top + h)
        b = shapely.box(x + g, top, x + g + GAP_LINE_MM, top + h)
        first.shapes.append((f"b{k + 1}", shapely.union_all([a, b])))
        gaps.samples.append(Sample(k + 1, f"{fmt_mm(g)} mm", (x, top, x + g, top + h)))
        lay.label(gaps, k + 1, fmt_mm(g), cx, top, h)
    rows.append(gaps)

    dots = Row(
        "c",
        "Dot lines: dot diameter - pitch, mm",
        "the dot lines still felt as separate dots, and those that read as one dotted line",
        "the `dots` texture's element size and spacing (stages/textures.py; recipes name it in "
        "`bana-views.textures`)",
    )
    for k, ((cx, top), (d, p)) in enumerate(
        zip(lay.row(dots, len(DOT_LINES_MM), h), DOT_LINES_MM, strict=True)
    ):
        n = int(h // p)
        ys = [top + d / 2 + j * p for j in range(n) if top + d / 2 + j * p + d / 2 <= top + h + 1e-9]
        discs = shapely.buffer(shapely.points([(cx, y) for y in ys]), d / 2, quad_segs=16)
        first.shapes.append((f"c{k + 1}", shapely.multipolygons(discs)))
        value = f"{fmt_mm(d)}-{fmt_mm(p)}"
        dots.samples.append(
            Sample(
                k + 1, f"{fmt_mm(d)} mm dots, {fmt_mm(p)} mm apart", (cx - d / 2, top, cx + d / 2, top + h)
            )
        )
        lay.label(dots, k + 1, value, cx, top, h)
    rows.append(dots)

    braille = Row(
        "d",
        "Braille: dot base - dot pitch, mm",
        "the cells that read cleanly (BANA: base 1.44 mm, pitch 2.34-2.54 mm); measure a swollen "
        "dot's diameter with a loupe",
        "the swell-paper braille cells (stages/braille_label.py `SWELL`: base 1.5 mm, pitch 2.5 mm)",
    )
    combos = [(b, p) for b in BRAILLE_BASES_MM for p in BRAILLE_PITCHES_MM]
    bh = 7.0
    for k, ((cx, top), (b, p)) in enumerate(
        zip(lay.row(braille, len(combos), bh, per_line=8), combos, strict=True)
    ):
        cells = Cells(dot_base_mm=b, dot_pitch_mm=p)
        w, hh = cells.size([BRAILLE_SAMPLE])
        centres = dot_centres([BRAILLE_SAMPLE], cx - w / 2, top, cells)
        discs = shapely.buffer(shapely.points(centres), b / 2, quad_segs=16)
        first.shapes.append((f"d{k + 1}", shapely.multipolygons(discs)))
        braille.samples.append(
            Sample(
                k + 1, f"base {fmt_mm(b)} mm, pitch {fmt_mm(p)} mm", (cx - w / 2, top, cx + w / 2, top + hh)
            )
        )
        lay.label(braille, k + 1, f"{fmt_mm(b)}-{fmt_mm(p)}", cx, top, bh)
    rows.append(braille)

    lay = _Layout(second, "tactilemake calibration, swell paper: page 2 of 2 (area textures)")
    s = TEXTURE_SQUARE_MM
    for letter, name in zip("efghi", SAMPLE_TEXTURES, strict=True):
        base = TEXTURES[name]
        row = Row(
            letter,
            f"Texture {name} ({base.doc}): pitch, mm",
            "the closest spacing still felt as this texture and told apart from the others",
            f"`bana-views.textures`, `textures.max_textures`, `pattern-paper.min_width_mm` (the "
            f"`{name}` texture's pitch in stages/textures.py)",
        )
        for k, (cx, top) in enumerate(lay.row(row, len(TEXTURE_SCALES), s)):
            tex = dataclasses.replace(base, pitch_mm=base.pitch_mm * TEXTURE_SCALES[k])
            box = (cx - s / 2, top, cx + s / 2, top + s)
            second.shapes.append((f"{letter}{k + 1}", texture_in(tex, shapely.box(*box))))
            row.samples.append(
                Sample(k + 1, f"pitch {fmt_mm(tex.pitch_mm)} mm, gap {fmt_mm(tex.gap_mm)} mm", box)
            )
            lay.label(row, k + 1, fmt_mm(tex.pitch_mm), cx, top, s)
        rows.append(row)
    return SwellSheet([first, second], rows)
