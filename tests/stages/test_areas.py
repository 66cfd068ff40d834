"""label_areas on tiny literal edge images with exact expected labels.

Borders in these images are 2 pixels thick where they separate two areas, so every border
pixel has one nearest area and the filled result does not depend on how ties are broken.
"""

from __future__ import annotations

import numpy as np
import pytest

from tactilemake.core.errors import AreaProblem, DrawingProblem
from tactilemake.stages.areas import fill_borders, label_areas


def rows(*text: str) -> np.ndarray:
    """Border mask from strings: '#' is a border pixel, anything else interior."""
    return np.array([[ch == "#" for ch in line] for line in text], dtype=bool)


def labels(*text: str) -> np.ndarray:
    return np.array([[int(ch) for ch in line] for line in text], dtype=np.int32)


# Two rooms split by a 2-pixel wall at cols 4-5.
TWO_ROOMS = rows(
    "....##....",
    "....##....",
    "....##....",
    "....##....",
)

# Three rooms: A (cols 0-2, 12 px), U1 (cols 5-6, 8 px), U2 (cols 9-11, 12 px).
THREE_ROOMS = rows(
    "...##..##...",
    "...##..##...",
    "...##..##...",
    "...##..##...",
)


def test_two_rooms_wall_split_down_the_middle():
    result = label_areas(TWO_ROOMS, {"left": (2, 1), "right": (2, 8)})
    assert result.names == ("left", "right")
    assert result.unnamed == ()
    np.testing.assert_array_equal(
        result.labels,
        labels(
            "1111122222",
            "1111122222",
            "1111122222",
            "1111122222",
        ),
    )
    assert result.labels.dtype == np.int32


def test_labels_follow_seed_order_not_image_order():
    result = label_areas(TWO_ROOMS, {"right": (0, 9), "left": (3, 0)})
    assert result.names == ("right", "left")
    np.testing.assert_array_equal(result.labels[0], [2, 2, 2, 2, 2, 1, 1, 1, 1, 1])


def test_frame_pixels_join_the_area_they_touch():
    border = rows(
        "##########",
        "#...##...#",
        "#...##...#",
        "#...##...#",
        "#...##...#",
        "##########",
    )
    result = label_areas(border, {"left": (1, 1), "right": (4, 8)})
    np.testing.assert_array_equal(result.labels, np.repeat([[1] * 5 + [2] * 5], 6, axis=0))


def test_unnamed_components_become_areas_in_scan_order():
    result = label_areas(THREE_ROOMS, {"a": (1, 1)})
    assert result.names == ("a",)
    # (label, row, col) of the pixel farthest inside each unnamed area (first in scan order
    # on ties): U1 is 2 px wide, so its first pixel; U2 is 3 px wide, so its middle column.
    assert result.unnamed == ((2, 0, 5), (3, 1, 10))
    np.testing.assert_array_equal(result.labels, np.repeat([[1] * 4 + [2] * 4 + [3] * 4], 4, axis=0))


def test_unnamed_component_below_merge_size_joins_its_nearest_neighbour():
    result = label_areas(THREE_ROOMS, {"a": (1, 1)}, merge_below_px=9)
    # U1 (8 px) is gone: cols 3-5 are nearer A, cols 6-8 nearer U2 (now label 2).
    assert result.unnamed == ((2, 1, 10),)
    np.testing.assert_array_equal(result.labels, np.repeat([[1] * 6 + [2] * 6], 4, axis=0))


def test_merge_size_is_exclusive():
    """A component of exactly merge_below_px pixels stays an area."""
    result = label_areas(THREE_ROOMS, {"a": (1, 1)}, merge_below_px=8)
    assert result.unnamed == ((2, 0, 5), (3, 1, 10))


def test_named_areas_are_never_merged_however_small():
    result = label_areas(THREE_ROOMS, {"a": (1, 1), "tiny": (3, 6)}, merge_below_px=100)
    assert result.names == ("a", "tiny")
    assert result.unnamed == ()
    np.testing.assert_array_equal(result.labels, np.repeat([[1] * 4 + [2] * 8], 4, axis=0))


def test_single_pixel_speck_merges_into_the_area_around_it():
    border = rows(
        ".......",
        ".#####.",
        ".##.##.",
        ".#####.",
        ".......",
    )
    kept = label_areas(border, {"sea": (0, 0)})
    assert kept.unnamed == ((2, 2, 3),)
    assert kept.labels[2, 3] == 2
    merged = label_areas(border, {"sea": (0, 0)}, merge_below_px=2)
    assert merged.unnamed == ()
    np.testing.assert_array_equal(merged.labels, np.ones((5, 7), dtype=np.int32))


def test_areas_are_4_connected():
    """Two interiors touching only at a corner are two areas."""
    border = rows(
        "..##",
        "..##",
        "##..",
        "##..",
    )
    result = label_areas(border, {"nw": (0, 0), "se": (3, 3)})
    assert result.names == ("nw", "se")
    assert set(np.unique(result.labels)) == {1, 2}


@pytest.mark.parametrize(
    ("seed", "message"),
    [
        ((4, 0), "seed lies outside the edge image (10 x 4 pixels); move it inside"),
        ((0, 10), "seed lies outside the edge image (10 x 4 pixels); move it inside"),
        ((-1, 0), "seed lies outside the edge image (10 x 4 pixels); move it inside"),
        ((1, 4), "seed lies on a border pixel; move it into the interior of the area"),
        ((2, 3), "seed lies in the same area as 'left'; an unbroken border must separate them"),
    ],
)
def test_bad_seed_names_the_area(seed, message):
    with pytest.raises(AreaProblem) as info:
        label_areas(TWO_ROOMS, {"left": (0, 0), "sky": seed})
    assert info.value.area == "sky"
    assert info.value.message == message
    assert str(info.value) == message


def test_a_non_mask_array_is_refused_naming_what_it_got():
    with pytest.raises(ValueError, match=r"got float64 with shape \(4, 10\)$"):
        label_areas(TWO_ROOMS.astype(np.float64), {})
    with pytest.raises(ValueError, match=r"got bool with shape \(40,\)$"):
        label_areas(TWO_ROOMS.ravel(), {})


def test_image_of_borders_only_is_an_input_error():
    with pytest.raises(DrawingProblem) as info:
        label_areas(np.ones((3, 3), dtype=bool), {})
    assert str(info.value) == "the edge image has no area interiors (every pixel is a border)"


def test_fill_borders_leaves_a_full_labelling_alone():
    full = labels("12", "21")
    assert fill_borders(full) is full
