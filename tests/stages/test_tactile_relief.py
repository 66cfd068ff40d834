"""Tactile outline and texturised pattern height maps, on small label arrays."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.boundaries import adjacency, border_distance, border_lines
from tactilemake.stages.tactile_relief import outline_surface, pattern_surface


def halves(rows: int = 6, cols: int = 20) -> np.ndarray:
    labels = np.ones((rows, cols), dtype=np.int32)
    labels[:, cols // 2 :] = 2
    return labels


def test_a_border_is_raised_exactly_line_mm_wide():
    # Border at x = 1.0 mm; pixel centres within 0.5 mm of it: columns 5..14, fully raised.
    z = outline_surface(halves(), 0.1, line_mm=1.0, relief_mm=0.8, base_mm=2.0, smooth_mm=0.0, frame=False)
    expected = np.where((np.arange(20) >= 5) & (np.arange(20) < 15), 2.8, 2.0).astype(np.float32)
    assert z.dtype == np.float32
    assert np.array_equal(z, np.tile(expected, (6, 1)))


def test_a_line_between_pixels_is_antialiased_to_its_width():
    # 0.9 mm: half of column 5 and 14 rise; the line still holds 0.9 mm of height per row.
    z = outline_surface(halves(), 0.1, line_mm=0.9, relief_mm=1.0, base_mm=1.0, smooth_mm=0.0, frame=False)
    row = z[0] - 1.0
    assert row[5] == pytest.approx(0.5) and row[14] == pytest.approx(0.5)
    assert float(row.sum()) * 0.1 == pytest.approx(0.9)


def test_smoothing_keeps_the_crest_and_the_half_height_width():
    labels = halves(rows=4, cols=80)
    z = outline_surface(labels, 0.05, line_mm=1.0, relief_mm=0.8, base_mm=2.0, smooth_mm=0.15, frame=False)
    row = z[2] - 2.0
    assert row.max() == pytest.approx(0.8, abs=0.002)
    assert float((row >= 0.4).sum()) * 0.05 == pytest.approx(1.0, abs=0.051)


def test_the_frame_runs_inside_the_edge():
    z = outline_surface(
        np.ones((30, 30), np.int32), 0.1, line_mm=1.0, relief_mm=1.0, base_mm=1.0, smooth_mm=0.0
    )
    assert np.allclose(z[:, :10], 2.0) and np.allclose(z[:10, :], 2.0)
    assert np.allclose(z[10:20, 10:20], 1.0)


def test_textures_keep_the_gap_from_the_outlines_and_outlines_stand_higher():
    labels = halves(rows=200, cols=200)
    z = pattern_surface(labels, ["solid", "grid"], 0.1, line_mm=1.0, gap_mm=2.0, smooth_mm=0.0, frame=False)
    dist = border_distance(labels, 0.1)
    raised = z - 2.0
    assert raised.max() == pytest.approx(0.78)
    texture = (raised > 0) & (dist > 0.5)
    assert np.all(dist[texture] >= 2.5 - 0.05)  # line half width + gap, less half a pixel
    assert np.allclose(raised[dist > 2.6][labels[dist > 2.6] == 1], 0.6)  # solid: everywhere 0.6
    assert raised[(labels == 2) & (dist > 2.6)].max() == pytest.approx(0.6)


def test_border_geometry_of_three_areas():
    labels = np.array([[1, 1, 2, 2], [1, 1, 2, 2], [3, 3, 3, 3]], dtype=np.int32)
    assert adjacency(labels) == [(1, 2, 2), (1, 3, 2), (2, 3, 2)]
    lines = border_lines(labels, 1.0, tolerance_mm=0.0, smooth_px=0.0)
    ends = sorted(tuple(map(tuple, np.round(line[[0, -1]], 6).tolist())) for line in lines)
    assert ends == [((0.0, 2.0), (2.0, 2.0)), ((2.0, 0.0), (2.0, 2.0)), ((2.0, 2.0), (4.0, 2.0))]


def test_bad_arguments_name_themselves():
    with pytest.raises(ValueError, match="pixel_mm must be greater than 0, got 0"):
        outline_surface(halves(), 0)
    with pytest.raises(ValueError, match="textures names 1 areas, but labels go up to 2"):
        pattern_surface(halves(), ["dots"], 0.1)
