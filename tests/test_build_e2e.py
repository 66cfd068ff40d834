"""End-to-end builds of the tiny project in tmp_path: files, up-to-date checks, determinism."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from conftest import (
    HEIGHTS,
    TASKS,
    UNLABELLED,
    UP_TO_DATE,
    WARNINGS,
    WRITERS,
    Project,
    make_project,
    tiny_edges,
    tree_bytes,
    write_edges,
)

SVG = "{http://www.w3.org/2000/svg}"
LDD = "layered-depth-diagram"


def build(cli, project: Project, *args: str):
    result = cli("-C", str(project.root), "build", *args)
    assert result.code == 0, result.out + result.err
    return result


def statuses(cli, project: Project) -> dict[str, str]:
    return build(cli, project, "--json").statuses()


def ran(cli, project: Project) -> list[str]:
    """Names of the tasks a build ran, in order; every other task must be up to date."""
    status = statuses(cli, project)
    assert set(status.values()) <= {"run", "up-to-date"}
    return [name for name, s in status.items() if s == "run"]


def cut_paths(svg: Path) -> list[str]:
    root = ET.parse(svg).getroot()
    (group,) = [g for g in root.iter(f"{SVG}g") if g.get("id") == "cut"]
    return [p.get("d") for p in group.iter(f"{SVG}path")]


def test_build_writes_the_layered_depth_diagram(cli, project):
    result = build(cli, project)
    lines = result.out.splitlines()
    done = [line.split(" (")[0] for line in lines[:-1] if line.startswith("built  ")]
    assert done == [f"built  {name}" for name in TASKS]
    # The top pieces of 'right' (layer 1) and 'box' (layer 2) stay exposed: 1.1 carries its number
    # underneath; 1.2 and 2.1 are too narrow for the number's real width in the stroke font with
    # half a millimetre to spare on either face.
    assert [line for line in lines if not line.startswith("built")] == [
        "note: specs/t.yaml: 1 of 4 pieces carry their number on the face that is glued down, because "
        "nothing above would hide it on top: 1.1; they are cut mirrored, turn them over before gluing "
        "(the guide says so)",
        "warning: specs/t.yaml: 2 pieces too small for an engraved number on either face: 1.2, 2.1; "
        "the sheet files and the guide's sheet maps name them by position",
        "note: specs/t.yaml: design-rule check (laser): 0 errors, 0 warnings",
    ]
    assert lines[-1] == f"built {len(TASKS)}, up to date 0, failed 0"
    out = project.output
    assert sorted(p.name for p in (out / "layers").iterdir()) == [
        "layer-00.svg",
        "layer-01.svg",
        "layer-02.svg",
    ]
    assert (out / "preview.png").is_file()

    manifest = project.manifest()
    assert manifest["heights"] == HEIGHTS
    assert manifest["size_mm"] == [30.0, 20.0]
    assert manifest["layer_mm"] == 1.0
    assert manifest["total_height_mm"] == 3.0
    assert manifest["pieces"] == 4
    assert [
        (layer["layer"], layer["file"], layer["top_mm"], layer["pieces"], layer["areas"])
        for layer in manifest["layers"]
    ] == [
        (0, "layers/layer-00.svg", 1.0, 1, ["bg", "box", "right"]),
        (1, "layers/layer-01.svg", 2.0, 2, ["box", "right"]),
        (2, "layers/layer-02.svg", 3.0, 1, ["box"]),
    ]


def test_svg_is_at_true_scale(built):
    for index, pieces in enumerate([1, 2, 1]):
        svg = built.output / "layers" / f"layer-{index:02d}.svg"
        root = ET.parse(svg).getroot()
        # 60 x 40 pixels at 0.5 mm.
        assert (root.get("width"), root.get("height"), root.get("viewBox")) == ("30mm", "20mm", "0 0 30 20")
        assert len(cut_paths(svg)) == pieces  # no holes in this drawing
        assert root.find(f"{SVG}title").text == f"Test: layer {index}"


def test_svg_size_follows_pixel_mm(cli, project):
    project.edit("pixel_mm: 0.5", "pixel_mm: 0.2")
    build(cli, project)
    root = ET.parse(project.output / "layers" / "layer-00.svg").getroot()
    assert (root.get("width"), root.get("height")) == ("12mm", "8mm")


def test_preview_shows_one_grey_per_layer(built):
    from PIL import Image

    with Image.open(built.output / "preview.png") as im:
        assert (im.size, im.mode) == ((60, 40), "L")
        grey = np.asarray(im)
    # Layer 0 dark, the top layer white; seeds at (row, col) = (y, x).
    assert (grey[5, 5], grey[20, 45], grey[15, 15]) == (40, 148, 255)
    assert set(np.unique(grey)) == {40, 148, 255}


def test_areas_cover_the_whole_image(built):
    areas = json.loads((built.root / "out/t/.build/areas/areas.json").read_text())["labels"]
    assert [a["name"] for a in areas] == ["bg", "right", "box"]
    assert built.manifest()["unnamed_areas"] == []
    assert sum(a["area_mm2"] for a in areas) == pytest.approx(30 * 20)
    # The box's interior is 8 x 9 pixels; it gains part of its drawn border, never more.
    assert 8 * 9 * 0.25 < areas[2]["area_mm2"] < 10 * 11 * 0.25


def test_unnamed_area_stays_on_layer_0_and_specks_merge(cli, tmp_path):
    border = tiny_edges()
    border[25:35, 40] = border[25:35, 50] = True  # a 9 x 9 interior box: 81 px = 20.25 mm2
    border[[25, 34], 40:51] = True
    border[5:8, 40] = border[5:8, 42] = True  # a 1 px speck: 0.25 mm2 < merge_below_mm2
    border[[5, 7], 40:43] = True
    project = make_project(tmp_path / "p", border=border)
    build(cli, project)
    ((name, at_mm, area_mm2),) = [tuple(u.values()) for u in project.manifest()["unnamed_areas"]]
    # Label 4 after the three named areas. Its interior is rows 26-33, cols 41-49; the first
    # pixel 4 px (chessboard) from its edge is (row 29, col 44): centre (22.25, 14.75) mm.
    # Its area is the interior 8 x 9 pixels, plus part of its border.
    assert (name, at_mm) == ("unnamed-4", [22.25, 14.75])
    assert 8 * 9 * 0.25 < area_mm2 < 10 * 11 * 0.25
    layers = {layer["layer"]: layer["areas"] for layer in project.manifest()["layers"]}
    assert layers == {0: ["bg", "box", "right", "unnamed-4"], 1: ["box", "right"], 2: ["box"]}
    # The unnamed box is a hole in the right area's layer-1 piece.
    assert len(cut_paths(project.output / "layers" / "layer-01.svg")) == 3


def test_second_build_is_a_no_op(cli, project):
    build(cli, project)
    assert build(cli, project).out == UP_TO_DATE


def test_json_report(cli, project):
    result = build(cli, project, "--json")
    report = json.loads(result.out)
    assert list(report) == ["ok", "summary", "tasks", "warnings", "notes", "errors"]
    assert (report["ok"], report["summary"]) == (True, f"built {len(TASKS)}, up to date 0, failed 0")
    assert report["errors"] == []
    assert report["warnings"] == [
        {"task": "t:layers", "file": "specs/t.yaml", "message": w.removeprefix("warning: specs/t.yaml: ")}
        for w in WARNINGS
    ]
    assert [list(t) for t in report["tasks"]] == [["name", "status", "seconds"]] * len(TASKS)
    assert [t["name"] for t in report["tasks"]] == TASKS
    assert {t["status"] for t in report["tasks"]} == {"run"}
    assert all(isinstance(t["seconds"], float) and t["seconds"] >= 0 for t in report["tasks"])
    # The human-readable lines go to stderr, so stdout stays one JSON document.
    assert result.err.splitlines()[-1] == f"built {len(TASKS)}, up to date 0, failed 0"
    assert statuses(cli, project) == dict.fromkeys(TASKS, "up-to-date")


def test_clean_builds_are_byte_identical(cli, built, tmp_path):
    first = tree_bytes(built.root / "out" / "t")
    assert cli("-C", str(built.root), "clean", "--all").code == 0
    build(cli, built)
    assert tree_bytes(built.root / "out" / "t") == first
    # The same project built elsewhere gives the same bytes too (no absolute paths inside).
    other = make_project(tmp_path / "other" / "place")
    build(cli, other)
    assert tree_bytes(other.root / "out" / "t") == first


def test_parallel_build_gives_the_same_bytes(cli, built, tmp_path):
    other = make_project(tmp_path / "parallel")
    result = build(cli, other, "-j", "2")
    assert result.out.splitlines()[-1] == f"built {len(TASKS)}, up to date 0, failed 0"
    assert tree_bytes(other.root / "out" / "t") == tree_bytes(built.root / "out" / "t")


def test_editing_a_depth_arrow_keeps_the_segmentation(cli, built):
    built.edit('"box >2 bg"', '"box >3 bg"')
    assert ran(cli, built) == [t for t in TASKS[1:] if t not in UNLABELLED]
    assert built.manifest()["heights"] == {"bg": 0, "right": 1, "box": 3}


def test_editing_pixel_mm_reruns_everything_that_reads_it(cli, built):
    built.edit("pixel_mm: 0.5", "pixel_mm: 0.25")
    # The relief is a height per pixel, the same at any pixel size: the preview that reads only
    # it is cut off (tests/engine/test_cutoff.py).
    # The tags (none) record the picture's size, which changes, so the tag files run too.
    assert ran(cli, built) == [t for t in TASKS if t not in ("t:preview", "t:labels")]
    assert built.manifest()["size_mm"] == [15.0, 10.0]


def test_editing_the_edge_image_reruns_the_areas(cli, built):
    border = tiny_edges()
    border[30:, 45] = True  # a wall from the bottom into the right area, not closing it
    write_edges(built.edges, border)
    # The wall changes the area map (its cut bits), so every stage that reads it runs; the
    # pieces come out the same (a wall inside a flat area is not cut), so nothing after runs.
    assert ran(cli, built) == [
        "t:areas", "t:heights", "t:relief", "t:layers", "t:label-tags", "t:description",
    ]  # fmt: skip


def test_rewriting_the_same_edge_image_changes_nothing(cli, built):
    data = built.edges.read_bytes()
    built.edges.unlink()
    built.edges.write_bytes(data)
    assert ran(cli, built) == []


def test_editing_the_title_rewrites_only_files_that_show_it(cli, built):
    built.edit("title: Test", "title: Madonna")
    assert ran(cli, built) == [
        "t:sheets",
        "t:layer-svgs",
        "t:guide",
        "t:tag-files",
        "t:drc-laser",
        "t:preview",
        "t:manifest",
        "t:description",
    ]
    assert built.manifest()["title"] == "Madonna"


def test_editing_layer_mm_reruns_layers_and_the_manifest(cli, built):
    # The sheet thickness sets the default smallest feature (the larger of 1.5 mm and it), so
    # the layers stage reads it too.
    built.edit("kind: layered-depth-diagram", "kind: layered-depth-diagram\n    layer_mm: 1.5")
    done = ran(cli, built)
    assert done[0] == "t:layers" and done[-1] == "t:manifest"
    assert built.manifest()["total_height_mm"] == 4.5


def test_fewer_layers_remove_the_stale_layer_file(cli, built):
    built.edit('"box >2 bg"', '"box > bg"')
    build(cli, built)
    assert sorted(p.name for p in (built.output / "layers").iterdir()) == ["layer-00.svg", "layer-01.svg"]
    assert [layer["layer"] for layer in built.manifest()["layers"]] == [0, 1]


def test_a_deleted_output_file_is_rebuilt(cli, built):
    (built.output / "manifest.json").unlink()
    assert ran(cli, built) == ["t:manifest"]
    svg = built.output / "layers" / "layer-01.svg"
    before = svg.read_bytes()
    svg.unlink()
    assert ran(cli, built) == ["t:layer-svgs"]
    assert svg.read_bytes() == before


def test_a_damaged_state_file_means_a_full_rebuild(cli, built):
    state = built.root / "out" / ".tactilemake-state.json"
    state.write_text(state.read_text()[:40])  # as if killed while doit saved it
    result = build(cli, built)
    assert (
        result.out.splitlines()[0]
        == "out/.tactilemake-state.json was damaged (an interrupted build?); rebuilding all"
    )
    assert result.out.splitlines()[-1] == f"built {len(TASKS)}, up to date 0, failed 0"
    assert build(cli, built).out == UP_TO_DATE


def test_two_outputs_share_the_upstream_stages(cli, project):
    project.edit(
        "  - kind: layered-depth-diagram\n",
        "  - kind: layered-depth-diagram\n    name: thin\n"
        "  - kind: layered-depth-diagram\n    name: thick\n    layer_mm: 2\n",
    )
    # Layers (and what reads them) run twice: the thicker sheet sets a wider smallest feature.
    twice = ["t:layers@thick", "t:nest@thick", "t:label-tags@thick", *(f"{w}@thick" for w in WRITERS)]
    assert statuses(cli, project) == dict.fromkeys([*TASKS, *twice], "run")
    thin, thick = project.manifest("thin"), project.manifest("thick")
    assert (thin["layer_mm"], thin["total_height_mm"]) == (1.0, 3.0)
    assert (thick["layer_mm"], thick["total_height_mm"]) == (2.0, 6.0)
    assert [layer["top_mm"] for layer in thin["layers"]] == [1.0, 2.0, 3.0]
    assert [layer["top_mm"] for layer in thick["layers"]] == [2.0, 4.0, 6.0]
    for index in range(3):
        name = f"layers/layer-{index:02d}.svg"
        root = project.root / "out" / "t"
        assert cut_paths(root / "thin" / name) == cut_paths(root / "thick" / name)
    assert not (project.root / "out" / "t" / LDD).exists()
    assert statuses(cli, project) == dict.fromkeys([*TASKS, *twice], "up-to-date")


# -- interrupted build -------------------------------------------------------------------------------

GRID_N, GRID_STEP = 3000, 300  # 10 x 10 areas on 9 M pixels: the areas and layers stages take seconds


def grid_project(root: Path) -> Project:
    border = np.zeros((GRID_N, GRID_N), dtype=bool)
    for k in range(0, GRID_N, GRID_STEP):
        border[k : k + 2, :] = True
        border[:, k : k + 2] = True
    border[-2:, :] = True
    border[:, -2:] = True
    cells = [(i, j) for i in range(GRID_N // GRID_STEP) for j in range(GRID_N // GRID_STEP)]
    areas = "".join(f"  a{i}_{j}: [{j * GRID_STEP + 150}, {i * GRID_STEP + 150}]\n" for i, j in cells)
    depth = "".join(f'  - "a{i}_{j} >{(i + j) % 4 + 1} a0_0"\n' for i, j in cells[1:] if (i * j) % 3)
    spec = (
        "title: Grid\npixel_mm: 0.1\nsource:\n  edges: edges.png\n"
        f"areas:\n{areas}depth:\n{depth}outputs:\n  - kind: layered-depth-diagram\n"
    )
    return make_project(root, spec, border)


@pytest.mark.slow
def test_killed_build_recovers(cli, tmp_path):
    killed = grid_project(tmp_path / "killed")
    proc = subprocess.Popen(
        [sys.executable, "-m", "tactilemake", "-C", str(killed.root), "build"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        # The first task done means the build is inside a stage now (layers takes seconds).
        first = proc.stdout.readline()
        assert first.startswith("built  t:"), first
        assert proc.poll() is None, "the build finished before it could be killed"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL
    assert not (killed.output / "manifest.json").exists(), "killed too late to test anything"

    result = build(cli, killed)
    assert result.out.splitlines()[-1].endswith("failed 0")

    reference = grid_project(tmp_path / "reference")
    build(cli, reference)
    out = killed.root / "out" / "t"
    assert tree_bytes(out) == tree_bytes(reference.root / "out" / "t")
    leftovers = [str(p.relative_to(killed.root)) for p in (killed.root / "out").rglob("*.tmp")]
    assert leftovers == []
    assert build(cli, killed).out == f"built 0, up to date {len(TASKS)}, failed 0\n"


def test_renamed_output_and_fewer_layers_leave_no_stale_files(cli, built):
    old = built.output
    assert (old / "layers" / "layer-02.svg").is_file()
    built.edit("  - kind: layered-depth-diagram\n", "  - kind: layered-depth-diagram\n    name: v2\n")
    built.edit('  - "box >2 bg"\n', '  - "box > bg"\n')  # box no longer reaches layer 2
    build(cli, built)
    assert not old.exists(), "the old output folder would still hold cut files"
    new = old.parent / "v2"
    assert sorted(p.name for p in (new / "layers").iterdir()) == ["layer-00.svg", "layer-01.svg"]
