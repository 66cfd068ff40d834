"""The three kinds of Furferi et al. (2014) on the tiny project: what a spec says, and a build."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from tests.conftest import make_project

SPEC = """\
title: Test
pixel_mm: 0.25
source:
  edges: edges.png
  image: painting.png
areas:
  bg: [5, 5]
  right: [45, 20]
  box: [15, 15]
textures:
  box: basket
planes:
  right: side
outputs:
  - kind: tactile-outline
  - kind: texturised-pattern
  - kind: flat-layered-bas-relief
"""


def _painting(path):
    from PIL import Image

    r = np.indices((40, 60))[0]
    Image.fromarray(np.clip(60 + 4 * r, 0, 255).astype(np.uint8)).save(path)


@pytest.fixture
def tactile(tmp_path):
    project = make_project(tmp_path / "proj", SPEC)
    _painting(project.root / "specs" / "painting.png")
    return project


@pytest.mark.slow
def test_a_build_makes_every_file_of_the_three_kinds(tactile, cli):
    import trimesh

    result = cli("-C", str(tactile.root), "build")
    assert result.code == 0, result.out + result.err
    out = tactile.root / "out" / "t"
    assert sorted(p.name for p in (out / "tactile-outline").iterdir() if p.name != "description.wav") == [
        "description.md", "drc-paper.json", "drc-paper.png", "drc-relief.json", "drc-relief.png",
        "key-plate.3mf", "key-plate.stl", "mesh.json", "outline.pdf", "outline.svg", "relief.3mf",
        "relief.stl", "shaded.png",
    ]  # fmt: skip
    assert {"pattern.svg", "key.svg", "pattern.pdf"} <= {
        p.name for p in (out / "texturised-pattern").iterdir()
    }
    for kind in ("tactile-outline", "texturised-pattern", "flat-layered-bas-relief"):
        mesh = trimesh.load(out / kind / "relief.stl")
        assert mesh.is_watertight and mesh.volume > 0
        assert json.loads((out / kind / "mesh.json").read_text())["manifold"] is True
    pdf = (out / "texturised-pattern" / "pattern.pdf").read_bytes()
    assert len(re.findall(rb"/Type\s*/Page[^s]", pdf)) == 2  # the picture and its key
    # The whole build again: nothing to do, byte for byte the same files.
    again = cli("-C", str(tactile.root), "build")
    assert again.code == 0 and "built 0," in again.out


def test_textures_must_name_known_areas(tactile, cli):
    tactile.edit("  box: basket\n", "  boxx: basket\n")
    result = cli("-C", str(tactile.root), "build")
    assert result.code == 1
    assert (
        "specs/t.yaml:11: textures.boxx: unknown area 'boxx' (did you mean 'box'? known: bg, right, box)"
        in result.err
    )


def test_an_unknown_texture_lists_the_library(tactile, cli):
    tactile.edit("  box: basket\n", "  box: stripes\n")
    result = cli("-C", str(tactile.root), "build")
    assert result.code == 1
    assert (
        "specs/t.yaml:11: textures.box: unknown texture 'stripes' (known: dots, lines_45, grid, basket, "
        "waves, lines_135, solid, lines_0, lines_90)"
    ) in result.err


def test_a_plane_must_be_one_of_three(tactile, cli):
    tactile.edit("  right: side\n", "  right: slanted\n")
    result = cli("-C", str(tactile.root), "build")
    assert result.code == 1
    assert (
        result.err
        == "specs/t.yaml:13: planes.right: input should be 'front', 'horizontal' or 'side' (got 'slanted')\n"
    )


def test_the_bas_relief_needs_the_painting(tactile, cli):
    tactile.edit("  image: painting.png\n", "")
    result = cli("-C", str(tactile.root), "build")
    assert result.code == 1
    assert (
        "painting: required field is missing: the flat layered bas-relief reads the painting's grey levels; "
        "give painting: <image file>"
    ) in result.err


def test_lines_narrower_than_the_guideline_are_refused(tactile, cli):
    tactile.edit("  - kind: tactile-outline\n", "  - kind: tactile-outline\n    line_mm: 0.3\n")
    result = cli("-C", str(tactile.root), "build")
    assert result.code == 1
    assert "specs/t.yaml:16: outputs[0].line_mm: must be at least 0.5, got 0.3" in result.err
