"""Real 3D files from the checkout's sibling ``shared/data/meshes`` (see its SOURCES.md): the glTF
models read as their named mesh nodes, in millimetres with z up, and a bas-relief of a real
multi-part model built end to end."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "meshes"

pytestmark = [
    pytest.mark.realdata,
    pytest.mark.skipif(not DATA.is_dir(), reason=f"real data not found at {DATA}"),
]

# file -> (part names in scene order, triangles as placed, extent in metres as SOURCES.md gives it)
MODELS = {
    "SheenChair/SheenChair.gltf": (
        ["SheenChair_fabric", "SheenChair_wood", "SheenChair_metal", "SheenChair_label"],
        39936,
        (0.83, 0.69, 0.57),
    ),
    "Lantern/Lantern.gltf": (
        ["LanternPole_Body", "LanternPole_Chain", "LanternPole_Lantern"], 5394, (15.5, 25.7, 4.6)
    ),
    "AntiqueCamera/AntiqueCamera.gltf": (["camera", "tripod"], 20066, (2.6, 7.2, 3.4)),
    "StainedGlassLamp/StainedGlassLamp.gltf": (
        ["grill", "steel", "amberbeads", "redgems", "hardware", "base", "bulbs", "stainedglass"],
        35132,
        (0.44, 0.69, 0.44),
    ),
    "IridescentDishWithOlives/IridescentDishWithOlives.gltf": (
        ["glassDish", "olives", "glassCover", "goldLeaf"], 24448, (0.46, 0.29, 0.46)
    ),
    # Both wheel nodes instance one mesh: each is a part of its own, placed by its node.
    "CesiumMilkTruck/CesiumMilkTruck.glb": (
        ["Cesium_Milk_Truck", "Wheels", "Wheels.001"], 3624, (2.79, 2.58, 4.87)
    ),
}  # fmt: skip


def values(**over):
    return {"units": None, "up": None, "size_mm": None, "parts": {}, **over}


@pytest.mark.parametrize("rel", sorted(MODELS))
def test_gltf_parts_names_triangles_and_size(rel):
    from tactilemake.io.meshparts import read_parts
    from tactilemake.tasks.parts import read_mesh_source

    names, triangles, (ex, ey, ez) = MODELS[rel]
    raw = read_parts(DATA / rel)
    assert [p.name for p in raw] == names
    assert sum(len(p.faces) for p in raw) == triangles
    obj = read_mesh_source(DATA / rel, values())
    assert list(obj.names) == names
    assert triangles - 10 <= obj.triangles <= triangles  # welding drops the few degenerate ones
    lo, hi = np.array(obj.bounds_mm[0]), np.array(obj.bounds_mm[1])
    # metres -> mm, and glTF's +y up turned onto +z: (x, y, z) extents become (x, z, y); SOURCES.md
    # rounds them to two figures.
    np.testing.assert_allclose(hi - lo, [1000 * ex, 1000 * ez, 1000 * ey], rtol=0.02)


def test_the_two_wheel_instances_are_placed_apart():
    from tactilemake.tasks.parts import read_mesh_source

    obj = read_mesh_source(DATA / "CesiumMilkTruck/CesiumMilkTruck.glb", values())
    front, back = obj.part("Wheels")[0], obj.part("Wheels.001")[0]
    assert front.shape == back.shape
    assert np.abs(front.mean(axis=0) - back.mean(axis=0)).max() > 1000  # metres apart, in mm


def test_teapot_stl_is_one_closed_part_scaled_to_its_size():
    from tactilemake.stages.meshes import signed_volume
    from tactilemake.tasks.parts import read_mesh_source

    obj = read_mesh_source(DATA / "utah_teapot.stl", values(size_mm=176.0))
    assert obj.names == ("utah_teapot",) and obj.closed == (True,) and obj.triangles == 9438
    lo, hi = np.array(obj.bounds_mm[0]), np.array(obj.bounds_mm[1])
    assert (hi - lo).max() == pytest.approx(176.0)
    assert signed_volume(*obj.part("utah_teapot")) > 0


def test_merging_and_dropping_real_parts():
    from tactilemake.tasks.parts import read_mesh_source

    obj = read_mesh_source(
        DATA / "StainedGlassLamp/StainedGlassLamp.gltf",
        values(parts={"shade": ["stainedglass", "grill", "amberbeads", "redgems"], "drop": ["bulbs"]}),
    )
    assert obj.names == ("shade", "steel", "hardware", "base")
    assert obj.triangles == 35132 - 344


SPEC = """\
title: Sheen chair (glTF sample model)
source:
  mesh: SheenChair/SheenChair.gltf
  size_mm: 150
  parts:
    upholstery: [SheenChair_fabric]
    frame: [SheenChair_wood, SheenChair_metal]
    drop: [SheenChair_label]
outputs:
  - kind: bas-relief
    pixel_mm: 0.3
    margin_mm: 5
    relief_mm: 5
"""


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from tactilemake.cli import main

    root = tmp_path_factory.mktemp("sheen") / "proj"
    (root / "specs" / "SheenChair").mkdir(parents=True)
    for f in ("SheenChair.gltf", "SheenChair.bin"):
        shutil.copy(DATA / "SheenChair" / f, root / "specs" / "SheenChair" / f)
    (root / "specs" / "sheen.yaml").write_text(SPEC, encoding="utf-8")
    assert main(["-C", str(root), "validate"]) == 0
    assert main(["-C", str(root), "build"]) == 0
    return root


@pytest.mark.slow
def test_bas_relief_of_a_real_multi_part_model(built):
    from tactilemake.core.depthview import DepthView
    from tactilemake.core.surface import ReliefSurface

    cache = built / "out" / "sheen" / ".build"
    view = DepthView.load(cache / "view")
    assert view.names == ("upholstery", "frame")
    seen = np.bincount(view.part[view.part >= 0], minlength=2)
    assert (seen > 0.1 * seen.sum()).all()  # both parts are in view, neither hidden by the other
    surface = ReliefSurface.load(cache / "bas-relief")
    assert surface.z_mm.min() == pytest.approx(3.0) and surface.z_mm.max() == pytest.approx(8.0)
    assert surface.z_mm[~view.covered].max() == pytest.approx(3.0)  # flat background at the base
    out = built / "out" / "sheen" / "bas-relief"
    report = json.loads((out / "mesh.json").read_text())
    assert report["manifold"] is True
    names = {p.name for p in out.iterdir()} - {"description.wav"}  # where espeak-ng is installed
    assert names == {
        "relief.stl",
        "relief.3mf",
        "mesh.json",
        "shaded.png",
        "drc-relief.json",
        "drc-relief.png",
        "key-plate.stl",
        "key-plate.3mf",
        "description.md",
    }


@pytest.mark.slow
def test_a_second_build_does_nothing_and_a_changed_part_map_reruns_from_parts(built, cli):
    result = cli("-C", str(built), "build", "--json")
    assert set(result.statuses().values()) == {"up-to-date"}
    spec = built / "specs" / "sheen.yaml"
    spec.write_text(SPEC.replace("    drop: [SheenChair_label]\n", "    label: [SheenChair_label]\n"))
    result = cli("-C", str(built), "build", "--json")
    assert result.statuses()["sheen:parts"] == "run"
