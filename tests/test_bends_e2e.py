"""End-to-end builds with bends: a colour-coded PNG edge drawing built in tmp_path.

The drawing (80 x 60 px at 0.5 mm, see ``drawing``): a black line on row 36 splits it in two.
Top: floor (white, cols 1-29) | red seam (col 30) | ramp (cyan, cols 31-55, t = 2) | red seam
(col 56) | table (white, cols 57-78); inside the ramp a cuff (cyan in a red outline, rows 12-24,
cols 36-48), one layer above the ramp. Bottom: low | red | slope (cyan, planar) | red | high.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from conftest import BLACK, CYAN, RED, TASKS, Project, colour_canvas, make_colour_project, tree_bytes

from tactilemake.cli import main

LDD = "layered-depth-diagram"
SVG = "{http://www.w3.org/2000/svg}"

#: Line numbers matter: error tests quote them.
SPEC = """\
title: Bends
pixel_mm: 0.5
source:
  edges: edges.png
areas:
  floor: [10, 10]
  ramp: {seed: [33, 5], bend: {t: 2}}
  cuff: [42, 18]
  table: [70, 10]
  low: [10, 50]
  slope: {seed: [40, 50], bend: {planar: true}}
  high: [70, 50]
depth:
  - "table >2 floor"
  - "cuff > ramp"
  - "high >2 low"
outputs:
  - kind: layered-depth-diagram
