"""A real painting segmented with the default parameters: Leonardo's Mona Lisa (754 x 1125)
from the checkout's sibling ``shared/data/paintings``, built with the ``segmentation`` recipe."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from tactilemake.cli import main
from tactilemake.core.artifacts import AreaMap
from tactilemake.core.clusters import Clusters

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "paintings"
PAINTING = DATA / "leonardo_mona_lisa.jpg"

pytestmark = [
    pytest.mark.realdata,
    pytest.mark.slow,
    pytest.mark.skipif(not PAINTING.is_file(), reason=f"real data not found at {PAINTING}"),
]

SPEC = """\
title: Mona Lisa
artist: Leonardo da Vinci
width_mm: 377
source:
  image: mona_lisa.jpg
areas:
  sky_left: [60, 150]
outputs:
  - kind: segmentation
"""


def test_mona_lisa_with_defaults(tmp_path, capsys):
    root = tmp_path / "proj"
    (root / "specs").mkdir(parents=True)
    shutil.copyfile(PAINTING, root / "specs" / "mona_lisa.jpg")
    (root / "specs" / "m.yaml").write_text(SPEC)
    assert main(["-C", str(root), "build"]) == 0
    build = root / "out" / "m" / ".build"
    clusters = Clusters.load(build / "clusters")
    areas = AreaMap.load(build / "segment")
    assert clusters.shape == (1125, 754)
    assert clusters.beta_px == pytest.approx(0.02 * 754)
    # The watershed over-segments and the small-cluster merge takes most of it back; the
    # paper's figure 6(b) shows some tens of clusters for a still life.
    assert clusters.raw_count > clusters.count
    assert 10 <= clusters.count <= 400
    # Every cluster is one 4-connected piece (merges only join touching clusters).
    for k in range(1, clusters.count + 1):
        _, pieces = ndimage.label(clusters.labels == k, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
        assert pieces == 1, k
    # No cluster is under the paper's area threshold (beta / 4)².
    assert np.bincount(clusters.labels.ravel())[1:].min() >= (clusters.beta_px / 4) ** 2
    assert areas.names[0] == "sky_left" and areas.pixel_mm == pytest.approx(0.5, abs=1e-3)
    assert areas.shape == (1125, 754) and areas.labels.min() == 1
    out = root / "out" / "m" / "segmentation"
    with Image.open(out / "segments.png") as im:
        assert im.size == (1072, 1600)  # 754 x 1125 scaled to a long side of 1600
    # Deterministic: a clean rebuild writes the same bytes.
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    shutil.rmtree(root / "out")
    assert main(["-C", str(root), "build"]) == 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    capsys.readouterr()
