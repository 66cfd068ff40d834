"""Mesh helpers of the parts stage: weld, closedness, volume, up axes and the spec's part map."""

import numpy as np
import pytest

from tactilemake.core.errors import DrawingProblem
from tactilemake.stages.meshes import is_closed, map_parts, signed_volume, up_rotation, weld

# A unit cube as 12 triangles, outward, each with its own three corners (as STL stores it).
CUBE_FACES = [
    [0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
    [1, 2, 6], [1, 6, 5], [2, 3, 7], [2, 7, 6], [3, 0, 4], [3, 4, 7],
]  # fmt: skip
CUBE_CORNERS = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], float
)


def soup():
    v = CUBE_CORNERS[np.array(CUBE_FACES).ravel()]
    return v, np.arange(36).reshape(12, 3)


def test_weld_joins_a_triangle_soup_into_a_closed_cube():
    v, f = soup()
    assert not is_closed(f)
    wv, wf = weld(v, f)
    assert len(wv) == 8 and len(wf) == 12
    assert is_closed(wf)
    assert signed_volume(wv, wf) == pytest.approx(1.0)
    # First occurrence order: the first triangle's corners come first.
    np.testing.assert_array_equal(wv[:3], CUBE_CORNERS[[0, 2, 1]])


def test_open_or_flipped_surfaces_are_not_closed():
    f = np.array(CUBE_FACES)
    assert not is_closed(f[:-1])  # a hole
    flipped = f.copy()
    flipped[0] = flipped[0][::-1]
    assert not is_closed(flipped)  # one face turned the wrong way
    assert signed_volume(CUBE_CORNERS, f[:, ::-1]) == pytest.approx(-1.0)


def test_weld_drops_faces_that_collapse():
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1e-9, 0], [0, 1, 0]], float)
    wv, wf = weld(v, np.array([[0, 1, 2], [0, 1, 3]]), tolerance_mm=1e-6)
    assert wf.tolist() == [[0, 1, 2]] and len(wv) == 3


@pytest.mark.parametrize("up", ["x", "y", "z", "-x", "-y", "-z"])
def test_up_rotation_is_proper_and_takes_up_to_z(up):
    axis = np.zeros(3)
    axis["xyz".index(up[-1])] = -1.0 if up.startswith("-") else 1.0
    rot = up_rotation(up)
    np.testing.assert_allclose(rot @ axis, [0, 0, 1])
    assert np.linalg.det(rot) == pytest.approx(1.0)


def test_gltf_front_faces_minus_y():
    np.testing.assert_allclose(up_rotation("y") @ [0, 0, 1], [0, -1, 0])


NAMES = ["node_0", "seat_a", "seat_b", "label", "leg"]
GROUPS = [(), ("chair",), ("chair",), (), ("chair", "legs")]


def test_merge_rename_drop():
    got = map_parts(
        NAMES, GROUPS, {"seat": ["seat_a", "seat_b"], "base": ["node_0"], "drop": ["label"]}, source="c.glb"
    )
    assert got == [("base", [0]), ("seat", [1, 2]), ("leg", [4])]


def test_groups_select_every_part_under_them():
    assert map_parts(NAMES, GROUPS, {"chair": ["chair"]}, source="c.glb") == [
        ("node_0", [0]),
        ("chair", [1, 2, 4]),
        ("label", [3]),
    ]


def test_unknown_selector_lists_parts_and_groups():
    with pytest.raises(DrawingProblem) as err:
        map_parts(NAMES, GROUPS, {"seat": ["seat_c"]}, source="c.glb")
    assert err.value.message == (
        "parts.seat: c.glb has no part 'seat_c' "
        "(parts: node_0, seat_a, seat_b, label, leg; groups: chair, legs)"
    )


def test_a_part_goes_to_one_place():
    with pytest.raises(DrawingProblem) as err:
        map_parts(NAMES, GROUPS, {"drop": ["leg"], "chair": ["chair"]}, source="c.glb")
    assert (
        err.value.message
        == "parts.chair: part 'leg' is taken by parts.drop already; a part goes to one place"
    )


def test_new_name_must_not_clash_with_a_kept_part():
    with pytest.raises(DrawingProblem) as err:
        map_parts(NAMES, GROUPS, {"label": ["leg"]}, source="c.glb")
    assert err.value.message == "parts.label: c.glb has a part called 'label' already; choose another name"


def test_dropping_everything_is_refused():
    with pytest.raises(DrawingProblem) as err:
        map_parts(["a"], [()], {"drop": ["a"]}, source="a.stl")
    assert err.value.message == "parts: every part of a.stl is dropped; keep at least one"
