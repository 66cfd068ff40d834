"""Black borders inside one bend area: cut along their middle, and the stretch check."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.layers import _black_cuts, _stretch


def u_bend() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(12, 20): one bend area (label 1) around a black wall (cols 8-10, rows 0-7) that ends at
    row 8; local height 0 left of the wall, 0.3 right of it, and on each wall pixel the height of
    its side (as borders take the nearest area's values)."""
    labels = np.ones((12, 20), dtype=np.int32)
    cut = np.zeros((12, 20), dtype=bool)
    cut[:8, 8:11] = True
    local = np.zeros((12, 20), dtype=np.float32)
    local[:, 10:] = 0.3
    bend_px = np.ones((12, 20), dtype=bool)
    return labels, cut, local, bend_px


def test_a_wall_inside_one_bend_area_is_cut_along_its_middle():
    labels, cut, _, bend_px = u_bend()
    cut_h, cut_v = _black_cuts(labels, cut, bend_px)
    # Across the wall, between cols 9 and 10 (nearest open pixels: col 7 and col 11), on rows
    # 0-6; its last row is nearest to the open row below it, where the sheet goes round the
    # end of the wall. Nothing else is cut.
    expected = np.zeros((12, 19), dtype=bool)
    expected[:7, 9] = True
    np.testing.assert_array_equal(cut_h, expected)
    assert not cut_v.any()


def test_a_wall_between_two_areas_is_cut_where_the_labels_change():
    labels, cut, _, bend_px = u_bend()
    labels[:, 10:] = 2
    bend_px[:, 10:] = False
    cut_h, cut_v = _black_cuts(labels, cut, bend_px)
    expected = np.zeros((12, 19), dtype=bool)
    expected[:8, 9] = True  # the label edge between cols 9 and 10, black on both sides
    np.testing.assert_array_equal(cut_h, expected)
    assert not cut_v.any()


def test_a_joined_wall_whose_sides_lie_at_different_heights_is_a_stretch():
    labels, cut, local, bend_px = u_bend()
    plab = np.ones(labels.shape, dtype=np.int32)  # one piece, the wall not cut
    assert _stretch(plab, local, None, cut) == pytest.approx(0.3)
    assert _stretch(plab, local, _black_cuts(labels, cut, bend_px), cut) == 0.0
    # Both sides at one height: nothing to stretch.
    assert _stretch(plab, np.zeros_like(local), None, cut) == 0.0
