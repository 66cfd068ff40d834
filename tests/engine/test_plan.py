"""plan_spec: spec + recipes -> tasks. Nothing runs while planning; keys hash only what a stage reads."""

from __future__ import annotations

import pytest
from conftest import TASKS, WRITERS, Project

from tactilemake.engine.plan import plan_spec, to_doit
from tactilemake.engine.project import load_one as load_spec
from tactilemake.recipes import load_recipes

TWO_OUTPUTS = """\
  - kind: layered-depth-diagram
    name: thin
  - kind: layered-depth-diagram
    name: thick
    layer_mm: 2
"""


def plan(project: Project):
    recipes = load_recipes(project.root)
    return plan_spec(load_spec(project.spec, project.root, recipes), recipes)


def keys(project: Project) -> dict[str, str]:
    return {t.name: t.job.config_key for t in plan(project)}


def test_one_output_is_one_task_per_recipe_stage_upstream_first(project):
    tasks = plan(project)
    assert [t.name for t in tasks] == TASKS
    assert {t.name: t.upstream for t in tasks} == {
        "t:areas": (),
        "t:heights": ("t:areas",),
        "t:relief": ("t:areas", "t:heights"),
        "t:layers": ("t:areas", "t:heights", "t:relief"),
        "t:layer-svgs": ("t:layers",),
        "t:guide": ("t:layers", "t:nest"),
        "t:preview": ("t:relief",),
        "t:nest": ("t:layers",),
        "t:sheets": ("t:layers", "t:nest"),
        "t:manifest": ("t:layers", "t:heights", "t:nest"),
        "t:labels": (),
        "t:label-tags": ("t:layers", "t:areas", "t:labels"),
        "t:tag-files": ("t:label-tags",),
        "t:drc-laser": ("t:layers", "t:nest", "t:label-tags"),
        "t:description": ("t:areas", "t:heights"),
    }


def test_targets_live_under_out(project):
    root = project.root.resolve()
    targets = {t.name: [str(p).removeprefix(f"{root}/") for p in t.targets] for t in plan(project)}
    assert targets == {
        "t:areas": [
            "out/t/.build/areas/labels.npy",
            "out/t/.build/areas/cut_bits.npy",
            "out/t/.build/areas/areas.json",
        ],
        "t:heights": ["out/t/.build/heights/heights.json"],
        "t:relief": ["out/t/.build/relief/surface.npy", "out/t/.build/relief/relief.json"],
        "t:layers": ["out/t/.build/layers/layers.json"],
        "t:nest": ["out/t/.build/nest/nest.json"],
        "t:sheets": ["out/t/layered-depth-diagram/sheets/"],
        "t:layer-svgs": ["out/t/layered-depth-diagram/layers/"],
        "t:guide": ["out/t/layered-depth-diagram/guide/", "out/t/layered-depth-diagram/guide.pdf"],
        "t:preview": ["out/t/layered-depth-diagram/preview.png"],
        "t:manifest": ["out/t/layered-depth-diagram/manifest.json"],
        "t:labels": ["out/t/.build/labels/labels.json"],
        "t:label-tags": ["out/t/.build/label-tags/tags.json"],
        "t:tag-files": ["out/t/layered-depth-diagram/tags/"],
        "t:drc-laser": [
            "out/t/layered-depth-diagram/drc-laser.json",
            "out/t/layered-depth-diagram/drc-laser.png",
        ],
        "t:description": ["out/t/layered-depth-diagram/description.md"],
    }


def test_file_dependencies_are_the_edge_image_and_upstream_files(project):
    root = project.root.resolve()
    deps = {t.name: [str(p).removeprefix(f"{root}/") for p in t.file_dep] for t in plan(project)}
    assert deps["t:areas"] == ["specs/edges.png"]
    areas = [
        "out/t/.build/areas/labels.npy",
        "out/t/.build/areas/cut_bits.npy",
        "out/t/.build/areas/areas.json",
    ]
    assert deps["t:heights"] == areas
    assert deps["t:layers"] == [
        *areas,
        "out/t/.build/heights/heights.json",
        "out/t/.build/relief/surface.npy",
        "out/t/.build/relief/relief.json",
    ]
    # A folder target is not a file dependency.
    assert deps["t:layer-svgs"] == ["out/t/.build/layers/layers.json"]
    assert deps["t:sheets"] == ["out/t/.build/layers/layers.json", "out/t/.build/nest/nest.json"]


def test_planning_runs_nothing(project):
    tasks = plan(project)
    assert not (project.root / "out").exists()
    task = to_doit(tasks[TASKS.index("t:layer-svgs")])
    assert task["basename"] == "t:layer-svgs"
    assert task["targets"] == [str(project.root.resolve() / "out/t/layered-depth-diagram/layers")]
    # Upstream artifacts are ordered by task_dep and compared by the receipt check, by content.
    assert task["file_dep"] == []
    assert task["task_dep"] == ["t:layers"]
    assert to_doit(tasks[0])["file_dep"] == [str(project.root.resolve() / "specs/edges.png")]


