import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from shapely.geometry import Polygon

from tactilemake.core.artifacts import Piece, place
from tactilemake.core.strokefont import text_strokes
from tactilemake.io.sheets import sheet_dxf, sheet_svg
from tactilemake.io.svg import read_metadata
from tactilemake.stages.cutorder import sheet_paths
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
    cuts = [p.get("d") for p in cut.findall(f"{SVG}path")]
    expected = cut_order(nesting)
    assert len(cuts) == len(expected) == 5
    for d, (points, closed) in zip(cuts, expected, strict=True):
        assert d.endswith("Z") == closed
        np.testing.assert_allclose(path_points(d), points, atol=5e-4)
    strokes = [p.get("d") for p in engrave.findall(f"{SVG}path")]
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
    assert {(layer.dxf.name, layer.dxf.color) for layer in doc.layers} >= {("CUT", 1), ("ENGRAVE", 5)}
    entities = list(doc.modelspace())
    assert {e.dxftype() for e in entities} == {"LWPOLYLINE"}
    cuts = [e for e in entities if e.dxf.layer == "CUT"]
    strokes = [e for e in entities if e.dxf.layer == "ENGRAVE"]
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
