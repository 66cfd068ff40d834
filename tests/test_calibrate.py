"""``tactilemake calibrate``: the sheets build, their samples measure back to their values (parsed
from the files written), the same command gives the same bytes, a bad medium is argparse's error."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from tactilemake.cli import main

SVG = "{http://www.w3.org/2000/svg}"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def paths_by_id(svg: Path) -> dict[str, np.ndarray]:
    """id -> (n, 2) every coordinate pair of that path's d (all our paths are M/Z polylines)."""
    out = {}
    for el in ET.parse(svg).getroot().iter(f"{SVG}path"):
        if el.get("id"):
            nums = [float(v) for v in NUMBER.findall(el.get("d", ""))]
            out[el.get("id")] = np.asarray(nums).reshape(-1, 2)
    return out


def extent(xy: np.ndarray) -> tuple[float, float]:
    return (float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1])))


def run(medium: str, out: Path, *extra: str) -> list[str]:
    assert main(["calibrate", "--medium", medium, "-o", str(out), *extra]) == 0
    return sorted(p.name for p in out.iterdir())


@pytest.fixture(scope="module")
def swell(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("swell")
    assert run("swell-paper", out) == [
        "calibration-1.svg",
        "calibration-2.svg",
        "calibration.md",
        "calibration.pdf",
    ]
    return out


def test_swell_line_widths_and_gaps_measure_back(swell):
    page = paths_by_id(swell / "calibration-1.svg")
    widths = [extent(page[f"a{k}"])[0] for k in range(1, 8)]
    assert widths == pytest.approx([0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0], abs=1e-9)
    assert extent(page["a4"])[1] == pytest.approx(15.0)
    # b6 is two 1 mm lines 1/8 inch apart: outer extent = 2 x 1 mm + 3.175 mm (3 decimals in the file)
    assert extent(page["b6"])[0] == pytest.approx(2.0 + 3.175, abs=1e-9)
    assert extent(page["scale-100mm"]) == pytest.approx((100.0, 5.0))


def test_swell_braille_dots_measure_back(swell):
    page = paths_by_id(swell / "calibration-1.svg")
    # d1: base 1.2, pitch 2.3; the sample is a full cell, g, x: the full cell is 2 dots wide.
    xy = page["d1"]
    height = extent(xy)[1]
    assert height == pytest.approx(2 * 2.3 + 1.2, abs=2e-3)
    d16 = page["d16"]  # base 1.8, pitch 2.6: 3 cells, 6.2 mm cell pitch
    assert extent(d16) == pytest.approx((2 * 6.2 + 2.6 + 1.8, 2 * 2.6 + 1.8), abs=2e-3)


def test_swell_pdf_is_two_a4_pages(swell):
    pdf = (swell / "calibration.pdf").read_bytes()
    boxes = re.findall(rb"/MediaBox \[ ?0 0 ([\d.]+) ([\d.]+) ?\]", pdf)
    assert len(boxes) == 2
    for w, h in boxes:  # points: 210 x 297 mm
        assert (float(w) * 25.4 / 72, float(h) * 25.4 / 72) == pytest.approx((210.0, 297.0), abs=0.01)


def test_swell_md_names_samples_and_recipe_fields(swell):
    md = (swell / "calibration.md").read_text(encoding="utf-8")
    assert "| b6 | 3.175 mm |" in md
    assert "`outline-paper.line_mm`" in md
    assert md.count("## Row ") == 9


@pytest.mark.parametrize("page, size", [("a3", (297.0, 420.0)), ("braille", (279.4, 292.1))])
def test_swell_other_pages_carry_the_same_samples_centred(page, size):
    from tactilemake.stages.calibration_swell import swell_sheet

    a4, other = swell_sheet("a4"), swell_sheet(page)
    assert [p.page_mm for p in other.pages] == [size, size]
    shift = round((size[0] - 180.0) / 2, 1) - 15.0  # the layout is 180 mm wide, on a 0.1 mm grid
    for row4, row in zip(a4.rows, other.rows, strict=True):
        for s4, s in zip(row4.samples, row.samples, strict=True):
            assert s.value == s4.value
            assert s.box_mm == pytest.approx(
                (s4.box_mm[0] + shift, s4.box_mm[1], s4.box_mm[2] + shift, s4.box_mm[3])
            )
    bottom = max(g.bounds[3] for p in other.pages for _, g in p.shapes if not g.is_empty)
    assert bottom < size[1] - 10.0  # everything inside the page's margin


def test_bad_medium_is_argparse_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["calibrate", "--medium", "paper"])
    assert exc.value.code == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "tactilemake calibrate: error: argument --medium: invalid choice: 'paper' "
        "(choose from 'swell-paper', 'relief', 'laser')"
    )


