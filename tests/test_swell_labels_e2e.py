"""Labels on the painting pages end to end: the shipped still life's counts, byte-identical
rebuilds, and a bad label parameter said at its spec line."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.conftest import make_project, tree_bytes

SHIPPED = Path(__file__).resolve().parents[1] / "specs"
PAGES = ("stilllife:outline-paper", "stilllife:pattern-paper")


def _stilllife(root: Path) -> Path:
    specs = root / "specs"
    specs.mkdir(parents=True)
    shutil.copy(SHIPPED / "stilllife.yaml", specs)
    shutil.copytree(SHIPPED / "stilllife", specs / "stilllife")
    return root


@pytest.mark.slow
def test_the_still_life_pages_carry_every_label_inline_or_keyed_the_same_bytes_each_build(tmp_path, cli):
    first, second = _stilllife(tmp_path / "a"), _stilllife(tmp_path / "b")
    result = cli("-C", str(first), "build", "--no-cache", *PAGES)
    assert result.code == 0, result.out + result.err
    counts = "labels: 5 inside their areas, 4 by a key: a bottle, b jar, c box_top, d box_side"
    assert result.out.count(counts) == 2  # the outline page and the pattern page alike
    build = first / "out" / "stilllife" / ".build"
    drawing = json.loads((build / "outline-page" / "drawing.json").read_text())
    assert drawing["measures"]["labels"] == {
        "inline": ["bowl", "box_front", "table", "table_edge", "wall"],
        "keyed": {"bottle": "a", "box_side": "d", "box_top": "c", "jar": "b"},
        "key_page_only": [],
        "unplaced": [],
    }
    out = first / "out" / "stilllife"
    for page, kind in (("outline", "tactile-outline"), ("pattern", "texturised-pattern")):
        svg = (out / kind / f"{page}.svg").read_text()
        assert svg.count('id="braille:') == 5 and svg.count('id="key:') == 4 and svg.count('id="lead:') >= 1
        key = (out / kind / "key.svg").read_text()
        assert ">a: Bottle</text>" in key and ">d: Box side</text>" in key
    # Another folder, the same bytes (the metadata names no path).
    assert cli("-C", str(second), "build", "--no-cache", *PAGES).code == 0
    for kind in ("tactile-outline", "texturised-pattern"):
        assert tree_bytes(out / kind) == tree_bytes(second / "out" / "stilllife" / kind)


SPEC = """\
title: Test
pixel_mm: 0.25
source:
  edges: edges.png
areas:
  bg: {seed: [5, 5], label: "Ground"}
  right: [45, 20]
  box: [15, 15]
outputs:
  - kind: tactile-outline
    label_clearance_mm: 2
"""


def test_a_label_clearance_below_the_guideline_is_refused_at_its_line(tmp_path, cli):
    project = make_project(tmp_path / "proj", SPEC)
    result = cli("-C", str(project.root), "build")
    assert result.code == 1
    assert "specs/t.yaml:11: outputs[0].label_clearance_mm: must be at least 3, got 2" in result.err
