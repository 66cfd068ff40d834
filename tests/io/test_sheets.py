import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from shapely.geometry import Polygon

from tactilemake.core.artifacts import Label, Nesting, Piece, Placement, Sheet, place
from tactilemake.core.strokefont import label_strokes, text_strokes
from tactilemake.io.sheets import sheet_dxf, sheet_svg
from tactilemake.io.svg import read_metadata
from tactilemake.stages.cutorder import offset_cuts, sheet_paths
from tactilemake.stages.nesting import nest_pieces

SVG = "{http://www.w3.org/2000/svg}"


def rect(w, h, x=0.0, y=0.0):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


# Pieces in artwork coordinates; the triangle ends up in the frame's hole.
PIECES = [
    Piece("1.1", rect(200, 200, 30, 40), (rect(150, 150, 55, 65),)),
    Piece("1.2", rect(100, 100, 400, 10)),
    Piece("2.1", np.array([[0, 0], [100, 0], [0, 60.0]])),
]
SLITS = {"1.1": [np.array([[35.0, 45.0], [45.0, 50.0], [50.0, 60.0]])]}  # in the frame's solid part
ENGRAVINGS = {
    "1.1": [np.array(s) for s in text_strokes("1.1", (40, 50), 4.0)],
    "2.1": [np.array(s) for s in text_strokes("2.1", (30, 20), 4.0)],
}


@pytest.fixture(scope="module")
def nesting():
    return nest_pieces(PIECES, sheet_width_mm=250, sheet_height_mm=320)


def test_layout_used_by_these_tests(nesting):
    assert [[p.id for p in s.placements] for s in nesting.sheets] == [["1.1", "1.2", "2.1"]]
    hole = Polygon(place(PIECES[0].holes[0], nesting.placement("1.1")))
    assert hole.contains(Polygon(place(PIECES[2].outer, nesting.placement("2.1"))))


def cut_order(nesting):
    """(points, closed) in the order the sheet must be cut: the triangle in the hole first,
    then the frame's slit, hole and outline."""
    by_id = {p.id: p for p in PIECES}
    out = []
    for pid in ("2.1", "1.1", "1.2"):
        p = nesting.placement(pid)
        out += [(place(s, p), False) for s in SLITS.get(pid, [])]
        out += [(place(h, p), True) for h in by_id[pid].holes] + [(place(by_id[pid].outer, p), True)]
    return out


def path_points(d):
    assert d[0] == "M"
    body = d[1:].removesuffix("Z")
    return np.array([[float(v) for v in xy.split(",")] for xy in body.split()])


def test_svg_is_the_sheet_at_true_scale_with_layers(nesting):
    svg = sheet_svg(
        sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS), metadata={"spec": "x.yaml"}
    )
    root = ET.fromstring(svg)
    assert (root.get("width"), root.get("height"), root.get("viewBox")) == ("250mm", "320mm", "0 0 250 320")
    groups = root.findall(f"{SVG}g")
    assert [g.get("id") for g in groups] == ["engrave", "cut"]
    engrave, cut = groups
    assert cut.get("stroke") == "#ff0000" and engrave.get("stroke") == "#0000ff"
    cuts = [p.get("d") for p in cut.iter(f"{SVG}path")]
    expected = cut_order(nesting)
    assert len(cuts) == len(expected) == 5
    for d, (points, closed) in zip(cuts, expected, strict=True):
        assert d.endswith("Z") == closed
        np.testing.assert_allclose(path_points(d), points, atol=5e-4)
    strokes = [p.get("d") for p in engrave.iter(f"{SVG}path")]
    assert len(strokes) == len(ENGRAVINGS["1.1"]) + len(ENGRAVINGS["2.1"])
    assert not any(d.endswith("Z") for d in strokes)
    # Engravings move with their piece: 2.1 comes first (its piece is cut before 1.1).
    first = place(ENGRAVINGS["2.1"][0], nesting.placement("2.1"))
    np.testing.assert_allclose(path_points(strokes[0]), first, atol=5e-4)
    meta = read_metadata(svg)
    assert meta["spec"] == "x.yaml" and meta["sheet"] == "1" and meta["pieces"] == "3"
    assert root.find(f"{SVG}title").text == "sheet 0"


def test_svg_of_an_oversized_sheet_has_its_own_size():
    pieces = [Piece("big", rect(700, 100)), Piece("s", rect(10, 10))]
    nesting = nest_pieces(pieces)
    root = ET.fromstring(sheet_svg(sheet_paths(pieces, nesting, 1), title="Madonna: oversized"))
    assert (root.get("width"), root.get("height")) == ("710mm", "110mm")
    assert root.find(f"{SVG}title").text == "Madonna: oversized"


