"""The shipped example specs/madonna.yaml, built in a copy of specs/ in tmp_path (never in the
repository's out/): its size, its bends, and the stacked layers against the solved relief."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from tactilemake.cli import main

SPECS = Path(__file__).resolve().parents[1] / "specs"
LDD = "layered-depth-diagram"

pytestmark = pytest.mark.slow  # one build of about 6 s


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("madonna")
    shutil.copytree(SPECS, root / "specs")
    assert main(["-C", str(root), "build", "specs/madonna.yaml"]) == 0
    return root


def manifest(root: Path) -> dict:
    return json.loads((root / "out" / "madonna" / LDD / "manifest.json").read_text())


def cache(root: Path, *parts: str) -> Path:
    return root.joinpath("out", "madonna", ".build", *parts)


def spec() -> dict:
    return yaml.safe_load((SPECS / "madonna.yaml").read_text(encoding="utf-8"))


def test_the_example_is_a_full_sized_diagram(built):
    m = manifest(built)
    assert len(m["heights"]) == len(spec()["areas"]) >= 25
    assert len(spec()["depth"]) >= 20
    levels = sorted({layer["layer"] for layer in m["layers"]})
    assert levels == list(range(len(levels))) and len(levels) >= 6
    assert m["unnamed_areas"] == []
    assert m["size_mm"] == [300.0, 400.0]


def test_the_example_has_a_planar_bend_a_bend_with_t_and_a_discontinuity_on_a_bend(built):
    areas = spec()["areas"]
    settings = {name: a["bend"] for name, a in areas.items() if isinstance(a, dict) and "bend" in a}
    m = manifest(built)
    groups = [set(g["areas"]) for g in m["bend_groups"]]
    assert len(groups) >= 2
    planar = [name for name, s in settings.items() if isinstance(s, dict) and s.get("planar")]
    with_t = [name for name, s in settings.items() if isinstance(s, dict) and "t" in s]
    assert planar and with_t
    assert next(g for g in groups if planar[0] in g) != next(g for g in groups if with_t[0] in g)
    # mary_cuff_right > mary_arm_right: two areas of one bend, the cuff one layer up (relative).
    assert "mary_cuff_right > mary_arm_right" in spec()["depth"]
    assert any({"mary_cuff_right", "mary_arm_right"} <= g for g in groups)
    offsets = json.loads(cache(built, "heights", "heights.json").read_text())["heights"]
    assert (offsets["mary_arm_right"], offsets["mary_cuff_right"]) == (0, 1)
    # The manifest gives each bend area the range of heights its surface reaches.
    (arm_lo, arm_hi), (cuff_lo, cuff_hi) = m["heights"]["mary_arm_right"], m["heights"]["mary_cuff_right"]
    assert arm_lo < arm_hi and cuff_lo < cuff_hi and arm_lo + 1 <= cuff_lo + 1e-3
    # The cuff rides on a second bent piece, one layer above the arm's sheet on its base layer.
    (arm_group,) = [g for g in m["bend_groups"] if "mary_arm_right" in g["areas"]]
    base = arm_group["base_layer"]
    pieces = json.loads(cache(built, "layers", "layers.json").read_text())["pieces"]
    bent = {(p["layer"], a) for p in pieces if p["bent"] for a in p["areas"]}
    assert {(base, "mary_arm_right"), (base, "mary_cuff_right"), (base + 1, "mary_cuff_right")} <= bent
    assert (base + 1, "mary_arm_right") not in bent


def test_restacking_reproduces_the_solved_relief(built):
    m = manifest(built)
    verify = m["verify"]
    assert verify["flat_max_error_layers"] == 0
    assert verify["bend_max_error_layers"] <= 1
    assert verify["max_gap_layers"] < 1
    assert verify["max_overlap_layers"] <= 1e-4
    relief = np.load(cache(built, "relief", "surface.npy"))
    labels = np.load(cache(built, "areas", "labels.npy")).astype(np.int32)
    table = json.loads(cache(built, "areas", "areas.json").read_text())
    assert relief.shape == labels.shape == tuple(table["shape"])
    names = [a["name"] for a in table["labels"]]
    solved = json.loads(cache(built, "heights", "heights.json").read_text())["heights"]
    height = np.array([0] + [solved[n] for n in names])
    in_group = np.zeros(len(names) + 1, dtype=bool)
    for g in m["bend_groups"]:
        in_group[[names.index(n) + 1 for n in g["areas"]]] = True
    outside = ~in_group[labels]
    # Outside the bend groups the relief is each area's solved height.
    assert (relief[outside] == height[labels][outside]).all()
    # Inside, bends stay between the lowest and highest layer of their groups' areas.
    assert relief[~outside].min() >= 0 and relief.max() <= max(solved.values()) + 1
    # The manifest's bend ranges are the relief's own.
    for name, value in m["heights"].items():
        if isinstance(value, list):
            on = labels == names.index(name) + 1
            assert value == [round(float(relief[on].min()), 3), round(float(relief[on].max()), 3)]


def raster(piece: dict, shape: tuple[int, int], pixel_mm: float) -> np.ndarray:
    """(H, W) bool: the piece's outline less its holes, filled (PIL's scanline fill, to a pixel)."""
    from PIL import Image, ImageDraw

    image = Image.new("1", (shape[1], shape[0]), 0)
    draw = ImageDraw.Draw(image)
    for ring, fill in [(piece["outer"], 1), *((h, 0) for h in piece["holes"])]:
        draw.polygon([(x, y) for x, y in (np.asarray(ring) / pixel_mm - 0.5).tolist()], fill=fill)
    return np.asarray(image)


def test_pieces_stacked_from_their_outlines_give_back_the_relief(built):
    """Rasterise every piece of layers.json and stack them.

    A flat piece's top is its layer + 1; a bent piece's lies between layer + lowest + 1 and
    layer + highest + 1 of its local heights. Checked at pixels 3 or more pixels inside an area
    and the image, where the smoothed, simplified outlines (within a pixel of the pixel edges)
    and the fill rule cannot matter.
    """
    from scipy import ndimage

    relief = np.load(cache(built, "relief", "surface.npy")).astype(np.float64)
    labels = np.load(cache(built, "areas", "labels.npy")).astype(np.int32)
    data = json.loads(cache(built, "layers", "layers.json").read_text())
    pixel_mm = json.loads(cache(built, "areas", "areas.json").read_text())["pixel_mm"]
    top_lo = np.full(labels.shape, -np.inf)
    top_hi = np.full(labels.shape, -np.inf)
    under_bent = np.zeros(labels.shape, dtype=bool)
    for p in data["pieces"]:
        inside = raster(p, labels.shape, pixel_mm)
        lo, hi = p["local_layers"]
        np.maximum(top_lo, p["layer"] + lo + 1, out=top_lo, where=inside)
        np.maximum(top_hi, p["layer"] + hi + 1, out=top_hi, where=inside)
        if p["bent"]:
            under_bent |= inside
    padded = np.pad(labels, 3, constant_values=-1)
    interior = (ndimage.maximum_filter(padded, size=7) == ndimage.minimum_filter(padded, size=7))[3:-3, 3:-3]
    assert interior.mean() > 0.8
    # Away from bent sheets, the stack is exactly one layer above the relief ...
    flat = interior & ~under_bent
    assert flat.sum() > 100_000
    assert (top_hi[flat] == relief[flat] + 1).all()
    assert (top_lo[flat] == relief[flat] + 1).all()
    # ... and under them the relief + 1 lies within the range of the pieces on top (local heights
    # are stored to 3 decimals).
    bent = interior & under_bent
    assert bent.sum() > 100_000
    assert (top_lo[bent] <= relief[bent] + 1 + 1e-3).all()
    assert (top_hi[bent] >= relief[bent] + 1 - 1e-3).all()


def test_second_build_is_built_0(built, cli):
    result = cli("-C", str(built), "build", "specs/madonna.yaml")
    assert result.code == 0
    assert result.out.splitlines()[-1] == "built 0, up to date 29, failed 0"  # with the drc and label stages


def test_every_piece_carries_its_number_clear_of_every_cut(built):
    """Issue 13: every piece identifiable, on top where hidden or on its glued face, and no
    engraved stroke within 0.5 mm of an outline, a hole or a slit."""
    import shapely
    from shapely.geometry import LineString, MultiLineString

    from tactilemake.core.artifacts import LayerSet
    from tactilemake.core.strokefont import label_strokes

    layers = LayerSet.load(cache(built, "layers"))
    unlabelled = [p.id for p in layers.pieces if p.label is None]
    assert unlabelled == []
    for piece in layers.pieces:
        rings = [np.vstack([r, r[:1]]) for r in (piece.outer, *piece.holes)]
        cuts = MultiLineString([*rings, *piece.slits])
        inside = shapely.Polygon(piece.outer, piece.holes)
        for stroke in label_strokes(piece.label):
            line = LineString(stroke) if len(stroke) > 1 else shapely.Point(stroke[0])
            assert inside.contains(line), piece.id
            assert line.distance(cuts) >= 0.5, (piece.id, line.distance(cuts))
    on_top = [p.id for p in layers.pieces if not p.label.underside]
    assert len(on_top) >= 16  # the 16 numbered under the next layer before, still on top


def test_no_piece_keeps_a_feature_narrower_than_the_sheet_can_hold(built):
    """Issue 13: at the default min_feature_mm (1.5 mm for 1 mm sheets), what an opening by a
    1.5 mm disc leaves on the edge of any piece is at most a corner's tip. Before, hooks of
    0.66 mm2 (5.2, 6.2) and slivers of 0.69 mm2 beside the slit in 4.1 were left. Wedges between
    two inner cuts are left alone (cutting them out would leave specks of holes)."""
    import shapely
    from shapely.geometry import MultiLineString

    from tactilemake.core.artifacts import LayerSet

    layers = LayerSet.load(cache(built, "layers"))
    worst = 0.0
    for piece in layers.pieces:
        poly = shapely.Polygon(piece.outer, piece.holes)
        if piece.slits:
            poly = poly.difference(MultiLineString(list(piece.slits)).buffer(0.01))
        rest = poly.difference(poly.buffer(-0.75, quad_segs=16).buffer(0.75, quad_segs=16).buffer(1e-6))
        edge = shapely.Polygon(piece.outer, piece.holes).boundary.buffer(0.05)
        parts = [g for g in getattr(rest, "geoms", [rest]) if g.intersects(edge)]
        worst = max([worst, *(g.area for g in parts)])
    assert worst < 0.3
    trimmed = manifest(built)["fragile_features"]
    assert {"5.2", "6.2", "4.1"} <= {t["piece"] for t in trimmed}
    assert all(0 < t["area_mm2"] < 10 for t in trimmed)
