"""The description's words, from tiny hand-made areas, heights and part boxes."""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.stages.description import (
    AreaWords,
    PartBox,
    area_centroids,
    describe_areas,
    describe_parts,
    place_words,
    speech_text,
)


def test_place_words_cover_the_thirds() -> None:
    grid = [[place_words((c + 0.5) / 3, (r + 0.5) / 3) for c in range(3)] for r in range(3)]
    assert grid == [
        ["upper left", "upper centre", "upper right"],
        ["centre left", "centre", "centre right"],
        ["lower left", "lower centre", "lower right"],
    ]
    assert place_words(1.0, 1.0) == "lower right"  # the far edge is still in the picture
    assert place_words(0.0, 0.0) == "upper left"


def test_area_centroids_are_fractions_of_pixel_centres() -> None:
    labels = np.array(
        [
            [1, 1, 2],
            [1, 1, 2],
            [0, 3, 3],
        ]
    )
    at = area_centroids(labels)
    assert sorted(at) == [1, 2, 3]
    assert at[1] == pytest.approx((1 / 3, 1 / 3))
    assert at[2] == pytest.approx((2.5 / 3, 1 / 3))
    assert at[3] == pytest.approx((2 / 3, 2.5 / 3))


#: A 60 x 40 mm picture: sky over everything, a house at the lower left in front of a tree.
AREAS = [
    AreaWords("sky", (0.5, 0.3), 1800.0),
    AreaWords("house", (0.2, 0.8), 300.0),
    AreaWords("tree", (0.8, 0.6), 200.0),
    AreaWords("path", (0.5, 0.9), 50.0, bend=True),
]


def test_areas_text_is_exact() -> None:
    text = describe_areas(
        title="A house",
        artist="Anon",
        year=1900,
        kind="layered-depth-diagram",
        width_mm=60.0,
        height_mm=40.0,
        areas=AREAS,
        heights={"sky": 0, "house": 2, "tree": 1, "path": 0},
        labels={"house": "The house"},
        unnamed=1,
    )
    assert text.split("## What this is")[0] == "# A house\n\n- Artist: Anon.\n- Year: 1900.\n\n"
    assert text.split("## What lies where\n\n")[1] == (
        "The picture is 6 cm wide and 4 cm high. Going from the top left to the bottom right, as seen by "
        "the viewer:\n\n"
        "- Upper centre: sky.\n"
        "- Centre right: tree.\n"
        "- Lower left: The house.\n"
        "- Lower centre: path.\n"
        "- 1 smaller unnamed area besides.\n\n"
        "## Front to back\n\n"
        "The nearest areas stand highest. From the front to the back:\n\n"
        "1. In front (layer 2): The house.\n"
        "2. Then (layer 1): tree.\n"
        "3. At the back (layer 0): sky.\n\n"
        "Sloping between their neighbours: path.\n\n"
        "## Labels\n\n"
        "The labels the spec gives, as they read on the exhibit:\n\n"
        "- The house\n"
    )


def test_areas_without_depth_or_identity() -> None:
    text = describe_areas(
        title="Plain",
        artist=None,
        year=None,
        kind="tactile-outline",
        width_mm=10.0,
        height_mm=12.5,
        areas=AREAS[:1],
    )
    assert text == (
        "# Plain\n\n## What this is\n\n"
        "A raised-line drawing of the picture's areas, as a printed relief and a swell-paper page. "
        "Follow each raised line with one fingertip while the other hand keeps a place on the frame.\n\n"
        "## What lies where\n\n"
        "The picture is 1 cm wide and 1.2 cm high. Going from the top left to the bottom right, as seen "
        "by the viewer:\n\n- Upper centre: sky.\n\n"
        "## Labels\n\nThe spec gives no labels; the areas are named as above.\n"
    )
    assert "Front to back" not in text


def test_fractional_heights_are_said_as_heights() -> None:
    text = describe_areas(
        title="T",
        artist=None,
        year=None,
        kind="textured-relief",
        width_mm=10.0,
        height_mm=10.0,
        areas=AREAS[:2],
        heights={"sky": 0, "house": 1.5},
    )
    assert "1. In front (height 1.5 layers): house.\n2. At the back (layer 0): sky.\n" in text


def test_parts_text_is_exact() -> None:
    # A table 100 x 60 x 75 cm: a top and two legs, the left leg at the front.
    parts = [
        PartBox("top", (0.0, 0.0, 700.0), (1000.0, 600.0, 750.0)),
        PartBox("leg_left", (0.0, 0.0, 0.0), (50.0, 50.0, 700.0)),
        PartBox("leg_right", (950.0, 550.0, 0.0), (1000.0, 600.0, 700.0)),
    ]
    text = describe_parts(
        title="Table", artist=None, year=None, kind="bas-relief", parts=parts, labels={"top": "Table top"}
    )
    assert text.split("## The object\n\n")[1] == (
        "The object is 100 cm wide, 60 cm deep and 75 cm high, in 3 parts. Seen from the front, left and "
        "right as the viewer sees them:\n\n"
        "- Table top: at the top; 100 cm wide, 60 cm deep, 5 cm high.\n"
        "- Leg left: at the front, on the left; 5 cm wide, 5 cm deep, 70 cm high.\n"
        "- Leg right: at the back, on the right; 5 cm wide, 5 cm deep, 70 cm high.\n\n"
        "## Front to back\n\nThe parts nearest the front first:\n\n"
        "1. Leg left.\n2. Table top.\n3. Leg right.\n\n"
        "## Labels\n\nThe labels the spec gives, as they read on the exhibit:\n\n- Table top\n"
    )


def test_speech_text_drops_the_marks() -> None:
    md = "# Title\n\n- Artist: Anon.\n\n## Front to back\n\n1. In front (layer 2): house.\n- Table top\n"
    assert (
        speech_text(md) == "Title.\nArtist: Anon.\nFront to back.\nIn front (layer 2): house.\nTable top.\n"
    )
