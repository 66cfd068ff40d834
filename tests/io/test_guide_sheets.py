"""Sheet maps (a position on a cut sheet maps to a piece) and 1:1 templates (true scale, tiled)."""

import io
import re
import xml.etree.ElementTree as ET

import numpy as np

from tactilemake.core.artifacts import Label, Piece, Placement, Sheet, place
from tactilemake.io.guide_sheets import CROSS_MM, sheet_map_svgs, template_svgs, tile_name, tiling

SVG = "{http://www.w3.org/2000/svg}"


def rect(x, y, w, h):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


PIECES = {
    "1.1": Piece("1.1", rect(0, 0, 120, 80), layer=1),
    "2.1": Piece("2.1", rect(10, 10, 50, 30), layer=2, label=Label("2.1", 20, 20, 4, underside=True)),
    "2s.1": Piece("2s.1", rect(70, 10, 20, 20), layer=2, role="support"),
}
SHEET = Sheet(
    0,
    600.0,
    400.0,
    (
        Placement("1.1", 0, 0.0, 5.0, 5.0),
        Placement("2.1", 0, 90.0, 200.0, 5.0, mirrored=True),
        Placement("2s.1", 0, 0.0, 300.0, 200.0),
    ),
    0.1,
    False,
)


def texts(svg, group):
    root = ET.fromstring(svg).find(f".//{SVG}g[@id='{group}']")
    return [("".join(t.itertext()), float(t.get("font-size"))) for t in root.iter(f"{SVG}text")]


def sheet_map():
    """The map's pages: the drawing and legend, then the list (beside, it would shrink the drawing)."""
    return sheet_map_svgs(
        title="T",
        sheet=SHEET,
        n_sheets=2,
        pieces=PIECES,
        order=["1.1", "2s.1", "2.1"],
        page_of={"1.1": 1, "2.1": 2, "2s.1": 2},
    )


def test_a_sheet_map_draws_each_piece_where_it_is_cut_with_its_id():
    svg, more = sheet_map()
    # Beside the drawing only the legend: the list would shrink it, and continues overleaf.
    assert [t for t, _ in texts(svg, "panel")][-1] == "The list continues on the next page."
    assert "page 2 of 2" in " ".join(t for t, _ in texts(more, "title"))
    root = ET.fromstring(svg)
    sheet_path = root.find(f".//{SVG}g[@id='drawing']/{SVG}path")
    corners = np.array(
        [[float(v) for v in p.split(",")] for p in re.findall(r"[\d.]+,[\d.]+", sheet_path.get("d"))]
    )
    (ox, oy), (x1, _) = corners.min(0), corners.max(0)
    s = (x1 - ox) / 600.0
    title = " ".join(t for t, _ in texts(svg, "title"))
    assert f"scale 1 : {1 / s:.3g}" in title and "sheet 1 of 2" in title
    drawn = {p.get("data-id"): p for p in root.iter(f"{SVG}path") if p.get("data-id")}
    assert set(drawn) == set(PIECES)
    # 2.1 is drawn turned and mirrored, as cut: place() of its outline, at the page's scale.
    got = np.array(
        [[float(v) for v in p.split(",")] for p in re.findall(r"-?[\d.]+,-?[\d.]+", drawn["2.1"].get("d"))]
    )
    want = place(PIECES["2.1"].outer, SHEET.placements[1]) * s + (ox, oy)
    assert np.allclose(got, want, atol=0.001)
    assert sorted(t for t, _ in texts(svg, "labels")) == ["1.1", "2.1", "2s.1"]


def test_a_mirrored_piece_is_marked_flip_before_gluing_on_the_sheet_map():
    svg, more = sheet_map()
    listed = " ".join(t for t, _ in texts(more, "panel"))
    assert "2.1, layer 2 · flip before gluing" in listed
    assert "2s.1 support, layer 2" in listed and "1.1, layer 1" in listed
    assert listed.index("1.1, layer 1") < listed.index("2s.1") < listed.index("2.1, layer 2")  # gluing order
    root = ET.fromstring(svg)
    flipped = [
        r for r in root.find(f".//{SVG}g[@id='labels']").iter(f"{SVG}rect") if r.get("class") == "flip"
    ]
    assert len(flipped) == 1
    (piece,) = [p for p in root.iter(f"{SVG}path") if "flip" in (p.get("class") or "")]
    assert piece.get("data-id") == "2.1"
    assert "1 to flip" in " ".join(t for t, _ in texts(svg, "title"))


