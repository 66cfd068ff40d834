"""Braille on a page: dots at the BANA pitches, domes of the right size, labels where they fit."""

import numpy as np
import pytest

from tactilemake.core.braille import BLANK, ueb_grade1
from tactilemake.stages.braille_cells import Cells, domes, dot_centres, fit_block, key_names, wrap


def test_dots_of_a_word_at_the_bana_pitches():
    cells = ueb_grade1("ab")  # a = dot 1, b = dots 1 2
    centres = dot_centres([cells], 10.0, 20.0)
    np.testing.assert_allclose(centres, [[10.72, 20.72], [16.92, 20.72], [16.92, 23.22]])
    second_line = dot_centres(["", cells], 0.0, 0.0)
    assert second_line[:, 1].min() == pytest.approx(0.72 + 10.0)  # line pitch 10 mm


def test_block_size():
    assert Cells().size(["\u2801" * 3]) == pytest.approx((2 * 6.2 + 2.5 + 1.44, 2 * 2.5 + 1.44))
    assert Cells().size(["\u2801", "\u2801"]) == pytest.approx((2.5 + 1.44, 10 + 5 + 1.44))


def test_wrap_at_blank_cells():
    text = BLANK.join(["\u2801" * 3, "\u2803" * 2, "\u2809" * 7])
    assert wrap(text, 6) == ["\u2801" * 3 + BLANK + "\u2803" * 2, "\u2809" * 6, "\u2809"]


def test_domes_are_spherical_caps_of_base_and_height():
    z = domes((41, 41), 0.05, np.array([[1.0, 1.0]]))
    assert z.max() == pytest.approx(0.48, abs=1e-6)
    raised = z > 0
    across = raised[20].sum() * 0.05  # row through the centre
    assert across == pytest.approx(1.44, abs=0.1)
    assert z[20, 20 + 15] == 0.0  # 0.75 mm from the centre is beyond the base radius 0.72


def test_fit_block_keeps_clearance_and_prefers_near():
    free = np.ones((100, 200), bool)
    free[:, 100] = False  # a line down the middle
    at = fit_block(free, 0.5, (10.0, 5.0), 3.0, near_rc=(50, 110))
    assert at is not None
    x, y = at
    # right of the line by the clearance at least, and the block inside the page less the clearance
    assert x >= 50.0 + 3.0
    assert x + 10.0 <= 100.0 - 3.0 + 0.5
    assert y >= 3.0 and y + 5.0 <= 50.0 - 3.0 + 0.5
    assert fit_block(free, 0.5, (60.0, 5.0), 3.0, near_rc=(50, 50)) is None  # wider than either half


def test_key_names():
    assert key_names(3) == ["a", "b", "c"]
    assert key_names(28)[-3:] == ["z", "aa", "ab"]
