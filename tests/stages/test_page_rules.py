"""The swell-paper design rules (stages.page_rules) and the drc-paper stage on planted drawings."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely

from tactilemake.core.drawing import TactileDrawing
from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.stages.page_rules import PageRules, check_page, drop_slivers, shape_class
from tactilemake.tasks.drc_paper import Params, check_drawing

A4 = (210.0, 297.0)


def _dots(lines: list[str], x: float, y: float) -> shapely.MultiPolygon:
    cells = Cells()
    centres = dot_centres(lines, x, y, cells)
    return shapely.multipolygons(shapely.buffer(shapely.points(centres), cells.dot_base_mm / 2, quad_segs=8))


def planted() -> TactileDrawing:
    """A 0.3 mm line, two shapes 1 mm apart, and a braille label 1 mm from a line."""
    shapes = [
        ("thin", shapely.box(30, 40, 70, 40.3)),
        ("square", shapely.box(30, 100, 40, 110)),
        ("disc", shapely.Point(46, 105).buffer(5, quad_segs=16)),
        ("wall", shapely.box(80, 140, 99, 160)),
        ("braille:seat", _dots(["\u2801"], 100, 150)),  # braille "a": dot 1 only
    ]
    return TactileDrawing.from_geometry(A4, shapes, [], "planted", {})


def test_planted_violations_are_reported_at_their_places() -> None:
    result, grey, px = check_drawing(planted(), Params())
    assert [v.line() for v in result.violations] == [
        "line-width at (50.0, 40.1) mm on the page: raised line 0.30 mm wide over 38.8 mm (at least 0.5 mm); "
        "widen it",
        "gap at (40.5, 105.0) mm on the page in square / disc: raised lines 1.00 mm apart (at least 3 mm); "
        "move them apart or join them",
        "label-clearance at (99.5, 150.7) mm on the page in braille:seat: braille label 1.00 mm from a "
        "raised line (at least 3 mm); move the label or use a key",
    ]
    assert [v.severity for v in result.violations] == ["error"] * 3
    assert grey.shape == (1485, 1050) and px == pytest.approx(0.2)
    doc = result.to_json()
    assert doc["passed"] is False and doc["errors"] == 3
    assert {r["rule"]: r["violations"] for r in doc["rules"]} == {
        "line-width": 1,
        "gap": 1,
        "texture-count": 0,
        "texture-spacing": 0,
        "label-clearance": 1,
        "smallest-feature": 0,
        "margin": 0,
    }
    json.dumps(doc)


def test_levels_turn_rules_into_warnings_or_off() -> None:
    params = Params(line_width_level="off", gap_level="warning", label_clearance_level="off")
    result, _, _ = check_drawing(planted(), params)
    assert [(v.rule, v.severity) for v in result.violations] == [("gap", "warning")]
    assert [r.rule for r in result.rules] == [
        "gap",
        "texture-count",
        "texture-spacing",
        "smallest-feature",
        "margin",
    ]


def test_a_clean_page_passes_and_reports_its_figures() -> None:
    ring = shapely.box(40, 40, 140, 140).difference(shapely.box(41, 41, 139, 139))  # 1 mm outline
    inner = shapely.box(60, 60, 100, 100).difference(shapely.box(60.5, 60.5, 99.5, 99.5))  # 0.5 mm
    label = _dots(["\u2801\u2803"], 62, 110)
    shapes = [("box-outline", ring), ("inner", inner), ("braille:box", label)]
    raised = _raster([ring, inner], 0.1)
    result = check_page(shapes, A4, raised, 0.1)
    assert result.violations == ()
    assert result.measured["thinnest_line_mm"] == pytest.approx(0.5, abs=0.05)
    assert "smallest_gap_mm" not in result.measured  # no two lines within 1/8 in of each other
    assert result.measured["smallest_label_clearance_mm"] == pytest.approx(10.0 - 0.0, abs=0.01)
    assert result.measured["smallest_margin_mm"] == pytest.approx(40.0)


def _raster(geoms: list, px: float) -> np.ndarray:
    """Pixel centres inside ``geoms`` on an A4 page."""
    cols, rows = round(A4[0] / px), round(A4[1] / px)
    yy, xx = np.mgrid[0:rows, 0:cols]
    union = shapely.union_all(geoms)
    shapely.prepare(union)
    return shapely.contains_xy(union, (xx + 0.5) * px, (yy + 0.5) * px)


def test_gap_between_the_minimum_and_the_preferred_is_a_warning() -> None:
    shapes = [("a", shapely.box(30, 30, 60, 31)), ("b", shapely.box(30, 34.1, 60, 35.1))]
    result = check_page(shapes, A4, None, 0.1)
    assert [v.line() for v in result.violations] == [
        "gap at (30.0, 32.5) mm on the page in a / b: raised lines 3.10 mm apart "
        "(3.175 mm (1/8 in) preferred, 3 mm at least); move them apart or join them"
    ]
    assert result.violations[0].severity == "warning"


def test_textures_counted_by_pattern_and_spaced() -> None:
    def lines(x: float, gap: float) -> shapely.MultiPolygon:
        step = 0.5 + gap
        return shapely.MultiPolygon([shapely.box(x + k * step, 50, x + k * step + 0.5, 70) for k in range(3)])

    shapes = [(f"texture:t{k}", lines(20 + 15 * k, 2.5)) for k in range(6)]
    close = shapely.MultiPolygon([shapely.box(20 + k * 1.5, 100, 20.5 + k * 1.5, 120) for k in range(3)])
    shapes.append(("texture:close", close))
    patterns = {f"texture:t{k}": "lines" if k < 4 else f"p{k}" for k in range(6)} | {"texture:close": "dots"}
    result = check_page(shapes, A4, None, 0.1, PageRules(max_textures=3), patterns=patterns)
    lines_ = [v.line() for v in result.violations]
    assert lines_ == [
        "texture-count at (95.2, 60.0) mm on the page in texture:t5: 4 distinct textures on the page "
        "(at most 3); texture 'p5' is one too many: reuse a texture or split the page",
        "texture-spacing at (21.0, 120.0) mm on the page in texture:close: texture elements 1.00 mm apart "
        "(at least 1.5 mm) at 2 places; space the texture out",
    ]
    assert result.measured["textures"] == 4


def test_small_specks_and_margins() -> None:
    shapes = [
        ("speck", shapely.box(100, 100, 102, 101)),
        ("edge", shapely.box(5, 150, 40, 151)),
        ("braille:x", _dots(["\u2801"], 100, 290)),
    ]
    result = check_page(shapes, A4, None, 0.1)
    assert [v.line() for v in result.violations] == [
        "smallest-feature at (101.0, 100.5) mm on the page in speck: raised shape only 2.00 mm across "
        "(at least 3 mm); enlarge it or leave it out",
        "margin at (5.0, 151.0) mm on the page in edge: raised shape 5.00 mm from the edge of the page "
        "(at least 10 mm)",
        "margin at (100.7, 291.4) mm on the page in braille:x: braille dots 5.56 mm from the edge of the "
        "page (at least 10 mm)",
    ]


def test_shape_classes() -> None:
    assert [shape_class(i) for i in ("braille:a", "key:a", "lead:a", "texture:a", "seat-outline", "x:y")] == [
        "braille",
        "key",
        "lead",
        "texture",
        "line",
        "line",
    ]


def test_drop_slivers_removes_what_is_thinner_than_a_line() -> None:
    shape = shapely.box(0, 0, 10, 1).union(shapely.box(10, 0, 20, 0.2))  # a 1 mm bar and a 0.2 mm tail
    kept = drop_slivers(shape, 0.5)
    assert kept.bounds == pytest.approx((0, 0, 10, 1), abs=0.01)
    assert kept.area == pytest.approx(10.0, abs=0.1)


def test_rules_check_their_levels() -> None:
    with pytest.raises(ValueError, match="gap must be one of error, warning, off, got 'loud'"):
        PageRules(gap="loud")
