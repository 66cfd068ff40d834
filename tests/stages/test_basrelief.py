"""Depth compression: the Poisson solve, the relief's bounds and outline walls, and small details
kept far better than by the plain linear scale at the same relief depth."""

import numpy as np
import pytest

from tactilemake.stages.basrelief import gradient_relief, linear_relief, solve_poisson


def test_poisson_gives_back_a_surface_from_its_exact_differences():
    rng = np.random.default_rng(1)
    surface = rng.normal(size=(37, 53)).cumsum(axis=0).cumsum(axis=1)
    r = solve_poisson(np.diff(surface, axis=1), np.diff(surface, axis=0))
    np.testing.assert_allclose(r, surface - surface.mean(), atol=1e-9)


def scene(px=0.5):
    """A deep scene seen from the front: a flat panel 20 mm deep with a small bump (a 1 mm
    spherical cap, 8 mm across) at its centre, and a post 300 mm nearer the viewer beside it.

    Returns height (H, W), covered (H, W), the bump's mask and the mask of its surrounding ring."""
    rows, cols = 161, 241
    y, x = np.mgrid[0:rows, 0:cols] * px
    height = np.zeros((rows, cols))
    covered = np.zeros((rows, cols), bool)
    panel = (x >= 10) & (x <= 80) & (y >= 10) & (y <= 70)
    covered |= panel
    height[panel] = 20.0
    d2 = (x - 45) ** 2 + (y - 40) ** 2
    cap_r, cap_h = 4.0, 1.0
    sphere_r = (cap_r**2 + cap_h**2) / (2 * cap_h)
    bump = d2 < cap_r**2
    height[bump] += np.sqrt(sphere_r**2 - d2[bump]) - (sphere_r - cap_h)
    post = (x >= 95) & (x <= 110) & (y >= 10) & (y <= 70)
    covered |= post
    height[post] = 320.0
    ring = (d2 > 6**2) & (d2 < 8**2)
    return height, covered, d2 < 0.5**2, ring


def bump_height(relief, top, ring):
    return float(relief[top].mean() - relief[ring].mean())


def test_a_small_bump_keeps_a_far_larger_share_of_its_height_than_linearly():
    height, covered, top, ring = scene()
    kw = dict(pixel_mm=0.5, relief_mm=5.0, wall_mm=0.8)
    grad = gradient_relief(height, covered, **kw)
    lin = linear_relief(height, covered, **kw)
    assert grad.max() == pytest.approx(5.0) and lin.max() == pytest.approx(5.0)
    # Linearly, 1 mm of 300 becomes (5 - 0.8) / 300 mm.
    assert bump_height(lin, top, ring) == pytest.approx(4.2 / 300, rel=0.05)
    # In the gradient domain it keeps a tenth of the relief's depth and more.
    assert bump_height(grad, top, ring) > 0.5
    assert bump_height(grad, top, ring) > 30 * bump_height(lin, top, ring)
    # The order in depth survives the compression: the post stands above the panel.
    assert grad[80, 200:210].min() > grad[80, 40:60].max() + 0.5


@pytest.mark.parametrize("method", [gradient_relief, linear_relief])
def test_background_flat_and_no_wall_taller_than_the_limit(method):
    height, covered, _top, _ring = scene()
    relief = method(height, covered, pixel_mm=0.5, relief_mm=5.0, wall_mm=0.8)
    assert (relief[~covered] == 0).all()
    assert relief.min() == 0 and relief.max() <= 5.0 + 1e-12
    assert relief[covered].min() >= 0.8 - 1e-12  # the object stands at least wall_mm high
    # Every step between an object sample and a background neighbour is at most wall_mm.
    steps = []
    for axis in (0, 1):
        a, b = np.swapaxes(relief, 0, axis), np.swapaxes(covered, 0, axis)
        edge = b[1:] != b[:-1]
        steps.append(np.abs(a[1:] - a[:-1])[edge])
    assert np.concatenate(steps).max() == pytest.approx(0.8)


def test_outline_rises_at_most_at_the_outline_slope():
    height, covered, _top, _ring = scene()
    relief = gradient_relief(height, covered, pixel_mm=0.5, relief_mm=5.0, wall_mm=0.8, outline_slope=0.5)
    # Along the post's middle row, from its left edge inwards: 0.8 at the edge, then <= 0.5 mm per mm.
    row = relief[80, 190:222]
    assert row[0] == pytest.approx(0.8)
    assert (np.diff(row[:8]) <= 0.5 * 0.5 + 1e-12).all()


def test_an_empty_view_is_flat():
    assert (
        gradient_relief(np.zeros((4, 5)), np.zeros((4, 5), bool), pixel_mm=1, relief_mm=5, wall_mm=1) == 0
    ).all()
