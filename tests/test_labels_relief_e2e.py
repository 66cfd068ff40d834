"""Braille labels on the shipped reliefs, built in a copy of specs/ in tmp_path: how many labels
sit inline, keyed or on the key plate only, dots measured back on madonna's surface and mesh,
labels clear of the outline relief's lines, watertight key plates, no dots for the mill."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from tactilemake.cli import main
from tactilemake.core.labelledsurface import LabelledSurface
from tactilemake.core.surface import ReliefSurface
from tactilemake.stages.braille_cells import Cells, dot_centres

SPECS = Path(__file__).resolve().parents[1] / "specs"
pytestmark = pytest.mark.slow  # two partial builds of about 40 s of CPU together


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("labels")
    shutil.copytree(SPECS, root / "specs")
    tasks = [
        "madonna:mesh",
        "madonna:key-plate",
        "madonna:key-plate@cnc-relief",
        "stilllife:key-plate",
        "stilllife:key-plate@texturised-pattern",
        "stilllife:key-plate@flat-layered-bas-relief",
    ]
    assert main(["-C", str(root), "build", *tasks]) == 0
    return root


def build(root: Path, spec: str, *parts: str) -> Path:
    return root.joinpath("out", spec, ".build", *parts)


def counts(surface: LabelledSurface) -> tuple[int, int, int]:
    return surface.count("inline"), surface.count("key"), surface.count("plate")


def test_label_counts_inline_keyed_and_plate_only(built):
    madonna = LabelledSurface.load(build(built, "madonna", "braille-relief"))
    assert counts(madonna) == (10, 7, 0)
    assert [label.name for label in madonna.labels if label.where == "inline"] == [
        "hills_near_right",
        "john_body",
        "mary_cloak",
        "mary_dress",
        "mary_lap",
        "meadow",
        "sky",
        "stream",
        "tree_left_crown",
        "tree_right_crown",
    ]
    assert counts(LabelledSurface.load(build(built, "madonna", "braille-relief@cnc-relief"))) == (0, 0, 17)
    outline = LabelledSurface.load(build(built, "stilllife", "braille-relief"))
    assert counts(outline) == (4, 5, 0)
    pattern = LabelledSurface.load(build(built, "stilllife", "braille-relief@texturised-pattern"))
    assert counts(pattern) == (0, 0, 9)  # textures everywhere: no flat ground 3 mm clear of them
    planes = LabelledSurface.load(build(built, "stilllife", "braille-relief@flat-layered-bas-relief"))
    assert counts(planes) == (4, 5, 0)


def test_madonnas_dots_measure_to_bana_on_the_surface_and_on_the_mesh(built):
    import trimesh

    surface = LabelledSurface.load(build(built, "madonna", "braille-relief"))
    px = surface.pixel_mm
    sky = next(label for label in surface.labels if label.name == "sky")
    centres = dot_centres(list(sky.full), *sky.at_mm, Cells())
    (x0, y0), (w, h) = sky.at_mm, sky.size_mm
    pad = surface.z_mm[round(y0 / px) : round((y0 + h) / px), round(x0 / px) : round((x0 + w) / px)]
    level = float(np.median(pad))  # the flat pad: most of the block is between dots
    heights, bases = [], []
    for x, y in centres:
        r, c = round(y / px), round(x / px)
        heights.append(float(surface.z_mm[r - 1 : r + 2, c - 1 : c + 2].max()) - level)
        row = surface.z_mm[r, c - 6 : c + 7] - level
        raised = np.flatnonzero(row > 1e-4)
        bases.append((raised[-1] - raised[0] + 2) * px)
    assert np.allclose(heights, 0.48, atol=0.02)
    assert np.all(np.abs(np.array(bases) - 1.44) <= px + 1e-9)
    mesh = trimesh.load(built / "out" / "madonna" / "textured-relief" / "relief.stl")
    assert mesh.is_watertight
    rows = surface.shape[0]
    v = mesh.vertices
    for (x, y), top in zip(centres, heights, strict=True):
        near = (np.abs(v[:, 0] - x) < 0.5) & (np.abs(v[:, 1] - (rows - 1) * px + y) < 0.5)
        assert abs(float(v[near, 2].max()) - level - top) <= 0.05  # mesh.max_error_mm keeps the domes


def test_outline_relief_labels_keep_3_mm_from_the_lines_and_from_each_other(built):
    plain = ReliefSurface.load(build(built, "stilllife", "outline-relief"))
    labelled = LabelledSurface.load(build(built, "stilllife", "braille-relief"))
    px = plain.pixel_mm
    lines = np.argwhere(plain.z_mm > plain.base_mm + 0.05) * px  # (row, col) -> (y, x) mm
    boxes = [
        (label.at_mm[0], label.at_mm[1], label.at_mm[0] + label.size_mm[0], label.at_mm[1] + label.size_mm[1])
        for label in labelled.labels
    ]
    for x0, y0, x1, y1 in boxes:
        dx = np.maximum(np.maximum(x0 - lines[:, 1], lines[:, 1] - x1), 0)
        dy = np.maximum(np.maximum(y0 - lines[:, 0], lines[:, 0] - y1), 0)
        assert float(np.hypot(dx, dy).min()) >= 3.0 - px
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]
    keyed = [label for label in labelled.labels if label.where == "key"]
    assert keyed and all(label.key_braille for label in keyed)


def test_the_key_plates_are_watertight_and_the_mill_gets_no_dots(built):
    import trimesh

    for kind in ("textured-relief", "cnc-relief"):
        mesh = trimesh.load(built / "out" / "madonna" / kind / "key-plate.stl")
        assert mesh.is_watertight and mesh.volume > 0
        assert mesh.bounds[1][2] == pytest.approx(2.0 + 0.48, abs=0.01)
    milled = LabelledSurface.load(build(built, "madonna", "braille-relief@cnc-relief"))
    plain = ReliefSurface.load(build(built, "madonna", "texture"))
    assert np.array_equal(milled.z_mm, plain.z_mm)
    remarks = json.loads((built / "out" / "madonna" / ".build" / "remarks.json").read_text())
    assert "17 labels on the key plate only: this relief carries no dots (dots: false)" in json.dumps(remarks)
