"""The documentation's examples stay true: the spec example in docs/spec.md loads."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from tactilemake.engine.project import input_problems
from tactilemake.engine.project import load_one as load_spec
from tactilemake.recipes import load_recipes

ROOT = Path(__file__).resolve().parents[1]


def test_the_complete_example_in_spec_md_is_valid(tmp_path):
    text = (ROOT / "docs" / "spec.md").read_text(encoding="utf-8")
    example = re.search(r"## A complete example\n\n```yaml\n(.*?)```", text, re.S).group(1)
    shutil.copytree(ROOT / "specs" / "madonna", tmp_path / "specs" / "madonna")
    path = tmp_path / "specs" / "example.yaml"
    path.write_text(example, encoding="utf-8")
    recipes = load_recipes(tmp_path)
    spec = load_spec(path, tmp_path, recipes)
    assert input_problems(spec, recipes) == []  # every seed names an area of its own in the drawing
    assert spec.name == "madonna"
    assert spec.outputs[0].params["manifest"].layer_mm == 1.5
    assert spec.model.areas["stream"].bend.planar is True


def test_the_example_spec_states_no_height_in_its_comments():
    """Heights written in comments went stale as the relations changed (bank 3 vs 4): the
    solved layers are in the manifest, and a comment naming an area never gives one."""
    import yaml

    path = ROOT / "specs" / "madonna.yaml"
    names = yaml.safe_load(path.read_text(encoding="utf-8"))["areas"]
    comments = [
        line.split("#", 1)[1] for line in path.read_text(encoding="utf-8").splitlines() if "#" in line
    ]
    stated = [c for c in comments for n in names if re.search(rf"\b{n}\b[^#]*?\s\d+\b", c)]
    assert stated == []
    # The words that the stale comments used for groups of areas, followed by a number.
    assert not [c for c in comments if re.search(r"\b(hills|trunks|crowns|flowers|children|arms)\s+\d", c)]
