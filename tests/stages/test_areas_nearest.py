"""nearest_label: the nearest label at a few pixels, from windows, exactly as fill_borders gives it."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.errors import DrawingProblem
from tactilemake.stages.areas import fill_borders, nearest_label


@pytest.mark.parametrize("seed", range(40))
def test_windows_give_the_whole_images_answer_ties_included(seed):
    """Sparse labels on a lattice make many equidistant candidates; margin 1 forces windows that
    are too small at first, so the widening is exercised too, and tile 4 many windows."""
    rng = np.random.default_rng(seed)
    rows, cols = rng.integers(5, 60, size=2)
    labels = np.zeros((rows, cols), dtype=np.int32)
    step = int(rng.integers(2, 7))
    lattice = np.zeros((rows, cols), dtype=bool)
    lattice[::step, ::step] = True
    keep = lattice & (rng.random((rows, cols)) < 0.6)
    if not keep.any():
        keep[0, 0] = True
    labels[keep] = rng.integers(1, 5, size=int(keep.sum()))
    where = (labels == 0) & (rng.random((rows, cols)) < 0.15)
    expected = fill_borders(labels)[where]
    for tile in (4, 64):
        for margin in (1, 3, 8):
            assert np.array_equal(nearest_label(labels, where, tile=tile, margin=margin), expected)


def test_a_tie_goes_where_the_whole_transform_sends_it():
    # Pixel (2, 2) is 2 from label 1 (left), label 2 (right), label 3 (above) and label 4 (below).
    labels = np.zeros((5, 5), dtype=np.int32)
    labels[2, 0], labels[2, 4], labels[0, 2], labels[4, 2] = 1, 2, 3, 4
    where = np.zeros((5, 5), dtype=bool)
    where[2, 2] = True
    assert nearest_label(labels, where, margin=1).tolist() == fill_borders(labels)[where].tolist()


def test_no_label_anywhere_is_a_drawing_problem():
    where = np.zeros((4, 4), dtype=bool)
    where[1, 1] = True
    with pytest.raises(DrawingProblem, match="no area interiors"):
        nearest_label(np.zeros((4, 4), dtype=np.int32), where)


def test_nothing_asked_is_nothing_returned():
    labels = np.ones((3, 3), dtype=np.int32)
    assert nearest_label(labels, np.zeros((3, 3), dtype=bool)).shape == (0,)
