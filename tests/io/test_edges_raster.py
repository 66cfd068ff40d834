"""Scan conversion for edge drawings: polygon fills by pixel centre, with holes and fill rules."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.io.raster import line_pixels, near_line_pixels, polygon_pixels


def mask(rings, shape=(6, 8), **kw) -> np.ndarray:
    out = np.zeros(shape, dtype=bool)
    out[polygon_pixels([np.asarray(r, dtype=float) for r in rings], shape, **kw)] = True
    return out


def grid(*text: str) -> np.ndarray:
    return np.array([[ch == "#" for ch in line] for line in text])


def test_a_square_covers_the_pixels_whose_centres_it_holds():
    assert np.array_equal(
        mask([[(1, 1), (4, 1), (4, 3), (1, 3)]]),
        grid("........", ".###....", ".###....", "........", "........", "........"),
    )
    # Moved by less than half a pixel: the same centres, the same pixels.
    assert np.array_equal(
        mask([[(0.6, 0.6), (4.4, 0.6), (4.4, 3.4), (0.6, 3.4)]]), mask([[(1, 1), (4, 1), (4, 3), (1, 3)]])
    )


def test_edges_through_centres_are_half_open_so_neighbours_share_nothing():
    left = [(0.5, 0.5), (3.5, 0.5), (3.5, 4.5), (0.5, 4.5)]  # edges through the centres of row 0, col 3 ...
    right = [(3.5, 0.5), (7.5, 0.5), (7.5, 4.5), (3.5, 4.5)]
    a, b = mask([left]), mask([right])
    assert not (a & b).any()
    # Top and left edges through centres take them, bottom and right ones do not.
    assert np.array_equal(a | b, grid("#######.", "#######.", "#######.", "#######.", "........", "........"))
    assert np.array_equal(a[0], [True, True, True, False, False, False, False, False])


@pytest.mark.parametrize("evenodd", [False, True])
def test_a_hole_wound_against_the_outline_is_open_under_both_rules(evenodd):
    outer = [(0, 0), (8, 0), (8, 6), (0, 6)]
    hole = [(2, 2), (2, 4), (6, 4), (6, 2)]
    assert np.array_equal(
        mask([outer, hole], evenodd=evenodd),
        grid("########", "########", "##....##", "##....##", "########", "########"),
    )


def test_a_hole_wound_along_the_outline_is_filled_under_nonzero_only():
    outer = [(0, 0), (8, 0), (8, 6), (0, 6)]
    inner = [(2, 2), (6, 2), (6, 4), (2, 4)]
    assert mask([outer, inner]).all()
    assert np.array_equal(
        mask([outer, inner], evenodd=True),
        grid("########", "########", "##....##", "##....##", "########", "########"),
    )


def test_a_self_crossing_star_differs_between_the_rules():
    """A pentagram: its centre is wound twice (nonzero: filled), crossed twice (evenodd: open)."""
    angles = np.pi / 2 + np.arange(5) * 4 * np.pi / 5
    star = np.column_stack([50 + 45 * np.cos(angles), 50 - 45 * np.sin(angles)])
    nonzero, evenodd = mask([star], (100, 100)), mask([star], (100, 100), evenodd=True)
    assert nonzero[50, 50] and not evenodd[50, 50]
    assert np.array_equal(nonzero & ~evenodd, nonzero ^ evenodd)  # evenodd only removes the pentagon
    assert nonzero.sum() > evenodd.sum() > 0


def test_a_polygon_is_clipped_to_the_raster_and_an_empty_one_covers_nothing():
    assert mask([[(-5, -5), (2, -5), (2, 2), (-5, 2)]]).sum() == 4
    assert mask([[(10, 10), (20, 10), (20, 20)]]).sum() == 0
    assert mask([]).sum() == 0
    assert mask([[(1, 1), (5, 1)]]).sum() == 0  # no area


def test_an_open_ring_is_closed():
    assert np.array_equal(
        mask([[(1, 1), (4, 1), (4, 3), (1, 3)]]), mask([[(1, 1), (4, 1), (4, 3), (1, 3), (1, 1)]])
    )


def test_line_pixels_are_8_connected():
    pix = line_pixels(np.array([(0.5, 0.5), (4.5, 2.5)]))
    assert pix.tolist() == [[0, 0], [1, 1], [2, 1], [3, 2], [4, 2]]  # (x, y), one step per column


def test_near_line_pixels_add_nothing_along_pixel_edges():
    edge = np.array([(0.0, 2.0), (8.0, 2.0)])  # between rows 1 and 2: centres 0.5 away
    rr, cc = near_line_pixels(edge, 0.45, (6, 8))
    assert len(rr) == 0
    rr, cc = near_line_pixels(np.array([(0.0, 2.4), (8.0, 2.4)]), 0.45, (6, 8))
    assert sorted(set(zip(rr.tolist(), cc.tolist(), strict=True))) == [(2, c) for c in range(8)]


def test_near_line_pixels_keep_a_steep_sliver_8_connected():
    """Centres within 0.45 of either side of a band 0.12 wide: one or more in every row, touching."""
    sliver = np.array([(0.2, 0.0), (3.1, 40.0), (3.22, 40.0), (0.32, 0.0), (0.2, 0.0)])
    rr, cc = near_line_pixels(sliver, 0.45, (40, 5))
    hit = np.zeros((40, 5), dtype=bool)
    hit[rr, cc] = True
    from scipy import ndimage

    assert hit.any(axis=1).all()  # every row
    assert ndimage.label(hit, structure=np.ones((3, 3)))[1] == 1


def test_near_line_pixels_refuse_a_radius_of_half_a_pixel():
    with pytest.raises(ValueError, match=r"radius must lie in \[0, 0.5\), got 0.5"):
        near_line_pixels(np.array([(0.0, 0.0), (1.0, 1.0)]), 0.5, (2, 2))
