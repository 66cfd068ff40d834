"""The textured-relief kind end to end on the tiny project: painting, heightfield, texture, mesh."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import SPEC, make_project

TEXTURED = SPEC.replace(
    "outputs:\n  - kind: layered-depth-diagram\n",
    "painting: painting.png\noutputs:\n  - kind: textured-relief\n",
)
TASKS = [
    "t:areas",
    "t:heights",
    "t:relief",
    "t:heightfield",
    "t:texture",
    "t:labels",
    "t:braille-relief",
    "t:mesh",
    "t:key-plate",
    "t:shade",
    "t:drc-relief",
    "t:description",
]


def write_painting(path, shape=(40, 60), seed=3):
    from PIL import Image

    rng = np.random.default_rng(seed)
    Image.fromarray(rng.integers(0, 256, (*shape, 3), dtype=np.uint8)).save(path)


@pytest.fixture
def textured(tmp_path):
    project = make_project(tmp_path / "proj", TEXTURED)
    write_painting(project.root / "specs" / "painting.png")
    return project


def test_build_writes_a_watertight_relief(cli, textured):
    result = cli("-C", str(textured.root), "build", "--json")
    assert result.code == 0, result.err
    assert list(result.statuses()) == TASKS
    out = textured.root / "out" / "t" / "textured-relief"
    names = sorted(p.name for p in out.iterdir() if p.name != "description.wav")  # where espeak-ng is
    assert names == [
        "description.md", "drc-relief.json", "drc-relief.png", "key-plate.3mf", "key-plate.stl", "mesh.json",
        "relief.3mf", "relief.stl", "shaded.png",
    ]  # fmt: skip
    assert json.loads((out / "drc-relief.json").read_text())["passed"] is True
    mesh = json.loads((out / "mesh.json").read_text())
    assert mesh["manifold"] is True
    # 60 x 40 samples at 0.5 mm; the top reaches base 5 + relief 10 (+ texture, at most 0.3 * 5.25).
    assert mesh["size_mm"][:2] == [29.5, 19.5]
    assert 15.0 - 1.6 <= mesh["size_mm"][2] <= 15.0 + 1.6


def test_a_changed_texture_gain_reruns_only_the_texture_and_what_reads_it(cli, textured):
    assert cli("-C", str(textured.root), "build").code == 0
    gains = "    gains: [0, 0.5, 1, 1, 1, 1, 0.5, 0]\n"
    textured.edit("  - kind: textured-relief\n", "  - kind: textured-relief\n" + gains)
    result = cli("-C", str(textured.root), "build", "--json")
    assert result.code == 0, result.err
    ran = [name for name, status in result.statuses().items() if status != "up-to-date"]
    assert ran == ["t:texture", "t:braille-relief", "t:mesh", "t:key-plate", "t:shade", "t:drc-relief"]


def test_a_changed_relief_depth_reruns_from_the_heightfield(cli, textured):
    assert cli("-C", str(textured.root), "build").code == 0
    textured.edit("  - kind: textured-relief\n", "  - kind: textured-relief\n    relief_mm: 8\n")
    result = cli("-C", str(textured.root), "build", "--json")
    ran = [name for name, status in result.statuses().items() if status != "up-to-date"]
    assert ran == [
        "t:heightfield", "t:texture", "t:braille-relief", "t:mesh", "t:key-plate", "t:shade", "t:drc-relief",
    ]  # fmt: skip


def test_a_fractional_step_builds_a_textured_relief(cli, textured):
    textured.edit('"box >2 bg"', '"box >1.5 bg"')
    assert cli("-C", str(textured.root), "build").code == 0, "fractional steps are for textured reliefs"


def test_missing_painting(cli, textured):
    textured.edit("painting: painting.png\n", "")
    result = cli("-C", str(textured.root), "validate")
    assert result.code == 1
    assert result.err == (
        "specs/t.yaml:1: painting: required field is missing: the textured relief takes its texture from the "
        "painting's brightness; give painting: <image file>\n"
    )


def test_painting_file_not_found(cli, textured):
    textured.edit("painting: painting.png", "painting: nothere.png")
    result = cli("-C", str(textured.root), "validate")
    assert result.err == "specs/t.yaml:12: painting: file not found: specs/nothere.png\n"


def test_a_painting_of_another_aspect_is_an_error_at_its_line(cli, textured):
    write_painting(textured.root / "specs" / "painting.png", shape=(40, 70))
    result = cli("-C", str(textured.root), "build")
    assert result.code == 1
    assert (
        "t:texture: specs/t.yaml:12: painting: specs/painting.png is 70 x 40 pixels (aspect 1.7500) but the "
        "drawing's grid is 60 x 40 (aspect 1.5000); crop the painting to the drawing's frame (they may "
        "differ by 1%)"
    ) in result.out + result.err


def test_a_painting_at_another_resolution_is_resampled(cli, textured):
    write_painting(textured.root / "specs" / "painting.png", shape=(20, 30))
    assert cli("-C", str(textured.root), "build").code == 0


def test_gains_must_be_eight(cli, textured):
    textured.edit("  - kind: textured-relief\n", "  - kind: textured-relief\n    gains: [1, 1]\n")
    result = cli("-C", str(textured.root), "validate")
    assert result.code == 1
    assert result.err.startswith("specs/t.yaml:15: outputs[0].gains: ")


def test_a_correction_layer_raises_its_box(cli, textured):
    from PIL import Image

    from tactilemake.core.files import read_npy

    Image.fromarray(np.full((10, 20), 65535, dtype=np.uint16)).save(textured.root / "specs" / "face.png")
    textured.edit(
        "painting: painting.png\n",
        "painting: painting.png\ncorrections:\n"
        "  - {depth: face.png, box: [35, 5, 20, 10], depth_mm: 2, blend_mm: 0}\n",
    )
    assert cli("-C", str(textured.root), "build").code == 0
    height = read_npy(textured.root / "out" / "t" / ".build" / "heightfield" / "height_mm.npy")
    # right is layer 1 of 2 (5 mm); the box (cols 35..54, rows 5..14, in the PNG's pixels) adds 2 mm.
    assert height[5:15, 35:55].min() == pytest.approx(7.0) and height[20, 40] == pytest.approx(5.0)


def test_a_missing_correction_map(cli, textured):
    textured.edit(
        "painting: painting.png\n",
        "painting: painting.png\ncorrections:\n  - {depth: no.png, box: [0, 0, 1, 1], depth_mm: 1}\n",
    )
    result = cli("-C", str(textured.root), "validate")
    assert result.err == "specs/t.yaml:14: corrections[0].depth: file not found: specs/no.png\n"
