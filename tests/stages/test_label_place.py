"""place_labels: inside the area with the clearance, else a key, inside or with a lead line."""

from __future__ import annotations

import numpy as np

from tactilemake.core.braille import translate
from tactilemake.core.labelset import LabelText
from tactilemake.stages.braille_cells import Cells
from tactilemake.stages.label_place import place_labels


def scene():
    """400 x 600 px at 0.2 mm: sky (left 80 mm), meadow (right 40 mm) holding a 6 mm flower,
    a drawn line 0.4 mm wide between sky and meadow."""
    regions = np.zeros((400, 600), np.int32)
    regions[:, :400] = 1
    regions[:, 400:] = 2
    regions[10:40, 450:480] = 3
    blocked = np.zeros(regions.shape, bool)
    blocked[:, 399:401] = True
    names = {1: "sky", 2: "meadow", 3: "flower"}
    texts = [("sky", "Blue sky over the hills"), ("meadow", "Meadow"), ("flower", "A small flower")]
    return regions, blocked, names, [LabelText(n, t, translate(t)) for n, t in texts]


def test_a_label_that_fits_is_wrapped_inside_its_area_with_the_clearance():
    regions, blocked, names, labels = scene()
    sky = {p.name: p for p in place_labels(regions, names, labels, 0.2, blocked)}["sky"]
    assert sky.inline and sky.key == "" and sky.lead_mm == ()
    assert sky.braille == ("⠠⠃⠇⠥⠑⠀⠎⠅⠽", "⠕⠧⠑⠗⠀⠞⠓⠑", "⠓⠊⠇⠇⠎")  # 20 cells do not fit 74 mm
    assert sky.full == ("⠠⠃⠇⠥⠑⠀⠎⠅⠽⠀⠕⠧⠑⠗⠀⠞⠓⠑", "⠓⠊⠇⠇⠎")
    w, h = Cells().size(list(sky.braille))
    assert sky.size_mm == (w, h)
    x, y = sky.at_mm
    # 3 mm from the picture's edge (the area's edge) and from the line at x = 79.8 mm
    assert x >= 3.0 and y >= 3.0 and x + w <= 79.8 - 3.0 and y + h <= 80.0 - 3.0
    # centred on the area's most inward point
    assert abs(x + w / 2 - sky.anchor_mm[0]) < 1.0 and abs(y + h / 2 - sky.anchor_mm[1]) < 1.0


def test_a_word_too_long_for_its_area_becomes_a_key_inside_it():
    regions, blocked, names, labels = scene()
    meadow = {p.name: p for p in place_labels(regions, names, labels, 0.2, blocked)}["meadow"]
    assert meadow.key == "a" and meadow.braille == ("⠁",) and meadow.full == ("⠠⠍⠑⠁⠙⠕⠺",)
    assert meadow.lead_mm == ()
    x = meadow.at_mm[0]
    assert x >= 80.2 + 3.0 and x + meadow.size_mm[0] <= 120.0 - 3.0


def test_a_key_with_no_room_in_its_area_goes_outside_with_a_lead_line():
    regions, blocked, names, labels = scene()
    placed = place_labels(regions, names, labels, 0.2, blocked)
    flower = {p.name: p for p in placed}["flower"]
    assert flower.key == "b" and flower.braille == ("⠃",)
    assert flower.lead_mm == ((99.0, 4.8), (92.8, 4.8))  # from the key's edge to inside the flower
    x = flower.at_mm[0]
    assert x >= 96.0 + 3.0  # 3 mm clear of the flower it names
    # no two blocks overlap
    boxes = [(p.at_mm, p.size_mm) for p in placed]
    for i, ((ax, ay), (aw, ah)) in enumerate(boxes):
        for (bx, by), (bw, bh) in boxes[i + 1 :]:
            assert ax + aw <= bx or bx + bw <= ax or ay + ah <= by or by + bh <= ay


def test_placement_depends_only_on_its_inputs():
    regions, blocked, names, labels = scene()
    assert place_labels(regions, names, labels, 0.2, blocked) == place_labels(
        regions, names, labels[::-1], 0.2, blocked.copy()
    )


def test_a_label_with_nowhere_to_go_is_on_the_key_page_only():
    regions = np.zeros((20, 20), np.int32)
    regions[5:15, 5:15] = 1
    placed = place_labels(regions, {1: "dot"}, [LabelText("dot", "Dot", translate("Dot"))], 0.2)
    assert [(p.key, p.braille, p.drawn) for p in placed] == [("a", (), False)]


def test_a_label_whose_area_has_no_sample_is_left_to_the_caller():
    regions = np.ones((40, 40), np.int32)
    bulb = LabelText("hidden", "Bulb", translate("Bulb"))
    assert place_labels(regions, {1: "wall", 2: "hidden"}, [bulb], 0.2) == ()
