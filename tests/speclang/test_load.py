"""load_spec: YAML -> validated SpecFile, or one SpecError naming every problem by line and field.

The CLI's rendering of these errors is in tests/test_cli.py; here the structure.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import SPEC, Project
from pydantic import ValidationError

from tactilemake.core.errors import SpecError
from tactilemake.core.relations import DepthEntry, Relation
from tactilemake.engine.project import load_one as load_spec
from tactilemake.recipes import STANDARD_DIR, load_recipes


def load(project: Project, path: Path | None = None):
    return load_spec(path or project.spec, project.root, load_recipes(project.root))


def problems(project: Project, path: Path | None = None) -> SpecError:
    with pytest.raises(SpecError) as info:
        load(project, path)
    return info.value


def test_loads_the_tiny_spec(project):
    spec = load(project)
    assert spec.name == "t"  # from the file name
    assert spec.shown == "specs/t.yaml"
    assert spec.path == project.spec.resolve()
    assert spec.project == project.root.resolve()
    m = spec.model
    assert m.title == "Test"
    assert m.pixel_mm == 0.5
    assert m.width_mm is None
    assert {name: area.seed for name, area in m.areas.items()} == {
        "bg": (5.0, 5.0),
        "right": (45.0, 20.0),
        "box": (15.0, 15.0),
    }
    assert {name: area.min_layer for name, area in m.areas.items()} == {"bg": 0, "right": 0, "box": 0}
    assert m.depth == (
        DepthEntry("right > bg", (Relation("push", "right", "bg", 1),)),
        DepthEntry("box >2 bg", (Relation("push", "box", "bg", 2),)),
    )
    assert spec.resolve(m.source.edges) == project.edges.resolve()


def params(out) -> dict[str, dict]:
    return {stage: model.model_dump() for stage, model in out.params.items()}


def test_outputs_take_the_recipe_values(project):
    (out,) = load(project).outputs
    assert out.kind == "layered-depth-diagram"
    assert out.folder == "layered-depth-diagram"
    assert params(out) == {
        "areas": {"merge_below_mm2": 2.0},
        "heights": {},
        "relief": {},
        "layers": {"simplify_mm": 0.05, "label_mm": 4.0, "layer_mm": 1.0, "min_feature_mm": None},
        "nest": {
            "sheet_width_mm": 600.0,
            "sheet_height_mm": 400.0,
            "kerf_mm": 0.2,
            "spacing_mm": 2.0,
            "margin_mm": 5.0,
            "rotate": True,
            "rotation_step_deg": 90.0,
            "offset_kerf": False,
            "resolution_mm": 1.0,
        },
        "sheets": {"cut_stroke_mm": 0.01, "engrave_stroke_mm": 0.2},
        "layer-svgs": {"cut_stroke_mm": 0.01, "engrave_stroke_mm": 0.2},
        "guide": {"page_width_mm": 297.0, "page_height_mm": 210.0, "templates": False},
        "preview": {"preview_px": 2000},
        "manifest": {"layer_mm": 1.0},
        "labels": {"show": "both", "table": None},
        "label-tags": {
            "clearance_mm": 3.0,
            "pad_mm": 2.0,
            "corner_mm": 1.5,
            "plate_mm": 1.5,
            "max_cells": 16,
        },
        "tag-files": {"cut_stroke_mm": 0.01, "pixel_mm": 0.1, "gap_mm": 4.0},
        "drc-laser": {
            "min_feature_mm": 1.5,
            "min_feature": "error",
            "min_piece_mm2": 4.0,
            "min_piece_width_mm": 1.5,
            "min_piece": "warning",
            "engrave_margin_mm": 0.3,
            "engrave_stroke_mm": 0.2,
            "engraving_inside": "error",
            "spacing_mm": 2.0,
            "kerf_gap": "error",
            "dot_base_min_mm": 1.44,
            "dot_base_max_mm": 1.6,
            "dot_pitch_min_mm": 2.34,
            "dot_pitch_max_mm": 2.54,
            "cell_pitch_min_mm": 6.0,
            "cell_pitch_max_mm": 6.4,
            "line_pitch_min_mm": 10.0,
            "line_pitch_max_mm": 10.2,
            "dot_edge_mm": 1.0,
            "tag_dots": "error",
            "overlay_px": 1600,
        },
        "description": {"speak": True, "words_per_minute": 160, "voice": None},
    }


def test_an_output_overrides_a_recipe_value(project):
    project.edit("  - kind: layered-depth-diagram\n", "  - kind: layered-depth-diagram\n    layer_mm: 3\n")
    (out,) = load(project).outputs
    assert out.params["manifest"].layer_mm == 3.0
    assert isinstance(out.params["manifest"].layer_mm, float)


def test_a_stage_parameter_is_named_with_its_stage(project):
    project.edit(
        "  - kind: layered-depth-diagram\n",
        "  - kind: layered-depth-diagram\n    sheets.cut_stroke_mm: 0.05\n",
    )
    (out,) = load(project).outputs
    assert out.params["sheets"].cut_stroke_mm == 0.05
    assert out.params["layer-svgs"].cut_stroke_mm == 0.01
    assert out.overridden == {"sheets.cut_stroke_mm": "sheets.cut_stroke_mm"}


def test_an_alias_sets_every_stage_it_names(project):
    project.edit(
        "  - kind: layered-depth-diagram\n", "  - kind: layered-depth-diagram\n    cut_stroke_mm: 0.05\n"
    )
    (out,) = load(project).outputs
    assert out.params["sheets"].cut_stroke_mm == out.params["layer-svgs"].cut_stroke_mm == 0.05


def test_an_ambiguous_bare_name_lists_the_stages_it_could_mean(project):
    recipes = project.root / "recipes"
    recipes.mkdir()
    text = (STANDARD_DIR / "layered-depth-diagram.yaml").read_text()
    start, end = text.index("aliases:"), text.index("stages:")
    (recipes / "layered-depth-diagram.yaml").write_text(text[:start] + text[end:])
    project.edit(
        "  - kind: layered-depth-diagram\n", "  - kind: layered-depth-diagram\n    cut_stroke_mm: 0.05\n"
    )
    assert str(problems(project)) == (
        "specs/t.yaml:14: outputs[0].cut_stroke_mm: 'cut_stroke_mm' is a parameter of several stages "
        "(sheets, layer-svgs, tag-files); write sheets.cut_stroke_mm or layer-svgs.cut_stroke_mm or "
        "tag-files.cut_stroke_mm"
    )


def test_line_of_a_field_or_its_nearest_parent(project):
    spec = load(project)
    assert spec.line("title") == 1
    assert spec.line("source.edges") == 4
    assert spec.line("areas.box") == 8
    assert spec.line("areas.box.seed") == 8
    assert spec.line("depth[1]") == 11
    assert spec.line("outputs[0].kind") == 13
    assert spec.line("nowhere") is None


def test_name_field_overrides_the_file_name(project):
    project.edit("title: Test\n", "name: madonna\ntitle: Test\n")
    assert load(project).name == "madonna"


def test_long_form_area(project):
    project.edit("  bg: [5, 5]\n", "  bg:\n    seed: [5, 5]\n    min_layer: 2\n")
    area = load(project).model.areas["bg"]
    assert area.seed == (5.0, 5.0)
    assert area.min_layer == 2


def test_spec_is_frozen(project):
    spec = load(project)
    with pytest.raises(ValidationError):
        spec.model.title = "Other"  # type: ignore[misc]


def test_every_problem_is_reported_at_once_in_line_order(project):
    project.edit('"box >2 bg"', '"box >2 bgg"')
    project.edit("edges: edges.png", "edges: nothere.png")
    project.edit("title: Test\n", "title: Test\ncolour: red\n")
    error = problems(project)
    assert error.path == "specs/t.yaml"
    assert [(line, field) for line, field, _ in error.problems] == [
        (2, "colour"),
    ]
    # Schema errors stop the load before paths and relations are checked.
    project.edit("colour: red\n", "")
    error = problems(project)
    assert error.problems == [
        (4, "source.edges", "file not found: specs/nothere.png"),
        (11, "depth[1]", "unknown area 'bgg' (did you mean 'bg'? known: bg, right, box)"),
    ]
    assert str(error) == (
        "specs/t.yaml:4: source.edges: file not found: specs/nothere.png\n"
        "specs/t.yaml:11: depth[1]: unknown area 'bgg' (did you mean 'bg'? known: bg, right, box)"
    )


def test_spec_file_not_found(project):
    error = problems(project, project.root / "specs" / "nope.yaml")
    assert str(error) == "specs/nope.yaml: file not found"


def test_spec_outside_the_project(project, tmp_path):
    outside = tmp_path / "elsewhere.yaml"
    outside.write_text(SPEC)
    error = problems(project, outside)
    assert str(error) == f"{outside}: spec is outside the project directory {str(project.root)!r}"


@pytest.mark.parametrize("text", ["- a\n- b\n", "", "just words\n"])
def test_spec_must_be_a_mapping(project, text):
    project.write(text)
    assert str(problems(project)) == (
        "specs/t.yaml:1: a spec is a YAML mapping of fields (name, title, source, ...)"
    )


def test_invalid_yaml_points_at_its_line(project):
    import yaml

    project.write(SPEC + "  - [\n")
    # libyaml (used where installed) and PyYAML's pure-Python parser word it differently.
    problem = (
        "did not find expected node content"
        if yaml.__with_libyaml__
        else "expected the node content, but found '<stream end>'"
    )
    assert str(problems(project)) == f"specs/t.yaml:15: invalid YAML: {problem}"


def test_yaml_tags_cannot_make_objects(project):
    """Safe YAML: a spec from a stranger cannot construct Python objects."""
    project.edit("title: Test", "title: !!python/object/apply:os.getcwd []")
    error = problems(project)
    assert error.problems[0][0] == 1
    assert "invalid YAML" in error.problems[0][2]


def test_two_cycles_are_two_problems(project):
    project.edit("  box: [15, 15]\n", "  box: [15, 15]\n  c: [1, 1]\n  d: [2, 2]\n")
    project.edit('  - "box >2 bg"\n', '  - "box >2 bg"\n  - "bg > right"\n  - "c > d"\n  - "d > c"\n')
    assert str(problems(project)) == (
        "specs/t.yaml:12: depth: depth relations form a cycle through bg, right; "
        "relations depth[0], depth[2]; remove or reverse one of them\n"
        "specs/t.yaml:15: depth: depth relations form a cycle through c, d; relations depth[3], depth[4]; "
        "remove or reverse one of them"
    )


def test_project_recipe_adds_an_output_kind(project):
    recipes = project.root / "recipes"
    recipes.mkdir()
    text = (
        (STANDARD_DIR / "layered-depth-diagram.yaml")
        .read_text()
        .replace("name: layered-depth-diagram", "name: thick-ldd")
    )
    (recipes / "thick-ldd.yaml").write_text(text.replace("layer_mm: 1.0", "layer_mm: 3.0"))
    project.edit("kind: layered-depth-diagram", "kind: thick-ldd")
    (out,) = load(project).outputs
    assert out.kind == "thick-ldd"
    assert out.params["manifest"].layer_mm == 3.0
