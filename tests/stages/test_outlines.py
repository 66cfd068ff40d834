"""trace_rings: outlines of a piece mask in mm. Unsmoothed, they run exactly along pixel edges."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.outlines import signed_area, trace_rings


def bounds(ring: np.ndarray) -> tuple[float, ...]:
    return tuple(round(float(v), 9) for v in (*ring.min(axis=0), *ring.max(axis=0)))


def padded(*text: str) -> np.ndarray:
    return np.pad(np.array([[ch == "#" for ch in line] for line in text]), 1)


RECT = padded("######", "######", "######", "######")  # 4 x 6 pixels
RING = padded(
    "#####",
    "#####",
    "##.##",
    "#####",
    "#####",
)


def test_unsmoothed_rectangle_runs_along_pixel_edges():
    outer, holes = trace_rings(RECT, pixel_mm=0.5, origin=(-1, -1), tolerance_mm=0.0, smooth_px=0)
    assert holes == []
    assert bounds(outer) == (0.0, 0.0, 3.0, 2.0)
    # One point on every pixel edge along the outline: 2 * (6 + 4).
    assert len(outer) == 20
    assert abs(signed_area(outer)) == pytest.approx(24 * 0.25 - 4 * 0.125 * 0.25)  # corners cut


def test_simplified_rectangle_keeps_its_corners_only():
    outer, _ = trace_rings(RECT, pixel_mm=0.5, origin=(-1, -1), tolerance_mm=0.05, smooth_px=0)
    assert len(outer) == 8  # four sides and four cut corners
    assert bounds(outer) == (0.0, 0.0, 3.0, 2.0)


def test_origin_places_the_mask_in_the_image():
    outer, _ = trace_rings(RECT, pixel_mm=0.5, origin=(9, 19), tolerance_mm=0.0, smooth_px=0)
    assert bounds(outer) == (10.0, 5.0, 13.0, 7.0)


def test_hole_and_orientation():
    outer, holes = trace_rings(RING, pixel_mm=1.0, origin=(-1, -1), tolerance_mm=0.0, smooth_px=0)
    assert bounds(outer) == (0.0, 0.0, 5.0, 5.0)
    (hole,) = holes
    assert bounds(hole) == (2.0, 2.0, 3.0, 3.0)
    # Counter-clockwise on screen (y down) outside, clockwise inside: opposite signs.
    assert signed_area(outer) < 0 < signed_area(hole)


def test_smoothing_stays_inside_the_pixel_boundary_by_under_half_a_pixel():
    big = np.pad(np.ones((40, 60), dtype=bool), 1)
    outer, _ = trace_rings(big, pixel_mm=0.2, origin=(-1, -1))
    x0, y0, x1, y1 = bounds(outer)
    for got, edge in ((x0, 0.0), (y0, 0.0)):
        assert edge <= got < edge + 0.1
    for got, edge in ((x1, 12.0), (y1, 8.0)):
        assert edge - 0.1 < got <= edge


def test_empty_mask():
    with pytest.raises(ValueError) as info:
        trace_rings(np.zeros((3, 3), dtype=bool), pixel_mm=1.0)
    assert str(info.value) == "mask holds no piece"
