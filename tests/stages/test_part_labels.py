"""Part labels on a page (stages.part_labels): braille inside the part when it fits, else a key
with a lead line and the full label on the key page; the dots measure to BANA's numbers."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from tactilemake.core.braille import translate
from tactilemake.core.labelset import LabelText
from tactilemake.stages.braille_cells import Cells
from tactilemake.stages.page_rules import check_page
from tactilemake.stages.part_labels import label_page, rasterise

A4 = (210.0, 297.0)


def _label(name: str, text: str) -> LabelText:
    return LabelText(name, text, translate(text))


def _page():
    big = shapely.box(30, 30, 150, 110)  # room for "seat back" inline
    small = shapely.box(40, 150, 48, 230)  # 8 mm wide: no room, even for a key
    outlines = [g.exterior.buffer(0.5) for g in (big, small)]
    labels = [_label("big", "Seat"), _label("small", "Leg"), _label("other", "Nowhere")]
    page = label_page(
        A4, [("big", big), ("small", small)], outlines, labels, braille=True, show_print=True, margin_mm=15
    )
    return page, outlines


def test_labels_go_inline_or_by_key() -> None:
    page, outlines = _page()
    assert page.inline == ["big"] and page.keyed == ["small"] and page.unplaced == []
    ids = [i for i, _ in page.shapes]
    assert ids == ["braille:big", "key:small", "lead:small"]
    assert [t[3] for t in page.texts] == ["Seat", "a"]
    assert [i for i, _ in page.key_shapes] == ["key:small"]
    assert [t[3] for t in page.key_texts] == ["a: Leg"]
    # The design rules hold for what was placed: clearance, margins, no overlaps.
    shapes = [("big-outline", outlines[0]), ("small-outline", outlines[1]), *page.shapes]
    result = check_page(shapes, A4, None, 0.1)
    assert [v.rule for v in result.violations if v.rule in ("label-clearance", "margin")] == []
    assert result.measured["smallest_label_clearance_mm"] >= 3.0


def test_dots_measure_to_the_bana_numbers() -> None:
    page, _ = _page()
    dots = shapely.get_parts(dict(page.shapes)["braille:big"])
    widths = [g.bounds[2] - g.bounds[0] for g in dots]
    assert widths == pytest.approx([1.44] * len(dots), abs=0.01)  # dot base
    centres = np.array([[g.centroid.x, g.centroid.y] for g in dots])
    # "Seat" in UEB grade 1: capital sign, s, e, a, t: 5 cells, 6.2 mm apart, dots 2.5 mm apart
    cells = Cells()
    assert len(translate("Seat")) == 5
    bx, by = page.blocks[0].bounds[:2]  # the block: dots and half a dot base all round
    x0, y0 = bx + 0.72, by + 0.72
    offset = centres[:, 0] - x0
    cell = np.floor(offset / cells.cell_pitch_mm + 1e-6)
    within = np.round(offset - cell * cells.cell_pitch_mm, 3)
    assert set(within.tolist()) == {0.0, 2.5}  # dot pitch within a cell
    assert cell.max() == 4  # five cells, 6.2 mm apart
    rows = sorted({round(float(v - y0), 3) for v in centres[:, 1]})
    assert rows == [0.0, 2.5, 5.0]
    assert page.blocks[0].bounds[2] - bx == pytest.approx(4 * 6.2 + 2.5 + 1.44)


def test_rasterise_keeps_holes_and_thin_lines() -> None:
    ring = shapely.box(1, 1, 9, 9).difference(shapely.box(3, 3, 7, 7))
    hair = shapely.box(1, 12, 9, 12.05)
    grid = rasterise([ring, hair], (70, 50), 0.2)
    assert grid[25, 25] == False  # noqa: E712 - the hole
    assert grid[10, 10] and grid[59:61, 25].any()  # the ring, and a line thinner than a pixel
