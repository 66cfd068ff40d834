"""Braille tags of the layered depth diagram on a hand-made picture: where they go (inline,
keyed, beside), what tags.svg draws (dot holes of 1.44 mm at the BANA pitches, closed cut
outlines on the sheet, an engrave region without the dots), the printed tags watertight, and
the design-rule check of their dots."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import replace

import numpy as np
import pytest

from tactilemake.core.artifacts import AreaInfo, AreaMap, LayerSet, Nesting, Piece
from tactilemake.core.braille import translate
from tactilemake.core.labelset import LabelText
from tactilemake.core.tags import TagSet
from tactilemake.stages.laser_tags import engrave_region, layout, outline, place_tags, tag_height

PX = 0.5  # mm per pixel; the picture is 120 x 70 mm


def _rect(x0, y0, x1, y1):
    return np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)], dtype=float)


def _picture():
    grid = np.ones((140, 240), dtype=np.int32)  # bg
    grid[20:120, 40:200] = 2  # box: x 20-100 mm, y 10-60 mm
    grid[2:6, 2:6] = 3  # speck: 2 x 2 mm
    table = (
        AreaInfo("bg", False, 0, 120 * 70 - 80 * 50 - 4, None),
        AreaInfo("box", False, 0, 80 * 50, None),
        AreaInfo("speck", False, 0, 4.0, None),
    )
    areas = AreaMap(grid, np.zeros(1, dtype=np.uint8), table, PX, (140, 240))
    base = Piece("0.1", _rect(0, 0, 120, 70), layer=0, number=1, areas=("bg", "box", "speck"), area_mm2=8400)
    box = Piece("1.1", _rect(20, 10, 100, 60), layer=1, number=1, areas=("box",), area_mm2=4000)
    layers = LayerSet(120.0, 70.0, (base, box), ("0.1", "1.1"))
    return layers, areas


def _label(name, text):
    return LabelText(name, text, translate(text, "ueb-grade1"))


LABELS = [_label("box", "Box of paints"), _label("bg", "The wall behind the box"), _label("speck", "Dust")]


@pytest.fixture(scope="module")
def tags() -> TagSet:
    layers, areas = _picture()
    return place_tags(layers, areas, LABELS)


def test_inline_keyed_and_beside(tags):
    by = {t.name: t for t in tags.tags}
    assert [t.name for t in tags.tags] == ["bg", "box", "speck"]  # larger areas first
    box = by["box"]
    # 14 cells are 84.5 mm wide, more than the 80 mm piece: wrapped at 12 cells, two lines
    assert (box.key, box.piece, box.lines) == ("", "1.1", ("⠠⠃⠕⠭⠀⠕⠋", "⠏⠁⠊⠝⠞⠎"))
    assert box.size_mm == pytest.approx((6 * 6.2 + 2.5 + 1.44 + 4, 10 + 5 + 1.44 + 4))
    # inline on the box's piece, 3 mm inside its edges
    x, y = box.at_mm
    w, h = box.size_mm
    assert x >= 23.0 and x + w <= 97.0 and y >= 13.0 and y + h <= 57.0
    # the wall's text (23 cells) fits the 10 mm frame round the box in no wrapping: a key tag
    bg = by["bg"]
    assert (bg.key, bg.lines, bg.piece) == ("a", (translate("a", "ueb-grade1"),), "0.1")
    assert bg.size_mm == pytest.approx((7.94, 10.44))
    # the key tag keeps 3 mm from the sheet's edge and from the box piece glued above
    bx, by_, bw, bh = *bg.at_mm, *bg.size_mm
    assert bx >= 3.0 and by_ >= 3.0 and bx + bw <= 117.0 and by_ + bh <= 67.0
    assert bx + bw <= 17.0 or bx >= 103.0 or by_ + bh <= 7.0 or by_ >= 63.0
    # the speck is too small even for its key: the key goes on the top piece next to it (the
    # nearest place with the clearance, clear of the key tag a), its text on the key plate
    speck = by["speck"]
    assert (speck.key, speck.piece) == ("b", "0.1")
    # a sits nearest the wall's deepest point (10.25, 9.75) mm, b nearest the speck below a
    assert (bg.at_mm, speck.at_mm) == ((6.0, 4.0), (3.5, 18.5))
    sx, sy, sw, sh = *speck.at_mm, *speck.size_mm
    assert sx >= bx + bw + 3.0 or sx + sw + 3.0 <= bx or sy >= by_ + bh + 3.0 or sy + sh + 3.0 <= by_
    # the key plate: each key, a blank cell, the text, wrapped at 20 cells
    wall = translate("The wall behind the box", "ueb-grade1")
    assert tags.key_lines == ("⠁⠀" + wall[:16], wall[17:], "⠃⠀" + translate("Dust", "ueb-grade1"))


def test_place_is_deterministic(tags):
    layers, areas = _picture()
    again = place_tags(layers, areas, list(reversed(LABELS)))
    assert again.to_json() == tags.to_json()


def _svg(tags):
    from tactilemake.io.tags import tags_svg

    laid = layout(tags.tags)
    plates = []
    for t in laid:
        region = engrave_region(t, _cells(tags), tags.pad_mm, tags.corner_mm)
        rings = [np.asarray(region.exterior.coords)[:-1]] + [
            np.asarray(r.coords)[:-1] for r in region.interiors
        ]
        plates.append((t.key or t.name, outline(t, tags.corner_mm), rings))
    w = max(t.at_mm[0] + t.size_mm[0] for t in laid) + 1
    h = max(t.at_mm[1] + t.size_mm[1] for t in laid) + 1
    return laid, tags_svg(plates, width_mm=w, height_mm=h, title="t", metadata={}), (w, h)


def _cells(tags):
    from tactilemake.stages.laser_tags import cells_of

    return cells_of(tags)


def _rings(d: str) -> list[np.ndarray]:
    out = []
    for part in re.findall(r"M([^MZ]*)Z", d):
        out.append(np.array([[float(v) for v in xy.split(",")] for xy in part.split()]))
    return out


def test_tags_svg_measures(tags):
    laid, svg, (w, h) = _svg(tags)
    root = ET.fromstring(svg)
    ns = {"s": "http://www.w3.org/2000/svg"}
    cuts = root.findall(".//s:g[@id='cut']/s:path", ns)
    engraves = root.findall(".//s:g[@id='engrave']/s:path", ns)
    assert len(cuts) == len(engraves) == 3
    assert root.find(".//s:g[@id='engrave']", ns).get("fill") == "#0000ff"
    for path in cuts:
        (ring,) = _rings(path.get("d"))  # one closed ring
        assert path.get("d").rstrip().endswith("Z")
        assert (
            ring[:, 0].min() >= 0
            and ring[:, 0].max() <= w
            and ring[:, 1].min() >= 0
            and ring[:, 1].max() <= h
        )
    box = next(e for e in engraves if e.get("id") == "tag-box-engrave")
    _outer, *holes = _rings(box.get("d"))
    text = translate("Box of paints", "ueb-grade1")
    from tactilemake.core.braille import dots_of

    assert len(holes) == sum(len(dots_of(c)) for c in text if c != "\u2800")
    centres = np.array([hole.mean(axis=0) for hole in holes])
    for hole, c in zip(holes, centres, strict=True):
        radius = np.hypot(*(hole - c).T)
        assert radius == pytest.approx(np.full(len(hole), 0.72), abs=0.002)  # 1.44 mm discs
    # pitches, measured between hole centres: dots 2.5 mm apart in a cell, cells 6.2 mm, lines 10 mm
    dx = np.round(centres[:, 0] - centres[:, 0].min(), 3)
    dy = np.round(centres[:, 1] - centres[:, 1].min(), 3)
    assert set(dx) <= {round(j * 6.2 + c, 3) for j in range(7) for c in (0, 2.5)}
    assert set(dy) == {0.0, 2.5, 5.0, 10.0, 12.5, 15.0}
    # the block sits pad_mm (2) inside the plate: first dot centre 2 + 0.72 from the plate's corner
    laid_box = next(t for t in laid if t.name == "box")
    assert centres[:, 0].min() == pytest.approx(laid_box.at_mm[0] + 2.72, abs=1e-3)
    assert centres[:, 1].min() == pytest.approx(laid_box.at_mm[1] + 2.72, abs=1e-3)


def test_engrave_region_excludes_the_dots(tags):
    from shapely.geometry import Point

    box = next(t for t in tags.tags if t.name == "box")
    region = engrave_region(box, _cells(tags), tags.pad_mm, tags.corner_mm)
    from tactilemake.stages.laser_tags import dots

    for x, y in dots(box, _cells(tags), tags.pad_mm):
        assert not region.contains(Point(x, y))
        assert not region.contains(Point(x + 0.7, y))
        assert region.contains(Point(x + 0.75, y)) or region.contains(Point(x - 0.75, y))
    plate = outline(box, tags.corner_mm)
    from shapely.geometry import Polygon

    n = len(dots(box, _cells(tags), tags.pad_mm))
    assert region.area == pytest.approx(Polygon(plate).area - n * np.pi * 0.72**2, rel=2e-3)


def test_printed_tag_is_watertight(tags):
    from tactilemake.stages.meshes import is_closed, signed_volume
    from tactilemake.stages.relief_mesh import check_solid, mesh_surface

    box = next(t for t in tags.tags if t.name == "box")
    z, px = tag_height(box, tags)
    assert z.min() == pytest.approx(1.5) and z.max() == pytest.approx(1.5 + 0.48, abs=0.01)
    v, f, _ = mesh_surface(z, px, 0.02)
    assert is_closed(f)
    volume = check_solid(v, f)
    assert volume == pytest.approx(signed_volume(v, f))
    w, h = box.size_mm
    assert volume > 1.5 * (w - 0.1) * (h - 0.1)
    assert v[:, 0].max() == pytest.approx(round(w / px) * px) and v[:, 2].max() == pytest.approx(z.max())


def test_drc_passes_the_tags_and_catches_a_bad_one(tags):
    from tactilemake.tasks.drc_laser import Params, measure

    layers, _ = _picture()
    nesting = Nesting((), 0.0, (), 0.0, 0.0)
    result = measure(Params(), layers, nesting, tags)
    assert result.errors == () and result.measured["tags_inline"] == 1 and result.measured["tags_keyed"] == 2
    assert result.measured["tag_cell_pitch_min_mm"] == pytest.approx(6.2)
    assert result.measured["tag_dot_pitch_max_mm"] == pytest.approx(2.5)
    # a tag moved onto the box piece's edge
    bad = TagSet(
        tuple(t if t.name != "box" else replace(t, at_mm=(18.0, 30.0)) for t in tags.tags),
        tags.key_lines,
        tags.width_mm,
        tags.height_mm,
        tags.pad_mm,
        tags.corner_mm,
        tags.plate_mm,
    )
    result = measure(Params(), layers, nesting, bad)
    (v,) = result.errors
    assert v.line().startswith("engraving-inside at (")
    assert "a tag on piece 1.1 crosses its edge by 2.00 mm, closer than 0.3 mm" in v.line()
