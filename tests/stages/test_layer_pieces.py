"""_pieces_of: pieces as components of the pixel graph with cut links, on literal arrays, and
against a plain labelling of that graph on a grid twice as fine (the way it was computed)."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.pixels import FOUR
from tactilemake.stages.layers import CUT_STEP, _first_pixels, _pieces_of, _roots


def reference(present, local, min_part_px=0, zone=None, apart=None):
    """The pixel graph labelled on a grid twice as fine, small parts merged over every link."""
    from scipy import ndimage

    link_h = present[:, :-1] & present[:, 1:]
    link_v = present[:-1, :] & present[1:, :]
    if apart is not None:
        link_h &= ~apart[0]
        link_v &= ~apart[1]
    if zone is not None:
        link_h &= zone[:, :-1] == zone[:, 1:]
        link_v &= zone[:-1, :] == zone[1:, :]
    joined_h, joined_v = link_h, link_v
    if local is not None:
        joined_h = link_h & (np.abs(local[:, :-1] - local[:, 1:]) < CUT_STEP)
        joined_v = link_v & (np.abs(local[:-1, :] - local[1:, :]) < CUT_STEP)
    rows, cols = present.shape
    fine = np.zeros((2 * rows - 1, 2 * cols - 1), dtype=bool)
    fine[::2, ::2] = present
    fine[::2, 1::2] = joined_h
    fine[1::2, ::2] = joined_v
    lab = ndimage.label(fine, structure=FOUR)[0][::2, ::2]
    n = int(lab.max())
    if n == 0 or min_part_px <= 1 or local is None:
        return lab, n
    small = np.bincount(lab.ravel(), minlength=n + 1) < min_part_px
    small[0] = False
    votes: dict[int, dict[int, int]] = {}
    for a, b in ((lab[:, :-1][link_h], lab[:, 1:][link_h]), (lab[:-1, :][link_v], lab[1:, :][link_v])):
        for p, q in zip([*a.tolist(), *b.tolist()], [*b.tolist(), *a.tolist()], strict=True):
            if small[p] and not small[q]:
                votes.setdefault(p, {}).setdefault(q, 0)
                votes[p][q] += 1
    target = np.arange(n + 1)
    for p, v in votes.items():
        target[p] = max(sorted(v), key=lambda q: v[q])  # longest border, lowest number on a tie
    merged = target[lab]
    ids, firsts = np.unique(merged.ravel(), return_index=True)
    order = ids[ids > 0][np.argsort(firsts[ids > 0])]
    number = np.zeros(n + 1, dtype=np.int64)
    number[order] = np.arange(1, len(order) + 1)
    return number[merged], len(order)


def test_a_jump_that_does_not_cross_the_piece_leaves_one_piece():
    """Rows 0-2 step from 0 to 0.6 between cols 2 and 3; below, the right side comes down in
    steps of 0.3 and rows 3-4 join both sides."""
    present = np.ones((5, 6), dtype=bool)
    local = np.zeros((5, 6), dtype=np.float32)
    local[:3, 3:] = 0.6
    local[3, 3:] = 0.3
    labels, count = _pieces_of(present, local)
    assert count == 1
    np.testing.assert_array_equal(labels, np.ones((5, 6), dtype=np.int32))
    # A black border cutting the two links left on that line splits it.
    apart_h = np.zeros((5, 5), dtype=bool)
    apart_h[3:, 2] = True
    labels, count = _pieces_of(present, local, apart=(apart_h, np.zeros((4, 6), dtype=bool)))
    assert count == 2
    np.testing.assert_array_equal(labels, np.repeat([[1, 1, 1, 2, 2, 2]], 5, axis=0))


def test_pieces_are_numbered_in_raster_order_of_their_first_pixel():
    """Zones 1 (an L from the bottom left) and 2: the piece of zone 2 starts at (0, 0)."""
    present = np.ones((4, 5), dtype=bool)
    present[0, 4] = False
    zone = np.array(
        [
            [2, 2, 2, 1, 0],
            [2, 2, 2, 1, 1],
            [1, 2, 2, 1, 1],
            [1, 1, 1, 1, 1],
        ],
        dtype=np.int32,
    )
    labels, count = _pieces_of(present, None, zone=zone)
    assert count == 2
    expected = np.array(
        [
            [1, 1, 1, 2, 0],
            [1, 1, 1, 2, 2],
            [2, 1, 1, 2, 2],
            [2, 2, 2, 2, 2],
        ],
        dtype=np.int32,
    )
    np.testing.assert_array_equal(labels, expected)
    assert labels.dtype == np.int32


def test_a_small_part_joins_the_piece_it_shares_the_longest_border_with():
    """Heights 0 | 1 | 2 in cols 0-2 | 3 | 4-6; left has no pixel in row 2. The middle column
    (3 px, under min_part_px 4) borders left on 2 links and right on 3: it joins right."""
    present = np.ones((3, 7), dtype=bool)
    present[2, :3] = False
    local = np.repeat([[0, 0, 0, 1, 2, 2, 2]], 3, axis=0).astype(np.float32)
    labels, count = _pieces_of(present, local, min_part_px=4)
    assert count == 2
    expected = np.array([[1, 1, 1, 2, 2, 2, 2], [1, 1, 1, 2, 2, 2, 2], [0, 0, 0, 2, 2, 2, 2]])
    np.testing.assert_array_equal(labels, expected)
    # On a tie (every row present: 3 links each side) the lower-numbered piece wins.
    labels, count = _pieces_of(np.ones((3, 7), dtype=bool), local, min_part_px=4)
    assert count == 2
    np.testing.assert_array_equal(labels, np.repeat([[1, 1, 1, 1, 2, 2, 2]], 3, axis=0))


def test_nothing_present_is_no_piece():
    labels, count = _pieces_of(np.zeros((3, 4), dtype=bool), np.zeros((3, 4), dtype=np.float32))
    assert count == 0
    np.testing.assert_array_equal(labels, np.zeros((3, 4), dtype=np.int32))


@pytest.mark.parametrize("seed", range(4))
def test_same_pieces_as_the_pixel_graph_on_a_doubled_grid(seed):
    rng = np.random.default_rng(seed)
    for _ in range(150):
        rows, cols = rng.integers(1, 30, 2)
        present = rng.random((rows, cols)) < rng.uniform(0.3, 1.0)
        local = None
        if rng.random() < 0.8:
            steps = rng.random((rows, cols)) < rng.uniform(0.0, 0.4)
            local = (steps * rng.choice([0.3, 0.6, 1.0])).astype(np.float32)
        zone = None
        if rng.random() < 0.5:
            zone = (rng.integers(1, 3, (rows, cols)) * (rng.random((rows, cols)) < 0.2)).astype(np.int32)
        apart = None
        if rng.random() < 0.5:
            apart = (rng.random((rows, cols - 1)) < 0.05, rng.random((rows - 1, cols)) < 0.05)
        min_part = int(rng.integers(0, 6))
        want, n = reference(present, local, min_part, zone, apart)
        got, count = _pieces_of(present, local, min_part, zone, apart)
        assert count == n
        np.testing.assert_array_equal(got, want)


def test_first_pixels_of_a_scipy_labelling():
    from scipy import ndimage

    mask = np.array([[0, 1, 0, 1], [1, 1, 0, 0], [0, 0, 1, 1]], dtype=bool)
    lab, n = ndimage.label(mask, structure=FOUR)
    assert n == 3
    assert _first_pixels(lab).tolist() == [0, 1, 3, 10]
    assert _first_pixels(np.array([[1, 0], [0, 2]])).tolist() == [0, 0, 3]


def test_roots_are_the_smallest_node_of_each_component():
    # 0; 1-5-3 (a path); 2-4; 6 alone.
    a = np.array([5, 3, 4])
    b = np.array([1, 5, 2])
    assert _roots(7, a, b).tolist() == [0, 1, 2, 1, 2, 1, 6]
    # A long path numbered against its order still ends at its smallest node.
    order = np.random.default_rng(0).permutation(1000)
    assert set(_roots(1000, order[:-1], order[1:]).tolist()) == {0}
