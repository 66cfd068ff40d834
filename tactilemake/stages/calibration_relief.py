"""The relief calibration plate: height steps, ridges, slopes, domed braille and print numbers
on a flat plate, as a :class:`~tactilemake.core.surface.ReliefSurface` the mesher makes a solid of.

Rows (y from the plate's far edge, as the legend shows it, x from its left edge):

- a: square pads raised 0.1-2 mm (the smallest step a finger tells apart);
- b: ridges 0.3-3 mm wide at half their height, 0.8 mm high (the outline reliefs' line);
- c: a 2 mm block rising at 15-90 degrees (how steep a wall may be);
- d: domed braille dots, dot base 1.2-1.8 mm (columns) by height 0.4-0.6 mm (sub-rows);
- e, f: print numbers 3-8 mm high, raised (e) and engraved (f) 0.6 mm.

Every sample has its value raised under it in print and its number in domed braille (BANA
cells), and every row its letter in print and braille at its left. Widths are exact on the
sample grid: a ridge of ``n`` samples at 0.1 mm is ``n`` x 0.1 mm wide at half its height (the
surface is bilinear between samples), so widths are whole numbers of samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.surface import ReliefSurface
from tactilemake.stages.braille_cells import Cells, domes, dot_centres
from tactilemake.stages.calibration_common import (
    Row,
    Sample,
    braille_of,
    fmt_mm,
    print_strokes,
    stroke_shapes,
)

PIXEL_MM = 0.1
BASE_MM = 2.0
WIDTH_MM = 150.0
MARGIN_MM = 5.0
LEFT_MM = 14.0  # the column of row letters
STEPS_MM = (0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0)
RIDGES_MM = (0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0)  # whole numbers of samples
RIDGE_HEIGHT_MM = 0.8
SLOPES_DEG = (15, 30, 45, 60, 75, 90)
SLOPE_HEIGHT_MM = 2.0
DOME_BASES_MM = (1.2, 1.44, 1.6, 1.8)
DOME_HEIGHTS_MM = (0.4, 0.48, 0.6)
BRAILLE_SAMPLE = "\u283f\u281b\u282d"  # a full cell, g and x
TEXT_HEIGHTS_MM = (3.0, 4.0, 5.0, 6.0, 8.0)
TEXT_SAMPLE = "38"
TEXT_MM = 0.6  # height of raised print, depth of engraved print
LABEL_MM = 3.0  # cap height of the printed values
SAMPLE_MM = 12.0
LABEL_CELLS = Cells()  # BANA: base 1.44 mm, height 0.48 mm


@dataclass
class ReliefPlate:
    surface: ReliefSurface
    rows: list[Row]


def _rc(x_mm: float, y_mm: float) -> tuple[int, int]:
    return (round(y_mm / PIXEL_MM), round(x_mm / PIXEL_MM))


class _Plate:
    def __init__(self, depth_mm: float) -> None:
        rows, cols = round(depth_mm / PIXEL_MM) + 1, round(WIDTH_MM / PIXEL_MM) + 1
        self.z = np.full((rows, cols), BASE_MM, dtype=np.float64)
        self.y = MARGIN_MM

    def pad(self, x_mm: float, y_mm: float, w_mm: float, h_mm: float, height_mm: float) -> None:
        """Raise the samples of a box ``w_mm`` x ``h_mm`` (top-left at x, y) to base + height."""
        r, c = _rc(x_mm, y_mm)
        n, m = round(h_mm / PIXEL_MM), round(w_mm / PIXEL_MM)
        if abs(m * PIXEL_MM - w_mm) > 1e-9 or abs(n * PIXEL_MM - h_mm) > 1e-9:
            raise ValueError(f"a pad {w_mm:g} x {h_mm:g} mm is not whole samples of {PIXEL_MM:g} mm")
        block = self.z[r : r + n, c : c + m]
        np.maximum(block, BASE_MM + height_mm, out=block)

    def shape(self, geometry: Any, height_mm: float) -> None:
        """Set the samples inside a shapely geometry to base + height (negative: engraved)."""
        import shapely

        if geometry.is_empty:
            return
        x0, y0, x1, y1 = geometry.bounds
        (r0, c0), (r1, c1) = _rc(x0, y0), _rc(x1, y1)
        rr, cc = np.mgrid[r0 : r1 + 1, c0 : c1 + 1]
        inside = shapely.contains_xy(geometry, cc * PIXEL_MM, rr * PIXEL_MM)
        block = self.z[r0 : r1 + 1, c0 : c1 + 1]
        if height_mm >= 0:
            block[inside] = np.maximum(block[inside], BASE_MM + height_mm)
        else:
            block[inside] = BASE_MM + height_mm

    def braille(self, cells_text: str, x_mm: float, y_mm: float, cells: Cells) -> tuple[float, float]:
        """Domed braille with its block's top-left at about (x, y), moved so that every dot centre
        is a grid sample (each dome's peak then is a sample); the block's (width, height)."""
        r = cells.dot_base_mm / 2
        x = round(x_mm + r, 1) - r
        y = round(y_mm + r, 1) - r
        centres = dot_centres([cells_text], x, y, cells)
        w, h = cells.size([cells_text])
        # domes() on the block's own window of the grid (a whole-plate grid per label is slow)
        (r0, c0), (r1, c1) = _rc(x - 1.0, y - 1.0), _rc(x + w + 1.0, y + h + 1.0)
        window = self.z[r0 : r1 + 1, c0 : c1 + 1]
        bumps = domes(window.shape, PIXEL_MM, centres - np.array([c0, r0]) * PIXEL_MM, cells)
        np.maximum(window, BASE_MM + bumps, out=window)
        return (w, h)

    def text(
        self, text: str, centre: tuple[float, float], height_mm: float, stroke_mm: float, z_mm: float
    ) -> None:
        self.shape(stroke_shapes(print_strokes(text, centre, height_mm), stroke_mm), z_mm)

    def row(self, row: Row, count: int, height_mm: float, per_line: int) -> list[tuple[float, float]]:
        """Slots (left x, top y) for ``count`` samples; sets the row letter and each sample's
        braille number, and moves down the plate."""
        slot = (WIDTH_MM - MARGIN_MM - LEFT_MM) / per_line
        self.text(row.letter, (MARGIN_MM + 1.5, self.y + 3.0), 4.0, 0.8, TEXT_MM)
        self.braille(braille_of(row.letter), MARGIN_MM + 4.5, self.y + 0.5, LABEL_CELLS)
        out = []
        y = self.y
        for k in range(count):
            if k and k % per_line == 0:
                y += height_mm + 16.0
            x = round(LEFT_MM + (k % per_line) * slot, 1)
            out.append((x, y))
            cells = braille_of(str(k + 1))
            self.braille(cells, x, y + height_mm + 6.0, LABEL_CELLS)
        self.y = y + height_mm + 16.0
        return out

    def value(self, text: str, x: float, top: float, height_mm: float) -> None:
        """The printed value under a sample, raised, its left end at x."""
        from tactilemake.stages.calibration_common import print_width

        w = print_width(text, LABEL_MM)
        self.text(text, (x + w / 2, top + height_mm + 1.5 + LABEL_MM / 2), LABEL_MM, 0.6, TEXT_MM)


def plate_depth_mm() -> float:
    """The plate's depth: its rows' heights (sample + print value + braille number) and margins."""
    sub_rows = [SAMPLE_MM] * 3 + [7.0] * len(DOME_HEIGHTS_MM) + [8.0] * 2
    return MARGIN_MM * 2 + sum(h + 16.0 for h in sub_rows) - 4.0


def relief_plate() -> ReliefPlate:
    """The calibration plate and its rows (sample boxes in mm from the left and far edges)."""
    plate = _Plate(plate_depth_mm())
    rows: list[Row] = []
    s = SAMPLE_MM

    steps = Row(
        "a",
        "Height steps, mm",
        "the lowest pad you still feel as a step; measure the printed pads' height with calipers "
        "(pad top minus plate top is the value)",
        "`planes.step_mm`, `pattern-relief.texture_mm` / `outline_mm`, `outline-relief.relief_mm`, "
        "`mesh.max_error_mm` (keep it well under the smallest step you feel)",
    )
    for k, ((x, top), h) in enumerate(zip(plate.row(steps, len(STEPS_MM), s, 8), STEPS_MM, strict=True)):
        plate.pad(x, top, s, s, h)
        steps.samples.append(Sample(k + 1, f"{fmt_mm(h)} mm", (x, top, x + s, top + s)))
        plate.value(fmt_mm(h), x, top, s)
    rows.append(steps)

    ridges = Row(
        "b",
        f"Ridges {fmt_mm(RIDGE_HEIGHT_MM)} mm high: width at half height, mm",
        "the narrowest ridge that prints whole and that you can follow; measure its width with "
        "calipers at half its height",
        "`outline-relief.line_mm`, `pattern-relief.line_mm`, `bas-relief.wall_mm`",
    )
    for k, ((x, top), w) in enumerate(zip(plate.row(ridges, len(RIDGES_MM), s, 7), RIDGES_MM, strict=True)):
        plate.pad(x + 2.0, top, w, s, RIDGE_HEIGHT_MM)
        ridges.samples.append(Sample(k + 1, f"{fmt_mm(w)} mm", (x + 2.0, top, x + 2.0 + w, top + s)))
        plate.value(fmt_mm(w), x, top, s)
    rows.append(ridges)

    slopes = Row(
        "c",
        f"Walls rising {fmt_mm(SLOPE_HEIGHT_MM)} mm: angle from the plate, degrees",
        "the steepest wall that prints cleanly and that a finger follows rather than bumps into",
        "`bas-relief.outline_slope`, `bas-relief.max_slope`, `bas-relief.wall_mm`, and the relief "
        "design-rule check's steepest wall",
    )
    for k, ((x, top), deg) in enumerate(
        zip(plate.row(slopes, len(SLOPES_DEG), s, 6), SLOPES_DEG, strict=True)
    ):
        run = 0.0 if deg == 90 else SLOPE_HEIGHT_MM / math.tan(math.radians(deg))
        (r0, c0), (r1, c1) = _rc(x, top), _rc(x + run + 4.0, top + s)
        xs = np.arange(c0, c1) * PIXEL_MM - x
        rise = SLOPE_HEIGHT_MM if run == 0 else np.clip(xs / run, 0.0, 1.0) * SLOPE_HEIGHT_MM
        block = plate.z[r0:r1, c0:c1]
        np.maximum(block, BASE_MM + np.broadcast_to(rise, block.shape), out=block)
        slopes.samples.append(Sample(k + 1, f"{deg} degrees", (x, top, x + run + 4.0, top + s)))
        plate.value(str(deg), x, top, s)
    rows.append(slopes)

    dots = Row(
        "d",
        "Domed braille: dot base - dot height, mm",
        "the dots that print round and read cleanly (BANA: base 1.44 mm, height 0.48 mm); "
        "measure a dot's height with calipers",
        "the braille cells of relief labels (stages/braille_cells.py `Cells`: `dot_base_mm`, "
        "`dot_height_mm`)",
    )
    combos = [(b, h) for h in DOME_HEIGHTS_MM for b in DOME_BASES_MM]
    for k, ((x, top), (b, h)) in enumerate(zip(plate.row(dots, len(combos), 7.0, 4), combos, strict=True)):
        cells = Cells(dot_base_mm=b, dot_height_mm=h)
        w, hh = plate.braille(BRAILLE_SAMPLE, x, top, cells)
        dots.samples.append(
            Sample(k + 1, f"base {fmt_mm(b)} mm, height {fmt_mm(h)} mm", (x, top, x + w, top + hh))
        )
        plate.value(f"{fmt_mm(b)}-{fmt_mm(h)}", x, top, 7.0)
    rows.append(dots)

    for letter, sign, word in (("e", 1.0, "raised"), ("f", -1.0, "engraved")):
        row = Row(
            letter,
            f"Print numbers {word} {fmt_mm(TEXT_MM)} mm: cap height, mm",
            f"the smallest {word} number a sighted helper reads at arm's length and the printer keeps sharp",
            "print labels on reliefs (no recipe field yet; `layers.label_mm` is the laser's)",
        )
        for k, ((x, top), th) in enumerate(
            zip(plate.row(row, len(TEXT_HEIGHTS_MM), 8.0, 5), TEXT_HEIGHTS_MM, strict=True)
        ):
            stroke = max(0.6, 0.15 * th)
            from tactilemake.stages.calibration_common import print_width

            w = print_width(TEXT_SAMPLE, th)
            plate.text(TEXT_SAMPLE, (x + w / 2, top + 4.0), th, stroke, sign * TEXT_MM)
            row.samples.append(
                Sample(k + 1, f"{fmt_mm(th)} mm", (x, top + 4.0 - th / 2, x + w, top + 4.0 + th / 2))
            )
            plate.value(fmt_mm(th), x, top, 8.0)
        rows.append(row)

    surface = ReliefSurface(plate.z.astype(np.float32), PIXEL_MM, BASE_MM - TEXT_MM)
    return ReliefPlate(surface, rows)
