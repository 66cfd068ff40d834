"""Bends on a real edge image: BSDS500 image 24077, annotator 1 (481 x 321, black 1-pixel borders
on white), from the checkout's sibling ``shared/data``, made colour-coded here.

Two areas become bends (cyan): the largest ones after the background that have two neighbours
sharing 20 or more border pixels with them, not touching each other or each other's neighbours.
Each bend's border with those two neighbours is painted red (its seams), so the bend bends from
the lower neighbour (layer 0) to the higher one (layer 2); everywhere else it keeps its black
border, a cut. The build must re-stack to the solved height map.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import CYAN, RED, Project, write_rgb

DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "edges" / "bsds500"
EDGES = DATA / "24077_edges_annot1.png"
PIXEL_MM = 0.5
N_NAMED = 25
MIN_SHARED = 20

pytestmark = [
    pytest.mark.realdata,
    pytest.mark.skipif(not EDGES.is_file(), reason=f"real data not found at {DATA}"),
]

_SHIFTS = ((-1, 0), (1, 0), (0, -1), (0, 1))


def _neighbour_stack(comp: np.ndarray) -> np.ndarray:
    """(4, H, W): the component id of each pixel's 4 neighbours (0 outside)."""
    out = np.zeros((4, *comp.shape), dtype=comp.dtype)
    for i, (dr, dc) in enumerate(_SHIFTS):
        padded = np.pad(comp, 1)
        out[i] = padded[1 + dr : 1 + dr + comp.shape[0], 1 + dc : 1 + dc + comp.shape[1]]
    return out


