"""From a spec that names only a painting and its size, all three Furferi models build."""

import io
import shutil
from pathlib import Path

import pytest

from tactilemake import api

STILL_LIFE = Path(__file__).parents[1] / "specs" / "stilllife" / "painting.png"

SPEC = """\
name: still
title: Still life
source:
  image: still/painting.png
width_mm: 240
outputs:
  - kind: tactile-outline
  - kind: texturised-pattern
  - kind: flat-layered-bas-relief
"""


@pytest.mark.slow
def test_three_models_from_the_painting_alone(tmp_path):
    import trimesh

    (tmp_path / "specs" / "still").mkdir(parents=True)
    shutil.copy(STILL_LIFE, tmp_path / "specs" / "still" / "painting.png")
    (tmp_path / "specs" / "still.yaml").write_text(SPEC)
    report = api.build(tmp_path, stream=io.StringIO())
    assert report.ok and report.count("failed") == 0
    out = tmp_path / "out" / "still"
    for kind, pages in (
        ("tactile-outline", ["outline.svg", "outline.pdf"]),
        ("texturised-pattern", ["pattern.svg", "pattern.pdf", "key.svg"]),
        ("flat-layered-bas-relief", []),
    ):
        files = {p.name for p in (out / kind).iterdir()}
        assert {"relief.stl", "relief.3mf", "shaded.png", "segments.png", *pages} <= files, kind
        solid = trimesh.load(out / kind / "relief.stl")
        assert solid.is_watertight and solid.volume > 0
        # 240 mm wide, as the spec says
        assert solid.bounds[1][0] == pytest.approx(240, abs=1.0)
