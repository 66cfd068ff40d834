"""A layered depth diagram of a real edge image: BSDS500 image 24077, annotator 1 (481 x 321,
black 1-pixel borders on white), from the checkout's sibling ``shared/data``.

Seeds are picked here (the interior point of each of the 25 largest areas) and the depth
relations form a DAG six layers deep; the build must put each area at its solved height,
and re-stacking its layers must give back every pixel's height.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from conftest import Project

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "edges" / "bsds500"
EDGES = DATA / "24077_edges_annot1.png"
PIXEL_MM = 0.5
N_AREAS = 25

pytestmark = [
    pytest.mark.realdata,
    pytest.mark.skipif(not EDGES.is_file(), reason=f"real data not found at {DATA}"),
]

# Depth relations over areas a00 (largest) .. a24, and the heights they give.
DEPTH = [
    "a01 > a00",
    "a02 > a01",
    "a03 >2 a02",
    "a04 > a03",
    "a05 <1 a04",  # pull: 5 - 1
    "a06 <2 a03",  # pull: 4 - 2
    "a07 = a01",
    "a08 = a09",
    "a09 > a02",
    "a10 <1 a04",  # pull says 4 ...
    "a10 >5 a00",  # ... push says 5: the higher wins
    *[f"a{k:02d} > a00" for k in range(11, N_AREAS, 2)],
]
FLOORS = {"a12": 2}
EXPECTED = {
    "a00": 0, "a01": 1, "a02": 2, "a03": 4, "a04": 5, "a05": 4, "a06": 2, "a07": 1,
    "a08": 3, "a09": 3, "a10": 5,
    **{f"a{k:02d}": (1 if k % 2 else 0) for k in range(11, N_AREAS)},
    "a12": 2,
}  # fmt: skip


def seeds() -> tuple[dict[str, tuple[int, int]], np.ndarray, np.ndarray]:
    """(x, y) seed per area, the interiors' component labels and their pixel counts."""
    from PIL import Image
    from scipy import ndimage

    border = np.asarray(Image.open(EDGES).convert("L")) < 128
    comp, n = ndimage.label(~border, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    sizes = np.bincount(comp.ravel(), minlength=n + 1)
    sizes[0] = 0
    largest = np.argsort(-sizes, kind="stable")[:N_AREAS]
    depth_in = ndimage.distance_transform_edt(~border)
    out = {}
    for i, k in enumerate(largest):
        r, c = np.unravel_index(int(np.argmax(np.where(comp == k, depth_in, 0))), comp.shape)
        out[f"a{i:02d}"] = (int(c), int(r))
    return out, comp, sizes


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("bsds24077")
    (root / "specs").mkdir()
    shutil.copy(EDGES, root / "specs" / EDGES.name)  # inputs must lie inside the project
    points, comp, sizes = seeds()
    areas = "".join(
        f"  {name}: {{seed: [{x}, {y}], min_layer: {FLOORS[name]}}}\n"
        if name in FLOORS
        else f"  {name}: [{x}, {y}]\n"
        for name, (x, y) in points.items()
    )
    depth = "".join(f'  - "{d}"\n' for d in DEPTH)
    (root / "specs" / "t.yaml").write_text(
        f"title: Two statues (BSDS500 24077)\npixel_mm: {PIXEL_MM}\nsource:\n  edges: {EDGES.name}\n"
        # Every feature kept (layers.min_feature_mm: 0): the layers must be exactly the level sets,
        # so the design-rule check of the smallest feature is off (it would rightly fail them).
        f"areas:\n{areas}depth:\n{depth}outputs:\n  - kind: layered-depth-diagram\n"
        '    layers.min_feature_mm: 0\n    drc-laser.min_feature: "off"\n'
    )
    from tactilemake.cli import main

    assert main(["-C", str(root), "validate"]) == 0
    assert main(["-C", str(root), "build"]) == 0
    return Project(root), points, comp, sizes


def test_areas_get_their_solved_heights(built):
    project, *_ = built
    assert project.manifest()["heights"] == EXPECTED


def test_one_layer_file_per_height(built):
    project, *_ = built
    manifest = project.manifest()
    assert manifest["size_mm"] == [481 * PIXEL_MM, 321 * PIXEL_MM]
    assert [layer["layer"] for layer in manifest["layers"]] == [0, 1, 2, 3, 4, 5]
    files = sorted(p.name for p in (project.output / "layers").iterdir())
    assert files == [f"layer-{i:02d}.svg" for i in range(6)]
    for layer in manifest["layers"]:
        assert set(layer["areas"]) >= {n for n, h in EXPECTED.items() if h >= layer["layer"]}


def test_restacked_layers_give_back_every_pixels_height(built):
    from scipy import ndimage

    project, *_ = built
    cache = project.root / "out" / "t" / ".build"
    labels = np.load(cache / "areas" / "labels.npy")
    names = [entry["name"] for entry in json.loads((cache / "areas" / "areas.json").read_text())["labels"]]
    height = np.array([0] + [EXPECTED.get(name, 0) for name in names])  # unnamed areas on layer 0
    hmap = height[labels]
    pieces = json.loads((cache / "layers" / "layers.json").read_text())["pieces"]
    manifest = project.manifest()
    for layer in manifest["layers"]:
        level = layer["layer"]
        mask = hmap >= level
        _, n_pieces = ndimage.label(mask, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
        assert layer["pieces"] == n_pieces, f"layer {level}"
        here = [p for p in pieces if p["layer"] == level]
        assert len(here) == n_pieces
        cut = sum(p["area_mm2"] for p in here)
        assert cut == pytest.approx(np.count_nonzero(mask) * PIXEL_MM**2, abs=0.01 * n_pieces)
    assert manifest["verify"]["flat_max_error_layers"] == 0.0


def test_named_areas_keep_their_interiors(built):
    project, points, comp, sizes = built
    entries = json.loads((project.root / "out/t/.build/areas/areas.json").read_text())["labels"]
    area = {e["name"]: e["area_mm2"] for e in entries}
    assert sum(area.values()) == pytest.approx(481 * 321 * PIXEL_MM**2, abs=0.01 * len(area))
    for name, (x, y) in points.items():
        interior = sizes[comp[y, x]] * PIXEL_MM**2
        # An area is its interior plus its share of the drawn borders around it.
        assert interior <= area[name] < 2 * interior + 20, name