def colour_code():
    """The colour-coded drawing, the chosen (bend, low, high) components, and the component map."""
    from PIL import Image
    from scipy import ndimage

    border = np.asarray(Image.open(EDGES).convert("L")) < 128
    comp, n = ndimage.label(~border, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    sizes = np.bincount(comp.ravel(), minlength=n + 1)
    sizes[0] = 0
    order = [int(k) for k in np.argsort(-sizes, kind="stable")]
    around = _neighbour_stack(comp)

    def shared(a: int) -> dict[int, int]:
        """Component -> number of border pixels 4-adjacent to both it and ``a``."""
        near_a = border & (around == a).any(axis=0)
        ids = around[:, near_a]
        return {int(k): int((ids == k).any(axis=0).sum()) for k in np.unique(ids) if k not in (0, a)}

    chosen: list[tuple[int, int, int]] = []
    taken: set[int] = set()
    for a in order[1:]:
        touching = shared(a)
        if a in taken or any(b in touching for b, _, _ in chosen):
            continue
        fits = [k for k, c in touching.items() if c >= MIN_SHARED and k not in taken and k != order[0]]
        best = sorted(fits, key=lambda k: (-touching[k], k))[:2]
        if len(best) == 2:
            chosen.append((a, *best))
            taken |= {a, *touching}
        if len(chosen) == 2:
            break
    assert len(chosen) == 2
    rgb = np.where(border[..., None], 0, 255).astype(np.uint8).repeat(3, axis=2)
    for a, *seams in chosen:
        rgb[comp == a] = CYAN
        for k in seams:
            rgb[border & (around == a).any(axis=0) & (around == k).any(axis=0)] = RED
    return rgb, chosen, comp, order


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    from scipy import ndimage

    rgb, chosen, comp, order = colour_code()
    root = tmp_path_factory.mktemp("bsds24077-bends")
    write_rgb(root / "specs" / "edges.png", rgb)
    named = list(dict.fromkeys(order[:N_NAMED] + [k for c in chosen for k in c]))
    depth_in = ndimage.distance_transform_edt(comp > 0)
    name = {k: f"a{i:02d}" for i, k in enumerate(named)}
    bends = {a for a, _, _ in chosen}
    areas = ""
    for k in named:
        r, c = np.unravel_index(int(np.argmax(np.where(comp == k, depth_in, 0))), comp.shape)
        seed = f"[{int(c)}, {int(r)}]"
        areas += f"  {name[k]}: {{seed: {seed}, bend: true}}\n" if k in bends else f"  {name[k]}: {seed}\n"
    depth = [f"{name[high]} >2 {name[low]}" for _, low, high in chosen]
    seams = {k for c in chosen for k in c}
    rest = [k for k in named[1:] if k not in seams]
    depth += [f"{name[k]} > {name[order[0]]}" for k in rest[::2]]
    expected = {name[k]: 0 for k in named}
    expected.update({name[k]: 1 for k in rest[::2]})
    expected.update({name[high]: 2 for _, _, high in chosen})
    (root / "specs" / "t.yaml").write_text(
        f"title: BSDS500 24077 with bends\npixel_mm: {PIXEL_MM}\nsource:\n  edges: edges.png\n"
        f"areas:\n{areas}depth:\n" + "".join(f'  - "{d}"\n' for d in depth) + "outputs:\n"
        "  - kind: layered-depth-diagram\n"
        # drc-laser finds 8 parts 1.1-1.49 mm wide along the picture's edge that the layers
        # stage's raster trim (min_feature 1.5 mm) keeps; listed as warnings here, where the
        # bends are what is tested (docs/design-rules-laser.md)
        '    drc-laser.min_feature: "warning"\n'
    )
    from tactilemake.cli import main

    assert main(["-C", str(root), "build"]) == 0
    groups = [[name[a], name[low], name[high]] for a, low, high in chosen]
    return Project(root), groups, expected


def test_the_bends_join_their_seam_neighbours_only(built):
    project, groups, expected = built
    manifest = project.manifest()
    solved = json.loads((project.root / "out" / "t" / ".build" / "heights" / "heights.json").read_text())
    assert solved["heights"] == expected
    # In the manifest each bend reaches from its low neighbour's layer (0) nearly to the high one's (2).
    for name, value in manifest["heights"].items():
        if isinstance(value, list):
            assert expected[name] == 0 and 0 <= value[0] < 0.1 and 1.9 < value[1] <= 2, (name, value)
        else:
            assert value == expected[name]
    got = [(sorted(g["areas"]), g["base_layer"], g["candidates"]) for g in manifest["bend_groups"]]
    assert got == sorted((sorted(g), 0, [0, 2]) for g in groups)


def test_restacking_reproduces_the_solved_height_map(built):
    project, _, _ = built
    manifest = project.manifest()
    verify = manifest["verify"]
    assert verify["flat_max_error_layers"] == 0
    assert verify["bend_max_error_layers"] <= 1
    assert verify["max_gap_layers"] < 1
    assert verify["max_overlap_layers"] <= 1e-4
    assert [(layer["layer"], layer["role"]) for layer in manifest["layers"]] == [
        (0, "main"),
        (0, "support"),
        (1, "main"),
    ]
    assert (project.output / "layers" / "layer-00s.svg").is_file()


def test_the_relief_bends_from_layer_0_to_layer_2(built):
    project, groups, expected = built
    cache = project.root / "out" / "t" / ".build"
    relief = np.load(cache / "relief" / "surface.npy")
    labels = np.load(cache / "areas" / "labels.npy").astype(np.int32)
    names = [a["name"] for a in json.loads((cache / "areas" / "areas.json").read_text())["labels"]]
    assert relief.shape == labels.shape == (321, 481)
    height = np.array([0] + [expected.get(n, 0) for n in names])
    bend_labels = [names.index(g[0]) + 1 for g in groups]
    in_bend = np.isin(labels, bend_labels)
    # Flat areas keep their solved height exactly, unnamed ones sit on layer 0.
    assert (relief[~in_bend] == height[labels][~in_bend]).all()
    for k in bend_labels:
        bend = relief[labels == k]
        assert bend.min() >= 0 and bend.max() <= 2
        assert bend.min() < 0.5 and bend.max() > 1.5  # it climbs from one seam to the other
