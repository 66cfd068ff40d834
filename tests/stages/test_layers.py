"""extract_layers on tiny literal label maps of flat areas: pieces, holes, outlines and areas.

Cut outlines are traced along pixel edges and smoothed a little (stages/outlines.py; the exact
tracing is tested there), so an outline lies on, or less than half a pixel inside, the pixel
boundary of its piece: ``bounds_ok`` checks that; counts and areas are exact.
"""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.artifacts import Label
from tactilemake.core.strokefont import text_width
from tactilemake.stages.layers import extract_layers

P = 0.5  # pixel_mm in these tests


def layers_of(labels: np.ndarray, heights: list[int] | np.ndarray, **kw) -> list[list]:
    """Main pieces per layer, layer 0 first, for flat areas (the relief is each area's height)."""
    heights = np.asarray(heights)
    kw.setdefault("pixel_mm", P)
    relief = np.take(heights, labels, mode="clip").astype(np.float32)
    result = extract_layers(labels, relief, heights, **kw)
    assert {p.role for p in result.pieces} == {"main"}, "flat areas need no support pieces"
    top = max(p.layer for p in result.pieces)
    return [[p for p in result.pieces if p.layer == level] for level in range(top + 1)]


def bounds_ok(ring: np.ndarray, edges: tuple[float, float, float, float], pixel_mm: float = P) -> bool:
    """True if the ring's bounds lie on, or under half a pixel inside, the pixel-edge ``edges``.

    For a hole, inside means into the hole: the same rule.
    """
    x0, y0, x1, y1 = edges
    gx0, gy0 = ring.min(axis=0)
    gx1, gy1 = ring.max(axis=0)
    half = pixel_mm / 2
    eps = 1e-9
    return (
        x0 - eps <= gx0 < x0 + half
        and y0 - eps <= gy0 < y0 + half
        and x1 - half < gx1 <= x1 + eps
        and y1 - half < gy1 <= y1 + eps
    )


def grid(*text: str) -> np.ndarray:
    return np.array([[int(ch) for ch in line] for line in text], dtype=np.int32)


def test_one_flat_area_is_one_base_piece():
    labels = np.ones((4, 6), dtype=np.int32)
    (layer0,) = layers_of(labels, [0, 0])
    (piece,) = layer0
    assert piece.number == 1
    assert piece.areas == ("1",)
    assert piece.area_mm2 == pytest.approx(24 * P * P)
    assert bounds_ok(piece.outer, (0.0, 0.0, 3.0, 2.0))
    assert piece.holes == ()


def test_simplifying_drops_points_within_the_tolerance():
    labels = np.ones((20, 30), dtype=np.int32)
    (simple,) = layers_of(labels, [0, 0], simplify_mm=0.05)[0]
    (exact,) = layers_of(labels, [0, 0], simplify_mm=0.0)[0]
    assert len(simple.outer) < len(exact.outer) / 4
    for ring in (simple.outer, exact.outer):
        assert bounds_ok(ring, (0.0, 0.0, 15.0, 10.0))


def test_raised_half_is_a_second_layer():
    labels = grid(
        "111222",
        "111222",
        "111222",
        "111222",
    )
    layer0, layer1 = layers_of(labels, [0, 0, 1])
    assert [p.areas for p in layer0] == [("1", "2")]
    assert layer0[0].area_mm2 == pytest.approx(24 * P * P)
    (top,) = layer1
    assert top.areas == ("2",)
    assert top.area_mm2 == pytest.approx(12 * P * P)
    assert bounds_ok(top.outer, (1.5, 0.0, 3.0, 2.0))


def test_ring_is_cut_with_a_hole():
    labels = grid(
        "1111111",
        "1222221",
        "1233321",
        "1233321",
        "1233321",
        "1222221",
        "1111111",
    )
    layer0, layer1 = layers_of(labels, [0, 0, 1, 0])
    (base,) = layer0
    assert base.holes == ()
    assert base.area_mm2 == pytest.approx(49 * P * P)
    (ring,) = layer1
    assert ring.areas == ("2",)
    assert ring.area_mm2 == pytest.approx(16 * P * P)
    assert bounds_ok(ring.outer, (0.5, 0.5, 3.0, 3.0))
    (hole,) = ring.holes
    assert bounds_ok(hole, (1.0, 1.0, 2.5, 2.5))


def test_island_in_a_hole_is_a_separate_piece():
    labels = grid(
        "22222",
        "21112",
        "21312",
        "21112",
        "22222",
    )
    _, layer1 = layers_of(labels, [0, 0, 1, 1])
    assert len(layer1) == 2
    ring, island = layer1
    assert len(ring.holes) == 1
    assert island.areas == ("3",)
    assert island.holes == ()
    assert bounds_ok(island.outer, (1.0, 1.0, 1.5, 1.5))


