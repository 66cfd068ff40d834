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