def test_dxf_round_trip(nesting, tmp_path):
    path = tmp_path / "sheet.dxf"
    path.write_bytes(sheet_dxf(sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS)))
    doc = ezdxf.readfile(path)
    assert doc.header["$INSUNITS"] == 4
    assert {(layer.dxf.name, layer.dxf.color) for layer in doc.layers} - {("0", 7), ("Defpoints", 7)} == {
        ("CUT_1.1", 1),
        ("CUT_1.2", 1),
        ("CUT_2.1", 1),
        ("ENGRAVE_1.1", 5),
        ("ENGRAVE_2.1", 5),
    }
    entities = list(doc.modelspace())
    assert {e.dxftype() for e in entities} == {"LWPOLYLINE"}
    cuts = [e for e in entities if e.dxf.layer.startswith("CUT_")]
    strokes = [e for e in entities if e.dxf.layer.startswith("ENGRAVE_")]
    assert len(entities) == len(cuts) + len(strokes)
    assert (len(cuts), len(strokes)) == (5, len(ENGRAVINGS["1.1"]) + len(ENGRAVINGS["2.1"]))
    assert all(e.dxf.color == 1 for e in cuts)
    assert not any(e.closed for e in strokes) and all(e.dxf.color == 5 for e in strokes)
    flip = np.array([[1.0, -1.0]])
    for e, (points, closed) in zip(cuts, cut_order(nesting), strict=True):
        assert e.closed == closed
        np.testing.assert_allclose(np.array(e.get_points("xy")), points * flip + [0, 320], atol=1e-6, rtol=0)
    line = place(ENGRAVINGS["2.1"][0], nesting.placement("2.1"))
    np.testing.assert_allclose(
        np.array(strokes[0].get_points("xy")), line * flip + [0, 320], atol=1e-6, rtol=0
    )


def test_dxf_bytes_are_identical_across_writes(nesting):
    first = sheet_dxf(sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS))
    assert sheet_dxf(sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS)) == first
    assert b"$TDCREATE" in first and b"{00000000-0000-0000-0000-000000000000}" in first


def test_dxf_bytes_are_identical_across_processes():
    # ezdxf orders part of the file by set iteration, which hangs on the string hash seed;
    # seeds 1 and 4 gave different bytes before sheet_dxf fixed that order.
    script = (
        "import hashlib, numpy as np\n"
        "from tactilemake.core.artifacts import Piece\n"
        "from tactilemake.stages.cutorder import sheet_paths\n"
        "from tactilemake.stages.nesting import nest_pieces\n"
        "from tactilemake.io.sheets import sheet_dxf\n"
        "p = [Piece('a', np.array([[0, 0], [50, 0], [0, 40.0]]))]\n"
        "print(hashlib.sha256(sheet_dxf(sheet_paths(p, nest_pieces(p), 0))).hexdigest())\n"
    )
    digests = {
        subprocess.run(
            [sys.executable, "-c", script],
            env={**os.environ, "PYTHONHASHSEED": seed},
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        for seed in ("1", "4")
    }
    assert len(digests) == 1


@pytest.mark.parametrize(
    ("sheet", "kwargs", "message"),
    [
        (1, {}, "sheet must be in 0..0, got 1"),
        (0, {"engravings": {"9.9": []}}, "engravings name unknown pieces: '9.9'"),
        (
            0,
            {"engravings": {"1.2": [np.zeros((1, 2))]}},
            "engravings['1.2'][0] must be (k >= 2, 2), got (1, 2)",
        ),
        (0, {"slits": {"1.2": [[0, 0], [1, 1]]}}, "slits['1.2'][0] must be (k >= 2, 2), got (2,)"),
        (0, {"slits": {"x": []}}, "slits name unknown pieces: 'x'"),
    ],
)
def test_bad_arguments_are_named(nesting, sheet, kwargs, message):
    with pytest.raises(ValueError) as err:
        sheet_paths(PIECES, nesting, sheet, **kwargs)
    assert str(err.value) == message


def test_pieces_missing_from_the_input_are_named(nesting):
    with pytest.raises(ValueError) as err:
        sheet_paths(PIECES[:1], nesting, 0)
    assert str(err.value) == "sheet 0 places pieces not given: '1.2', '2.1'"


INKSCAPE = "{http://www.inkscape.org/namespaces/inkscape}"


def test_svg_groups_every_piece_under_its_id(nesting):
    root = ET.fromstring(sheet_svg(sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS)))
    engrave, cut = root.findall(f"{SVG}g")
    # In cut order: the triangle in the frame's hole first.
    assert [(g.get("id"), g.get(f"{INKSCAPE}label")) for g in cut] == [
        ("piece-2.1", "2.1"),
        ("piece-1.1", "1.1"),
        ("piece-1.2", "1.2"),
    ]
    assert [len(g.findall(f"{SVG}path")) for g in cut] == [1, 3, 1]  # the frame: slit, hole, outline
    assert [(g.get("id"), g.get(f"{INKSCAPE}label")) for g in engrave] == [
        ("piece-2.1-engrave", "2.1"),
        ("piece-1.1-engrave", "1.1"),
    ]
    for g in engrave:
        pid = g.get(f"{INKSCAPE}label")
        assert len(g.findall(f"{SVG}path")) == len(ENGRAVINGS[pid])
    ids = [e.get("id") for e in root.iter() if e.get("id")]
    assert len(ids) == len(set(ids))  # ids are unique in the document


