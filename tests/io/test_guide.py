import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from tactilemake.core.artifacts import Label, Piece
from tactilemake.io.guide import guide_layer_svgs
from tactilemake.io.pdf import PDF_DATE
from tactilemake.io.pdf import pages_pdf as guide_pdf

SVG = "{http://www.w3.org/2000/svg}"


def rect(x, y, w, h):
    return np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]], dtype=float)


BELOW = [Piece("1.1", rect(0, 0, 200, 100))]
PIECES = [
    Piece("2.10", rect(10, 10, 60, 40), holes=(rect(20, 20, 10, 10),), label=Label("2.10", 55.0, 30.0, 4.0)),
    Piece("2.3", rect(100, 10, 90, 80), bent=True, supports=("2s.2", "2s.1")),
    Piece("2s.1", rect(110, 30, 20, 40), role="support"),
    Piece("2s.2", rect(150, 30, 20, 40), role="support"),
    Piece("2.9", rect(10, 60, 60, 30)),
    Piece("2.4", rect(80, 95, 1, 1)),  # far too small for its id at any print scale
]
#: A gluing order of PIECES (supports before the sheet bent over them), as the assembly gives one.
ORDER = ["2s.1", "2s.2", "2.3", "2.4", "2.9", "2.10"]


def page(**kw):
    args = dict(
        title="Virgin & Child <1512>",
        layer=2,
        width_mm=200.0,
        height_mm=100.0,
        below=BELOW,
        pieces=PIECES,
        order=ORDER,
    )
    (svg,) = guide_layer_svgs(**(args | kw))
    return svg


def texts(svg, group=None):
    root = ET.fromstring(svg)
    if group is not None:
        root = root.find(f".//{SVG}g[@id='{group}']")
    return [("".join(t.itertext()), float(t.get("font-size"))) for t in root.iter(f"{SVG}text")]


def listed(svg):
    """The gluing-order list, one string per entry (numbers dropped, wrapped lines joined)."""
    entries: list[str] = []
    for t, _ in texts(svg, "panel"):
        if re.fullmatch(r"\d+\.", t):
            entries.append("")
        elif entries:
            entries[-1] = f"{entries[-1]} {t}".strip()
    return entries


def test_a_support_from_an_earlier_layer_is_named_but_does_not_constrain_the_order():
    pieces = [Piece("2.1", rect(0, 0, 50, 50), bent=True, supports=("1s.7", "2s.1")), PIECES[2]]
    svg = page(pieces=pieces, order=["2s.1", "2.1"])
    assert "2. 2.1 bent: rests on 1s.7, 2s.1" in " ".join(t for t, _ in texts(svg, "panel"))


def test_a_piece_cannot_support_itself():
    pieces = [Piece("2.1", rect(0, 0, 5, 5), bent=True, supports=("2.1",))]
    with pytest.raises(ValueError, match=re.escape("pieces[0] ('2.1'): a piece cannot support itself")):
        page(pieces=pieces, order=["2.1"])


def test_a_bent_piece_before_its_support_is_refused():
    with pytest.raises(
        ValueError, match=re.escape("order: bent piece '2.3' comes before its support '2s.2'")
    ):
        page(order=["2s.1", "2.3", "2s.2", "2.4", "2.9", "2.10"])


@pytest.mark.parametrize(
    ("page_mm", "size"), [((297.0, 210.0), ("297mm", "210mm")), ((210, 297), ("210mm", "297mm"))]
)
def test_page_parses_and_has_true_millimetre_size(page_mm, size):
    root = ET.fromstring(page(page_mm=page_mm))
    assert (root.get("width"), root.get("height")) == size
    assert root.get("viewBox") == f"0 0 {size[0][:-2]} {size[1][:-2]}"
    assert root.find(f"{SVG}title").text == "Virgin & Child <1512>: layer 2"


def test_every_piece_id_is_printed_in_the_drawing_and_in_the_list():
    svg = page()
    assert sorted(t for t, _ in texts(svg, "labels")) == sorted(p.id for p in PIECES)
    assert sorted(t.split(" ")[0] for t in listed(svg)) == sorted(p.id for p in PIECES)


def test_no_text_is_smaller_than_3_mm():
    assert min(size for _, size in texts(page())) >= 3.0


