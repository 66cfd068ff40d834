"""Which page shows which piece, what a bent sheet's entry says, and long layers over pages."""

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from tactilemake.core.artifacts import Label, Piece
from tactilemake.io.guide import guide_layer_svgs
from tactilemake.io.guide_layout import MIN_DRAW_SHARE, MIN_TEXT_MM, guide_pages, rise_text, stack_notes

SVG = "{http://www.w3.org/2000/svg}"
ENTRY = r"3\.\d+( \*| \(see D\d+\))?"


def rect(x, y, w, h):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


#: Madonna's arm in small: sheet 4.1 bends over 4s.1 and, higher, 5s.1 stacked on it; 5.3 lies on
#: the raised part of 4.1 (it has no supports of its own); 4.2 is flat and cut mirrored.
STACK = [
    Piece("3.1", rect(0, 0, 100, 60), layer=3),
    Piece("4.1", rect(10, 10, 60, 40), layer=4, bent=True, local_range=(0.0, 2.0), supports=("4s.1", "5s.1"),
          slits=(np.array([[20.0, 12.0], [20.0, 30.0]]),)),
    Piece("4.2", rect(80, 10, 10, 10), layer=4, label=Label("4.2", 85, 15, 3, underside=True)),
    Piece("4s.1", rect(30, 20, 30, 20), layer=4, role="support"),
    Piece("5s.1", rect(40, 25, 15, 10), layer=5, role="support"),
    Piece("5.3", rect(42, 26, 10, 8), layer=5, bent=True, local_range=(1.938, 2.0)),
    Piece("5.4", rect(80, 40, 10, 10), layer=5),
]  # fmt: skip
ORDER = ("3.1", "4s.1", "4.2", "5s.1", "4.1", "5.4", "5.3")
BY_ID = {p.id: p for p in STACK}


def texts(svg, group):
    root = ET.fromstring(svg).find(f".//{SVG}g[@id='{group}']")
    if root is None:
        return []
    return [("".join(t.itertext()), float(t.get("font-size"))) for t in root.iter(f"{SVG}text")]


def layer_page(level, flip=frozenset()):
    page = guide_pages(STACK)
    notes, raised = stack_notes(STACK, ORDER, page, flip)
    order = [pid for pid in ORDER if page[pid] == level]
    return guide_layer_svgs(
        title="T",
        layer=level,
        width_mm=100.0,
        height_mm=60.0,
        below=[p for p in STACK if p.role == "main" and page[p.id] == level - 1],
        pieces=[BY_ID[pid] for pid in order],
        order=order,
        flip=flip,
        notes=notes,
        raised=raised,
    )


def test_a_bent_sheet_is_on_its_own_layers_page_with_its_supports():
    assert guide_pages(STACK) == {"3.1": 3, "4.1": 4, "4.2": 4, "4s.1": 4, "5s.1": 4, "5.3": 5, "5.4": 5}


def test_bent_sheets_name_what_they_rest_on_and_how_high_they_rise():
    (svg,) = layer_page(4)
    listed = " ".join(t for t, _ in texts(svg, "panel"))  # entries wrap over lines
    assert "4.1 bent: rests on 4s.1, 5s.1; rises up to 2 layers" in listed
    assert "5s.1 support under 4.1, on 4s.1" in listed
    assert "1. 4s.1 support under 4.1 2. 4.2 3. 5s.1" in listed  # nothing more: the next entry follows
    (svg,) = layer_page(5)
    assert "5.3 bent: rests on 4.1; raised 1.9 to 2 layers" in " ".join(t for t, _ in texts(svg, "panel"))


@pytest.mark.parametrize(
    ("lo", "hi", "text"),
    [
        (0.0, 2.0, "rises up to 2 layers"),
        (0.0, 1.04, "rises up to 1 layer"),
        (1.938, 2.0, "raised 1.9 to 2 layers"),
        (-0.16, 1.119, "from -0.2 to 1.1 layers"),
        (0.0, 0.0, ""),
    ],
)
def test_rise_text(lo, hi, text):
    assert rise_text(lo, hi) == text


def test_the_raised_part_bend_line_and_slit_are_drawn_where_the_sheet_rises():
    (svg,) = layer_page(4)
    root = ET.fromstring(svg)
    frame = root.find(f".//{SVG}g[@id='drawing']/{SVG}rect")
    s = float(frame.get("width")) / 100.0
    ox, oy = float(frame.get("x")), float(frame.get("y"))
    (raised,) = root.iterfind(f".//{SVG}path[@class='raised']")
    assert raised.get("data-id") == "4.1"
    xy = np.array([[float(v) for v in pt.split(",")] for pt in re.findall(r"[\d.]+,[\d.]+", raised.get("d"))])
    # The raised part of 4.1 is where its supports are: 4s.1 (5s.1 lies inside it).
    assert np.allclose(
        [xy.min(0), xy.max(0)], [[ox + 30 * s, oy + 20 * s], [ox + 60 * s, oy + 40 * s]], atol=0.01
    )
    (bend,) = root.iterfind(f".//{SVG}path[@class='bendline']")
    assert bend.get("stroke-dasharray") and bend.get("data-id") == "4.1"
    (slit,) = root.iterfind(f".//{SVG}path[@class='slit']")
    assert slit.get(
        "d"
    ) == f"M{20 * s + ox:.3f},{12 * s + oy:.3f} {20 * s + ox:.3f},{30 * s + oy:.3f}".replace(
        ".000", ""
    ) or np.allclose(
        [float(v) for v in re.findall(r"[\d.]+", slit.get("d"))],
        [20 * s + ox, 12 * s + oy, 20 * s + ox, 30 * s + oy],
        atol=0.001,
    )
    legend = [t for t, _ in texts(svg, "panel")]
    assert {
        "Raised part of a bent sheet",
        "Bend line: the sheet rises inside it",
        "Slit, cut through the sheet",
    } <= set(legend)


