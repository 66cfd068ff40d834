"""A textured relief of a real painting: Leonardo's Mona Lisa (754 x 1125, from the checkout's
sibling ``shared/data/paintings``), with an edge drawing the spec names: a few closed outlines
traced here in the painting's own pixels (figure, face, hands, the horizon), fractional steps."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "paintings"
PAINTING = DATA / "leonardo_mona_lisa.jpg"

pytestmark = [
    pytest.mark.realdata,
    pytest.mark.slow,
    pytest.mark.skipif(not PAINTING.is_file(), reason=f"real data not found at {DATA}"),
]


def pts(*xy: tuple[int, int]) -> str:
    return " ".join(f"{2 * x},{2 * y}" for x, y in xy)  # traced on a half-size view


FIGURE = pts(
    (10, 562), (15, 420), (60, 330), (105, 280), (115, 200), (120, 120), (150, 65), (190, 52), (230, 62),
    (255, 105), (262, 190), (270, 255), (320, 300), (360, 340), (372, 400), (372, 562),
)  # fmt: skip
HANDS = pts((90, 470), (120, 420), (200, 430), (245, 470), (230, 500), (120, 510))
SVG = f"""<svg xmlns="http://www.w3.org/2000/svg" width="754" height="1125" viewBox="0 0 754 1125">
<g fill="none" stroke="black" stroke-width="2">
<rect x="1" y="1" width="752" height="1123"/>
<polygon points="{FIGURE}"/>
<ellipse cx="350" cy="280" rx="80" ry="110"/>
<polygon points="{HANDS}"/>
<polyline points="0,500 {2 * 113},500"/>
<polyline points="{2 * 266},500 754,480"/>
</g></svg>
"""
SPEC = """\
title: Mona Lisa (textured relief test)
artist: Leonardo da Vinci
source:
  edges: edges.svg
painting: leonardo_mona_lisa.jpg
width_mm: 150
pixel_mm: 0.25
areas:
  sky: [80, 120]
  land_left: [60, 620]
  land_right: [680, 600]
  figure: [360, 700]
  face: [350, 280]
  hands: [340, 930]
depth:
  - land_left > sky
  - land_right = land_left
  - figure >1.5 land_left
  - face >0.5 figure
  - hands > figure
outputs:
  - kind: textured-relief
"""
#: Solved heights in layers, and the relief over base_mm 5 scaled to relief_mm 10 at 3.5 layers.
LAYERS = {"sky": 0, "land_left": 1, "land_right": 1, "figure": 2.5, "face": 3.0, "hands": 3.5}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from tactilemake.cli import main

    root = tmp_path_factory.mktemp("monalisa")
    specs = root / "specs"
    specs.mkdir()
    shutil.copy(PAINTING, specs / PAINTING.name)  # inputs must lie inside the project
    (specs / "edges.svg").write_text(SVG, encoding="utf-8")
    (specs / "monalisa.yaml").write_text(SPEC, encoding="utf-8")
    assert main(["-C", str(root), "build"]) == 0
    return root


def _load(root: Path, stage: str, name: str) -> np.ndarray:
    from tactilemake.core.files import read_npy

    return read_npy(root / "out" / "monalisa" / ".build" / stage / name)


def test_the_relief_is_a_watertight_solid(built):
    mesh = json.loads((built / "out" / "monalisa" / "textured-relief" / "mesh.json").read_text())
    assert mesh["manifold"] is True
    assert mesh["max_error_mm"] <= 0.05
    assert mesh["size_mm"][:2] == [149.75, 223.5]  # 600 x 895 samples at 0.25 mm


def test_fractional_steps_reach_the_height_field(built):
    height = _load(built, "heightfield", "height_mm.npy")
    seeds = {
        "sky": (80, 120),
        "land_left": (60, 620),
        "figure": (360, 700),
        "face": (350, 280),
        "hands": (340, 930),
    }
    for name, (x, y) in seeds.items():
        r, c = int(y * 600 / 754), int(x * 600 / 754)
        assert height[r, c] == pytest.approx(10.0 * LAYERS[name] / 3.5, abs=1e-4), name


def test_the_texture_follows_the_painting(built):
    from PIL import Image
    from scipy import ndimage

    z = _load(built, "texture", "z_mm.npy")
    height = _load(built, "heightfield", "height_mm.npy")
    texture = z - height - 5.0
    texture -= np.median(texture)
    grey = np.asarray(Image.open(PAINTING).convert("L").resize((600, 895)), dtype=np.float64)
    detail = grey - ndimage.gaussian_filter(grey, 8)
    inside = ndimage.binary_erosion(height == height[560, 450], iterations=10)  # the figure, off its borders
    assert inside.sum() > 50_000
    assert np.corrcoef(texture[inside], detail[inside])[0, 1] > 0.3  # brighter is higher (0.45 measured)
    assert 0.05 < texture[inside].std() < 1.0