"""
HEIGHTS = {"floor": 0, "ramp": 0, "cuff": 1, "table": 2, "low": 0, "slope": 0, "high": 2}


def drawing() -> np.ndarray:
    """(60, 80, 3) uint8, the colour code of docs/spec.md."""
    rgb = colour_canvas(60, 80)
    rgb[36, :] = BLACK
    for rows in (slice(1, 36), slice(37, 59)):
        rgb[rows, 31:56] = CYAN
        rgb[rows, [30, 56]] = RED
    rgb[12:25, 36:49] = RED  # the cuff's outline ...
    rgb[13:24, 37:48] = CYAN  # ... and inside
    return rgb


def with_island(rgb: np.ndarray) -> np.ndarray:
    """The drawing with a cyan island inside a black outline in the floor (rows 24-33, cols 5-14)."""
    rgb = rgb.copy()
    rgb[24:34, 5:15] = BLACK
    rgb[25:33, 6:14] = CYAN
    return rgb


def run(*argv: str) -> int:
    return main(list(argv))


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Project:
    project = make_colour_project(tmp_path_factory.mktemp("bends") / "proj", SPEC, drawing())
    assert run("-C", str(project.root), "build") == 0
    return project


def cache(project: Project, *parts: str) -> Path:
    return project.root.joinpath("out", "t", ".build", *parts)


def layers_json(project: Project) -> dict:
    return json.loads(cache(project, "layers", "layers.json").read_text())


# -- a successful build ------------------------------------------------------------------------------


def test_build_writes_every_output(built):
    out = built.output
    assert sorted(p.name for p in (out / "sheets").iterdir()) == ["sheet-01.dxf", "sheet-01.svg"]
    assert sorted(p.name for p in (out / "layers").iterdir()) == [
        "layer-00.svg",
        "layer-00s.svg",  # the support layer under the raised sheets
        "layer-01.svg",
    ]
    # Sheet 0.1 bends up over the flat pieces of layer 1, which are glued first: one page.
    assert sorted(p.name for p in (out / "guide").glob("layer-*.svg")) == ["layer-00.svg"]
    assert (out / "guide.pdf").read_bytes()[:5] == b"%PDF-"
    assert (out / "preview.png").is_file()
    root = ET.parse(out / "layers" / "layer-00s.svg").getroot()
    assert root.find(f"{SVG}title").text == "Bends: support layer 0"
    manifest = built.manifest()
    assert {"sheets", "material_utilisation", "verify", "gluing_order"} <= set(manifest)
    assert manifest["sheets"] == 1 and manifest["sheet_files"] == ["sheets/sheet-01"]
    assert 0 < manifest["material_utilisation"] < 0.05  # 40 x 30 mm of pieces on a 600 x 400 sheet


def test_manifest_heights_groups_and_layers(built):
    manifest = built.manifest()
    # Bend areas: the lowest and highest height their surface reaches (ramp: from the floor at
    # 0 to the table at 2; the cuff one layer above the ramp; the planar slope from 0 to 2).
    heights = manifest["heights"]
    assert {k: v for k, v in heights.items() if k not in ("ramp", "cuff", "slope")} == {
        k: v for k, v in HEIGHTS.items() if k not in ("ramp", "cuff", "slope")
    }
    for area, (low, high) in {"ramp": (0, 2), "cuff": (1, 3), "slope": (0, 2)}.items():
        lo, hi = heights[area]
        assert low <= lo < hi <= high and hi - lo > 0.8 * (high - low - 1), (area, lo, hi)
    assert manifest["bend_groups"] == [
        {"areas": ["floor", "ramp", "cuff", "table"], "base_layer": 0, "candidates": [0, 2]},
        {"areas": ["low", "slope", "high"], "base_layer": 0, "candidates": [0, 2]},
    ]
    assert [
        (layer["layer"], layer["role"], layer["file"], layer["bent_pieces"]) for layer in manifest["layers"]
    ] == [
        (0, "main", "layers/layer-00.svg", ["0.1", "0.2"]),
        (0, "support", "layers/layer-00s.svg", []),
        (1, "main", "layers/layer-01.svg", []),
    ]
    # The highest top: the cuff, one layer over the ramp where the ramp is highest, and its
    # own layer (1 mm): above the table's 3 mm.
    assert manifest["total_height_mm"] == pytest.approx(heights["cuff"][1] + 1, abs=1e-3)
    assert manifest["total_height_mm"] > 3.0


def test_verify_figures_and_gluing_order(built):
    manifest = built.manifest()
    verify = manifest["verify"]
    assert verify["flat_max_error_layers"] == 0
    assert verify["bend_max_error_layers"] <= 1
    assert verify["max_gap_layers"] < 1
    assert verify["max_overlap_layers"] <= 1e-4
    order = manifest["gluing_order"]
    assert order == ["0s.1", "1.1", "1.2", "0.2", "1.3", "0.1"]
    pieces = {p["id"]: p for p in layers_json(built)["pieces"]}
    assert sorted(order) == sorted(pieces)
    # Every bent piece is glued after the pieces it rests on.
    bent = {pid: p["supports"] for pid, p in pieces.items() if p["bent"]}
    assert bent == {"0.1": ["0s.1", "1.1", "1.3"], "0.2": ["0s.1", "1.2"]}
    for pid, supports in bent.items():
        assert all(order.index(s) < order.index(pid) for s in supports), pid


def test_relief_follows_the_bend_settings(built):
    relief = np.load(cache(built, "relief", "surface.npy"))
    cols = np.arange(30, 57)  # the bend with its red seams; seam pixels at cols 29 and 57
    f0, f2 = cols - 29.0, 57.0 - cols
    # ramp, t = 2, away from the cuff (row 5): h = 2 f0^2 / (f0^2 + f2^2).
    np.testing.assert_allclose(relief[5, 30:57], 2 * f0**2 / (f0**2 + f2**2), rtol=0, atol=1e-6)
    # The cuff rides one layer above it.
    np.testing.assert_allclose(relief[18, 38:47] - relief[5, 38:47], 1.0, rtol=0, atol=1e-6)
    # slope, planar: the plane through low (col 29, at 0) and high (col 57, at 2), on every row.
    for row in range(37, 59):
        np.testing.assert_allclose(relief[row, 30:57], 2 * f0 / 28, rtol=0, atol=1e-6)
    assert (relief[1:36, 1:30] == 0).all() and (relief[1:36, 57:79] == 2).all()


def test_areas_on_each_layer(built):
    """A flat area is on every layer up to its height; the supports hold what lies under sheets."""
    manifest = built.manifest()
    by_layer = {(layer["layer"], layer["role"]): set(layer["areas"]) for layer in manifest["layers"]}
    assert by_layer[(0, "main")] == set(HEIGHTS)
    assert by_layer[(1, "main")] == {"table", "high", "cuff"}
    assert by_layer[(0, "support")] == {"ramp", "cuff", "table", "slope", "high"}


def test_sheet_svg_is_600_by_400_mm(built):
    root = ET.parse(built.output / "sheets" / "sheet-01.svg").getroot()
    assert (root.get("width"), root.get("height"), root.get("viewBox")) == ("600mm", "400mm", "0 0 600 400")


def test_dxf_is_readable_with_cut_and_engrave_layers(built):
    import ezdxf

    doc = ezdxf.readfile(built.output / "sheets" / "sheet-01.dxf")
    entities = list(doc.modelspace())
    pieces = layers_json(built)["pieces"]
    # Every piece has its own cut layer (CUT_<id>); numbered ones an engrave layer too.
    layers = {tuple(e.dxf.layer.split("_", 1)) for e in entities}
    assert {kind for kind, _ in layers} == {"CUT", "ENGRAVE"}
    assert {pid for kind, pid in layers if kind == "CUT"} == {p["id"] for p in pieces}
    cuts = [e for e in entities if e.dxf.layer.startswith("CUT_")]
    # One closed outline per piece and hole, one open path per slit.
    assert len(cuts) == sum(1 + len(p["holes"]) + len(p["slits"]) for p in pieces)
    assert sum(e.closed for e in cuts) == sum(1 + len(p["holes"]) for p in pieces)
    assert all(e.dxftype() == "LWPOLYLINE" for e in entities)
    # Every point lies on the sheet.
    for e in entities:
        xy = np.array([p[:2] for p in e.get_points()])
        assert (xy >= 0).all() and (xy[:, 0] <= 600).all() and (xy[:, 1] <= 400).all()


def test_second_build_is_a_no_op(built, cli):
    result = cli("-C", str(built.root), "build")
    # Nothing runs; the warning the layers task gave is said again, as by every build.
    assert (result.code, result.out) == (
        0,
        "warning: specs/t.yaml: 2 pieces too small for an engraved number on either face: 0.2, 1.2; "
        "the sheet files and the guide's sheet maps name them by position\n"
        f"built 0, up to date {len(TASKS)}, failed 0\n",
    )


def test_two_clean_builds_are_byte_identical(built, cli, tmp_path):
    other = make_colour_project(tmp_path / "elsewhere", SPEC, drawing())
    assert cli("-C", str(other.root), "build").code == 0
    first, second = tree_bytes(built.output), tree_bytes(other.output)
    assert {"sheets/sheet-01.svg", "sheets/sheet-01.dxf", "guide.pdf", "manifest.json"} <= set(first)
    assert second == first


# -- errors, printed as specs/t.yaml:LINE: FIELD: message --------------------------------------------


def failed_build(cli, project: Project, task: str, message: str) -> None:
    """The build exits 1; with --json the human lines on stderr name the failed task and the error."""
    result = cli("-C", str(project.root), "build", "--json")
    assert result.code == 1
    assert "Traceback" not in result.out + result.err
    lines = result.err.splitlines()
    failed = [i for i, line in enumerate(lines) if line.startswith("FAILED ")]
    assert failed, result.err
    assert lines[failed[0]].startswith(f"FAILED t:{task} (")
    assert lines[failed[0] + 1] == message
    statuses = result.statuses()
    assert statuses[f"t:{task}"] == "failed"
    assert lines[-1].endswith(f"failed {sum(s == 'failed' for s in statuses.values())}")


SADDLE_SPEC = """\
title: Saddle
pixel_mm: 0.5
source:
  edges: edges.png