def test_dxf_puts_every_piece_on_its_own_layers_with_xdata(nesting, tmp_path):
    path = tmp_path / "sheet.dxf"
    path.write_bytes(sheet_dxf(sheet_paths(PIECES, nesting, 0, engravings=ENGRAVINGS, slits=SLITS)))
    msp = ezdxf.readfile(path).modelspace()
    assert len(msp.query('LWPOLYLINE[layer=="CUT_1.1"]')) == 3
    assert len(msp.query('LWPOLYLINE[layer=="ENGRAVE_1.1"]')) == len(ENGRAVINGS["1.1"])
    assert len(msp.query('LWPOLYLINE[layer=="CUT_1.2"]')) == 1
    for e in msp:
        ((code, pid),) = e.get_xdata("TACTILEMAKE")
        assert code == 1000 and e.dxf.layer.split("_", 1)[1] == pid


def test_odd_piece_ids_are_made_safe_for_xml_and_dxf(tmp_path):
    pieces = [Piece('a<b "c"', rect(10, 10))]
    nesting = nest_pieces(pieces)
    root = ET.fromstring(sheet_svg(sheet_paths(pieces, nesting, 0)))
    (group,) = root.findall(f"{SVG}g")[1]
    assert group.get("id") == "piece-a_b__c_" and group.get(f"{INKSCAPE}label") == 'a<b "c"'
    path = tmp_path / "s.dxf"
    path.write_bytes(sheet_dxf(sheet_paths(pieces, nesting, 0)))
    (e,) = ezdxf.readfile(path).modelspace()
    assert e.dxf.layer == "CUT_a_b__c_" and e.get_xdata("TACTILEMAKE")[0][1] == 'a<b "c"'


# -- pieces cut face down ------------------------------------------------------------------------


def l_shape(x=0.0, y=0.0):
    """An L: no mirror symmetry, so a mirrored placement shows."""
    return np.array([[0, 0], [80, 0], [80, 20], [20, 20], [20, 60], [0, 60]], dtype=float) + np.array([x, y])


def test_a_piece_numbered_on_its_underside_is_nested_and_cut_mirrored(tmp_path):
    under = Label("7.2", 50.0, 10.0, 4.0, underside=True)
    pieces = [
        Piece("7.2", l_shape(30, 40), label=under),
        Piece("7.3", l_shape(200, 40), label=Label("7.3", 250.0, 50.0, 4.0)),
    ]
    nesting = nest_pieces(pieces, sheet_width_mm=300, sheet_height_mm=200)
    flipped, upright = nesting.placement("7.2"), nesting.placement("7.3")
    assert flipped.mirrored and not upright.mirrored
    engravings = {p.id: [np.asarray(s) for s in label_strokes(p.label)] for p in pieces}
    drawing = sheet_paths(pieces, nesting, 0, engravings=engravings)
    (outline,) = [line for (line, _), pid in zip(drawing.cuts, drawing.cut_ids, strict=True) if pid == "7.2"]
    # The outline on the sheet is the L's mirror image: x negated, then placed.
    mirror = np.array([-1.0, 1.0])
    c, s = (
        round(math.cos(math.radians(flipped.rotation_deg))),
        round(math.sin(math.radians(flipped.rotation_deg))),
    )
    expected = (l_shape(30, 40) * mirror) @ np.array([[c, s], [-s, c]]) + [flipped.dx_mm, flipped.dy_mm]
    np.testing.assert_allclose(outline, expected, atol=1e-9)
    sheet_poly = Polygon(outline)
    assert Polygon(l_shape(30, 40)).area == pytest.approx(sheet_poly.area)
    assert not sheet_poly.equals(
        Polygon(
            place(l_shape(30, 40), Placement("7.2", 0, flipped.rotation_deg, flipped.dx_mm, flipped.dy_mm))
        )
    )
    # The number is not mirrored: its strokes are the upright text's, turned with the piece
    # and moved, and they cover the region the mirrored text would.
    strokes = [
        line for line, pid in zip(drawing.engravings, drawing.engraving_ids, strict=True) if pid == "7.2"
    ]
    text = engravings["7.2"]
    turn = Placement("7.2", 0, flipped.rotation_deg, 0.0, 0.0)
    shift = strokes[0][0] - place(text[0][:1], turn)[0]
    for line, drawn in zip(strokes, text, strict=True):
        np.testing.assert_allclose(line, place(drawn, turn) + shift, atol=1e-9)
    mirrored_text = [place(t, flipped) for t in text]
    lo, hi = np.min(np.vstack(strokes), axis=0), np.max(np.vstack(strokes), axis=0)
    np.testing.assert_allclose(lo, np.min(np.vstack(mirrored_text), axis=0), atol=1e-9)
    np.testing.assert_allclose(hi, np.max(np.vstack(mirrored_text), axis=0), atol=1e-9)
    # Reading order survives: the first glyph ("7") is still left of the last ("2") along the
    # text's own x axis, which a mirror would reverse.
    axis = place(np.array([[1.0, 0.0]]), turn)[0]
    assert np.dot(strokes[0].mean(axis=0), axis) < np.dot(strokes[-1].mean(axis=0), axis)
    assert np.dot(mirrored_text[0].mean(axis=0), axis) > np.dot(mirrored_text[-1].mean(axis=0), axis)
    # And the upright piece keeps its engraving as placed.
    up = [line for line, pid in zip(drawing.engravings, drawing.engraving_ids, strict=True) if pid == "7.3"]
    for line, drawn in zip(up, engravings["7.3"], strict=True):
        np.testing.assert_allclose(line, place(drawn, upright), atol=1e-9)