def test_the_list_is_in_gluing_order_and_bent_pieces_name_their_supports():
    svg = page()
    assert listed(svg) == [
        "2s.1 support under 2.3",
        "2s.2 support under 2.3",
        "2.3 bent: rests on 2s.2, 2s.1",
        "2.4",
        "2.9",
        "2.10",
    ]
    numbers = [t for t, _ in texts(svg, "panel") if re.fullmatch(r"\d+\.", t)]
    assert numbers == ["1.", "2.", "3.", "4.", "5.", "6."]


def test_a_tiny_piece_gets_its_id_on_a_leader_line_outside_it():
    root = ET.fromstring(page())
    labels = root.find(f".//{SVG}g[@id='labels']")
    (dot,) = labels.iter(f"{SVG}circle")
    (tiny,) = [t for t in labels.iter(f"{SVG}text") if t.text == "2.4"]
    # The leader starts at the piece and its label sits clear of it.
    assert float(tiny.get("font-size")) >= 3.0
    assert (
        abs(float(tiny.get("y")) - float(dot.get("cy"))) + abs(float(tiny.get("x")) - float(dot.get("cx")))
        > 4
    )


def test_pieces_are_drawn_by_kind_with_bent_sheets_dashed():
    root = ET.fromstring(page())
    drawn = {p.get("data-id"): p for p in root.iter(f"{SVG}path") if p.get("data-id")}
    assert set(drawn) == {p.id for p in PIECES}
    assert drawn["2s.1"].get("fill") == "url(#tm-hatch)"
    assert drawn["2.3"].get("stroke-dasharray")
    assert drawn["2.9"].get("stroke-dasharray") is None
    assert drawn["2.10"].get("d").count("M") == 2  # outline and hole
    below = root.find(f".//{SVG}g[@id='below']")
    assert len(below.findall(f"{SVG}path")) == 1


def test_page_rejects_an_order_that_glues_a_bent_piece_before_its_support():
    order = ["2s.1", "2.3", "2s.2", "2.4", "2.9", "2.10"]
    with pytest.raises(
        ValueError, match=re.escape("order: bent piece '2.3' comes before its support '2s.2'")
    ):
        page(order=order)


def test_page_rejects_an_order_missing_a_piece():
    with pytest.raises(ValueError, match=re.escape("missing ['2.4'], unknown ['9.9'], twice []")):
        page(order=["2s.1", "2s.2", "2.3", "9.9", "2.9", "2.10"])


def test_a_long_title_is_cut_short_within_the_page():
    svg = page(title="The Virgin and Child with Saint Anne and the Infant Saint John the Baptist " * 3)
    (title,) = [t for t, size in texts(svg, "title") if size == 5.0]
    assert title.endswith("…") and title.startswith("The Virgin and Child")


def test_a_layer_without_pieces_still_makes_a_page():
    root = ET.fromstring(page(pieces=[], order=[]))
    assert root.find(f".//{SVG}g[@id='pieces']/{SVG}path") is None
    assert "0 pieces" in texts(ET.tostring(root, encoding="unicode"), "title")[2][0]


def test_page_is_the_same_text_every_time():
    assert page() == page()