areas:
  top: [20, 3]
  bottom: [20, 36]
  left: [3, 20]
  right: [36, 20]
  saddle: {seed: [20, 20], bend: {planar: true}}
depth:
  - "top >2 left"
  - "bottom = top"
  - "right = left"
outputs:
  - kind: layered-depth-diagram
"""


def saddle_drawing() -> np.ndarray:
    """(40, 40): a 20 x 20 cyan square, a red seam on each side, four flat areas around it that
    black diagonals from its corners to the frame's corners keep apart."""
    rgb = colour_canvas(40, 40)
    rgb[10:30, 10:30] = CYAN
    rgb[[9, 30], 10:30] = RED
    rgb[10:30, [9, 30]] = RED
    for k in range(1, 10):
        rgb[k, k] = rgb[k, 39 - k] = rgb[39 - k, k] = rgb[39 - k, 39 - k] = BLACK
    return rgb


def test_planar_bend_that_fits_no_plane(cli, tmp_path):
    project = make_colour_project(tmp_path / "p", SADDLE_SPEC, saddle_drawing())
    failed_build(
        cli,
        project,
        "relief",
        "specs/t.yaml:10: areas.saddle: planar bend of saddle: no plane fits its surroundings (they "
        "stray up to 1.00 layers from the best plane, over the 0.5 allowed); use 't' instead of "
        "'planar', or change the neighbours' heights",
    )