def test_a_piece_to_flip_is_marked_in_the_list_and_framed_in_the_drawing():
    (svg,) = layer_page(4, flip=frozenset({"4.2"}))
    assert "4.2 flip before gluing" in [t for t, _ in texts(svg, "panel")]
    root = ET.fromstring(svg)
    labels = root.find(f".//{SVG}g[@id='labels']")
    flipped = [r for r in labels.iter(f"{SVG}rect") if r.get("class") == "flip"]
    assert len(flipped) == 1
    assert "Flip before gluing (number underneath)" in [t for t, _ in texts(svg, "panel")]
    assert "1 to flip" in "".join(t for t, _ in texts(svg, "title"))


def crowd(n, width=300.0, height=400.0, cell=18.0):
    """``n`` pieces of 12 x 12 mm on one layer, in a grid of ``cell`` mm over the diagram."""
    per_row = int(width // cell)
    return [
        Piece(
            f"3.{k + 1}",
            rect(3 + cell * (k % per_row), 3 + cell * (k // per_row), 12, 12),
            layer=3,
            number=k + 1,
        )
        for k in range(n)
    ]


def test_a_layer_of_250_pieces_on_a4_continues_over_pages_and_never_fails():
    pieces = crowd(250)
    svgs = guide_layer_svgs(
        title="T",
        layer=3,
        width_mm=300.0,
        height_mm=400.0,
        below=[],
        pieces=pieces,
        order=[p.id for p in pieces],
    )
    assert len(svgs) == 6  # the drawing, the rest of the list, four detail pages
    lists = svgs[:2]
    entries = [t for svg in lists for t, _ in texts(svg, "panel")]
    listed = [t.split(" ")[0] for t in entries if re.fullmatch(ENTRY, t)]
    assert listed == [p.id for p in pieces]  # every piece once, in gluing order
    numbers = [t for t in entries if re.fullmatch(r"\d+\.", t)]
    assert numbers == [f"{k}." for k in range(1, 251)]
    # Every piece is identifiable: its id in the drawing, or on the detail page its entry names.
    in_drawing = {t for t, _ in texts(svgs[0], "labels")}
    for t in entries:
        if re.fullmatch(ENTRY, t):
            pid, *see = t.replace("(see ", "").rstrip(")").split(" ")
            assert (
                (pid in in_drawing)
                if not see
                else pid in {t for t, _ in texts(svgs[int(see[0][1:]) + 1], "labels")}
            )
    assert not [t for t in entries if t.endswith("*")]
    first = ET.fromstring(svgs[0])
    frame = first.find(f".//{SVG}g[@id='drawing']/{SVG}rect")
    alone = min(277 / 300, (210 - 10 - 33.4) / 400)  # the drawing alone on the page's content box
    assert float(frame.get("height")) / 400 >= MIN_DRAW_SHARE * alone
    titles = [" ".join(t for t, _ in texts(svg, "title")) for svg in svgs]
    assert [re.search(r"page \d of \d", t).group() for t in titles] == [f"page {k} of 6" for k in range(1, 7)]
    assert "entries 97–250" in titles[1]
    assert "Layer 3 · D1" in titles[2] and "scale 1 : 1.02" in titles[2] and "Layer 3 · D4" in titles[5]
    for svg in lists:
        assert min(size for _, size in texts(svg, "panel")) >= MIN_TEXT_MM
        # No column runs past the margin: every entry starts at least a column's width from the edge.
        xs = [
            float(t.get("x")) for t in ET.fromstring(svg).find(f".//{SVG}g[@id='panel']").iter(f"{SVG}text")
        ]
        assert max(xs) < 297 - 10 - 20


def test_a_crowded_layer_on_the_smallest_page_still_makes_pages():
    pieces = crowd(60)
    svgs = guide_layer_svgs(
        title="T",
        layer=3,
        width_mm=300.0,
        height_mm=400.0,
        below=[],
        pieces=pieces,
        order=[p.id for p in pieces],
        page_mm=(100.0, 100.0),
    )
    listed = [t.split(" ")[0] for svg in svgs for t, _ in texts(svg, "panel") if re.fullmatch(ENTRY, t)]
    assert listed == [p.id for p in pieces]
    assert len(svgs) == 14  # the drawing alone, six pages of the list, seven detail pages
    assert [len(texts(svg, "panel")) > 0 for svg in svgs] == [False] + [True] * 6 + [False] * 7
    # The first page holds the drawing alone: the legend starts the list on the next page.
    assert texts(svgs[0], "panel") == []
    assert texts(svgs[1], "panel")[0][0] == "Flat piece"
