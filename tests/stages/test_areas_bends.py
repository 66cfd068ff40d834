"""Pixel states of colour-coded edge drawings, and the bend areas and groups label_areas forms
from them (Reichinger et al. 2011, section 4.4).

Drawings are written as strings (see conftest.states): '.' flat interior (white), '#' border
(black), 'c' bend interior (cyan), 'r' bend border (red). Borders that separate two areas are
2 pixels thick, so that every border pixel has one nearest area.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import BLACK, CYAN, RED, WHITE, states, write_rgb

from tactilemake.core.errors import AreaProblem
from tactilemake.io.edges import BEND, BEND_BORDER, BORDER, FLAT, classify_rgb, read_png_edges
from tactilemake.stages.areas import label_areas


def grid(*text: str) -> np.ndarray:
    return np.array([[int(ch) for ch in line] for line in text], dtype=np.int32)


# -- colour classification ---------------------------------------------------------------------------

COLOURS = [
    # The colour code.
    ("white", WHITE, FLAT),
    ("black", BLACK, BORDER),
    ("cyan", CYAN, BEND),
    ("red", RED, BEND_BORDER),
    # Near the code (scanned or JPEG-compressed drawings): each channel counts as on from 128.
    ("off-white", (250, 250, 250), FLAT),
    ("dark grey", (20, 20, 20), BORDER),
    ("noisy cyan", (10, 240, 250), BEND),
    ("dark cyan", (0, 128, 128), BEND),
    ("noisy red", (250, 10, 10), BEND_BORDER),
    ("dark red", (128, 0, 0), BEND_BORDER),
    # Greys: border below 128, interior from 128.
    ("grey 127", (127, 127, 127), BORDER),
    ("grey 128", (128, 128, 128), FLAT),
    # Off the code: by lightness (channel sum below 384 is dark).
    ("yellow", (255, 255, 0), FLAT),
    ("magenta", (255, 0, 255), FLAT),
    ("pink", (255, 192, 203), FLAT),
    ("sky blue", (135, 206, 235), FLAT),
    ("light green", (127, 255, 127), FLAT),
    ("navy", (0, 0, 128), BORDER),
    ("blue", (0, 0, 255), BORDER),
    ("brown", (120, 60, 20), BORDER),
    ("olive", (128, 128, 0), BORDER),
]


def test_classify_rgb_follows_the_colour_code():
    rgb = np.array([[c for _, c, _ in COLOURS]], dtype=np.uint8)  # (1, n, 3)
    got = classify_rgb(rgb)
    assert got.shape == (1, len(COLOURS)) and got.dtype == np.uint8
    assert dict(zip([n for n, _, _ in COLOURS], got[0].tolist(), strict=True)) == {
        n: s for n, _, s in COLOURS
    }


FOUR_COLOURS = np.array([[WHITE, BLACK, CYAN, RED], [CYAN, RED, WHITE, BLACK]], dtype=np.uint8)  # (2, 4, 3)
FOUR_STATES = [[FLAT, BORDER, BEND, BEND_BORDER], [BEND, BEND_BORDER, FLAT, BORDER]]


def test_png_in_rgb_and_palette_modes_reads_the_same_states(tmp_path):
    from PIL import Image

    write_rgb(tmp_path / "rgb.png", FOUR_COLOURS)
    Image.fromarray(FOUR_COLOURS).convert("P", palette=Image.Palette.ADAPTIVE, colors=4).save(
        tmp_path / "palette.png"
    )
    with Image.open(tmp_path / "palette.png") as im:
        assert im.mode == "P"
    for name in ("rgb.png", "palette.png"):
        drawing = read_png_edges(tmp_path / name, name, width_mm=2.0, pixel_mm=None)
        assert drawing.state.tolist() == FOUR_STATES, name
        assert drawing.pixel_mm == 0.5
        assert drawing.border.tolist() == [[False, True, False, True], [False, True, False, True]]


def test_grey_png_has_only_flat_and_border(tmp_path):
    from PIL import Image

    grey = np.array([[0, 127, 128, 255]], dtype=np.uint8)
    Image.fromarray(grey).save(tmp_path / "grey.png")
    drawing = read_png_edges(tmp_path / "grey.png", "grey.png", width_mm=None, pixel_mm=0.2)
    assert drawing.state.tolist() == [[BORDER, BORDER, FLAT, FLAT]]


# -- bend areas and groups ---------------------------------------------------------------------------


def test_cyan_areas_are_bend_areas_in_one_id_space_with_flat_ones():
    s = states(
        "...##ccc",
        "...##ccc",
        "...##ccc",
    )
    areas = label_areas(s, {"flat": (0, 0), "bend": (0, 7)})
    assert areas.labels.tolist() == grid("11112222", "11112222", "11112222").tolist()
    assert areas.bend.tolist() == [False, False, True]
    assert areas.group.tolist() == [0, 0, 1]
    assert areas.cut.tolist() == (s == BORDER).tolist()


def test_bend_areas_that_a_red_line_joins_form_one_group():
    s = states(
        "ccccrrcccc##cccc",
        "ccccrrcccc##cccc",
        "ccccrrcccc##cccc",
    )
    areas = label_areas(s, {"arm": (0, 0), "cuff": (0, 9), "other": (0, 15)})
    assert areas.bend.tolist() == [False, True, True, True]
    # arm and cuff touch the same red line: one bend; the black border makes 'other' its own.
    assert areas.group.tolist() == [0, 1, 1, 2]
    # The red pixels go to the nearest bend area, the black ones to the nearest area.
    assert areas.labels.tolist() == grid(*["1111122222233333"] * 3).tolist()


def test_groups_join_over_4_connected_pixels_only():
    """A red line touching a bend at a corner only does not join it."""
    s = states(
        "cccc#.....",
        "cccc#.....",
        "####r#####",
        "....#rcccc",
        "....#rcccc",
    )
    areas = label_areas(s, {"a": (0, 0), "b": (4, 9), "x": (0, 9), "y": (4, 0)})
    assert areas.bend.tolist() == [False, True, True, False, False]
    assert areas.group.tolist() == [0, 1, 2, 0, 0]


def test_groups_are_numbered_in_label_order():
    s = states(
        "cccc##cccc",
        "cccc##cccc",
    )
    areas = label_areas(s, {"right": (0, 9), "left": (0, 0)})
    assert areas.names == ("right", "left")
    assert areas.group.tolist() == [0, 1, 2]
    assert areas.labels[0].tolist() == [2, 2, 2, 2, 2, 1, 1, 1, 1, 1]


def test_unnamed_cyan_component_is_an_unnamed_bend_area():
    s = states(
        "....##cc",
        "....##cc",
    )
    areas = label_areas(s, {"flat": (0, 0)})
    assert areas.unnamed == ((2, 0, 6),)
    assert areas.bend.tolist() == [False, False, True]
    assert areas.group.tolist() == [0, 0, 1]


def test_bend_names_turn_a_flat_area_into_a_bend():
    s = states(
        "....##....rr....",
        "....##....rr....",
        "....##....rr....",
    )
    seeds = {"meadow": (0, 0), "stream": (0, 6), "bank": (0, 15)}
    plain = label_areas(s, seeds)
    assert plain.bend.tolist() == [False] * 4
    assert plain.group.tolist() == [0] * 4
    areas = label_areas(s, seeds, bend_names={"stream"})
    assert areas.bend.tolist() == [False, False, True, False]
    assert areas.group.tolist() == [0, 0, 1, 0]
    # Its red outline now belongs to the bend: red pixels go to the nearest bend area, here
    # both columns of the line, so the bank starts right after it.
    assert areas.labels[0].tolist() == [1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3]
    assert plain.labels[0].tolist() == [1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 3]


def test_named_bend_and_cyan_bend_sharing_a_red_line_are_one_group():
    s = states(
        "....rrcccc##..",
        "....rrcccc##..",
    )
    areas = label_areas(s, {"stream": (0, 0), "ramp": (0, 8), "bank": (0, 13)}, bend_names=["stream"])
    assert areas.bend.tolist() == [False, True, True, False]
    assert areas.group.tolist() == [0, 1, 1, 0]


def test_red_pixels_go_to_a_bend_even_where_they_touch_a_flat_area():
    """A 3-pixel-thick red seam between a flat area and a bend: every red pixel joins the bend."""
    s = states(
        "....rrrcccc",
        "....rrrcccc",
    )
    areas = label_areas(s, {"floor": (0, 0), "ramp": (0, 10)})
    assert areas.labels.tolist() == grid("11112222222", "11112222222").tolist()
    assert not areas.cut.any()
    # A black border of the same width is shared out by distance instead.
    black = label_areas(states(*["....###cccc"] * 2), {"floor": (0, 0), "ramp": (0, 10)})
    assert black.labels[0, [4, 6]].tolist() == [1, 2]
    assert black.cut[0].tolist() == [False] * 4 + [True] * 3 + [False] * 4


def test_red_line_inside_a_bend_is_split_between_its_areas():
    s = states(
        "cccc",
        "cccc",
        "rrrr",
        "rrrr",
        "cccc",
        "cccc",
    )
    areas = label_areas(s, {"arm": (0, 0), "cuff": (5, 0)})
    assert areas.labels.tolist() == grid("1111", "1111", "1111", "2222", "2222", "2222").tolist()
    assert areas.group.tolist() == [0, 1, 1]
    assert not areas.cut.any()


RED_IN_FLAT = [
    "..........##......",
    "..........##......",
    "rrrrrrrrrr##......",
    "rrrrrrrrrr##......",
    "..........##......",
    "..........##......",
]


@pytest.mark.parametrize("bend_elsewhere", [False, True], ids=["no-bend", "bend-elsewhere"])
def test_red_line_in_a_flat_region_is_a_plain_border(bend_elsewhere):
    """A red line that touches no bend separates two flat areas like a black one, even when the
    drawing has a bend elsewhere (across a black border)."""
    text = list(RED_IN_FLAT)
    if bend_elsewhere:
        text[1:5] = [line[:13] + "ccc" + line[16:] for line in text[1:5]]
    seeds = {"up": (0, 0), "down": (5, 0), "right": (0, 17)}
    if bend_elsewhere:
        seeds["pond"] = (2, 14)
    areas = label_areas(states(*text), seeds)
    assert areas.bend[:4].tolist() == [False] * 4
    assert areas.group[:4].tolist() == [0] * 4
    # Rows 2 and 3 are the red line: each row goes to the flat area it is nearest to.
    assert areas.labels[:, :10].tolist() == grid(*["1111111111"] * 3, *["2222222222"] * 3).tolist()
    assert not areas.cut[:, :10].any()


def test_seed_on_a_red_pixel_is_refused():
    s = states(
        "..rr..",
        "..rr..",
    )
    with pytest.raises(AreaProblem) as err:
        label_areas(s, {"a": (0, 0), "b": (0, 2)})
    assert err.value.area == "b"
    assert str(err.value) == ("seed lies on a bend border pixel; move it into the interior of the area")
