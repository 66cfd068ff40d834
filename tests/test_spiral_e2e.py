"""A spiral bend (issue 13): a cyan corridor winding from 'low' up to 'top', three layers
higher, with black walls between its turns. Every wall must be cut, so that the sheet as
cut can take the spiral's shape; the manifest's figures must be the spiral's own."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from conftest import BLACK, CYAN, WHITE, colour_canvas, make_colour_project

from tactilemake.cli import main

SPEC = """\
title: Spiral
pixel_mm: 0.25
source:
  edges: edges.png
areas:
  low: [5, 5]
  corridor: {seed: [30, 100], bend: {t: 1}}
  top: [110, 90]
depth:
  - "top >3 low"
outputs:
  - kind: layered-depth-diagram
"""
#: The corridor's centre line, (x, y) px, from its mouth in 'low' to 'top' at the centre.
PATH = [(30, 199), (30, 30), (170, 30), (170, 170), (50, 170), (50, 50), (150, 50), (150, 150)]
PATH += [(70, 150), (70, 70), (130, 70), (130, 130), (90, 130), (90, 90), (112, 90)]


def spiral() -> np.ndarray:
    """(200, 200, 3): the corridor 12 px wide in a black square (rows and cols 20-179), walls
    8 px (2 mm) between its turns and 4 px around it."""
    rgb = colour_canvas(200, 200)
    rgb[20:180, 20:180] = BLACK
    for (x0, y0), (x1, y1) in itertools.pairwise(PATH):
        r0, r1 = sorted((y0, y1))
        c0, c1 = sorted((x0, x1))
        rgb[r0 - 6 : r1 + 6, c0 - 6 : c1 + 6] = CYAN
    rgb[82:98, 104:118] = WHITE  # 'top', where the corridor ends
    rgb[180:199, 22:38] = WHITE  # the corridor's mouth opens into 'low'
    rgb[199, :] = BLACK
    return rgb


def wall_crossings(rgb: np.ndarray, pixel_mm: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Straight segments (mm) from an open pixel across exactly one wall to the next open
    pixel, along rows and columns, with the corridor on at least one side."""
    black = (rgb == BLACK).all(axis=2)
    cyan = (rgb == CYAN).all(axis=2)
    out = []
    for transpose in (False, True):
        b, c = (black.T, cyan.T) if transpose else (black, cyan)
        for i in range(21, 179):
            # Runs of black along line i: [start, stop) between two open pixels.
            line = b[i]
            starts = np.flatnonzero(line[1:] & ~line[:-1]) + 1
            stops = np.flatnonzero(~line[1:] & line[:-1]) + 1
            for start, stop in zip(starts, stops[stops > starts[0]], strict=False):
                if stop - start <= 10 and (c[i, start - 1] or c[i, stop]):
                    p, q = (i, start - 1), (i, stop)
                    if transpose:
                        p, q = (p[1], p[0]), (q[1], q[0])
                    out.append(tuple(((rc[1] + 0.5) * pixel_mm, (rc[0] + 0.5) * pixel_mm) for rc in (p, q)))
    return out


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("spiral") / "proj"
    project = make_colour_project(root, SPEC, spiral())
    assert main(["-C", str(root), "build"]) == 0
    return project


def test_every_wall_of_the_spiral_is_cut(built):
    import shapely
    from shapely.geometry import LineString, MultiLineString

    from tactilemake.core.artifacts import LayerSet

    layers = LayerSet.load(Path(built.root, "out", "t", ".build", "layers"))
    (sheet,) = [p for p in layers.pieces if p.layer == 0 and p.role == "main"]
    assert sheet.bent and set(sheet.areas) == {"low", "corridor", "top"}
    cuts = MultiLineString(
        [np.vstack([r, r[:1]]) for r in (sheet.outer, *sheet.holes)] + [s for s in sheet.slits]
    )
    crossings = wall_crossings(spiral(), 0.25)
    assert len(crossings) > 1400  # every row and column through every wall
    # Cut: the crossing leaves the sheet, through a slit or where a fragile corner was cut off.
    sheet_cut = shapely.Polygon(sheet.outer, sheet.holes).difference(
        MultiLineString(list(sheet.slits)).buffer(0.01)
    )
    uncut = [seg for seg in crossings if sheet_cut.contains(LineString(seg))]
    assert uncut == []
    # Nothing but the walls is cut: no cut comes nearer the corridor than a wall's edge, away
    # from its two open ends (the mouth, rows 178 on, and where it meets 'top').
    corridor = (spiral() == CYAN).all(axis=2)
    corridor[178:] = False
    corridor[78:102, 98:122] = False
    rows, cols = np.nonzero(corridor)
    points = shapely.points((cols + 0.5) * 0.25, (rows + 0.5) * 0.25)
    assert shapely.distance(points, cuts).min() >= 0.25 - 1e-9


def test_the_spiral_manifest_reports_its_own_figures(built):
    manifest = built.manifest()
    low, high = manifest["heights"]["corridor"]
    assert low == pytest.approx(0.0, abs=0.05) and high == pytest.approx(3.0, abs=0.05)
    assert manifest["heights"]["top"] == 3 and manifest["heights"]["low"] == 0
    # 'top' stands 3 layers up and its layer is 1 mm thick: 4 mm from the bottom.
    assert manifest["total_height_mm"] == 4.0
    assert manifest["verify"]["max_stretch_layers"] == 0.0
    assert set(manifest["verify_notes"]) == set(manifest["verify"])
