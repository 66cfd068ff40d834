"""Tactile line drawings and the BANA baseline, built end to end from the shipped CAD chair and
table (and the lamp), and from a real multi-part glTF model: the measures in each manifest meet
the issue's goals, the files are what they say, a bad part_order is a spec error."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import tree_bytes

from tactilemake.io.svg import read_metadata

REPO = Path(__file__).resolve().parents[1]
MESHES = REPO.parent / "shared" / "data" / "meshes"
SVG = "{http://www.w3.org/2000/svg}"
KINDS = ("tactile-line-drawing", "bana-views")


def project_with(root: Path, name: str, outputs: tuple[str, ...] = KINDS, extra: str = "") -> Path:
    """A project holding the shipped spec ``name`` with only ``outputs``."""
    text = (REPO / "specs" / f"{name}.yaml").read_text()
    head = text.split("\noutputs:\n")[0]
    (root / "specs").mkdir(parents=True, exist_ok=True)
    spec = root / "specs" / f"{name}.yaml"
    spec.write_text(head + "\n" + extra + "outputs:\n" + "".join(f"  - kind: {k}\n" for k in outputs))
    return spec


def manifest(root: Path, spec: str, kind: str) -> dict:
    return json.loads((root / "out" / spec / kind / "manifest.json").read_text())


def check_line_drawing(m: dict, parts: list[str], *, every_part_textured: bool = True) -> None:
    """The goals of issue 11 on one tactile-line-drawing manifest."""
    assert m["kind"] == "tactile-line-drawing"
    assert sorted(m["parts"]) == sorted(parts)
    goals = m["goals"]
    assert goals == {
        "connection_distance_mm": 1.0,
        "visible_outline_fraction": 0.9,
        "gap_mm": 3.0,
        "texture_spacing_mm": 2.5,
    }
    tree = [c for c in m["connections"] if c["in_tree"]]
    assert len(tree) == len(parts) - 1  # a spanning tree
    assert all(c["distance_mm"] < 1.0 for c in tree)
    assert m["below_goal"]["connections"] == []
    assert m["below_goal"]["cycle_connections"] == [c["parts"] for c in m["connections"] if not c["in_tree"]]
    low = [p for p in parts if m["parts"][p]["visible_outline_fraction"] < 0.9]
    assert m["below_goal"]["visible_outline"] == low
    assert m["smallest_gap_mm"] >= 3.0 - 1e-3
    assert m["smallest_texture_spacing_mm"] >= 2.5 - 1e-3
    for p in parts:
        spacing = m["parts"][p]["texture_spacing_mm"]
        assert spacing is None or spacing >= 2.5 - 1e-3
        if every_part_textured:
            assert m["parts"][p]["sections"] >= 1


def check_files(folder: Path, page_mm: list[float]) -> None:
    root = ET.parse(folder / "drawing.svg").getroot()
    assert root.get("width") == f"{page_mm[0]:g}mm" and root.get("height") == f"{page_mm[1]:g}mm"
    assert root.find(f"{SVG}g").get("fill") == "#000000"  # black is raised
    assert read_metadata((folder / "drawing.svg").read_bytes())["task"]
    assert (folder / "drawing.pdf").read_bytes().startswith(b"%PDF-")
    import numpy as np
    from PIL import Image

    with Image.open(folder / "preview.png") as im:
        assert im.width == 1200
        ink = float((np.asarray(im.convert("L")) < 128).mean())
    assert 0.01 < ink < 0.5  # something raised, mostly paper
    drc = json.loads((folder / "drc-paper.json").read_text())  # the design-rule check passed
    assert drc["medium"] == "swell-paper" and drc["passed"] and drc["errors"] == 0
    assert drc["measured"]["thinnest_line_mm"] >= 0.5 - 0.1  # within a pixel of 0.1 mm


@pytest.mark.slow
def test_chair_and_table_meet_the_goals(tmp_path, cli):
    project_with(tmp_path, "chair")
    project_with(tmp_path, "table")
    result = cli("-C", str(tmp_path), "build")
    assert result.code == 0, result.err
    chair = manifest(tmp_path, "chair", "tactile-line-drawing")
    check_line_drawing(
        chair,
        [
            "seat",
            "back",
            "leg_front_left",
            "leg_front_right",
            "leg_back_left",
            "leg_back_right",
            "rail_left",
            "rail_right",
        ],
    )
    # The chair's two side frames (seat, two legs, the rail between them) are cycles: each loses
    # its weakest contact, a rail's joint to a back leg, and the build says so.
    assert sorted(chair["below_goal"]["cycle_connections"]) == [
        ["leg_back_left", "rail_left"],
        ["leg_back_right", "rail_right"],
    ]
    assert (
        "note: specs/chair.yaml: the part graph has 2 cycle(s); dropped the weakest contact of each"
        in result.out
    )
    # The legs are in front of everything they cross: whole outlines.
    for leg in ("leg_front_left", "leg_front_right", "leg_back_left", "leg_back_right"):
        assert chair["parts"][leg]["visible_outline_fraction"] >= 0.9
        assert chair["parts"][leg]["skeleton"] == "principal-axis"
    assert chair["parts"]["seat"]["direction"] == [0.0, 0.0, -1.0]  # the seat from above
    table = manifest(tmp_path, "table", "tactile-line-drawing")
    check_line_drawing(table, ["top", "leg_front_left", "leg_front_right", "leg_back_left", "leg_back_right"])
    assert table["below_goal"]["cycle_connections"] == []  # a tree: the top and four legs
    for spec, m in (("chair", chair), ("table", table)):
        check_files(tmp_path / "out" / spec / "tactile-line-drawing", m["page_mm"])
        bana = manifest(tmp_path, spec, "bana-views")
        assert bana["kind"] == "bana-views"
        assert bana["smallest_gap_mm"] >= 3.2 - 1e-3
        assert set(bana["views"]) == {"front", "side"}
        assert set(bana["textures"]) == set(m["parts"])
        check_files(tmp_path / "out" / spec / "bana-views", bana["page_mm"])
    # The chair's touching parts differ in texture: the seat and each leg.
    textures = manifest(tmp_path, "chair", "bana-views")["textures"]
    assert all(textures[leg] != textures["seat"] for leg in chair["parts"] if leg.startswith("leg"))
    assert cli("-C", str(tmp_path), "build").out.endswith("built 0, up to date 20, failed 0\n")


@pytest.mark.slow
def test_same_spec_gives_the_same_bytes(tmp_path, cli):
    for side in ("a", "b"):
        project_with(tmp_path / side, "lamp", ("tactile-line-drawing",))
        assert cli("-C", str(tmp_path / side), "build").code == 0
    a, b = (tree_bytes(tmp_path / s / "out" / "lamp" / "tactile-line-drawing") for s in ("a", "b"))
    assert a == b  # description.wav too, where espeak-ng is installed
    assert set(a) - {"description.wav"} == {
        "drawing.svg",
        "drawing.pdf",
        "preview.png",
        "manifest.json",
        "drc-paper.json",
        "drc-paper.png",
        "key.svg",  # the lamp's pole and bulb are keyed
        "description.md",
    }


def test_part_order_names_parts_of_the_scene(tmp_path, cli):
    spec = project_with(tmp_path, "table", ("tactile-line-drawing",), extra="part_order: [top, leg_a]\n")
    line = spec.read_text().splitlines().index("part_order: [top, leg_a]") + 1
    result = cli("-C", str(tmp_path), "validate")
    assert result.code == 1
    assert result.err == (
        f"specs/table.yaml:{line}: part_order[1]: unknown part 'leg_a' (parts: top, leg_front_left, "
        "leg_front_right, leg_back_left, leg_back_right)\n"
    )


@pytest.mark.realdata
@pytest.mark.slow
@pytest.mark.skipif(not (MESHES / "SheenChair").is_dir(), reason=f"real data not found at {MESHES}")
def test_a_real_gltf_chair_builds_and_meets_the_goals(tmp_path, cli):
    shutil.copytree(MESHES / "SheenChair", tmp_path / "specs" / "SheenChair")
    (tmp_path / "specs" / "sheen.yaml").write_text(
        "title: Sheen chair\nsource:\n  mesh: SheenChair/SheenChair.gltf\n  size_mm: 200\n"
        "outputs:\n  - kind: tactile-line-drawing\n  - kind: bana-views\n"
    )
    result = cli("-C", str(tmp_path), "build")
    assert result.code == 0, result.err
    m = manifest(tmp_path, "sheen", "tactile-line-drawing")
    parts = ["SheenChair_fabric", "SheenChair_wood", "SheenChair_metal", "SheenChair_label"]
    # SheenChair_metal is four separate legs in one node: no 1D skeleton runs inside it, and
    # its sections miss it (docs/line-drawings.md, limits). The other three parts are textured.
    check_line_drawing(m, parts, every_part_textured=False)
    assert [p for p in parts if m["parts"][p]["sections"] == 0] == ["SheenChair_metal"]
    check_files(tmp_path / "out" / "sheen" / "tactile-line-drawing", m["page_mm"])
    bana = manifest(tmp_path, "sheen", "bana-views")
    assert bana["smallest_gap_mm"] >= 3.0 - 1e-3
    assert "SheenChair_label" in bana["views"]["front"]["hidden_parts"]  # a tag under the seat
