"""An edge PNG traced to SVG by potrace (what Inkscape's Trace Bitmap runs) builds the PNG's areas.

The fixture ``data/traced.png`` is :func:`drawing`; ``data/traced.svg`` is what

    potrace -s data/traced.pbm -o data/traced.svg     (potrace 1.16, Debian bookworm)

made of it, committed so that no test needs potrace. potrace writes each connected black
region as one filled path, its white islands as holes (subpaths wound the other way, under
the nonzero rule), inside ``<g transform="translate(0,120) scale(0.1,-0.1)">`` on a page of
160 x 120 pt: every border there is a fill, and none a stroke.

How close the two must be. potrace fits its curves to the outline of the black pixels:
straight runs stay on pixel edges, corners and curves move by less than a pixel (its polygon
keeps each vertex within half a pixel of the outline; the curve optimiser adds at most 0.2
pixel). Asserted:

1. every pixel whose state changed touches (8-adjacent) a pixel of the other state in the PNG,
   and fewer than 3 % of the PNG's border pixels changed (measured 56 of 2994);
2. the label maps differ only on pixels that are borders in the PNG: label_areas gives each
   border pixel to the nearest area, and moving a border's edges by under a pixel moves where
   it is split by no more (measured 31 pixels);
3. the same area names, no unnamed area in either, the same neighbours;
4. IoU of each area: the disc is the only one with a curved border; were its whole circumference
   (2 pi x 21.5, about 135 pixels) to change hands, its IoU would be (1456 - 135) / (1456 + 135)
   = 0.83; measured 0.980, asserted 0.97. The areas with straight borders lose almost nothing
   (measured 0.9965 and up), asserted 0.995.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from tactilemake.core.pixels import BORDER, FLAT
from tactilemake.io.edges import read_edges
from tactilemake.stages.areas import label_areas

DATA = Path(__file__).resolve().parent / "data"
PNG, SVG = DATA / "traced.png", DATA / "traced.svg"
#: 160 x 120 pixels of 0.25 mm: the SVG is rasterised on the PNG's own grid.
WIDTH_MM, PIXEL_MM = 40.0, 0.25
#: (row, col) seeds; the SVG takes (x, y) in its user units, which are the PNG's pixels.
SEEDS = {"outer": (10, 10), "disc": (60, 40), "upper": (10, 150), "lower": (60, 110), "box": (90, 110)}
ADJACENT = {("disc", "outer"), ("lower", "outer"), ("lower", "upper"), ("box", "lower")}


def drawing() -> np.ndarray:
    """(120, 160) bool, True on borders 3 pixels wide: a frame, a wall at cols 78..80, a ring
    around the disc (radius 20..23 about (60, 40)), a slanted wall splitting the right half
    into upper and lower, and a box in the lower part."""
    rows, cols, w = 120, 160, 3
    yy, xx = np.mgrid[:rows, :cols] + 0.5
    b = np.zeros((rows, cols), dtype=bool)
    b[:w] = b[-w:] = True
    b[:, :w] = b[:, -w:] = True
    b[:, 78:81] = True
    r = np.hypot(yy - 60, xx - 40)
    b |= (r >= 20) & (r < 23)
    across = ((xx - 95) * 120 - yy * 55) / np.hypot(120, 55)  # distance from (95, 0)-(150, 120)
    b |= (np.abs(across) < 1.5) & (xx > 80)
    b[80:83, 100:121] = b[100:103, 100:121] = True
    b[80:103, 100:103] = b[80:103, 118:121] = True
    return b


def write_fixtures() -> None:
    """Write data/traced.png and trace it to data/traced.svg (run by hand; needs potrace)."""
    from PIL import Image

    Image.fromarray(np.where(drawing(), 0, 255).astype(np.uint8)).save(PNG)
    trace(PNG, SVG)


def trace(png: Path, svg: Path) -> None:
    from PIL import Image

    pbm = svg.with_suffix(".pbm")
    Image.open(png).convert("1").save(pbm)
    try:
        subprocess.run(["potrace", "-s", str(pbm), "-o", str(svg)], check=True)
    finally:
        pbm.unlink()


def areas(path: Path, seeds: dict[str, tuple[int, int]] = SEEDS):
    drawing = read_edges(path, path.name, width_mm=WIDTH_MM, pixel_mm=PIXEL_MM)
    if path.suffix == ".svg":
        # Seeds at pixel centres in user units, so that no rounding picks a neighbour.
        seeds = {n: drawing.seed_pixel(c + 0.5, r + 0.5) for n, (r, c) in seeds.items()}
    return drawing, label_areas(drawing.state, seeds)


def neighbours(labels: np.ndarray, names: tuple[str, ...]) -> set[tuple[str, str]]:
    """Pairs of areas that share a 4-connected pixel edge in the label map."""
    pairs = set()
    for a, b in ((labels[:, :-1], labels[:, 1:]), (labels[:-1], labels[1:])):
        differ = a != b
        for i, j in {tuple(sorted(p)) for p in zip(a[differ].tolist(), b[differ].tolist(), strict=True)}:
            pairs.add(tuple(sorted((names[i - 1], names[j - 1]))))
    return pairs


def test_the_fixture_is_the_drawing_and_potrace_made_the_svg():
    from PIL import Image

    assert np.array_equal(np.asarray(Image.open(PNG).convert("L")) < 128, drawing())
    text = SVG.read_text()
    assert "Created by potrace" in text and 'width="160.000000pt"' in text
    assert 'fill="#000000" stroke="none"' in text and "scale(0.100000,-0.100000)" in text


def test_the_traced_svg_builds_the_areas_of_the_png():
    png, png_areas = areas(PNG)
    svg, svg_areas = areas(SVG)
    assert svg.state.shape == png.state.shape == (120, 160)
    assert svg.pixel_mm == png.pixel_mm == PIXEL_MM
    assert svg_areas.names == png_areas.names == tuple(SEEDS)
    assert svg_areas.unnamed == png_areas.unnamed == ()
    # Borders move by at most one pixel: each changed pixel touches one of the other state.
    from scipy import ndimage

    was_border = png.state == BORDER
    changed = was_border != (svg.state == BORDER)
    near_border = ndimage.binary_dilation(was_border, np.ones((3, 3), bool))
    near_inside = ndimage.binary_dilation(~was_border, np.ones((3, 3), bool))
    assert changed.any() and (near_border & near_inside)[changed].all()
    assert changed.sum() < 0.03 * was_border.sum()
    # The label maps differ only on the PNG's borders, shared between the areas either side.
    differ = png_areas.labels != svg_areas.labels
    assert was_border[differ].all()
    for k, name in enumerate(SEEDS, start=1):
        a, b = png_areas.labels == k, svg_areas.labels == k
        assert (a & b).sum() / (a | b).sum() >= (0.97 if name == "disc" else 0.995), name
    assert neighbours(png_areas.labels, png_areas.names) == ADJACENT
    assert neighbours(svg_areas.labels, svg_areas.names) == ADJACENT


def traced_project(root: Path):
    """A project whose spec t.yaml reads the traced SVG, seeds at the centres of SEEDS' pixels."""
    from conftest import Project

    project = Project(root)
    (root / "specs").mkdir(parents=True)
    shutil.copy(SVG, root / "specs" / "traced.svg")
    seeds = "".join(f"  {n}: [{c}.5, {r}.5]\n" for n, (r, c) in SEEDS.items())
    project.write(
        f"title: Traced\nwidth_mm: {WIDTH_MM}\npixel_mm: {PIXEL_MM}\nsource:\n  edges: traced.svg\n"
        f"areas:\n{seeds}depth:\n  - disc > outer\n  - box >2 lower\n"
        "outputs:\n  - kind: layered-depth-diagram\n"
    )
    return project