def test_the_saddle_builds_with_t(cli, tmp_path):
    spec = SADDLE_SPEC.replace("bend: {planar: true}", "bend: {t: 1}")
    project = make_colour_project(tmp_path / "p", spec, saddle_drawing())
    assert cli("-C", str(project.root), "build").code == 0
    verify = project.manifest()["verify"]
    assert verify["flat_max_error_layers"] == 0 and verify["max_gap_layers"] < 1


NO_FLAT = (
    "the bend of {} touches no flat area directly; a bend bends between the flat areas it meets "
    "without a black border (cyan against white, or across a red line)"
)


def test_named_bend_with_no_flat_neighbour(cli, tmp_path):
    spec = SPEC.replace("  cuff: [42, 18]\n", "  cuff: [42, 18]\n  island: [9, 28]\n")
    project = make_colour_project(tmp_path / "p", spec, with_island(drawing()))
    failed_build(cli, project, "relief", "specs/t.yaml:9: areas.island: " + NO_FLAT.format("island"))


def test_unnamed_bend_with_no_flat_neighbour(cli, tmp_path):
    project = make_colour_project(tmp_path / "p", SPEC, with_island(drawing()))
    # Label 8, after the seven named areas; the error points at the edge drawing.
    failed_build(cli, project, "relief", "specs/t.yaml:4: source.edges: " + NO_FLAT.format("unnamed-8"))


@pytest.mark.parametrize(
    ("relation", "message"),
    [
        (
            "cuff > slope",
            "specs/t.yaml:15: depth[1]: relation 'cuff > slope' crosses bend groups: 'cuff' and "
            "'slope' lie in different bends; relate areas of one bend only",
        ),
        (
            "ramp > floor",
            "specs/t.yaml:15: depth[1]: relation 'ramp > floor' joins bend area 'ramp' and flat area "
            "'floor'; a bend takes its height from its neighbours, so relate flat areas to flat areas "
            "and bend areas to areas of the same bend",
        ),
        (
            "table = slope",
            "specs/t.yaml:15: depth[1]: relation 'table = slope' joins bend area 'slope' and flat area "
            "'table'; a bend takes its height from its neighbours, so relate flat areas to flat areas "
            "and bend areas to areas of the same bend",
        ),
    ],
    ids=["crosses-bend-groups", "bend-and-flat", "flat-and-bend-same"],
)
def test_relation_that_a_bend_cannot_take(cli, tmp_path, relation, message):
    project = make_colour_project(tmp_path / "p", SPEC.replace("cuff > ramp", relation), drawing())
    failed_build(cli, project, "heights", message)
    # validate finds the same problem, without building
    result = cli("-C", str(project.root), "validate")
    assert (result.code, result.err) == (1, message + "\n")


@pytest.mark.parametrize(
    ("cuff", "message"),
    [
        (
            "{seed: [42, 18], bend: {t: 3}}",
            "specs/t.yaml:8: areas.cuff: bend t 3.0 of 'cuff' differs from 2.0 given on 'ramp', "
            "which lies in the same bend",
        ),
        (
            "{seed: [42, 18], bend: {t: 2}}",
            None,  # the same setting twice is fine
        ),
    ],
    ids=["t-differs", "t-agrees"],
)
def test_bend_settings_given_twice_must_agree(cli, tmp_path, cuff, message):
    project = make_colour_project(tmp_path / "p", SPEC.replace("[42, 18]", cuff), drawing())
    if message is None:
        assert cli("-C", str(project.root), "build").code == 0
        assert project.manifest()["heights"]["table"] == HEIGHTS["table"]
    else:
        failed_build(cli, project, "relief", message)
