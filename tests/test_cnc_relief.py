"""The cnc-relief stages on a relief surface made here: cam plans the passes, gcode writes the
programs after carving them back from their text, and refuses a program that gouges."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from pydantic import ValidationError

from tactilemake.core.errors import StageError
from tactilemake.core.surface import ReliefSurface
from tactilemake.core.toolpath import Toolpaths
from tactilemake.io.gcode import parse_gcode
from tactilemake.tasks import cam, gcode
from tactilemake.tasks.base import Job, TaskContext

TOOLS = {
    "flat6": {
        "shape": "flat",
        "diameter_mm": 6.0,
        "flute_mm": 22.0,
        "stepover_mm": 2.4,
        "stepdown_mm": 2.0,
        "feed_mm_min": 1800.0,
        "plunge_mm_min": 500.0,
        "spindle_rpm": 18000.0,
    },
    "ball3": {
        "shape": "ball",
        "diameter_mm": 3.0,
        "flute_mm": 15.0,
        "stepover_mm": 0.4,
        "feed_mm_min": 1500.0,
        "plunge_mm_min": 400.0,
        "spindle_rpm": 18000.0,
    },
}


def relief() -> ReliefSurface:
    """12 x 9.8 mm: a base of 5 mm, a hemisphere, a steep diagonal step and a ramp."""
    rows, cols = 50, 61
    r, c = np.mgrid[0:rows, 0:cols] * 0.2
    z = np.full((rows, cols), 5.0)
    z += np.sqrt(np.maximum(2.5**2 - (r - 4.0) ** 2 - (c - 3.5) ** 2, 0.0))
    z += np.where(c + r > 12.0, 3.0, 0.0)
    z += np.where(r > 7.0, 0.15 * c, 0.0)
    return ReliefSurface(z.astype(np.float32), 0.2, 5.0)


def params(**change) -> cam.Params:
    return cam.Params.model_validate(
        {
            "tools": TOOLS,
            "roughing": {"tool": "flat6"},
            "finishing": [{"tool": "ball3", "direction": "x"}],
            **change,
        }
    )


def context(tmp_path, stage: str, fmt: str | None = None) -> TaskContext:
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
        format=fmt,
    )
    return TaskContext(job, "0" * 64)


@pytest.fixture(scope="module")
def planned(tmp_path_factory) -> Toolpaths:
    return cam.run(context(tmp_path_factory.mktemp("cam"), "cam"), params(), relief())


def test_the_programs_carve_the_relief_without_gouging(planned, tmp_path):
    ctx = context(tmp_path, "gcode", "linuxcnc")
    gcode.run(ctx, gcode.Params(), relief(), planned)
    assert ctx.written == ["roughing.nc", "finishing.nc", "carve.png", "cam-report.json"]
    report = json.loads((tmp_path / "cam-report.json").read_text())
    carved = report["carved"]
    assert carved["deepest_below_target_mm"] <= 0.01
    assert 0.0 < carved["scallop_p99_mm"] < carved["largest_scallop_mm"]
    # the most is left at the foot of the 3 mm step, where the ball cannot reach
    x, y = carved["largest_scallop_at_mm"]
    row_mm, col_mm = (49 - y / 0.2) * 0.2, x
    assert abs(row_mm + col_mm - 12.0) / np.sqrt(2) <= 1.5 + 0.2
    assert [p["file"] for p in report["programs"]] == ["roughing.nc", "finishing.nc"]
    text = (tmp_path / "finishing.nc").read_text()
    assert "(Test relief, tactilemake, 2026)" in text
    assert (
        "(stock 12.000 x 9.800 x 9.801 mm; X0 Y0 = front left corner of the relief, Z0 = top of the stock)"
        in text
    )
    assert "T2 M6" in text and "G43 H2" in text
    segs = parse_gcode(text)
    assert [s.tool for s in segs] == [2]
    pts = segs[0].points
    assert pts[:, 0].min() == 0.0 and pts[:, 0].max() == 12.0 and pts[:, 1].max() == 9.8
    assert ctx.remarks[0][1].startswith("gouge check passed: the carve lies nowhere more than 0.01 mm below")


def test_same_input_same_bytes(planned, tmp_path):
    again = cam.run(context(tmp_path, "cam"), params(), relief())
    assert np.array_equal(again.points, planned.points) and np.array_equal(again.moves, planned.moves)
    out = []
    for k in range(2):
        folder = tmp_path / str(k)
        folder.mkdir()
        gcode.run(context(folder, "gcode", "grbl"), gcode.Params(), relief(), planned)
        out.append({f.name: f.read_bytes() for f in sorted(folder.iterdir())})
    assert out[0] == out[1]
    assert b"M6" not in out[0]["finishing.nc"]


def test_a_planted_gouge_of_five_hundredths_fails_the_task(planned, tmp_path):
    pts = planned.points.copy()
    lo, hi = planned.starts[1], planned.starts[2]
    flat = np.flatnonzero(
        (planned.moves[lo:hi] == 1) & (np.abs(pts[lo:hi, 2] - 5.0) < 1e-9) & (pts[lo:hi, 1] > 9)
    )
    k = lo + flat[len(flat) // 2]
    pts[k, 2] -= 0.05
    bad = dataclasses.replace(planned, points=pts)
    with pytest.raises(StageError) as err:
        gcode.run(context(tmp_path, "gcode"), gcode.Params(), relief(), bad)
    x, y = pts[k, 0], pts[k, 1]
    assert str(err.value) == (
        f"relief:gcode: finishing.nc gouges the relief: with ball3 at x {x:.3f} mm, y {y:.3f} mm the tool "
        "cuts 0.050 mm into the surface (at most 0.01 mm is allowed); no program was written. "
        "This is a bug, please report it"
    )
    assert list(tmp_path.iterdir()) == []


def test_a_dilation_over_the_samples_only_gouges_the_step(planned, tmp_path, monkeypatch):
    """The naive tool offset (samples only, straight moves between them) cuts into the step."""
    import tactilemake.stages.toolpaths as toolpaths

    def naive(z, pixel_mm, tool, *, diagonal="upper", along="x"):
        k = int(tool.radius_mm / pixel_mm)
        pad = np.pad(z, k, constant_values=-np.inf)
        out = np.full(z.shape, -np.inf)
        for a in range(-k, k + 1):
            for b in range(-k, k + 1):
                d = np.hypot(a, b) * pixel_mm
                if d <= tool.radius_mm:
                    h = float(tool.profile(d))
                    out = np.maximum(out, pad[k + a : k + a + z.shape[0], k + b : k + b + z.shape[1]] - h)
        return out

    real = toolpaths.raster_heights

    def naive_raster(z, pixel_mm, tool, *, diagonal="upper", along="x"):
        if tool.shape != "ball":
            return real(z, pixel_mm, tool, diagonal=diagonal, along=along)
        cl = naive(z, pixel_mm, tool)
        return cl, np.maximum(cl[:, :-1], cl[:, 1:])  # the highest on a move taken at its ends

    monkeypatch.setattr(toolpaths, "raster_heights", naive_raster)
    naive_plan = cam.run(context(tmp_path, "cam"), params(), relief())
    # checked against what the relief allows (the plan of the real tool offset)
    bad = dataclasses.replace(naive_plan, clear=planned.clear)
    with pytest.raises(StageError) as err:
        gcode.run(context(tmp_path, "gcode"), gcode.Params(), relief(), bad)
    assert str(err.value) == (
        "relief:gcode: finishing.nc gouges the relief: with ball3 at x 2.400 mm, y 2.200 mm the tool cuts "
        "1.490 mm into the surface (at most 0.01 mm is allowed); no program was written. "
        "This is a bug, please report it"
    )


def test_a_move_off_the_grid_lines_is_caught_by_the_carve(planned, tmp_path):
    """A straight move across the hemisphere, at the height of the base."""
    lo = planned.starts[1]
    pts = np.insert(planned.points, lo + 3, [[11.037, 0.413, 5.0], [0.621, 9.053, 5.0]], axis=0)
    moves = np.insert(planned.moves, lo + 3, [1, 1])
    starts = planned.starts + np.array([0, 0, 2])
    bad = dataclasses.replace(planned, points=pts, moves=moves, starts=starts)
    with pytest.raises(StageError) as err:
        gcode.run(context(tmp_path, "gcode"), gcode.Params(), relief(), bad)
    assert str(err.value) == (
        "relief:gcode: finishing.nc gouges the relief: at x 11.200 mm, y 0.400 mm the carve lies 4.671 mm "
        "below the surface (at most 0.01 mm is allowed); no program was written. "
        "This is a bug, please report it"
    )


def test_a_tool_too_short_for_the_relief(tmp_path):
    short = {**TOOLS, "ball3": {**TOOLS["ball3"], "flute_mm": 4.0}}
    with pytest.raises(StageError) as err:
        cam.run(context(tmp_path, "cam"), params(tools=short), relief())
    assert str(err.value) == (
        "relief:cam: tools.ball3.flute_mm: the finishing pass cuts 4.80 mm below the top of the stock, "
        "deeper than the 4 mm flutes of 'ball3'; use a tool with longer flutes or a shallower relief"
    )


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            {"finishing": [{"tool": "ball4"}]},
            "finishing[0].tool: unknown tool 'ball4' (the tools: ball3, flat6)",
        ),
        ({"roughing": {"tool": "ball3"}}, "roughing.tool: 'ball3' is not a flat end mill"),
        ({"finishing": [{"tool": "flat6"}]}, "finishing[0].tool: 'flat6' is a flat end; finish with a ball"),
        ({"finishing": []}, "finishing: give at least one finishing pass"),
    ],
)
def test_pass_and_tool_mistakes_are_named(change, message):
    with pytest.raises(ValidationError) as err:
        params(**change)
    assert err.value.errors()[0]["msg"] == f"Value error, {message}"


def test_the_recipe_loads_and_the_docs_show_it(tmp_path):
    import re
    from pathlib import Path

    import yaml

    from tactilemake.recipes import load_recipes

    root = Path(__file__).resolve().parents[1]
    text = (root / "docs" / "cnc-relief.md").read_text(encoding="utf-8")
    shown = re.search(r"## The recipe\n.*?```yaml\n(.*?)```", text, re.S).group(1)
    shipped = (root / "tactilemake" / "recipes" / "cnc-relief.yaml").read_text(encoding="utf-8")
    assert yaml.safe_load(shown) == yaml.safe_load(shipped)
    recipe = load_recipes(tmp_path).recipes["cnc-relief"]
    steps = {s.stage: s for s in recipe.stages}
    cam_params = cam.Params.model_validate(steps["cam"].params)
    assert cam_params.roughing.tool == "flat6" and [f.tool for f in cam_params.finishing] == ["ball3"]
    plan = cam.run(context(tmp_path, "cam"), cam_params, relief())
    assert [p["tool"]["name"] for p in plan.passes] == ["flat6", "ball3"]


def test_a_stock_lower_than_the_relief(tmp_path):
    with pytest.raises(StageError) as err:
        cam.run(context(tmp_path, "cam"), params(stock_mm=5.0), relief())
    assert (
        str(err.value) == "relief:cam: stock_mm 5 is lower than the relief, whose highest point is 9.801 mm"
    )


def test_a_higher_stock_is_roughed_from_its_top(tmp_path):
    plan = cam.run(context(tmp_path, "cam"), params(stock_mm=12.0), relief())
    rough, moves = plan.pass_points(0)
    assert plan.stock_mm[2] == 12.0 and plan.safe_z_mm == 17.0
    # in from the safe height, down to the first level: one stepdown (2 mm) under the block's top
    assert moves[:2].tolist() == [0, 2] and rough[:2, 2].tolist() == [17.0, 10.0]
