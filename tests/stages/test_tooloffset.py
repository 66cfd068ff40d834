"""The cutter-location surface: exact for a ball against the triangulated surface, safe for
flat ends and cones, and safe along raster moves between samples."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tactilemake.stages.cutter import Tool
from tactilemake.stages.tooloffset import cutter_location, main_diagonals, path_heights

P = 0.2


def ball(d: float = 3.0) -> Tool:
    return Tool("ball", "ball", d, 20.0, 0.3, 1.0, 1000.0, 300.0, 18000.0)


def flat(d: float = 3.0) -> Tool:
    return Tool("flat", "flat", d, 20.0, 1.0, 1.0, 1000.0, 300.0, 18000.0)


def tapered() -> Tool:
    return Tool(
        "taper", "tapered", 3.0, 20.0, 0.3, 1.0, 1000.0, 300.0, 18000.0, tip_diameter_mm=1.0, taper_deg=10.0
    )


def steps(rows: int = 24, cols: int = 30, seed: int = 4) -> np.ndarray:
    """Flat areas joined by steep steps (5 mm over one sample), with some noise."""
    rng = np.random.default_rng(seed)
    z = np.full((rows, cols), 5.0)
    z[:, cols // 2 :] += 5.0
    z[rows // 3 : 2 * rows // 3, 4:9] += 3.0
    z[rows // 2 :, :] += np.linspace(0.0, 2.0, cols)[None, :]
    return z + rng.random((rows, cols)) * 0.2


def dense_surface(z: np.ndarray, main: np.ndarray, n: int = 12) -> np.ndarray:
    """(m, 3) points (row, col, z) on the triangulated surface, n per cell side."""
    t = np.linspace(0.0, 1.0, n + 1)
    u, v = np.meshgrid(t, t, indexing="ij")
    u, v = u.ravel(), v.ravel()
    out = []
    for r in range(z.shape[0] - 1):
        for c in range(z.shape[1] - 1):
            z00, z01, z10, z11 = z[r, c], z[r, c + 1], z[r + 1, c], z[r + 1, c + 1]
            if main[r, c]:
                h = np.where(
                    u <= v, z00 + v * (z01 - z00) + u * (z11 - z01), z00 + u * (z10 - z00) + v * (z11 - z10)
                )
            else:
                h = np.where(
                    u + v <= 1,
                    z00 + v * (z01 - z00) + u * (z10 - z00),
                    z11 + (1 - v) * (z10 - z11) + (1 - u) * (z01 - z11),
                )
            out.append(np.column_stack([r + u, c + v, h]))
    return np.concatenate(out)


def brute(points: np.ndarray, tool: Tool, centres: np.ndarray) -> np.ndarray:
    """A lower bound of the exact cutter location: the tool dropped on many surface points."""
    out = np.empty(len(centres))
    reach = tool.radius_mm / P
    for i, (r, c) in enumerate(centres):
        box = points[(np.abs(points[:, 0] - r) <= reach) & (np.abs(points[:, 1] - c) <= reach)]
        d = np.hypot(box[:, 0] - r, box[:, 1] - c) * P
        near = d <= tool.radius_mm
        out[i] = (box[near, 2] - tool.profile(d[near])).max()
    return out


def test_a_plane_lifts_a_ball_by_r_times_sqrt_1_plus_g2_minus_1():
    rr, cc = np.mgrid[0:30, 0:30]
    g = (0.3, -0.4)
    z = 10 + g[0] * rr * P + g[1] * cc * P
    cl = cutter_location(z, P, ball())
    lift = 1.5 * (math.sqrt(1 + 0.25) - 1)
    inner = (slice(10, 20), slice(10, 20))
    assert np.allclose(cl[inner], z[inner] + lift, atol=1e-12)


def test_a_single_spike_is_the_ball_upside_down():
    z = np.zeros((21, 21))
    z[10, 10] = 4.0
    cl = cutter_location(z, P, ball())
    d = np.hypot(*(np.mgrid[0:21, 0:21] - 10)) * P
    expect = np.where(d <= 1.5, 4.0 - (1.5 - np.sqrt(np.maximum(2.25 - d * d, 0))), 0.0)
    # the spike's four triangles are also touched on their flanks; those contacts are lower
    # than the apex except beyond the ball's reach of it
    assert cl[10, 10] == 4.0
    assert np.allclose(cl[d <= 1.2], expect[d <= 1.2], atol=1e-12)
    assert (cl >= expect - 1e-12).all()


@pytest.mark.parametrize("diagonal", ["main", "anti", "upper"])
def test_ball_matches_a_dense_drop_on_the_triangles(diagonal):
    z = steps()
    tool = ball()
    cl = cutter_location(z, P, tool, diagonal=diagonal)
    pts = dense_surface(z, main_diagonals(z, diagonal))
    centres = np.array([(r, c) for r in range(2, 22, 3) for c in range(1, 29, 2)])
    low = brute(pts, tool, centres)
    mine = cl[centres[:, 0], centres[:, 1]]
    assert (mine >= low - 1e-9).all()  # never below a real contact: no gouge
    assert (mine - low).max() < 0.02  # and the dense drop comes close to it (it samples the facets)


def test_ball_against_opencamlib():
    ocl = pytest.importorskip("opencamlib")
    z = steps(16, 18)
    main = main_diagonals(z, "main")
    s = ocl.STLSurf()
    pt = lambda r, c: ocl.Point(c * P, r * P, float(z[r, c]))  # noqa: E731
    for r in range(z.shape[0] - 1):
        for c in range(z.shape[1] - 1):
            s.addTriangle(ocl.Triangle(pt(r, c), pt(r, c + 1), pt(r + 1, c + 1)))
            s.addTriangle(ocl.Triangle(pt(r, c), pt(r + 1, c), pt(r + 1, c + 1)))
    assert main.all()
    bdc = ocl.BatchDropCutter()
    bdc.setSTL(s)
    bdc.setCutter(ocl.BallCutter(3.0, 20.0))
    centres = [(r, c) for r in range(0, 16, 3) for c in range(0, 18, 2)]
    for r, c in centres:
        bdc.appendPoint(ocl.CLPoint(c * P, r * P, -100.0))
    bdc.run()
    theirs = np.array([q.z for q in bdc.getCLPoints()])
    mine = cutter_location(z, P, ball(), diagonal="main")[tuple(np.array(centres).T)]
    assert np.abs(mine - theirs).max() < 1e-9


def test_grid_points_alone_miss_the_steep_facets():
    """A dilation over the samples only lets the ball into the facets of a step: a gouge."""
    z = np.full((20, 20), 5.0)
    z[:, 10:] = 10.0
    z[8:, 9] = 9.0  # a diagonal run of steep facets
    cl = cutter_location(z, P, ball())
    rr, cc = np.mgrid[-7:8, -7:8]
    d = np.hypot(rr, cc) * P
    keep = d <= 1.5
    pad = np.pad(z, 7, constant_values=-np.inf)
    vertex = np.max(
        [
            pad[7 + a : 27 + a, 7 + b : 27 + b] - (1.5 - math.sqrt(2.25 - (dd) ** 2))
            for a, b, dd in zip(rr[keep], cc[keep], d[keep], strict=True)
        ],
        axis=0,
    )
    assert (cl >= vertex - 1e-12).all()
    assert (cl - vertex).max() > 0.3


def test_flat_end_takes_the_highest_corner_of_every_cell_it_reaches():
    z = np.zeros((15, 15))
    z[7, 7] = 2.0
    cl = cutter_location(z, P, flat(1.0))
    d = np.hypot(*(np.mgrid[0:15, 0:15] - 7)) * P
    assert (cl[d <= 0.5] == 2.0).all()  # the spike under the flat bottom
    assert (cl[d > 0.5 + 2 * P] == 0.0).all()  # beyond any cell holding it
    centres = np.argwhere(np.ones((15, 15)))[::3]
    low = brute(dense_surface(z, main_diagonals(z)), flat(1.0), centres)
    assert (cl[centres[:, 0], centres[:, 1]] >= low - 1e-12).all()


def test_tapered_ball_is_never_below_a_dense_drop():
    z = steps()
    tool = tapered()
    cl = cutter_location(z, P, tool)
    centres = np.array([(r, c) for r in range(2, 22, 4) for c in range(1, 29, 3)])
    low = brute(dense_surface(z, main_diagonals(z, "upper"), 8), tool, centres)
    mine = cl[centres[:, 0], centres[:, 1]]
    assert (mine >= low - 1e-9).all()
    assert (mine >= cutter_location(z, P, ball(1.0))[centres[:, 0], centres[:, 1]] - 1e-12).all()


@pytest.mark.parametrize("make", [ball, tapered, flat])
@pytest.mark.parametrize("along", ["x", "y"])
def test_straight_moves_between_path_heights_stay_clear(make, along):
    """Along each line, the straight move between two samples never drops into the surface:
    checked against the tool dropped on many surface points at 12 places on every move."""
    z = steps(14, 16, seed=9)
    tool = make()
    heights = path_heights(z, P, tool, along=along)
    assert (heights >= cutter_location(z, P, tool) - 1e-12).all()
    pts = dense_surface(z, main_diagonals(z, "upper"), 8)
    t = np.linspace(0, 1, 9)[1:-1]
    for line in (0, 5, 13):
        if along == "x":
            a, b = np.array([(line, c) for c in range(15)]), np.array([(line, c + 1) for c in range(15)])
        else:
            a, b = np.array([(r, line) for r in range(13)]), np.array([(r + 1, line) for r in range(13)])
        for ti in t:
            centres = a + (b - a) * ti
            chord = heights[a[:, 0], a[:, 1]] * (1 - ti) + heights[b[:, 0], b[:, 1]] * ti
            assert (chord >= brute(pts, tool, centres) - 1e-9).all()
