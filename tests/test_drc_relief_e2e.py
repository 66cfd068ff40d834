"""drc-relief end to end on the tiny project's textured relief: drc-relief.json and drc-relief.png beside the
solid, a design-rule warning printed with its place, and ``build --strict`` failing on it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SPEC, make_project

TEXTURED = SPEC.replace(
    "outputs:\n  - kind: layered-depth-diagram\n",
    "painting: painting.png\noutputs:\n  - kind: textured-relief\n",
)


@pytest.fixture
def textured(tmp_path):
    from PIL import Image

    project = make_project(tmp_path / "proj", TEXTURED)
    rng = np.random.default_rng(3)
    Image.fromarray(rng.integers(0, 256, (40, 60, 3), dtype=np.uint8)).save(
        project.root / "specs" / "painting.png"
    )
    return project


@pytest.mark.slow
def test_a_design_rule_warning_is_listed_and_strict_fails_on_it(cli, textured):
    from PIL import Image

    result = cli("-C", str(textured.root), "build")
    assert result.code == 0, result.out + result.err
    out = textured.root / "out" / "t" / "textured-relief"
    report = json.loads((out / "drc-relief.json").read_text())
    assert (report["medium"], report["passed"], report["errors"], report["warnings"]) == (
        "relief",
        True,
        0,
        0,
    )
    assert [r["rule"] for r in report["rules"]] == ["height-step", "thin-feature", "relief-depth", "bed-size"]
    assert report["measured"]["width_mm"] == 29.5 and report["measured"]["depth_mm"] == 19.5
    with Image.open(out / "drc-relief.png") as image:
        assert image.size == (60, 40) and image.mode == "RGB"
    assert "note: specs/t.yaml: design-rule check (relief): 0 errors, 0 warnings" in result.out
    assert cli("-C", str(textured.root), "build", "--strict").code == 0

    # A bed smaller than the relief (the recipe gives a mill's, 600 x 400 x 100 mm): a warning at the
    # solid's far corner, and --strict fails.
    textured.edit(
        "  - kind: textured-relief\n", "  - kind: textured-relief\n    bed_x_mm: 20\n    bed_y_mm: 20\n"
    )
    result = cli("-C", str(textured.root), "build")
    assert result.code == 0, result.out + result.err
    top = json.loads((out / "drc-relief.json").read_text())["measured"]["height_mm"]
    warning = (
        "warning: specs/t.yaml: design rule bed-size at (29.5, 19.5) mm on the picture: the solid, "
        f"29.5 x 19.5 x {top:.1f} mm, does not fit the 20 x 20 x 100 mm bed; print it in parts or scale it"
    )
    assert warning in result.out.splitlines()
    strict = cli("-C", str(textured.root), "build", "--strict")
    assert strict.code == 1
    assert warning in strict.out.splitlines()  # said again though the task is up to date
    assert "--strict: 1 warnings, so the build fails" in strict.out + strict.err
