"""Fragile features: what an opening by a disc leaves of a piece, corner tips apart."""

from __future__ import annotations

import numpy as np

from tactilemake.stages.features import fragile_parts, open_disc


def block_with_hook(width: int) -> np.ndarray:
    mask = np.zeros((30, 40), dtype=bool)
    mask[5:25, 5:25] = True
    mask[14 : 14 + width, 25:38] = True  # a hook ``width`` px wide sticking out 13 px
    return mask


def test_a_hook_narrower_than_the_disc_is_cut_off_and_the_corners_stay():
    mask = block_with_hook(3)
    removed = fragile_parts(mask, 3.75)  # 1.5 mm at 0.2 mm/px
    expected = np.zeros_like(mask)
    expected[14:17, 25:38] = True
    np.testing.assert_array_equal(removed, expected)
    # The block's right-angled corners lose a pixel each to the opening, but are not features.
    square = mask & ~expected
    assert (square & ~open_disc(square, 3.75)).sum() == 4
    assert not fragile_parts(square, 3.75).any()


def test_a_hook_as_wide_as_the_disc_stays():
    assert not fragile_parts(block_with_hook(8), 3.75).any()


def test_a_diagonal_spike_is_one_feature():
    mask = np.zeros((40, 40), dtype=bool)
    mask[20:38, 2:38] = True
    for i in range(15):  # a spike 2 px wide running up and right from the block
        mask[19 - i, 10 + i : 12 + i] = True
    removed = fragile_parts(mask, 3.75)
    assert removed[5:20].sum() == 30 and removed[:5].sum() == 0


def test_a_sliver_beside_a_slit_is_cut_off():
    """A slit along row 3 | 4 of a 20 x 30 block, from the left edge to col 19: rows 0-3 are a
    4 px sliver above it."""
    mask = np.ones((20, 30), dtype=bool)
    cut_v = np.zeros((19, 30), dtype=bool)
    cut_v[3, :20] = True
    removed = fragile_parts(mask, 3.75, None, cut_v)
    assert removed[:4, :19].all()  # the sliver, to where the slit ends
    assert not removed[:, 22:].any()
    # Below the slit, only the block's corner pixel at the left edge, diagonal to the sliver.
    assert np.argwhere(removed[4:]).tolist() == [[0, 0]]
    assert not fragile_parts(mask, 3.75).any()  # without the slit the block is solid