def test_the_traced_svg_validates(cli, tmp_path):
    """Read by its strokes only, it was: areas.disc: seed lies in the same area as 'outer' (and 3 more)."""
    result = cli("-C", str(traced_project(tmp_path).root), "validate")
    assert (result.code, result.out, result.err) == (0, "1 spec valid\n", "")


@pytest.mark.slow
def test_the_traced_svg_builds_the_areas_of_the_png_end_to_end(cli, tmp_path):
    from tactilemake.core.artifacts import AreaMap

    project = traced_project(tmp_path)
    assert cli("-C", str(project.root), "build").code == 0
    built = AreaMap.load(project.root / "out" / "t" / ".build" / "areas")
    png, png_areas = areas(PNG)
    assert built.names == list(SEEDS) and built.labels.shape == (120, 160)
    assert (png.state == BORDER)[built.labels != png_areas.labels].all()
    assert project.manifest()["heights"] == {"outer": 0, "disc": 1, "upper": 0, "lower": 0, "box": 2}
    assert project.manifest()["unnamed_areas"] == []


@pytest.mark.skipif(shutil.which("potrace") is None, reason="potrace is not installed")
def test_potrace_still_traces_the_png_to_the_fixture(tmp_path):
    """The committed SVG is what this machine's potrace makes of the PNG (by its raster)."""
    trace(PNG, tmp_path / "traced.svg")
    fresh = read_edges(tmp_path / "traced.svg", "traced.svg", width_mm=WIDTH_MM, pixel_mm=PIXEL_MM)
    committed = read_edges(SVG, "traced.svg", width_mm=WIDTH_MM, pixel_mm=PIXEL_MM)
    assert np.array_equal(fresh.state, committed.state)


def test_the_png_and_svg_grid_agree_on_a_seed():
    png = read_edges(PNG, PNG.name, width_mm=WIDTH_MM, pixel_mm=None)
    svg = read_edges(SVG, SVG.name, width_mm=WIDTH_MM, pixel_mm=PIXEL_MM)
    assert png.seed_pixel(40, 60) == svg.seed_pixel(40.5, 60.5) == (60, 40)
    assert svg.state[60, 40] == png.state[60, 40] == FLAT
