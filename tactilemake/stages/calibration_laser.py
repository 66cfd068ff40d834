"""The laser calibration sheet: kerf squares and a slot comb, the smallest pieces and features
that survive the cut, engraved number sizes, and braille label tags whose dots are left raised
by engraving the tag's face around them.

A :class:`~tactilemake.core.artifacts.SheetDrawing` of one 240 x 100 mm sheet, every path named
by its sample (``a2``, ``f3``), so that the project's cutting-file writers (SVG and DXF,
:mod:`tactilemake.io.sheets`) write it as they write a nested sheet: red hairline cuts, blue
engraving, engraving first. Lengths mm, (x, y) y down from the sheet's top-left corner.

Rows:

- a: squares 10, 20 and 30 mm (cut on the line): a square measures its size less one kerf;
- b: a comb with slots the sheet's thickness -0.3 to +0.3 mm wide: which slot holds a strip of
  the same sheet snugly;
- c: square pieces 1-5 mm: the smallest that comes out whole;
- d: fingers 0.5-3 mm wide on a bar: the narrowest that survives;
- e: the number 38 engraved 2-6 mm high, inside a piece;
- f: braille tags, dot base 1.2-1.8 mm: the face engraved by lines ``hatch_mm`` apart, the dots
  left standing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifacts import Placement, Sheet, SheetDrawing
from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.stages.calibration_common import Row, Sample, fmt_mm, print_strokes, print_width

SHEET_MM = (240.0, 100.0)
MARGIN_MM = 8.0
LEFT_MM = 16.0  # the column of row letters
KERF_SQUARES_MM = (10.0, 20.0, 30.0)
SLOT_OFFSETS_MM = (-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3)  # slot width = thickness + this
SLOT_DEPTH_MM = 10.0
SLOT_PITCH_MM = 14.0
COMB_HEIGHT_MM = 20.0
PIECES_MM = (1.0, 1.5, 2.0, 3.0, 4.0, 5.0)
FINGERS_MM = (0.5, 0.75, 1.0, 1.5, 2.0, 3.0)
FINGER_LENGTH_MM = 8.0
FINGER_PITCH_MM = 14.0
TEXT_HEIGHTS_MM = (2.0, 3.0, 4.0, 5.0, 6.0)
TEXT_SAMPLE = "38"
TAG_BASES_MM = (1.2, 1.44, 1.6, 1.8)
BRAILLE_SAMPLE = "\u283f\u281b\u282d"  # a full cell, g and x
LABEL_MM = 3.0  # height of the engraved values
ROW_LETTER_MM = 5.0


@dataclass
class LaserSheet:
    drawing: SheetDrawing
    rows: list[Row]
    thickness_mm: float
    hatch_mm: float


def _square(x: float, y: float, w: float, h: float | None = None) -> np.ndarray:
    """A closed ring (not repeating its first point), clockwise on screen from the top-left."""
    h = w if h is None else h
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=np.float64)


def hatch(region: Any, spacing_mm: float) -> list[np.ndarray]:
    """Engraving lines filling ``region``: horizontal, ``spacing_mm`` apart, each split where the
    region has a hole (so a raster engraving leaves the holes standing), alternating direction."""
    import shapely

    x0, y0, x1, y1 = region.bounds
    out: list[np.ndarray] = []
    n = int(np.floor((y1 - y0) / spacing_mm + 1e-9))
    for k in range(n):
        y = round(y0 + (k + 0.5) * spacing_mm, 3)
        cut = region.intersection(shapely.LineString([(x0 - 1, y), (x1 + 1, y)]))
        parts = [np.asarray(p.coords) for p in shapely.get_parts(cut) if p.geom_type == "LineString"]
        parts.sort(key=lambda p: float(p[:, 0].min()))
        if k % 2:
            parts = [p[::-1] for p in parts[::-1]]
        out += parts
    return out


def laser_sheet(thickness_mm: float = 1.0, hatch_mm: float = 0.2) -> LaserSheet:
    """The calibration sheet for a material ``thickness_mm`` thick; braille faces are engraved by
    lines ``hatch_mm`` apart (the engraving stroke width)."""
    import shapely

    cuts: list[tuple[np.ndarray, bool]] = []
    cut_ids: list[str] = []
    engravings: list[np.ndarray] = []
    engraving_ids: list[str] = []
    pieces: list[tuple[str, Any]] = []  # (id, polygon) for the placements and utilisation
    rows: list[Row] = []

    def cut(ident: str, ring: np.ndarray) -> None:
        cuts.append((np.round(ring, 3), True))
        cut_ids.append(ident)
        pieces.append((ident, shapely.Polygon(ring)))

    def engrave(ident: str, lines: list) -> None:
        for line in lines:
            engravings.append(np.round(np.asarray(line, dtype=np.float64), 3))
            engraving_ids.append(ident)

    def text(ident: str, value: str, centre: tuple[float, float], height: float) -> None:
        engrave(ident, print_strokes(value, centre, height))

    y = MARGIN_MM

    def row_letter(letter: str, top: float) -> None:
        text(f"row-{letter}", letter, (MARGIN_MM + 2.0, top + ROW_LETTER_MM / 2), ROW_LETTER_MM)

    # a: kerf squares, their size engraved inside
    kerf = Row(
        "a",
        "Kerf squares: side as drawn, mm",
        "each square's side with calipers: these paths are cut on the line, so the kerf is the "
        "drawn side minus the measured one; set `nest.kerf_mm` to it, and `nest.offset_kerf: true` "
        "cuts half of it outside every outline so that pieces keep their drawn size",
        "`nest.kerf_mm`, `nest.offset_kerf`",
    )
    row_letter("a", y)
    x = LEFT_MM
    for k, side in enumerate(KERF_SQUARES_MM):
        ident = f"a{k + 1}"
        text(ident, fmt_mm(side), (x + side / 2, y + side / 2), min(LABEL_MM, side / 3))
        cut(ident, _square(x, y, side))
        kerf.samples.append(Sample(k + 1, f"{fmt_mm(side)} mm", (x, y, x + side, y + side)))
        x += side + 8.0
    rows.append(kerf)

    # b: the slot comb, right of the squares
    comb = Row(
        "b",
        f"Slot comb: slot width, mm (sheet {fmt_mm(thickness_mm)} mm thick)",
        "push a strip of the same sheet into each slot: the narrowest it enters without force "
        "is the fit (the slot's cut width is its drawn width plus one kerf)",
        "`nest.kerf_mm` (a slot that fits when drawn `t - kerf` wide confirms the kerf), `layers.layer_mm`",
    )
    cx0 = x + 6.0
    text("row-b", "b", (cx0 - 4.0, y + ROW_LETTER_MM / 2), ROW_LETTER_MM)
    width = SLOT_PITCH_MM * len(SLOT_OFFSETS_MM)
    ring = [(cx0, y + COMB_HEIGHT_MM), (cx0, y)]
    for k, off in enumerate(SLOT_OFFSETS_MM):
        w = round(thickness_mm + off, 3)
        sx = round(cx0 + (k + 0.5) * SLOT_PITCH_MM - w / 2, 3)
        ring += [(sx, y), (sx, y + SLOT_DEPTH_MM), (sx + w, y + SLOT_DEPTH_MM), (sx + w, y)]
        text("b", fmt_mm(w), (sx + w / 2, y + SLOT_DEPTH_MM + 2.5 + LABEL_MM / 2), LABEL_MM * 0.8)
        comb.samples.append(Sample(k + 1, f"{fmt_mm(w)} mm", (sx, y, sx + w, y + SLOT_DEPTH_MM)))
    ring += [(cx0 + width, y), (cx0 + width, y + COMB_HEIGHT_MM)]
    cut("b", np.asarray(ring, dtype=np.float64))
    rows.append(comb)
    y += max(KERF_SQUARES_MM) + 10.0

    # c: small pieces, their sizes engraved on a strip below them
    small = Row(
        "c",
        "Smallest pieces: side, mm",
        "which squares come out whole (not burnt, not lost under the grid); smaller parts of "
        "pieces are cut off by the layers stage",
        "`layers.min_feature_mm`, `areas.merge_below_mm2` (areas smaller than a piece that "
        "survives join their neighbour)",
    )
    row_letter("c", y)
    x = LEFT_MM
    for k, side in enumerate(PIECES_MM):
        ident = f"c{k + 1}"
        top = y + (5.0 - side) / 2
        cut(ident, _square(x, top, side))
        small.samples.append(Sample(k + 1, f"{fmt_mm(side)} mm", (x, top, x + side, top + side)))
        # the size is engraved on the frame strip below (a 1 mm piece has no room for it)
        x += 16.0
    strip_top = y + 7.0
    frame = _square(LEFT_MM - 2.0, strip_top, 16.0 * len(PIECES_MM), 7.0)
    for k, side in enumerate(PIECES_MM):
        text("c", fmt_mm(side), (LEFT_MM + 16.0 * k + 2.5, strip_top + 3.5), LABEL_MM)
    cut("c", frame)
    rows.append(small)

    # d: fingers on a bar, right of the small pieces
    fingers = Row(
        "d",
        "Thinnest features: finger width, mm",
        "the narrowest finger that survives the cut whole and stiff",
        "`layers.min_feature_mm` (parts of pieces narrower than it are cut off)",
    )
    fx0 = LEFT_MM + 16.0 * len(PIECES_MM) + 14.0
    text("row-d", "d", (fx0 - 6.0, y + ROW_LETTER_MM / 2), ROW_LETTER_MM)
    bar_top = y + FINGER_LENGTH_MM
    bar_w = FINGER_PITCH_MM * len(FINGERS_MM)
    ring = [(fx0, bar_top + 7.0), (fx0, bar_top)]
    for k, w in enumerate(FINGERS_MM):
        sx = round(fx0 + (k + 0.5) * FINGER_PITCH_MM - w / 2, 3)
        ring += [(sx, bar_top), (sx, y), (sx + w, y), (sx + w, bar_top)]
        text("d", fmt_mm(w), (sx + w / 2, bar_top + 3.5), LABEL_MM * 0.8)
        fingers.samples.append(Sample(k + 1, f"{fmt_mm(w)} mm", (sx, y, sx + w, bar_top)))
    ring += [(fx0 + bar_w, bar_top), (fx0 + bar_w, bar_top + 7.0)]
    cut("d", np.asarray(ring, dtype=np.float64))
    rows.append(fingers)
    y = bar_top + 7.0 + 10.0

    # e: engraved number sizes on one piece
    texts = Row(
        "e",
        "Engraved numbers: cap height, mm",
        "the smallest number that stays legible (strokes not merged) at your engraving settings",
        "`layers.label_mm` (piece numbers), `sheets.engrave_stroke_mm`",
    )
    row_letter("e", y)
    x = LEFT_MM + 3.0
    for k, h in enumerate(TEXT_HEIGHTS_MM):
        w = print_width(TEXT_SAMPLE, h)
        text("e", TEXT_SAMPLE, (x + w / 2, y + 4.0 + 3.0), h)
        text("e", fmt_mm(h), (x + w / 2, y + 14.0), LABEL_MM * 0.8)
        texts.samples.append(Sample(k + 1, f"{fmt_mm(h)} mm", (x, y + 7.0 - h / 2, x + w, y + 7.0 + h / 2)))
        x += w + 10.0
    cut("e", _square(LEFT_MM, y, x - LEFT_MM, 18.0))
    rows.append(texts)

    # f: braille tags, right of the numbers
    tags = Row(
        "f",
        "Braille tags, raised by engraving around the dots: dot base, mm",
        "engrave with the depth you want the dots to stand (0.48 mm per BANA), then read each "
        "tag; measure a dot's base and height",
        "the laser's engraving depth (power and speed, set on the machine), `sheets.engrave_stroke_mm` "
        "(the hatch spacing), and the dot base of label tags",
    )
    tx = x + 12.0
    text("row-f", "f", (tx - 6.0, y + ROW_LETTER_MM / 2), ROW_LETTER_MM)
    for k, base in enumerate(TAG_BASES_MM):
        cells = Cells(dot_base_mm=base)
        bw, bh = cells.size([BRAILLE_SAMPLE])
        face = shapely.box(tx + 2.0, y + 2.0, tx + 2.0 + bw + 3.0, y + 2.0 + bh + 3.0)
        centres = dot_centres([BRAILLE_SAMPLE], tx + 3.5, y + 3.5, cells)
        discs = shapely.buffer(shapely.points(centres), base / 2, quad_segs=16)
        ident = f"f{k + 1}"
        engrave(ident, hatch(face.difference(shapely.union_all(discs)), hatch_mm))
        tw = bw + 7.0
        text(ident, fmt_mm(base), (tx + tw / 2, y + bh + 5.0 + 2.0 + LABEL_MM / 2), LABEL_MM * 0.8)
        cut(ident, _square(tx, y, tw, bh + 7.0 + LABEL_MM + 2.0))
        tags.samples.append(
            Sample(k + 1, f"dot base {fmt_mm(base)} mm", (tx + 3.5, y + 3.5, tx + 3.5 + bw, y + 3.5 + bh))
        )
        tx += tw + 4.0
    rows.append(tags)

    reach = np.vstack([ring for ring, _ in cuts]).max(axis=0)
    if reach[0] > SHEET_MM[0] - MARGIN_MM or reach[1] > SHEET_MM[1] - MARGIN_MM:
        raise ValueError("the laser calibration sheet's samples run past its margin")  # a layout bug
    area = sum(p.area for _, p in pieces)
    sheet = Sheet(
        index=0,
        width_mm=SHEET_MM[0],
        height_mm=SHEET_MM[1],
        placements=tuple(Placement(pid, 0, 0.0, 0.0, 0.0) for pid in dict.fromkeys(pid for pid, _ in pieces)),
        utilisation=area / (SHEET_MM[0] * SHEET_MM[1]),
        oversized=False,
    )
    drawing = SheetDrawing(sheet, tuple(cuts), tuple(engravings), tuple(cut_ids), tuple(engraving_ids))
    return LaserSheet(drawing, rows, thickness_mm, hatch_mm)