def test_a_long_list_continues_on_the_next_page_and_leaves_room_for_the_drawing():
    pieces = [Piece(f"5.{k}", rect(2 * k % 190, 5 * (k // 95), 1.5, 4)) for k in range(1, 121)]
    svgs = guide_layer_svgs(
        title="T",
        layer=5,
        width_mm=200.0,
        height_mm=100.0,
        below=[],
        pieces=pieces,
        order=[p.id for p in pieces],
    )
    assert len(svgs) == 6  # the drawing, the rest of the list, four detail pages
    entries = [t for svg in svgs[:2] for t, _ in texts(svg, "panel")]
    ids = [t.split(" ")[0] for t in entries if re.fullmatch(r"5\.\d+( \*| \(see D\d\))?", t)]
    assert ids == [f"5.{k}" for k in range(1, 121)]  # each once, in order, over both pages
    numbers = [t for t in entries if re.fullmatch(r"\d+\.", t)]
    assert numbers == [f"{k}." for k in range(1, 121)]
    assert "The list continues on the next page." in [t for t, _ in texts(svgs[0], "panel")]
    assert "Gluing order, continued" in [t for t, _ in texts(svgs[1], "panel")]
    frame = ET.fromstring(svgs[0]).find(f".//{SVG}g[@id='drawing']/{SVG}rect")
    assert float(frame.get("width")) > 150  # mm on an A4 page, for a 200 mm wide diagram
    assert ET.fromstring(svgs[1]).find(f".//{SVG}g[@id='drawing']") is None
    # Pieces 1.5 x 4 mm get their ids on detail pages drawn 3 times larger; the list says where.
    detailed = {t for svg in svgs[2:] for t, _ in texts(svg, "labels")}
    for t in entries:
        if (m := re.fullmatch(r"(5\.\d+) \(see (D\d)\)", t)) is not None:
            d = int(m.group(2)[1:]) + 1
            assert m.group(1) in {t for t, _ in texts(svgs[d], "labels")}
    starred = [t for t in entries if t.endswith(" *")]
    assert len(detailed) >= 90 and len(starred) == 1


def pdf_pages(pdf):
    return len(re.findall(rb"/Type\s*/Page(?!s)", pdf))


def test_pdf_has_one_page_per_svg_at_its_size():
    pdf = guide_pdf([page(), page(layer=3), page(page_mm=(210.0, 297.0))])
    assert pdf.startswith(b"%PDF-")
    assert pdf.rstrip().endswith(b"%%EOF")
    assert pdf_pages(pdf) == 3
    boxes = re.findall(rb"/MediaBox \[ 0 0 ([\d.]+) ([\d.]+) \]", pdf)
    mm = [(round(float(w) * 25.4 / 72, 1), round(float(h) * 25.4 / 72, 1)) for w, h in boxes]
    assert mm == [(297.0, 210.0), (297.0, 210.0), (210.0, 297.0)]


def test_pdf_is_byte_identical_and_carries_a_fixed_date():
    pages = [page(), page(layer=3)]
    first = guide_pdf(pages)
    assert guide_pdf(pages) == first
    # cairo would stamp the current time; the date must be PDF_DATE (2000-01-01) instead.
    dates = re.findall(rb"/CreationDate \((?:D:)?(\d{14})", first)
    assert dates == [PDF_DATE[:10].replace("-", "").encode() + b"000000"]
    assert b"/ModDate" not in first


def test_pdf_bytes_do_not_depend_on_the_process_or_the_clock(tmp_path):
    import subprocess
    import sys

    pages = [page(), page(layer=3)]
    for i, svg in enumerate(pages):
        (tmp_path / f"{i}.svg").write_text(svg, encoding="utf-8")
    code = (
        "import sys, pathlib; from tactilemake.io.pdf import pages_pdf as guide_pdf; "
        "d = pathlib.Path(sys.argv[1]); "
        "sys.stdout.buffer.write(guide_pdf([(d / f'{i}.svg').read_text('utf-8') for i in range(2)]))"
    )
    other = subprocess.run(
        [sys.executable, "-c", code, str(tmp_path)], capture_output=True, check=True
    ).stdout
    assert other == guide_pdf(pages)


def test_pdf_cross_reference_table_points_at_its_objects():
    pdf = guide_pdf([page(), page(layer=3)])
    start = int(re.search(rb"startxref\s+(\d+)", pdf).group(1))
    assert pdf[start:].startswith(b"xref")
    first, count = map(int, re.match(rb"xref\s+(\d+) (\d+)", pdf[start:]).groups())
    entries = re.findall(rb"(\d{10}) (\d{5}) ([nf])", pdf[start:])[:count]
    for number, (offset, _, kind) in enumerate(entries, start=first):
        if kind == b"n":
            assert pdf[int(offset) :].startswith(f"{number} 0 obj".encode())


def test_pdf_needs_a_page():
    with pytest.raises(ValueError, match="at least one page"):
        guide_pdf([])


def test_page_renders_to_a_picture():
    import io

    import cairosvg
    from PIL import Image

    png = cairosvg.svg2png(bytestring=page().encode(), dpi=40)
    image = np.asarray(Image.open(io.BytesIO(png)).convert("L"))
    assert image.shape == (round(210 / 25.4 * 40), round(297 / 25.4 * 40))
    assert image.min() < 60 and np.median(image) > 200  # dark ink on a mostly white page
