"""A painting alone as the source: the segmentation recipe, the corrections in the spec, which
tasks they rerun, the error texts for bad seeds and corrections, and the promise that the areas
of a painting mean what the areas of an edge drawing mean."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tactilemake.core.artifacts import AreaMap

ROWS, COLS = 90, 120

#: Line numbers matter: the error tests quote them.
SPEC = """\
title: Painting
pixel_mm: 0.5
source:
  image: painting.png
areas:
  left: [10, 10]
  right: [100, 60]
  disk: [30, 45]
outputs:
  - kind: segmentation
"""
TASKS = ["p:clusters", "p:segment", "p:segment-preview", "p:description-areas"]


def painting() -> np.ndarray:
    """(90, 120, 3) uint8: a dark left half, a light right half, a mid-grey disk in the left
    half at (x 30, y 45) radius 20, a light bar in the right half (rows 10..29, cols 80..109),
    all with noise."""
    rng = np.random.default_rng(11)
    rr, cc = np.mgrid[0:ROWS, 0:COLS]
    level = np.where(cc < COLS // 2, 60.0, 190.0)
    level[(rr - 45) ** 2 + (cc - 30) ** 2 < 20**2] = 120
    level[10:30, 80:110] = 240
    grey = np.clip(np.round(level + rng.normal(0, 5, level.shape)), 0, 255).astype(np.uint8)
    return np.repeat(grey[:, :, None], 3, axis=2)


class PaintingProject:
    def __init__(self, root: Path, spec: str = SPEC):
        self.root = root
        (root / "specs").mkdir(parents=True)
        Image.fromarray(painting()).save(root / "specs" / "painting.png")
        self.write(spec)

    @property
    def spec(self) -> Path:
        return self.root / "specs" / "p.yaml"

    def write(self, text: str) -> None:
        self.spec.write_text(text, encoding="utf-8")

    def edit(self, old: str, new: str) -> None:
        text = self.spec.read_text(encoding="utf-8")
        assert text.count(old) == 1, old
        self.write(text.replace(old, new))

    def areas(self) -> AreaMap:
        return AreaMap.load(self.root / "out" / "p" / ".build" / "segment")


def build(cli, project: PaintingProject, *extra: str):
    result = cli("-C", str(project.root), "build", "--json", *extra)
    return result, json.loads(result.out) if result.out else None


def statuses(cli, project: PaintingProject) -> dict[str, str]:
    result, report = build(cli, project)
    assert result.code == 0, result.err
    return {t["name"]: t["status"] for t in report["tasks"]}


def ran(cli, project: PaintingProject) -> list[str]:
    return [name for name, status in statuses(cli, project).items() if status != "up-to-date"]


@pytest.fixture
def proj(tmp_path) -> PaintingProject:
    return PaintingProject(tmp_path / "proj")


def test_segmentation_build(cli, proj):
    result, report = build(cli, proj)
    assert result.code == 0, result.err
    assert [t["name"] for t in report["tasks"]] == TASKS
    areas = proj.areas()
    assert areas.names == ["left", "right", "disk", "unnamed-4"]
    assert areas.pixel_mm == 0.5 and areas.shape == (ROWS, COLS)
    labels = areas.labels
    assert (labels[45, 30], labels[10, 10], labels[60, 100], labels[20, 95]) == (3, 1, 2, 4)
    # The bar is 20 x 30 pixels, its border on its upper and left sides: 19 x 29 inside, plus
    # the nearest of its contour pixels.
    assert 19 * 29 <= (labels == 4).sum() <= 20 * 30
    assert areas.table[3].at_mm is not None and areas.table[0].at_mm is None
    # The cut mask is the contour image, one pixel wide: no two 4-neighbours off it differ.
    cut = areas.cut
    off = ~cut[:, :-1] & ~cut[:, 1:]
    assert (labels[:, :-1][off] == labels[:, 1:][off]).all()
    out = proj.root / "out" / "p" / "segmentation"
    # description.wav too where espeak-ng is installed (tests/test_description_e2e.py)
    assert sorted(p.name for p in out.iterdir() if p.name != "description.wav") == [
        "contours.png",
        "description.md",
        "labels.png",
        "segments.png",
    ]
    with Image.open(out / "labels.png") as im:
        assert im.mode == "I;16" and np.array_equal(np.asarray(im), labels)
    with Image.open(out / "contours.png") as im:
        assert np.array_equal(np.asarray(im) == 0, cut)
    with Image.open(out / "segments.png") as im:
        assert im.size == (1600, 1200) and im.mode == "RGB"
    assert result.err.splitlines()[2:4] == [
        "note: specs/p.yaml: 1 area of the segmentation has no name (a layered depth diagram puts it on "
        "layer 0); to refer to one, name it under 'areas' with its seed (x, y in the painting's pixels; "
        "segments.png prints the numbers), or join areas with source.merge:",
        "  unnamed_4: [90, 19]",  # the bar's innermost pixel: rows 10..29, cols 80..109
    ]


def test_the_painting_areas_are_the_areas_of_its_contour_drawing(cli, proj):
    """contours.png read as an edge drawing with the same seeds gives the very same AreaMap."""
    assert build(cli, proj)[0].code == 0
    painted = proj.areas()
    contours = proj.root / "out" / "p" / "segmentation" / "contours.png"
    edges = proj.root / "specs" / "contours.png"
    edges.write_bytes(contours.read_bytes())
    proj.write(
        SPEC.replace("image: painting.png", "edges: contours.png").replace(
            "kind: segmentation", "kind: layered-depth-diagram"
        )
        + "depth: ['disk > left']\n"
    )
    result = cli("-C", str(proj.root), "build", "p:areas")
    assert result.code == 0, result.err
    drawn = AreaMap.load(proj.root / "out" / "p" / ".build" / "areas")
    assert np.array_equal(painted.labels, drawn.labels)
    assert np.array_equal(painted.cut, drawn.cut)
    assert painted.table == drawn.table and painted.pixel_mm == drawn.pixel_mm


def test_corrections_rerun_only_what_follows(cli, proj):
    assert ran(cli, proj) == TASKS
    # Merging the bar into the right half: the watershed stays, the areas change.
    proj.edit("  image: painting.png\n", "  image: painting.png\n  merge:\n    - [[100, 60], [95, 20]]\n")
    assert ran(cli, proj) == ["p:segment", "p:segment-preview", "p:description-areas"]
    areas = proj.areas()
    assert areas.names == ["left", "right", "disk"]
    assert areas.labels[20, 95] == 2
    # A contour across the left half: the top strip becomes an area of its own.
    proj.edit("  merge:\n", "  contours:\n    - [[0, 5], [59, 5]]\n  merge:\n")
    assert ran(cli, proj) == ["p:segment", "p:segment-preview", "p:description-areas"]
    areas = proj.areas()
    assert areas.names == ["left", "right", "disk", "unnamed-4"]
    assert areas.labels[2, 10] == 4 and areas.labels[10, 10] == 1 and areas.cut[5, 0:59].all()
    # A seed moved within its area: segment reruns, makes the same areas, the preview stays.
    proj.edit("  left: [10, 10]", "  left: [12, 11]")
    assert ran(cli, proj) == ["p:segment"]
    # A watershed parameter: everything from clusters on.
    proj.edit("  - kind: segmentation", "  - kind: segmentation\n    marker_gradient: 30")
    assert ran(cli, proj)[0] == "p:clusters"


def test_contours_from_an_svg(cli, proj):
    svg = proj.root / "specs" / "stem.svg"
    svg.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="120" height="90" viewBox="0 0 120 90">'
        '<path d="M 0 5.5 L 59.5 5.5" stroke="black" fill="none"/></svg>'
    )
    proj.edit("  image: painting.png\n", "  image: painting.png\n  contours_svg: stem.svg\n")
    result, _ = build(cli, proj)
    assert result.code == 0, result.err
    areas = proj.areas()
    assert areas.cut[5, 0:60].all() and areas.labels[2, 10] != areas.labels[10, 10]
    svg.write_text(svg.read_text().replace("M 0 5.5 L 59.5 5.5", "M 0 6.5 L 59.5 6.5"))
    assert ran(cli, proj) == ["p:segment", "p:segment-preview", "p:description-areas"]
    assert proj.areas().cut[6, 0:60].all()


def test_a_merge_of_clusters_that_do_not_touch_warns(cli, proj):
    proj.edit("  image: painting.png\n", "  image: painting.png\n  merge:\n    - [[30, 45], [95, 20]]\n")
    result, _ = build(cli, proj)
    assert result.code == 0
    assert (
        "warning: specs/p.yaml: source.merge[0]: the clusters of its seeds do not all touch, so they stay 2 "
        "areas; name each and relate them with '=' under depth, or merge only clusters that touch"
    ) in result.err.splitlines()


BAD = [
    (
        "seed-outside",
        ("  right: [100, 60]", "  right: [130, 60]"),
        "specs/p.yaml:7: areas.right: seed lies outside the painting (120 x 90 pixels); move it inside",
    ),
    (
        "seed-on-contour",
        ("  right: [100, 60]", "  right: [59, 60]"),
        "specs/p.yaml:7: areas.right: seed lies on a contour of the segmentation (see segments.png); move it "
        "into the area",
    ),
    (
        "two-seeds-one-area",
        ("  right: [100, 60]", "  right: [20, 80]"),
        "specs/p.yaml:7: areas.right: seed lies in the same area as 'left'; merge them, or draw a contour "
        "between them under source.contours",
    ),
    (
        "merge-seed-outside",
        ("  image: painting.png\n", "  image: painting.png\n  merge:\n    - [[10, 10], [10, 95]]\n"),
        "specs/p.yaml:6: source.merge[0][1]: seed lies outside the painting (120 x 90 pixels); move it "
        "inside",
    ),
    (
        "contour-outside",
        ("  image: painting.png\n", "  image: painting.png\n  contours:\n    - [[-5, -5], [-1, -30]]\n"),
        "specs/p.yaml:6: source.contours[0]: the polyline lies outside the painting (120 x 90 pixels); give "
        "points inside it",
    ),
    (
        "scale-disagrees",
        ("pixel_mm: 0.5", "pixel_mm: 0.5\nwidth_mm: 100"),
        "specs/p.yaml:3: width_mm: width_mm 100 disagrees with pixel_mm 0.5 x 120 pixels = 60 mm; give only "
        "one of them",
    ),
]


@pytest.mark.parametrize(("edit", "message"), [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_seeds_and_corrections(cli, proj, edit, message):
    proj.edit(*edit)
    result = cli("-C", str(proj.root), "build")
    assert result.code == 1
    lines = result.out.splitlines()
    assert lines[0].startswith("built  p:clusters (") and lines[1].startswith("FAILED p:segment (")
    assert lines[2:] == [message, "built 1, up to date 0, failed 3"]
    assert "Traceback" not in result.out + result.err


LOAD_ERRORS = [
    (
        ("  image: painting.png\n", "  image: painting.png\n  merge:\n    - [[10, 10]]\n"),
        "specs/p.yaml:6: source.merge[0]: a merge group needs at least 2 points, got 1",
    ),
    (
        ("  image: painting.png\n", "  image: painting.png\n  contours_svg: missing.svg\n"),
        "specs/p.yaml:5: source.contours_svg: file not found: specs/missing.svg",
    ),
    (("pixel_mm: 0.5\n", ""), "specs/p.yaml:1: pixel_mm: give pixel_mm, width_mm or both"),
]


@pytest.mark.parametrize(("edit", "message"), LOAD_ERRORS)
def test_spec_errors_before_anything_runs(cli, proj, edit, message):
    proj.edit(*edit)
    result = cli("-C", str(proj.root), "build")
    assert (result.code, result.err.splitlines()) == (1, [message])
    assert not (proj.root / "out").exists()


@pytest.mark.slow
def test_a_layered_depth_diagram_from_a_painting(cli, proj):
    proj.edit("  - kind: segmentation", "  - kind: layered-depth-diagram")
    proj.edit("outputs:", "depth:\n  - 'disk >2 left'\n  - 'right > left'\noutputs:")
    result, report = build(cli, proj)
    assert result.code == 0, result.err
    names = [t["name"] for t in report["tasks"]]
    assert names[:4] == ["p:clusters", "p:segment", "p:segment-preview", "p:heights"]
    assert "p:areas" not in names
    manifest = json.loads((proj.root / "out" / "p" / "layered-depth-diagram" / "manifest.json").read_text())
    assert manifest["heights"] == {"left": 0, "right": 1, "disk": 2}


def test_recipe_steps_for_one_source_kind(cli, proj):
    recipes = proj.root / "recipes"
    recipes.mkdir()
    (recipes / "mine.yaml").write_text(
        "name: mine\ndescription: x\nsources: [edges, image]\nstages:\n"
        "  - {stage: clusters, source: image}\n"
        "  - {stage: segment}\n"
        "  - {stage: segment-preview, source: mesh}\n"
    )
    result = cli("-C", str(proj.root), "build")
    assert result.code == 1
    assert result.err.splitlines() == [
        "recipes/mine.yaml:6: stages[1]: stage 'segment' reads clusters (Clusters), which no stage "
        "before it makes for a source with 'edges'",
        "recipes/mine.yaml:7: stages[2].source: source kind 'mesh' is not one this recipe accepts "
        "(edges, image)",
    ]


def test_an_edge_drawing_spec_cannot_set_a_painting_stage_parameter(cli, proj):
    from conftest import SPEC as EDGES_SPEC
    from conftest import tiny_edges, write_edges

    write_edges(proj.root / "specs" / "edges.png", tiny_edges())
    proj.spec.unlink()
    (proj.root / "specs" / "t.yaml").write_text(
        EDGES_SPEC.replace(
            "  - kind: layered-depth-diagram", "  - kind: layered-depth-diagram\n    beta_fraction: 0.03"
        )
    )
    result = cli("-C", str(proj.root), "build")
    assert result.code == 1
    assert result.err.startswith("specs/t.yaml:14: outputs[0].beta_fraction: unknown key 'beta_fraction'")
