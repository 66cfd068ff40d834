"""Braille on a relief: rough ground, flat pads, domed dots measured back, lead lines, the key plate."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.braille import cell
from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.stages.key_plate import key_lines, plate_heights
from tactilemake.stages.relief_labels import Block, label_surface, rough_ground
from tactilemake.stages.relief_mesh import check_solid, mesh_surface, surface_error

PX = 0.2
A = cell(1)  # one dot
FULL = cell(1, 2, 3, 4, 5, 6)  # six dots
BLANK = "\u2800"


def _dot_mask(rows: tuple[int, int], cols: tuple[int, int], centre: np.ndarray) -> np.ndarray:
    """True on the samples of the window under a dot's base (plus a pixel)."""
    y = np.arange(*rows)[:, None] * PX
    x = np.arange(*cols)[None, :] * PX
    return np.asarray(np.hypot(x - centre[0], y - centre[1]) < 0.72)


def test_rough_ground_marks_a_raised_line_and_leaves_gentle_texture():
    z = np.full((9, 12), 2.0, dtype=np.float32)
    z[:, 6] = 2.8  # a 0.8 mm line
    z[0:3, 0:3] += np.float32(0.1)  # texture within bump_mm
    blocked = rough_ground(z, 0.5, bump_mm=0.3, window_mm=1.5)  # a 3 x 3 window
    expected = np.zeros((9, 12), dtype=bool)
    expected[:, 5:8] = True
    assert np.array_equal(blocked, expected)