def test_sheet_files_carry_the_true_reading_number_of_a_mirrored_piece(tmp_path):
    piece = Piece("5.1", l_shape(), label=Label("5.1", 10.0, 40.0, 4.0, underside=True))
    sheet = Sheet(0, 100, 100, (Placement("5.1", 0, 0.0, 90.0, 5.0, mirrored=True),), 0.1, False)
    nesting = Nesting((sheet,), 0.1, (), 3.0, 5.0)
    drawing = sheet_paths(
        [piece], nesting, 0, engravings={"5.1": [np.asarray(s) for s in label_strokes(piece.label)]}
    )
    np.testing.assert_allclose(drawing.cuts[0][0], l_shape() * [-1, 1] + [90, 5])
    # The text, read true, centred where the mirrored label would be: x = 90 - 10.
    upright = [np.asarray(s) for s in text_strokes("5.1", (80.0, 45.0), 4.0)]
    offset = np.vstack(drawing.engravings).min(axis=0) - np.vstack(upright).min(axis=0)
    for line, want in zip(drawing.engravings, upright, strict=True):
        np.testing.assert_allclose(line, want + offset, atol=1e-9)
    assert abs(offset[1]) < 1e-9 and abs(offset[0]) < 1.0  # only the glyphs' own side bearing
    path = tmp_path / "s.dxf"
    path.write_bytes(sheet_dxf(drawing))
    texts = ezdxf.readfile(path).modelspace().query('LWPOLYLINE[layer=="ENGRAVE_5.1"]')
    for e, want in zip(texts, drawing.engravings, strict=True):
        np.testing.assert_allclose(np.array(e.get_points("xy")), want * [1, -1] + [0, 100], atol=1e-9)


# -- kerf offsets --------------------------------------------------------------------------------


def test_kerf_offset_moves_outlines_out_and_holes_in_by_half_the_kerf():
    frame = Piece(
        "f",
        rect(100, 80),
        (rect(40, 30, 20, 20), rect(0.1, 10, 80, 20)),
        slits=(np.array([[5.0, 5], [5, 15]]),),
    )
    cut = offset_cuts(frame, 0.1)
    outer = Polygon(cut.outer)
    assert outer.bounds == pytest.approx((-0.1, -0.1, 100.1, 80.1))
    assert outer.area == pytest.approx(100.2 * 80.2)  # corners stay sharp (mitred)
    hole, narrow = (Polygon(h) for h in cut.holes)
    assert hole.bounds == pytest.approx((20.1, 20.1, 59.9, 49.9))
    # A hole narrower than the kerf keeps its drawn ring: the beam burns it out whole.
    np.testing.assert_array_equal(cut.holes[1], frame.holes[1])
    assert narrow.area == pytest.approx(1.0)
    np.testing.assert_array_equal(cut.slits[0], frame.slits[0])
    assert offset_cuts(frame, 0.0) is frame
    # The burn (half the kerf beside each cut) ends exactly on the drawn outline.
    assert Polygon(frame.outer).exterior.distance(Polygon(cut.outer).exterior) == pytest.approx(0.1)
    with pytest.raises(ValueError, match=r"offset_mm must be >= 0, got -1"):
        offset_cuts(frame, -1)