def test_pieces_touching_at_a_corner_are_cut_apart():
    labels = grid(
        "12",
        "21",
    )
    _, layer1 = layers_of(labels, [0, 0, 1])
    assert [(p.number, p.id) for p in layer1] == [(1, "1.1"), (2, "1.2")]
    # Numbered in raster order: the piece at (row 0, col 1) first.
    assert bounds_ok(layer1[0].outer, (0.5, 0.0, 1.0, 0.5))
    assert bounds_ok(layer1[1].outer, (0.0, 0.5, 0.5, 1.0))
    assert [p.area_mm2 for p in layer1] == [pytest.approx(P * P)] * 2


def test_areas_of_one_height_that_touch_are_one_piece():
    labels = grid(
        "1223",
        "1223",
    )
    _, layer1 = layers_of(labels, [0, 0, 1, 1])
    (piece,) = layer1
    assert piece.areas == ("2", "3")
    assert bounds_ok(piece.outer, (0.5, 0.0, 2.0, 1.0))


def test_an_area_three_layers_up_is_in_every_layer_below():
    labels = np.ones((3, 3), dtype=np.int32)
    stack = layers_of(labels, [0, 3])
    assert [len(layer) for layer in stack] == [1, 1, 1, 1]
    assert all(bounds_ok(layer[0].outer, (0.0, 0.0, 1.5, 1.5)) for layer in stack)
    assert [p.id for layer in stack for p in layer] == ["0.1", "1.1", "2.1", "3.1"]


def test_restacking_the_layers_gives_back_every_pixels_height():
    labels = grid(
        "11112222",
        "13312442",
        "13312442",
        "11112222",
        "55555555",
    )
    heights = np.array([0, 1, 3, 2, 4, 0])
    stack = layers_of(labels, heights)
    assert len(stack) == 5
    hmap = heights[labels]
    for level, pieces in enumerate(stack):
        assert sum(p.area_mm2 for p in pieces) == pytest.approx(np.count_nonzero(hmap >= level) * P * P)
    # Layer 1 joins 1, 2, 3, 4; layer 2 has 3 apart from 2 with 4; layer 3 is 2 with 4.
    assert [len(pieces) for pieces in stack] == [1, 1, 2, 1, 1]


def test_number_goes_under_the_next_layer_and_never_on_an_exposed_surface():
    labels = np.ones((40, 40), dtype=np.int32)
    labels[:20, :20] = 2
    layer0, layer1 = layers_of(labels, [0, 0, 1], pixel_mm=1.0, label_mm=4.0)
    x, y = layer0[0].label_xy
    assert 0 < x < 20 and 0 < y < 20, "label should lie under the raised block"
    assert layer0[0].label.height_mm == 4.0
    assert (layer0[0].label.text, layer0[0].label.underside) == ("0.1", False)
    # Nothing covers the top piece: a number on top would be felt, so it goes on the face that
    # is glued down, at the middle of the block, full size.
    assert layer1[0].label == Label("1.1", 9.5, 9.5, 4.0, underside=True)


def test_no_number_where_the_covered_part_is_too_small_for_it():
    labels = np.ones((40, 40), dtype=np.int32)
    labels[10:12, 10:12] = 2
    layer0, layer1 = layers_of(labels, [0, 0, 1], pixel_mm=1.0, label_mm=4.0)
    # The base sheet is covered only by a 2 x 2 speck: no room for a number there, so it goes
    # underneath; the speck has no room for one on either face.
    assert layer0[0].label.underside and layer0[0].label.height_mm == 4.0
    (speck,) = layer1
    assert speck.label is None


def test_a_number_shrinks_to_stay_half_a_millimetre_inside_its_piece():
    from tactilemake.stages.layers import LABEL_CLEARANCE_MM, STROKE_HALF_MM

    labels = np.ones((10, 60), dtype=np.int32)  # a 10 x 60 mm strip: too low for 4 mm text
    (layer0,) = layers_of(labels, [0, 0], pixel_mm=1.0, label_mm=4.0)
    label = layer0[0].label
    assert label.underside and label.text == "0.1"
    half_diag = 0.5 * np.hypot(text_width("0.1", label.height_mm), label.height_mm)
    # The disc around the text, strokes and clearance included, stays clear of the outline
    # (y = 0.5 .. 9.5 mm as traced from pixel centres, within simplify_mm).
    assert half_diag + LABEL_CLEARANCE_MM + STROKE_HALF_MM <= min(label.y_mm - 0.5, 9.5 - label.y_mm) - 0.05
    assert 1.6 <= label.height_mm < 4.0


def test_heights_need_one_value_per_label():
    with pytest.raises(ValueError) as info:
        layers_of(grid("12"), [0, 0])
    assert str(info.value) == "heights needs one value per label, got shape (2,)"


def test_pixel_size_must_be_positive():
    with pytest.raises(ValueError) as info:
        layers_of(grid("11"), [0, 0], pixel_mm=0)
    assert str(info.value) == "pixel_mm must be positive, got 0"
