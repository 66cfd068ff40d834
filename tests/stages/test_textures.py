"""The texture library: guideline numbers, and raster and vector forms that agree."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from tactilemake.stages.textures import MIN_ELEMENT_MM, MIN_GAP_MM, PALETTE, TEXTURES, texture, texture_in

PATTERNS = [t for t in TEXTURES.values() if t.kind != "solid"]


def test_the_library_has_the_issues_patterns():
    kinds = {t.kind for t in TEXTURES.values()}
    assert {"dots", "lines", "grid", "basket", "waves", "solid"} <= kinds
    assert {t.angle_deg for t in TEXTURES.values() if t.kind == "lines"} >= {45.0, 135.0}
    assert len(TEXTURES) >= 6 and PALETTE[0] == "dots"


@pytest.mark.parametrize("tex", PATTERNS, ids=lambda t: t.name)
def test_elements_keep_the_guideline_numbers(tex):
    assert tex.width_mm >= MIN_ELEMENT_MM
    assert tex.gap_mm >= MIN_GAP_MM


def _measure(mask: np.ndarray, px: float) -> tuple[float, float]:
    """(least element width, least gap between elements) of a raster, mm, by EDT."""
    from scipy import ndimage

    # Width: twice the largest inscribed radius of the thinnest element part (ridge of the EDT).
    inside = ndimage.distance_transform_edt(mask)
    ridge = mask & (inside >= ndimage.maximum_filter(inside, size=3))
    ridge &= ndimage.binary_erosion(mask, iterations=2)  # not the pixels at the patch's edge
    width = 2 * float(np.percentile(inside[ridge], 1)) * px
    labels, n = ndimage.label(mask)
    # Gap: grow every element until two meet; the distance grown is half the gap.
    _, (ri, ci) = ndimage.distance_transform_edt(~mask, return_indices=True)
    owner = labels[ri, ci]
    meet = (owner[:, 1:] != owner[:, :-1]) | np.zeros_like(owner[:, 1:], dtype=bool)
    dist = ndimage.distance_transform_edt(~mask)
    gaps = (dist[:, 1:] + dist[:, :-1])[meet]
    gap = (float(gaps.min()) + 1) * px if n > 1 and gaps.size else np.inf
    return width, gap


@pytest.mark.parametrize("tex", PATTERNS, ids=lambda t: t.name)
def test_measured_on_the_raster_elements_are_wide_and_apart(tex):
    px = 0.05
    ys, xs = np.mgrid[0:400, 0:400]
    cover = tex.coverage((xs + 0.5) * px + 0.3, (ys + 0.5) * px + 0.7, px)
    width, gap = _measure(cover >= 0.5, px)
    assert width >= tex.width_mm - 2 * px
    if tex.kind != "grid":  # the grid is one element
        assert gap >= min(tex.gap_mm, 2.5) - 2 * px


@pytest.mark.parametrize("tex", list(TEXTURES.values()), ids=lambda t: t.name)
def test_vector_and_raster_forms_agree(tex):
    px = 0.05
    ys, xs = np.mgrid[0:400, 0:500]
    x, y = (xs + 0.5) * px + 12.3, (ys + 0.5) * px - 4.1
    raster = tex.coverage(x, y, px) >= 0.5
    shapes = tex.shapes((12.3, -4.1, 12.3 + 25, -4.1 + 20))
    vector = shapely.contains_xy(shapes, x, y)
    assert (raster != vector).mean() < 0.006  # only edge pixels differ (waves: a 1st-order distance)
    assert 0.05 < raster.mean() <= 1.0


def test_solid_covers_everything_and_unknown_names_list_the_known():
    assert texture("solid").coverage(np.zeros(3), np.zeros(3), 0.1).tolist() == [1.0, 1.0, 1.0]
    with pytest.raises(ValueError, match=r"unknown texture 'stripes' \(known: dots, lines_45, grid"):
        texture("stripes")


def test_clipping_to_a_region_drops_slivers_and_keeps_whole_dots():
    region = shapely.box(0, 0, 20, 10)
    dots = texture_in(texture("dots"), region)
    assert dots.within(region)
    parts = shapely.get_parts(dots)
    assert np.allclose(shapely.area(parts), np.pi * 0.25, rtol=0.02)  # every dot whole
    lines = texture_in(texture("lines_45"), region, min_width_mm=0.5)
    assert lines.within(region.buffer(1e-6))
    # Nothing thinner than 0.5 mm: an inward buffer by just under half of it leaves every part.
    for part in shapely.get_parts(lines):
        assert not part.buffer(-0.22).is_empty  # (the opening's disc is an octagon)
