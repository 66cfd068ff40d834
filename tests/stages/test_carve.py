"""Simulated carving: exact dimples, the scallops a raster leaves, and the comparison."""

from __future__ import annotations

import numpy as np

from tactilemake.stages.carve import _samples, carve, compare
from tactilemake.stages.cutter import Tool
from tactilemake.stages.toolpaths import finishing_pass

BALL = Tool("ball3", "ball", 3.0, 20.0, 0.4, 1.0, 1500.0, 400.0, 18000.0)
FLAT = Tool("flat2", "flat", 2.0, 20.0, 0.8, 1.0, 1500.0, 400.0, 18000.0)


def test_a_plunge_leaves_the_ball_and_a_flat_end_its_disc():
    block = np.full((21, 21), 10.0)
    pts = np.array([[2.0, 2.0, 20.0], [2.0, 2.0, 9.0], [2.0, 2.0, 20.0]])
    out = carve(block, 0.2, [(BALL, pts)], step_mm=0.1)
    r, c = np.mgrid[0:21, 0:21]
    d = np.hypot(r - 10, c - 10) * 0.2
    expect = np.where(d <= 1.5, np.minimum(10.0, 9.0 + 1.5 - np.sqrt(np.maximum(2.25 - d * d, 0))), 10.0)
    assert np.allclose(out, expect, atol=1e-12)
    out = carve(
        block, 0.2, [(FLAT, pts + np.array([0.1, 0.0, 0.0]))], step_mm=0.1
    )  # off the grid by half a sample
    assert np.array_equal(out == 9.0, np.hypot(r - 10, c - 10.5) * 0.2 <= 1.0)


def test_moves_are_sampled_at_the_step_and_at_both_ends():
    s = _samples(np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]), 0.3)
    assert np.allclose(s[:, 0], [0, 0.25, 0.5, 0.75, 1.0, 1.0])
    assert np.allclose(s[:, 2], [1, 0.75, 0.5, 0.25, 0.0, 0.0])


def test_a_raster_over_a_plane_leaves_only_its_scallops():
    z = np.full((41, 50), 5.0)  # lines on the even rows
    p = finishing_pass(z, 0.2, BALL, safe_z_mm=10.0)
    carved = carve(np.full(z.shape, 6.0), 0.2, [(BALL, p.points)], step_mm=0.1)
    left = carved - z
    assert np.abs(left[::2]).max() <= 1e-9  # on the lines: down to the surface
    cusp = 1.5 - np.sqrt(1.5**2 - 0.2**2)  # halfway between lines 0.4 mm apart
    assert np.allclose(left[1::2, 1:-1], cusp, atol=1e-9)  # (the links between lines run at the ends)
    check = compare(z, carved, 0.2)
    assert check.gouge_mm == 0.0 and abs(check.excess_mm - cusp) < 1e-9


def test_compare_finds_the_deepest_and_the_highest_place():
    target = np.zeros((3, 4))
    carved = np.zeros((3, 4))
    carved[0, 3] = -0.02
    carved[2, 1] = 0.5
    c = compare(target, carved, 0.5)
    assert (c.gouge_mm, c.gouge_at, c.excess_mm, c.excess_at) == (0.02, (1.5, 1.0), 0.5, (0.5, 0.0))
