"""The laser design rules on small exact pieces: a planted neck, a stroke over an edge, a tight
nest, tag dots off their pitch, each reported at its place with its exact text."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.artifacts import Nesting, Piece, Placement, Sheet
from tactilemake.stages.laser_rules import (
    Check,
    TagCell,
    TagDots,
    engraving_inside,
    kerf_gap,
    min_feature,
    min_piece,
    tag_dots,
)

SQUARE = np.array([(0, 0), (20, 0), (20, 20), (0, 20)], dtype=float)
# two 20 mm squares joined by a neck 0.5 mm wide and 4 mm long
NECK = np.array(
    [
        (0, 0),
        (20, 0),
        (20, 9.75),
        (24, 9.75),
        (24, 0),
        (44, 0),
        (44, 20),
        (24, 20),
        (24, 10.25),
        (20, 10.25),
        (20, 20),
        (0, 20),
    ],
    dtype=float,
)


def test_neck_is_reported_at_its_place():
    found = min_feature([Piece("1.1", NECK)], Check(1.5, "error"))
    assert [v.line() for v in found] == [
        "min-feature at (22.0, 10.0) mm on the picture in piece 1.1: piece 1.1 has a neck about 0.50 mm "
        "wide (1.97 mm²), narrower than 1.5 mm; it breaks when handled: widen it in the drawing or "
        "lower min_feature_mm"
    ]
    assert found[0].value == pytest.approx(0.5, abs=0.01)


def test_wide_neck_and_corners_pass():
    wide = NECK.copy()
    wide[[2, 3], 1] = 8.0  # the neck 4 mm wide
    wide[[8, 9], 1] = 12.0
    hexagon = np.array([(10 + 8 * np.cos(a), 10 + 8 * np.sin(a)) for a in np.arange(6) * np.pi / 3])
    assert (
        min_feature([Piece("1.1", wide), Piece("2.1", SQUARE), Piece("3.1", hexagon)], Check(1.5, "error"))
        == []
    )


def test_spike_and_whole_sliver():
    spike = np.array([(0, 0), (20, 0), (20, 9.6), (30, 10), (20, 10.4), (20, 20), (0, 20)], dtype=float)
    found = min_feature([Piece("2.1", spike)], Check(1.5, "error"))
    assert len(found) == 1 and found[0].at_mm[0] > 20 and "has a part about" in found[0].message
    sliver = Piece("2.2", np.array([(0, 0), (10, 0), (10, 1), (0, 1)], dtype=float))
    (v,) = min_feature([sliver], Check(1.5, "warning"))
    assert v.line() == (
        "min-feature at (5.0, 0.5) mm on the picture in piece 2.2: piece 2.2 is narrower than 1.5 mm "
        "everywhere; merge its area into a neighbour or lower min_feature_mm"
    )
    assert v.severity == "warning"


def test_engraving_crossing_an_edge():
    strokes = {"2.1": [np.array([(15.0, 5.0), (22.0, 5.0)])], "3.1": []}
    found, least = engraving_inside([Piece("2.1", SQUARE)], strokes, 0.2, Check(0.5, "error"))
    assert [v.line() for v in found] == [
        "engraving-inside at (21.1, 5.0) mm on the picture in piece 2.1: an engraved stroke on piece 2.1 "
        "crosses its edge by 2.10 mm, closer than 0.5 mm; move it inside or lower label_mm"
    ]
    assert least == pytest.approx(-2.1, abs=1e-6)
    inside = {"2.1": [np.array([(5.0, 5.0), (15.0, 5.0)])]}
    found, least = engraving_inside([Piece("2.1", SQUARE)], inside, 0.2, Check(0.5, "error"))
    assert found == [] and least == pytest.approx(4.9, abs=1e-6)


def test_tag_too_near_the_edge():
    tag = np.array([(1.0, 2.0), (9.0, 2.0), (9.0, 8.0), (1.0, 8.0)])
    (v,) = engraving_inside([Piece("2.1", SQUARE)], {}, 0.2, Check(3.0, "error"), tags={"2.1": [tag]})[0]
    assert (
        v.message
        == "a tag on piece 2.1 is 1.00 mm from its edge, closer than 3 mm; move it inside or lower label_mm"
    )
    assert v.at_mm == (0.0, 2.0)


def test_small_piece():
    tiny = Piece("5.1", np.array([(0, 0), (3, 0), (3, 1), (0, 1)], dtype=float))
    found, figures = min_piece([tiny, Piece("2.1", SQUARE)], Check(4.0, "warning"), Check(1.5, "warning"))
    assert [v.rule for v in found] == ["min-piece-area", "min-piece-width"]
    assert found[0].message.startswith("piece 5.1 is 3.00 mm², smaller than 4 mm²")
    assert figures == {"smallest_piece_mm2": 3.0, "narrowest_piece_mm": 1.0}


def test_kerf_gap_on_a_sheet():
    pieces = [Piece("1.1", SQUARE), Piece("1.2", SQUARE)]
    sheet = Sheet(0, 100, 100, (Placement("1.1", 0, 0, 5, 5), Placement("1.2", 0, 90, 46.5, 5)), 0.08, False)
    nesting = Nesting((sheet,), 0.08, (), 1.5, 5.0, (100, 100), 0.2)
    (v,) = kerf_gap(pieces, nesting, 2.0, Check(0.0, "error"))[0]
    assert v.line() == (
        "kerf-gap at (20.0, 20.0) mm on the picture in piece 1.1: pieces 1.1 and 1.2 are 1.50 mm apart on "
        "sheet 1 at (25.0, 25.0) sheet mm, less than kerf 0.2 + spacing 2 mm; raise the nest's spacing_mm"
    )
    assert v.value == 1.5 and v.limit == pytest.approx(2.2)
    assert kerf_gap(pieces, nesting, 1.3, Check(0.0, "error")) == ([], 1.5)


def _cell(line, column, x, y, dots):
    return TagCell(line, column, (x, y), np.array(dots, dtype=float))


def test_tag_dots_measured():
    ring = np.array([(0, 0), (30, 0), (30, 20), (0, 20)], dtype=float)
    good = TagDots(
        "a", ring, (_cell(0, 0, 5, 5, [(5, 5), (7.5, 10)]), _cell(0, 1, 11.2, 5, [(13.7, 5)])), 1.44
    )
    found, figures = tag_dots(
        [good],
        base=(1.44, 1.6),
        dot_pitch=(2.34, 2.54),
        cell_pitch=(6.0, 6.4),
        line_pitch=(10, 10.2),
        edge_mm=1.0,
        severity="error",
    )
    assert found == []
    assert figures["tag_cell_pitch_min_mm"] == pytest.approx(6.2)
    assert figures["tag_dot_pitch_min_mm"] == pytest.approx(2.5)
    bad = TagDots("b", ring, (_cell(0, 0, 5, 5, [(5, 5), (8.0, 5)]), _cell(0, 1, 10.5, 5, [(29.0, 5)])), 1.0)
    found, _ = tag_dots(
        [bad],
        base=(1.44, 1.6),
        dot_pitch=(2.34, 2.54),
        cell_pitch=(6.0, 6.4),
        line_pitch=(10, 10.2),
        edge_mm=1.0,
        severity="error",
    )
    assert [v.message for v in found] == [
        "the dots of tag b are 1 mm across, outside 1.44-1.6 mm",
        "a dot of tag b lies 3.00 mm from its cell's first dot, off a dot pitch of 2.34-2.54 mm",
        "a dot of tag b is 0.50 mm from the tag's edge, less than 1 mm",
        "a dot of tag b lies 18.50 mm from its cell's first dot, off a dot pitch of 2.34-2.54 mm",
        "cells of tag b are 5.50 mm apart, outside 6-6.4 mm",
    ]
