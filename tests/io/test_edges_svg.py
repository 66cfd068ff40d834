"""SVG edge drawings as drawing programs write them: fills, fill rules, hidden layers, clones, CSS,
transforms and units, and the error for a drawing without a border.

Most drawings here are 20 x 10 user units on a 20 mm x 10 mm page read at 1 mm per pixel, so a
user unit is a pixel: pixel (row, col) covers x in [col, col + 1), y in [row, row + 1), and a
fill covers the pixels whose centres it holds.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from tactilemake.core.errors import DrawingProblem
from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT
from tactilemake.io.edges import read_edges

HEAD = (
    '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
    'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
)
PAGE = 'width="20mm" height="10mm" viewBox="0 0 20 10">'
SPECS = Path(__file__).resolve().parents[2] / "specs"


def svg(tmp_path: Path, body: str, page: str = PAGE, name: str = "edges.svg") -> Path:
    path = tmp_path / name
    path.write_text(f"{HEAD}{page}{body}</svg>", encoding="utf-8")
    return path


def state(tmp_path: Path, body: str, page: str = PAGE, pixel_mm: float = 1.0) -> np.ndarray:
    return read_edges(svg(tmp_path, body, page), "edges.svg", width_mm=None, pixel_mm=pixel_mm).state


def box(rows: slice, cols: slice, value: int = BORDER, shape: tuple[int, int] = (10, 20)) -> np.ndarray:
    out = np.full(shape, FLAT, dtype=np.uint8)
    out[rows, cols] = value
    return out


BAR = '<rect x="0" y="0" width="20" height="2" fill="#000000"/>'  # rows 0..1
TOP = box(slice(0, 2), slice(None))

#: Outer ring clockwise on screen (y down), inner ring counter-clockwise: potrace's holes.
OUTER = "M2,2 H18 V8 H2 Z"
HOLE_AGAINST = "M5,4 V6 H15 V4 Z"
HOLE_ALONG = "M5,4 H15 V6 H5 Z"
RING = box(slice(2, 8), slice(2, 18))
RING[4:6, 5:15] = FLAT


def test_a_black_fill_is_a_border_with_its_hole_open(tmp_path):
    """nonzero (the default): a hole wound against the outline is open, as potrace writes it."""
    assert np.array_equal(state(tmp_path, f'<path d="{OUTER} {HOLE_AGAINST}"/>'), RING)


@pytest.mark.parametrize(
    ("rule", "hole", "expected"),
    [
        ("nonzero", HOLE_ALONG, box(slice(2, 8), slice(2, 18))),  # winding 2 inside: filled
        ("evenodd", HOLE_ALONG, RING),
        ("evenodd", HOLE_AGAINST, RING),
    ],
)
def test_fill_rules(tmp_path, rule, hole, expected):
    as_attribute = state(tmp_path, f'<path fill-rule="{rule}" d="{OUTER} {hole}"/>')
    inherited = state(tmp_path, f'<g style="fill-rule:{rule}"><path d="{OUTER} {hole}"/></g>')
    assert np.array_equal(as_attribute, expected)
    assert np.array_equal(inherited, expected)


def test_an_evenodd_hole_in_a_cyan_fill_is_flat(tmp_path):
    body = f'<path fill="#00ffff" fill-rule="evenodd" d="{OUTER} {HOLE_ALONG}"/>{BAR}'
    expected = np.where(RING == BORDER, BEND, FLAT).astype(np.uint8)
    expected[0:2] = BORDER
    assert np.array_equal(state(tmp_path, body), expected)


@pytest.mark.parametrize(
    "hidden",
    [
        '<g inkscape:groupmode="layer" inkscape:label="sketch" style="display:none">{}</g>',
        '<g display="none">{}</g>',
        '<g style="visibility:hidden">{}</g>',
        '<g visibility="collapse">{}</g>',
        '<g opacity="0">{}</g>',
        "<defs>{}</defs>",
        '<g style="fill-opacity:0;stroke-opacity:0">{}</g>',
    ],
    ids=[
        "inkscape-layer",
        "display-none",
        "visibility-hidden",
        "collapse",
        "opacity-0",
        "defs",
        "transparent",
    ],
)
def test_what_a_viewer_hides_is_ignored(tmp_path, hidden):
    wall = '<rect x="9" y="0" width="2" height="10" fill="black" stroke="black"/>'
    assert np.array_equal(state(tmp_path, BAR + hidden.format(wall)), TOP)


def test_a_visible_shape_in_a_hidden_group_shows(tmp_path):
    """visibility, unlike display, is inherited and may be turned back on (as in a browser)."""
    body = '<g style="visibility:hidden"><rect x="0" y="0" width="20" height="2" visibility="visible"/></g>'
    assert np.array_equal(state(tmp_path, body), TOP)


def test_use_clones_count_as_borders(tmp_path):
    body = (
        '<defs><rect id="bar" width="10" height="2"/></defs>'
        '<use href="#bar" x="5" y="6"/>'
        '<use xlink:href="#bar" transform="translate(0,1)"/>'
    )
    expected = box(slice(6, 8), slice(5, 15))
    expected[1:3, 0:10] = BORDER
    assert np.array_equal(state(tmp_path, body), expected)


def test_css_sheets_and_style_attributes_give_the_colours(tmp_path):
    body = (
        "<style>.wall { fill: #000; stroke: none } #seam { fill: #ff0000 }</style>"
        '<rect class="wall" x="0" y="0" width="20" height="2" fill="white"/>'
        '<rect id="seam" x="0" y="8" width="20" height="2"/>'
        '<rect x="5" y="3" width="10" height="4" style="fill:#00ffff;stroke:none"/>'
    )
    expected = box(slice(0, 2), slice(None))
    expected[8:10] = BEND_BORDER
    expected[3:7, 5:15] = BEND
    assert np.array_equal(state(tmp_path, body), expected)


def test_fills_paint_in_order_and_strokes_over_them(tmp_path):
    """A white fill drawn over a black one opens it, as on screen; a stroke stays on top."""
    body = (
        '<rect x="0" y="0" width="20" height="10" fill="black"/>'
        '<path d="M5.5,0 V10" stroke="black" fill="none"/>'
        '<rect x="2" y="2" width="16" height="6" fill="#ffffff"/>'
    )
    expected = np.full((10, 20), BORDER, dtype=np.uint8)
    expected[2:8, 2:18] = FLAT
    expected[:, 5] = BORDER
    assert np.array_equal(state(tmp_path, body), expected)


def test_a_class_bend_shape_is_a_bend_whatever_its_fill(tmp_path):
    body = f'{BAR}<rect class="bend" x="0" y="4" width="20" height="2" fill="none"/>'
    expected = TOP.copy()
    expected[4:6] = BEND
    assert np.array_equal(state(tmp_path, body), expected)


def test_gradients_transparent_fills_and_zero_width_strokes_paint_nothing(tmp_path):
    body = (
        f"{BAR}"
        '<defs><linearGradient id="g"><stop offset="0" stop-color="#000"/></linearGradient></defs>'
        '<rect x="0" y="4" width="20" height="2" fill="url(#g)"/>'
        '<rect x="0" y="6" width="20" height="2" fill="black" fill-opacity="0"/>'
        '<path d="M0,8.5 H20" fill="none" stroke="black" stroke-width="0"/>'
        '<path d="M0,9.5 H20" fill="none" stroke="black" stroke-opacity="0"/>'
    )
    assert np.array_equal(state(tmp_path, body), TOP)


def test_nested_transforms_and_units(tmp_path):
    """A rect in a scaled group in a translated group, on pages of 2 x 1 inch in six spellings."""
    body = (
        '<g transform="translate(100,0)"><g transform="scale(10)">'
        '<rect x="1" y="2" width="3" height="4"/></g></g>'
    )
    expected = box(slice(2, 6), slice(11, 14))  # user x 110..140, y 20..60; 10 user units a pixel
    sizes = [
        'width="2in" height="1in"',
        'width="144pt" height="72pt"',
        'width="50.8mm" height="25.4mm"',
        'width="5.08cm" height="2.54cm"',
        'width="192" height="96"',
        'width="192px" height="96px"',
    ]
    for size in sizes:
        drawing = read_edges(
            svg(tmp_path, body, f'{size} viewBox="0 0 200 100">'), "edges.svg", width_mm=None, pixel_mm=2.54
        )
        assert np.array_equal(drawing.state, expected), size
        assert drawing.seed_pixel(115, 25) == (2, 11)


def test_a_black_sliver_thinner_than_a_pixel_still_separates(tmp_path):
    """No pixel centre lies in a 0.3-unit band along a diagonal; its outline still closes it."""
    body = (
        '<path d="M0,0 L20.3,10 L20,10 L-0.3,0 Z" fill="black"/>'
        '<rect width="20" height="10" fill="none" stroke="red"/>'
    )
    drawing = state(tmp_path, body)
    from scipy import ndimage

    _, n = ndimage.label(drawing == FLAT, structure=[[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    assert n == 2
    assert ((drawing == BORDER).sum(axis=1) <= 3).all()  # about 2.3 pixels a row, not a wide band


def test_a_wide_fill_along_pixel_edges_is_exactly_its_pixels(tmp_path):
    """Only thin shapes grow: a 1-pixel bar along pixel edges is that one row of pixels."""
    assert np.array_equal(
        state(tmp_path, '<rect x="0" y="3" width="20" height="1"/>'), box(slice(3, 4), slice(None))
    )


def test_strokes_read_as_before(tmp_path):
    """A stroke-only drawing reads to the very pixels it did before fills were read (sha256 of the
    raster of specs/madonna/edges.svg as main read it at 5b45c15..b92d32d)."""
    drawing = read_edges(SPECS / "madonna" / "edges.svg", "edges.svg", width_mm=300, pixel_mm=0.2)
    digest = hashlib.sha256(drawing.state.tobytes()).hexdigest()
    assert digest == "3c44113de3c1c30d99764883ccf0c54b1ea2eebaee69cb048cea18f8cdd65bf2"


RULE = "strokes of any colour and fills of black (#000000) or another dark colour are borders"


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            '<g inkscape:groupmode="layer" style="display:none"><path d="M0,5 H20" stroke="black"/></g>'
            "<text x='1' y='5'>sky</text>",
            f"no border found in edges.svg: {RULE}, and it shows no shape (hidden layers, text and "
            "images do not count); draw the borders as lines or black shapes in a visible layer",
        ),
        (
            '<rect width="20" height="10" fill="white"/><rect width="5" height="5" fill="#00ffff"/>',
            f"no border found in edges.svg: {RULE}, and none of its 2 visible shapes is stroked or filled "
            "dark (hidden layers, text and images do not count); draw the borders as lines or black "
            "shapes in a visible layer",
        ),
        (
            '<rect x="30" y="0" width="5" height="5" fill="black"/>',
            f"no border found in edges.svg: {RULE}, and its 1 border shape lies outside its page or "
            "under light fills; move them onto the page (the viewBox)",
        ),
    ],
    ids=["hidden", "light", "off-page"],
)
def test_a_drawing_without_a_border_says_so(tmp_path, body, message):
    with pytest.raises(DrawingProblem) as caught:
        state(tmp_path, body)
    assert caught.value.message == message


def test_the_cli_names_the_file_and_the_fix_for_a_drawing_without_a_border(cli, project):
    """The traced drawing of issue 13 hidden in a layer: the error says so, not 'same area as'."""
    svg(
        project.root / "specs",
        '<g style="display:none"><rect width="20" height="10"/></g>',
        'width="30mm" height="20mm" viewBox="0 0 60 40">',
    )
    project.edit("edges: edges.png", "edges: edges.svg")
    result = cli("-C", str(project.root), "validate")
    assert (result.code, result.err) == (
        1,
        f"specs/t.yaml:4: source.edges: no border found in edges.svg: {RULE}, and it shows no shape "
        "(hidden layers, text and images do not count); draw the borders as lines or black shapes "
        "in a visible layer\n",
    )