def test_a_task_reads_the_spec_files_and_its_artifacts_each_with_the_receipt_that_made_it(project):
    root = project.root.resolve()
    reads = {
        t.name: [(f.removeprefix(f"{root}/"), r.removeprefix(f"{root}/")) for f, r in t.job.reads]
        for t in plan(project)
    }
    assert reads["t:areas"] == [("specs/edges.png", "")]
    assert reads["t:relief"] == [
        ("out/t/.build/areas/labels.npy", "out/t/.build/receipts/areas.json"),
        ("out/t/.build/areas/cut_bits.npy", "out/t/.build/receipts/areas.json"),
        ("out/t/.build/areas/areas.json", "out/t/.build/receipts/areas.json"),
        ("out/t/.build/heights/heights.json", "out/t/.build/receipts/heights.json"),
    ]
    assert reads["t:sheets"] == [
        ("out/t/.build/layers/layers.json", "out/t/.build/receipts/layers.json"),
        ("out/t/.build/nest/nest.json", "out/t/.build/receipts/nest.json"),
    ]


@pytest.mark.parametrize(
    ("old", "new", "changed"),
    [
        ('"box >2 bg"', '"box >3 bg"', ["t:heights"]),
        ("  bg: [5, 5]", "  bg: {seed: [5, 5], min_layer: 1}", ["t:heights"]),
        ("  bg: [5, 5]", "  bg: [6, 5]", ["t:areas"]),
        ("pixel_mm: 0.5", "pixel_mm: 0.25", ["t:areas"]),
        (
            "title: Test",
            "title: Other",
            WRITERS,
        ),
        (
            "title: Test",
            "title: Test\nartist: Anon",
            WRITERS,
        ),
        (
            # The sheet thickness sets the layers stage's default smallest feature too.
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    layer_mm: 2",
            ["t:layers", "t:manifest"],
        ),
        ("kind: layered-depth-diagram", "kind: layered-depth-diagram\n    preview_px: 99", ["t:preview"]),
        (
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    cut_stroke_mm: 0.1",
            ["t:sheets", "t:layer-svgs", "t:tag-files"],  # the alias sets every hairline the laser cuts
        ),
        (
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    layer-svgs.cut_stroke_mm: 0.1",
            ["t:layer-svgs"],
        ),
        (
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    kerf_mm: 0.3",
            ["t:nest"],
        ),
        (
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    simplify_mm: 0.1",
            ["t:layers"],
        ),
        (
            "kind: layered-depth-diagram",
            "kind: layered-depth-diagram\n    merge_below_mm2: 1",
            ["t:areas"],
        ),
    ],
    ids=[
        "depth-arrow",
        "floor",
        "seed",
        "pixel_mm",
        "title",
        "artist",
        "layer_mm",
        "preview_px",
        "cut_stroke_mm",
        "layer-svgs.cut_stroke_mm",
        "kerf_mm",
        "simplify_mm",
        "merge_below_mm2",
    ],
)
def test_a_change_reaches_only_the_keys_of_the_stages_that_read_it(project, old, new, changed):
    """Only the configuration key of a stage given the changed value changes: the tasks after it
    see the change through the content of what they read (tests/engine/test_cutoff.py)."""
    before = keys(project)
    project.edit(old, new)
    after = keys(project)
    assert [name for name in TASKS if before[name] != after[name]] == changed


def test_moving_the_project_keeps_every_key(project, tmp_path):
    """Keys hash contents and project-relative paths, so a clone elsewhere is up to date."""
    import shutil

    before = keys(project)
    moved = Project(tmp_path / "elsewhere" / "proj")
    shutil.copytree(project.root, moved.root)
    assert keys(moved) == before


def test_two_outputs_share_the_stages_they_agree_on(project):
    project.edit("  - kind: layered-depth-diagram\n", TWO_OUTPUTS)
    tasks = plan(project)
    # The thick output's layers differ (its smallest feature is wider): its own layers and nest.
    assert (
        [t.name for t in tasks]
        == [
            *TASKS,
            "t:layers@thick",
            "t:nest@thick",
            *(f"{w}@thick" for w in WRITERS[:3]),
            "t:label-tags@thick",  # it reads the layers; the labels are shared
            *(f"{w}@thick" for w in WRITERS[3:]),
        ]
    )
    by_name = {t.name: t for t in tasks}
    assert by_name["t:manifest@thick"].upstream == ("t:layers@thick", "t:heights", "t:nest@thick")
    assert by_name["t:manifest"].job.params.layer_mm == 1.0
    assert by_name["t:manifest@thick"].job.params.layer_mm == 2.0
    root = project.root.resolve()
    assert by_name["t:manifest"].targets == (str(root / "out/t/thin/manifest.json"),)
    assert by_name["t:manifest@thick"].targets == (str(root / "out/t/thick/manifest.json"),)


def test_outputs_that_differ_upstream_get_their_own_cache(project):
    project.edit(
        "  - kind: layered-depth-diagram\n",
        TWO_OUTPUTS.replace("layer_mm: 2", "merge_below_mm2: 5"),
    )
    tasks = plan(project)
    assert (
        [t.name for t in tasks]
        == [
            *TASKS,
            "t:areas@thick",
            "t:heights@thick",
            "t:relief@thick",
            "t:layers@thick",
            "t:nest@thick",
            *(f"{w}@thick" for w in WRITERS[:3]),
            "t:label-tags@thick",  # it reads the layers; the labels are shared
            *(f"{w}@thick" for w in WRITERS[3:]),
        ]
    )
    by_name = {t.name: t for t in tasks}
    assert by_name["t:layers@thick"].upstream == ("t:areas@thick", "t:heights@thick", "t:relief@thick")
    root = project.root.resolve()
    assert by_name["t:areas@thick"].targets[0] == str(root / "out/t/.build/areas@thick/labels.npy")