def _one_dot(ground: np.ndarray, base_mm: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    size = Cells().size([A])
    z = label_surface(ground, PX, base_mm, [Block((A,), (4.0, 4.0), size)])
    return z, dot_centres([A], 4.0, 4.0)[0]


def test_a_dot_measures_1_44_mm_across_and_0_48_mm_high_on_its_pad():
    ground = np.full((60, 60), 3.0, dtype=np.float32)
    z, (x, y) = _one_dot(ground)
    r, c = round(y / PX), round(x / PX)
    assert abs(float(z[r, c]) - 3.0 - 0.48) <= 0.02
    row = z[r] - 3.0
    across = np.flatnonzero(row > 1e-6)
    width = (across[-1] - across[0] + 2) * PX  # the dome starts between the last flat samples
    assert abs(width - 1.44) <= PX
    assert float(z.min()) == pytest.approx(3.0)


def test_the_pad_is_flat_at_the_median_of_the_ground_under_it():
    rows, cols = np.mgrid[0:80, 0:80]
    ground = (3.0 + 0.1 * ((rows + cols) % 2)).astype(np.float32)  # a fine checker, 0.1 mm
    size = Cells().size([A])
    z = label_surface(ground, PX, 2.0, [Block((A,), (6.0, 6.0), size)], pad_mm=0.75)
    # the pad: 0.75 mm beyond the block; the dot's own samples excluded
    r0, r1 = int(np.ceil((6.0 - 0.75) / PX)), int((6.0 + size[1] + 0.75) / PX)
    c0, c1 = int(np.ceil((6.0 - 0.75) / PX)), int((6.0 + size[0] + 0.75) / PX)
    pad = z[r0 : r1 + 1, c0 : c1 + 1]
    dot = _dot_mask((r0, r1 + 1), (c0, c1 + 1), dot_centres([A], 6.0, 6.0)[0])
    level = np.float32(np.median(ground[r0 : r1 + 1, c0 : c1 + 1]))
    assert np.all(pad[~dot] == level)
    assert np.all(pad[dot] > level) and dot.sum() > 20
    # far from the pad the ground is untouched
    assert np.array_equal(z[:, 70:], ground[:, 70:])


def test_the_pad_never_cuts_below_the_base():
    ground = np.full((60, 60), 2.0, dtype=np.float32)
    ground[::2] = 5.0  # half the samples on the plate, half 3 mm up: the median is 3.5
    ground[:30] = 2.0  # the block's ground is mostly the plate
    z, _ = _one_dot(ground, base_mm=2.0)
    assert float(z.min()) >= 2.0


def test_a_lead_line_is_at_least_0_5_mm_wide_at_half_height_and_stops_at_the_pad():
    ground = np.full((150, 150), 3.0, dtype=np.float32)
    size = Cells().size([A])
    at = (2.0, 2.0)
    centre = (at[0] + size[0] / 2, at[1] + size[1] / 2)
    block = Block((A,), at, size, (centre, (centre[0], 25.0)))
    z = label_surface(ground, PX, 2.0, [block], lead_width_mm=0.8, lead_height_mm=0.5)
    row = z[round(20.0 / PX)] - 3.0  # across the vertical lead, 20 mm down
    assert float(row.max()) == pytest.approx(0.5)
    half = np.flatnonzero(row >= 0.25)
    assert 0.5 <= (half[-1] - half[0] + 1) * PX <= 0.8 + PX
    # inside the pad, the lead line is not raised: only the dot rises above the pad
    r0, r1 = round(at[1] / PX), round((at[1] + size[1]) / PX)
    c0, c1 = round(at[0] / PX), round((at[0] + size[0]) / PX)
    pad = z[r0:r1, c0:c1]
    dot = _dot_mask((r0, r1), (c0, c1), dot_centres([A], *at)[0])
    assert np.all(pad[~dot] == np.float32(3.0))


def test_lead_lines_thinner_than_half_a_millimetre_are_refused():
    with pytest.raises(ValueError, match=r"lead_width_mm must be at least 0\.5"):
        label_surface(np.ones((4, 4), np.float32), PX, 1.0, [], lead_width_mm=0.4)


def test_the_mesh_keeps_the_domes_within_its_error():
    ground = np.full((90, 120), 3.0, dtype=np.float32)
    lines = [FULL + BLANK + A]
    size = Cells().size(lines)
    z = label_surface(ground, PX, 2.0, [Block(tuple(lines), (5.0, 5.0), size)])
    vertices, faces, error = mesh_surface(z, PX, 0.05)
    assert error <= 0.05
    assert surface_error(z, vertices, faces, PX) <= 0.05 + 1e-9
    assert check_solid(vertices, faces) > 0
    # every dot's top is a vertex of the mesh, 0.48 mm above the pad (within the mesh error)
    rows = z.shape[0]
    for x, y in dot_centres(lines, 5.0, 5.0):
        near = (np.abs(vertices[:, 0] - x) < 0.3) & (np.abs(vertices[:, 1] - (rows - 1) * PX + y) < 0.3)
        top = float(vertices[near, 2].max())
        assert abs(top - 3.0 - 0.48) <= 0.02 + 0.05


def test_key_lines_indent_a_long_label_under_its_first_cell():
    key = cell(1)
    assert key_lines([(key, ["xy", "z"]), ("", ["w"])]) == [key + BLANK + "xy", BLANK * 2 + "z", "w"]


def test_the_key_plate_is_a_watertight_plate_with_one_dome_per_dot():
    from scipy import ndimage

    lines = key_lines([(cell(1), [FULL]), (cell(1, 2), [A + A])])
    z = plate_heights(lines, pixel_mm=0.1, plate_mm=2.0, margin_mm=6.0)
    width, height = Cells().size(lines)
    assert z.shape == (np.ceil((height + 12) / 0.1) + 1, np.ceil((width + 12) / 0.1) + 1)
    assert float(z.min()) == pytest.approx(2.0)
    assert float(z.max()) == pytest.approx(2.48, abs=0.005)
    _, count = ndimage.label(z > 2.0 + 1e-6)
    assert count == 1 + 6 + 2 + 2  # key a, the full cell, key b, two a's
    vertices, faces, _ = mesh_surface(z, 0.1, 0.02)
    volume = check_solid(vertices, faces)
    plate = (z.shape[1] - 1) * 0.1 * (z.shape[0] - 1) * 0.1 * 2.0
    assert plate + 11 * 0.4 < volume < plate + 11 * 0.5  # a cap of 1.44 x 0.48 mm: 0.449 mm^3