@pytest.mark.slow
def test_swell_second_run_gives_the_same_bytes(swell, tmp_path):
    run("swell-paper", tmp_path)
    for name in ("calibration-1.svg", "calibration-2.svg", "calibration.pdf", "calibration.md"):
        assert (tmp_path / name).read_bytes() == (swell / name).read_bytes(), name


# --- relief -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def plate():
    from tactilemake.stages.calibration_relief import relief_plate

    return relief_plate()


def _window(plate, box):
    """The surface's samples inside a sample's box (y down from the far edge = row)."""
    p = plate.surface.pixel_mm
    x0, y0, x1, y1 = (round(v / p) for v in box)
    return plate.surface.z_mm[y0 : y1 + 1, x0 : x1 + 1]


def test_relief_steps_ridges_slopes_domes_measure_back(plate):
    from tactilemake.stages import calibration_relief as cr

    rows = {row.letter: row for row in plate.rows}
    base = np.float32(cr.BASE_MM)
    z = plate.surface.z_mm
    p = plate.surface.pixel_mm
    for s, h in zip(rows["a"].samples, cr.STEPS_MM, strict=True):
        x0, y0, x1, y1 = s.box_mm
        assert z[round((y0 + y1) / 2 / p), round((x0 + x1) / 2 / p)] == np.float32(cr.BASE_MM + h)
    for s, w in zip(rows["b"].samples, cr.RIDGES_MM, strict=True):
        x0, y0, x1, y1 = s.box_mm
        line = z[round((y0 + y1) / 2 / p), round((x0 - 1) / p) : round((x1 + 1) / p)]
        # bilinear between samples: n raised samples make a ridge n * pixel wide at half height
        assert int((line > base).sum()) * p == pytest.approx(w)
        assert line.max() == np.float32(cr.BASE_MM + cr.RIDGE_HEIGHT_MM)
    for s, deg in zip(rows["c"].samples, cr.SLOPES_DEG, strict=True):
        x0, y0, x1, y1 = s.box_mm
        line = z[round((y0 + y1) / 2 / p)].astype(np.float64)
        if deg == 90:
            c = round(x0 / p)
            assert (line[c - 1], line[c]) == pytest.approx((cr.BASE_MM, cr.BASE_MM + cr.SLOPE_HEIGHT_MM))
            continue
        run = cr.SLOPE_HEIGHT_MM / np.tan(np.radians(deg))
        mid, k = round((x0 + run / 2) / p), max(1, int(run / p / 2) - 1)  # k samples each side, on the ramp
        assert (line[mid + k] - line[mid - k]) / (2 * k * p) == pytest.approx(
            np.tan(np.radians(deg)), rel=1e-4
        )
    combos = [(b, h) for h in cr.DOME_HEIGHTS_MM for b in cr.DOME_BASES_MM]
    for s, (_b, h) in zip(rows["d"].samples, combos, strict=True):
        assert _window(plate, s.box_mm).max() == pytest.approx(cr.BASE_MM + h, abs=1e-6)
    for s in rows["f"].samples:  # engraved 0.6 mm into the plate
        assert _window(plate, s.box_mm).min() == np.float32(cr.BASE_MM - cr.TEXT_MM)
    for s in rows["e"].samples:  # raised 0.6 mm
        assert _window(plate, s.box_mm).max() == np.float32(cr.BASE_MM + cr.TEXT_MM)


