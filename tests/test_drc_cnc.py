"""drc-cnc on a relief made here: a V-groove and a slot tighter than the finishing ball are
reported at their place in mm, the fillet at the foot of a wall is not; flute length, stock and
scallop rules; the stage writes drc-cnc.json and drc-cnc.png."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from tactilemake.core.errors import StageError
from tactilemake.core.surface import ReliefSurface
from tactilemake.stages.cnc_rules import deepest_cut, reach, scallop_mm
from tactilemake.stages.cutter import Tool
from tactilemake.tasks import cam, drc_cnc
from tactilemake.tasks.base import Job, TaskContext

TOOL = {"stepdown_mm": 2.0, "feed_mm_min": 1500.0, "plunge_mm_min": 400.0, "spindle_rpm": 18000.0}
TOOLS = {
    "flat6": {"shape": "flat", "diameter_mm": 6.0, "flute_mm": 22.0, "stepover_mm": 2.4, **TOOL},
    "ball3": {"shape": "ball", "diameter_mm": 3.0, "flute_mm": 15.0, "stepover_mm": 0.4, **TOOL},
    "ball1": {"shape": "ball", "diameter_mm": 1.0, "flute_mm": 15.0, "stepover_mm": 0.2, **TOOL},
}


def grooved() -> ReliefSurface:
    """16 x 9.9 mm at 0.1 mm: a plateau 10 mm high over a 5 mm base (x < 14 mm), a V-groove 4 mm
    deep and 1 mm wide at x = 4 mm, a slot 3 mm deep and 2 mm wide at x = 9 to 11 mm."""
    rows, cols = 100, 161
    x = np.arange(cols) * 0.1
    z = np.where(x < 14.0, 10.0, 5.0)
    z = z - np.maximum(0.0, 4.0 * (1 - np.abs(x - 4.0) / 0.5))
    z = z - np.where(np.abs(x - 10.0) <= 1.0 + 1e-9, 3.0, 0.0)
    return ReliefSurface(np.repeat(z[None, :], rows, axis=0).astype(np.float32), 0.1, 5.0)


def context(tmp_path, stage: str) -> TaskContext:
    values = {"name": "relief", "title": "Test relief", "artist": "tactilemake", "year": 2026}
    job = Job(
        task=f"relief:{stage}",
        stage=stage,
        spec="relief",
        spec_file="specs/relief.yaml",
        lines={},
        params=None,
        values=values,
        files=(),
        inputs=(),
        out=str(tmp_path),
        config_key="k",
        format=None,
    )
    return TaskContext(job, "0" * 64)


def planned(tmp_path, *finishing: str):
    surface = grooved()
    params = cam.Params.model_validate(
        {"tools": TOOLS, "roughing": {"tool": "flat6"}, "finishing": [{"tool": t} for t in finishing]}
    )
    return surface, cam.run(context(tmp_path, "cam"), params, surface)


def test_a_v_groove_tighter_than_the_ball_is_found_where_it_is(tmp_path):
    surface, paths = planned(tmp_path, "ball3")
    result = drc_cnc.check_cnc(drc_cnc.Params(), surface, paths)
    assert [v.line() for v in result.violations] == [
        "concave-radius at (4.0, 4.9) mm on the picture: a concave place tighter than the 1.5 mm radius "
        "of 'ball3': the tools leave 3.91 mm of material over 5.0 mm²; finish with a smaller ball or "
        "widen the place",
        "concave-radius at (10.0, 4.9) mm on the picture: a concave place tighter than the 1.5 mm radius "
        "of 'ball3': the tools leave 2.90 mm of material over 21.0 mm²; finish with a smaller ball or "
        "widen the place",
    ]
    assert result.violations[0].limit == 1.75  # the ball's fillet and the height that counts
    assert result.measured["left_max_mm"] == pytest.approx(3.9, abs=0.02)
    assert result.measured["scallop_ball3_mm"] == pytest.approx(
        scallop_mm(Tool("b", "ball", 3, 15, 0.4, 1, 1, 1, 1), 0.4)
    )
    # the 1 mm ball gets into the slot, where it leaves no more than its fillet; no ball reaches
    # the V's apex (a ball of radius r in a V of half-angle a stops r / sin(a) - r above it)
    surface, paths = planned(tmp_path, "ball3", "ball1")
    again = drc_cnc.check_cnc(drc_cnc.Params(), surface, paths)
    assert [(v.at_mm, v.value) for v in again.violations] == [((4.0, 4.9), 3.5311)]
    half_angle = np.arctan(0.5 / 4.0)
    assert again.violations[0].value == pytest.approx(0.5 / np.sin(half_angle) - 0.5, abs=0.01)


def test_a_ball_leaves_its_fillet_at_the_foot_of_a_vertical_wall():
    from tactilemake.stages.tooloffset import raster_heights

    z = np.where(np.arange(60) < 20, 10.0, 6.0)[None, :].repeat(10, axis=0)
    ball = Tool("ball3", "ball", 3.0, 15.0, 0.4, 1.0, 1.0, 1.0, 1.0)
    tip, _ = raster_heights(z, 0.1, ball, diagonal="upper", along="x")
    left = reach(tip, 0.1, ball) - z
    # the fillet of a ball against a wall that slopes over one sample: about its radius, never
    # the wall's 4 mm; none on the plateau, none a radius and a sample away from the wall
    assert left.max() == pytest.approx(1.5, abs=0.1)
    assert left[:, :20].max() < 1e-6 and left[:, 37:].max() < 1e-6


def test_flute_stock_and_scallop_rules(tmp_path):
    surface, paths = planned(tmp_path, "ball3")
    short = [
        p | {"tool": p["tool"] | {"flute_mm": 3.0}} if p["name"] == "finishing" else p for p in paths.passes
    ]
    low = dataclasses.replace(paths, passes=tuple(short), stock_mm=(10.0, 9.9, 10.0))
    params = drc_cnc.Params(concave_level="off", max_scallop_mm=0.01)
    result = drc_cnc.check_cnc(params, surface, low)
    assert [v.line() for v in result.violations] == [
        "stock at (0.0, 0.0) mm on the picture: the stock, 10.0 x 9.9 mm, is smaller than the relief, "
        "16.0 x 9.9 mm",
        "flute-length at (15.5, 0.0) mm on the picture in finishing: the finishing pass cuts 5.00 mm below "
        "the stock top with 'ball3', deeper than its 3 mm flutes; use a tool with longer flutes or a "
        "shallower relief",
        "scallop at (0.0, 0.0) mm on the picture in finishing: 'ball3' leaves cusps 0.013 mm high between "
        "raster lines 0.4 mm apart, more than 0.01 mm; lower its stepover_mm",
    ]
    assert [v.severity for v in result.violations] == ["error", "error", "warning"]
    pts = np.array([[0, 0, 20.0], [0, 0, 12.0], [1, 0, 11.0], [2, 0, 30.0]])
    assert deepest_cut(pts, np.array([0, 2, 1, 0], dtype=np.uint8), 15.0) == (4.0, 2)
    assert deepest_cut(pts, np.zeros(4, dtype=np.uint8), 15.0) == (0.0, -1)


def test_the_stage_writes_drc_json_and_png_and_fails_on_errors(tmp_path):
    from PIL import Image

    surface, paths = planned(tmp_path, "ball3")
    ctx = context(tmp_path / "out", "drc-cnc")
    drc_cnc.run(ctx, drc_cnc.Params(), surface, paths)
    assert ctx.written == ["drc-cnc.json", "drc-cnc.png"]
    report = json.loads((tmp_path / "out" / "drc-cnc.json").read_text())
    assert report["passed"] is True and report["warnings"] == 2
    assert [v["at_mm"] for v in report["violations"]] == [[4.0, 4.9], [10.0, 4.9]]
    assert ctx.remarks[0] == (
        "warning",
        "design rule concave-radius at (4.0, 4.9) mm on the picture: a concave place tighter than the 1.5 mm "
        "radius of 'ball3': the tools leave 3.91 mm of material over 5.0 mm²; finish with a smaller ball or "
        "widen the place",
    )
    with Image.open(tmp_path / "out" / "drc-cnc.png") as image:
        assert image.size == (161, 100)
    strict = drc_cnc.Params(concave_level="error")
    with pytest.raises(
        StageError,
        match=r"design-rule check \(cnc\): 2 errors, 0 warnings:\n  concave-radius at \(4\.0, 4\.9\)",
    ):
        drc_cnc.run(context(tmp_path / "again", "drc-cnc"), strict, surface, paths)
