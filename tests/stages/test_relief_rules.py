"""The relief design rules on small planted height fields: each violation at its place in mm
(picture frame: x right, y down from the top-left sample, row 0 being the relief's far edge)."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.surface import ReliefSurface
from tactilemake.stages.relief_rules import (
    Blob,
    Step,
    fits_bed,
    height_steps,
    highest_at,
    slope_deg,
    steep_walls,
    thin_features,
)
from tactilemake.tasks import drc_relief


def plate(rows: int = 60, cols: int = 120, base: float = 2.0) -> np.ndarray:
    return np.full((rows, cols), base)


def test_a_step_of_a_tenth_is_found_where_it_is():
    z = plate()
    z[:, 40:] += 0.1  # x >= 4.0 mm: a step of 0.1 mm, too low to feel
    z[:, 80:] += 1.0  # x >= 8.0 mm: a step of 1 mm, felt
    steps, figures = height_steps(z, 0.1)
    assert steps == [Step(at_mm=(3.9, 2.9), step_mm=pytest.approx(0.1), length_mm=pytest.approx(6.0))]
    assert figures["plateaus"] == 3
    assert figures["step_border_mm"] == pytest.approx(12.0)
    assert figures["step_p05_mm"] == pytest.approx(0.1)


def test_felt_steps_ridges_and_gentle_slopes_are_no_low_steps():
    z = plate()
    z[:, 80:] += 0.3  # felt
    z[:, 38:42] += 0.6  # a raised line between two plateaus of one level: a ridge, no step
    steps, _ = height_steps(z, 0.1)
    assert steps == []
    ramp = plate() + np.where(np.arange(120) >= 40, 0.1 * np.minimum(np.arange(120) - 40, 20) / 20, 0.0)
    assert height_steps(ramp, 0.1)[0] == []  # 0.1 mm over 2 mm: a slope of 3 degrees, no step


def test_a_ridge_thinner_than_the_nozzle_is_found_and_a_wide_one_is_not():
    z = plate()
    z[10:50, 30:33] += 0.8  # 0.3 mm wide, 4 mm long: narrower than 0.5 mm
    z[10:50, 60:70] += 0.8  # 1 mm wide: fine
    found = thin_features(z, 0.1, min_feature_mm=0.5, height_mm=0.25)
    assert found == [Blob(at_mm=(3.1, 2.9), area_mm2=pytest.approx(1.2), value=pytest.approx(0.3))]
    # lower than the height that counts: left alone
    assert thin_features(z, 0.1, min_feature_mm=0.5, height_mm=0.8) == []
    # a disk smaller than one sample checks nothing
    assert thin_features(z, 0.5, min_feature_mm=0.5, height_mm=0.25) == []


def test_slopes_walls_and_the_highest_point():
    z = plate(20, 20)
    z[:, 10:] += 6.0
    slope = slope_deg(z, 0.2)
    assert slope[0, 8] == 0 and slope[0, 9] == slope[0, 10] == pytest.approx(np.degrees(np.arctan(30)))
    walls = steep_walls(z, 0.2, wall_deg=80, max_wall_mm=5)
    assert walls == [Blob(at_mm=(1.8, 1.8), area_mm2=pytest.approx(1.6), value=pytest.approx(6.0))]
    assert steep_walls(z, 0.2, wall_deg=80, max_wall_mm=6) == []
    assert highest_at(z, 0.2) == (2.0, 0.0)
    assert fits_bed((300, 200, 10), (250, 310, 20)) and not fits_bed((300, 200, 30), (250, 310, 20))


def test_bad_arguments_are_named():
    with pytest.raises(
        ValueError, match=r"z_mm must be a 2-D height field of at least 2 x 2 samples, got shape \(3,\)"
    ):
        slope_deg(np.zeros(3), 0.1)
    with pytest.raises(ValueError, match="pixel_mm must be > 0, got 0"):
        height_steps(np.zeros((3, 3)), 0)


def test_the_stage_reports_each_planted_violation_with_its_text():
    z = plate(60, 140)
    z[:, 40:] += 0.1
    z[:, 80:] += 1.0
    z[10:50, 110:113] += 0.8
    surface = ReliefSurface(z.astype(np.float32), 0.1, 2.0)
    params = drc_relief.Params(bed_x_mm=12.0, bed_y_mm=12.0)
    result = drc_relief.check_relief(params, surface)
    assert [v.line() for v in result.violations] == [
        "height-step at (3.9, 2.9) mm on the picture: the step between two plateaus is 0.10 mm along "
        "6.0 mm, lower than the 0.25 mm a finger feels; make the layers differ more",
        "thin-feature at (11.1, 2.9) mm on the picture: a raised feature 0.3 mm wide (1.2 mm²) is "
        "narrower than the 0.5 mm the nozzle or tool forms; widen it or leave it out",
        "bed-size at (13.9, 5.9) mm on the picture: the solid, 13.9 x 5.9 x 3.9 mm, does not fit the "
        "12 x 12 x 210 mm bed; print it in parts or scale it",
    ]
    assert [v.severity for v in result.violations] == ["warning"] * 3
    assert [(r.rule, r.severity) for r in result.rules] == [
        ("height-step", "warning"),
        ("thin-feature", "warning"),
        ("relief-depth", "error"),
        ("bed-size", "warning"),
    ]
    assert result.measured["relief_mm"] == pytest.approx(1.9)
    off = drc_relief.Params(step_level="off", feature_level="off", bed_level="off", max_relief_mm=1.5)
    deep = drc_relief.check_relief(off, surface)
    assert [v.line() for v in deep.errors] == [
        "relief-depth at (11.0, 1.0) mm on the picture: the relief rises 1.90 mm above its base, "
        "more than 1.5 mm"
    ]


def test_a_bare_off_in_yaml_turns_a_rule_off():
    import yaml

    from tactilemake.tasks import drc_cnc

    params = yaml.safe_load("step_level: off\nbed_level: error\n")
    assert params == {"step_level": False, "bed_level": "error"}
    assert drc_relief.Params.model_validate(params).step_level == "off"
    assert drc_cnc.Params.model_validate({"concave_level": False}).concave_level == "off"
    with pytest.raises(ValueError, match="Input should be 'error', 'warning' or 'off'"):
        drc_relief.Params.model_validate({"step_level": True})