@pytest.fixture(scope="module")
def relief(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("relief")
    assert run("relief", out) == [
        "calibration.3mf",
        "calibration.md",
        "calibration.stl",
        "legend.png",
        "legend.svg",
    ]
    return out


def read_stl(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Indexed (vertices, faces) of a binary STL, equal corners merged."""
    data = path.read_bytes()
    tri = np.frombuffer(data, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")], offset=84)["v"]
    vertices, faces = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
    return vertices.astype(np.float64), faces.reshape(-1, 3)


@pytest.mark.slow
def test_relief_stl_is_the_plate_watertight(relief, plate):
    from tactilemake.stages import calibration_relief as cr
    from tactilemake.stages.relief_mesh import check_solid

    vertices, faces = read_stl(relief / "calibration.stl")
    w, d = plate.surface.size_mm
    assert vertices.min(axis=0) == pytest.approx((0.0, 0.0, 0.0))
    assert vertices.max(axis=0) == pytest.approx((w, d, cr.BASE_MM + cr.SLOPE_HEIGHT_MM))
    levels = set(np.unique(vertices[:, 2].astype(np.float32)).tolist())
    for h in cr.STEPS_MM:  # every step's top is a level of the mesh
        assert float(np.float32(cr.BASE_MM + h)) in levels
    volume = check_solid(vertices, faces)  # raises unless a closed, valid manifold
    z = plate.surface.z_mm.astype(np.float64)
    cells = (z[:-1, :-1] + z[1:, :-1] + z[:-1, 1:] + z[1:, 1:]) / 4
    assert volume == pytest.approx(cells.sum() * plate.surface.pixel_mm**2, rel=1e-3)
    model = __import__("zipfile").ZipFile(relief / "calibration.3mf").read("3D/3dmodel.model")
    assert model.count(b"<triangle ") == len(faces)
    legend = {e.get("id") for e in ET.parse(relief / "legend.svg").getroot().iter(f"{SVG}rect")}
    assert legend == {"sheet", None} | {f"{r.letter}{s.number}" for r in plate.rows for s in r.samples}


# --- laser ------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def laser(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("laser")
    assert run("laser", out, "--layer-mm", "3") == ["calibration.dxf", "calibration.md", "calibration.svg"]
    return out


def dxf_points(path: Path) -> dict[str, list[np.ndarray]]:
    """Layer -> the points of each LWPOLYLINE on it."""
    import ezdxf

    out: dict[str, list[np.ndarray]] = {}
    for e in ezdxf.readfile(path).modelspace().query("LWPOLYLINE"):
        out.setdefault(e.dxf.layer, []).append(np.asarray(e.get_points("xy")))
    return out


def test_laser_kerf_squares_and_slots_measure_back(laser):
    layers = dxf_points(laser / "calibration.dxf")
    assert [extent(layers[f"CUT_a{k}"][0]) for k in (1, 2, 3)] == [(10.0, 10.0), (20.0, 20.0), (30.0, 30.0)]
    comb = layers["CUT_b"][0]
    widths = [comb[2 + 4 * k + 2, 0] - comb[2 + 4 * k + 1, 0] for k in range(7)]
    assert widths == pytest.approx([2.7, 2.8, 2.9, 3.0, 3.1, 3.2, 3.3], abs=1e-9)
    assert [extent(layers[f"CUT_c{k}"][0])[0] for k in range(1, 7)] == [1.0, 1.5, 2.0, 3.0, 4.0, 5.0]
    md = (laser / "calibration.md").read_text(encoding="utf-8")
    assert "| b4 | 3 mm |" in md and "`nest.kerf_mm`" in md


def test_laser_braille_tags_leave_the_dots_standing(laser):
    import shapely

    from tactilemake.stages.calibration_laser import TAG_BASES_MM, laser_sheet

    layers = dxf_points(laser / "calibration.dxf")
    sheet = laser_sheet(3.0)
    tags = {row.letter: row for row in sheet.rows}["f"].samples
    for k, (sample, base) in enumerate(zip(tags, TAG_BASES_MM, strict=True)):
        flip = [0, sheet.drawing.sheet.height_mm]  # DXF is y up
        lines = [e * [1, -1] + flip for e in layers[f"ENGRAVE_f{k + 1}"]]
        hatch = shapely.MultiLineString([ln for ln in lines if len(ln) == 2 and ln[0, 1] == ln[1, 1]])
        x0, y0 = sample.box_mm[:2]
        # the dot centres of a full cell at the block's top-left: no engraving nearer than a radius
        r = base / 2
        first = shapely.points([(x0 + r, y0 + r), (x0 + r, y0 + r + 2.5), (x0 + r + 2.5, y0 + r + 5.0)])
        assert min(hatch.distance(p) for p in first.tolist()) == pytest.approx(r, abs=0.11)
        assert len(hatch.geoms) > 100  # the face is engraved line by line


def test_laser_svg_has_hairline_cuts_and_engrave_layer(laser):
    root = ET.parse(laser / "calibration.svg").getroot()
    groups = {g.get("id"): g for g in root.iter(f"{SVG}g")}
    assert groups["cut"].get("stroke-width") == "0.01" and groups["cut"].get("stroke") == "#ff0000"
    assert groups["engrave"].get("stroke-width") == "0.2"
    assert root.get("width") == "240mm" and root.get("height") == "100mm"
    assert "piece-f4" in groups and "piece-a1" in groups


def test_bad_layer_mm_is_a_clear_error(tmp_path, capsys):
    assert main(["calibrate", "--medium", "laser", "--layer-mm", "12", "-o", str(tmp_path)]) == 1
    assert capsys.readouterr().err.strip() == (
        "--layer-mm must be between 0.3 and 6 mm (the material's thickness), got 12"
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_relief_and_laser_second_run_give_the_same_bytes(relief, laser, tmp_path):
    for medium, first, extra in (("relief", relief, ()), ("laser", laser, ("--layer-mm", "3"))):
        names = run(medium, tmp_path / medium, *extra)
        for name in names:
            assert (tmp_path / medium / name).read_bytes() == (first / name).read_bytes(), name