def test_tiling_turns_the_page_when_that_needs_fewer_tiles():
    t = tiling(300.0, 400.0, (297.0, 210.0))
    assert t.page_mm == (210.0, 297.0)  # portrait: 2 x 2 tiles instead of 2 x 3
    assert (t.rows, t.cols) == (2, 2)
    assert t.tile_mm == (210 - 20 - 16, 297 - 20 - 18 - 13 - 16)
    assert [tile_name(r, c) for r in (0, 1, 25, 26) for c in (0, 2)] == [
        "A1", "A3", "B1", "B3", "Z1", "Z3", "AA1", "AA3",
    ]  # fmt: skip


LAYER = [
    Piece("2.1", rect(10, 10, 50, 30), layer=2),
    Piece("2.2", rect(200, 300, 60, 40), layer=2),  # in tile B2
]


def templates(flip=()):
    return template_svgs(
        title="T",
        layer=2,
        width_mm=300.0,
        height_mm=400.0,
        below=[Piece("1.1", rect(0, 0, 300, 400), layer=1)],
        pieces=LAYER,
        flip=flip,
    )


def test_only_tiles_that_hold_a_piece_are_printed_and_each_names_them():
    tiles = templates()
    assert [name for name, _ in tiles] == ["A1", "B2"]
    for _, svg in tiles:
        title = " ".join(t for t, _ in texts(svg, "title"))
        assert "printed tiles: A1, B2" in title and "scale 1 : 1" in title
        assert "10 mm" in " ".join(t for t, _ in texts(svg, "check-bar"))


def test_registration_crosses_sit_on_the_frame_corners_and_the_frame_is_one_tile():
    t = tiling(300.0, 400.0, (297.0, 210.0))
    (fx, fy), (tw, th) = t.frame_xy, t.tile_mm
    for _, svg in templates():
        root = ET.fromstring(svg)
        assert (root.get("width"), root.get("height")) == ("210mm", "297mm")
        crosses = sorted(
            (float(g.get("data-x")), float(g.get("data-y")))
            for g in root.iter(f"{SVG}g")
            if g.get("class") == "registration"
        )
        assert crosses == sorted([(fx, fy), (fx + tw, fy), (fx, fy + th), (fx + tw, fy + th)])
        assert (fx, fy, tw, th) == (18.0, 36.0, 174.0, 230.0)
        frame = root.find(f".//{SVG}rect[@id='frame']")
        assert [float(frame.get(k)) for k in ("x", "y", "width", "height")] == [fx, fy, tw, th]
        # A cross's arms are 2 * CROSS_MM long, centred on the corner.
        path = root.find(f".//{SVG}g[@class='registration']/{SVG}path").get("d")
        assert (
            path
            == f"M{fx - CROSS_MM:g},{fy:g} H{fx + CROSS_MM:g} M{fx:g},{fy - CROSS_MM:g} V{fy + CROSS_MM:g}"
        )


def test_a_template_draws_pieces_at_their_true_size():
    import cairosvg
    from PIL import Image

    (name, svg), _ = templates()
    assert name == "A1"
    # Rendered at 10 pixels per mm, piece 2.1 (50 x 30 mm) covers 500 x 300 pixels measured to
    # the middle of its 0.35 mm outline: its fill is 3.5 pixels less.
    png = cairosvg.svg2png(bytestring=svg.encode(), dpi=254)
    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    main_fill = np.array([0xCF, 0xE2, 0xF3])
    rows, cols = np.nonzero(np.abs(image - main_fill).sum(axis=2) < 12)
    assert abs((cols.max() - cols.min() + 1) + 3.5 - 500) <= 1.5
    assert abs((rows.max() - rows.min() + 1) + 3.5 - 300) <= 1.5
    # Where it is: the frame's corner is diagram (0, 0) on tile A1, so 2.1 starts 10 mm inside it.
    t = tiling(300.0, 400.0, (297.0, 210.0))
    assert abs(cols.min() - 1.75 - (t.frame_xy[0] + 10) * 10) <= 1.5
    assert abs(rows.min() - 1.75 - (t.frame_xy[1] + 10) * 10) <= 1.5
    # The check bar is 10 mm long, in a document whose user unit is the millimetre.
    bar = ET.fromstring(svg).find(f".//{SVG}g[@id='check-bar']/{SVG}rect")
    assert bar.get("width") == "10"


def test_a_tile_names_its_neighbours_and_marks_pieces_to_flip():
    tiles = dict(templates(flip={"2.2"}))
    joins = [
        " ".join(t.itertext())
        for t in ET.fromstring(tiles["A1"]).iter(f"{SVG}text")
        if t.text and t.text.startswith("joins")
    ]
    assert joins == []  # A1's neighbours A2 and B1 hold no piece and are not printed
    root = ET.fromstring(tiles["B2"])
    assert [
        r.get("class") for r in root.find(f".//{SVG}g[@id='diagram']").iter(f"{SVG}rect") if r.get("class")
    ] == ["flip"]
