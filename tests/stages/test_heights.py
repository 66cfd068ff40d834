"""solve_heights: Reichinger et al. 2011, section 4.2.

h_i = max(floor_i, max_{push j}(h_j + d), min_{pull j}(h_j - d)); same-height relations merge.
"""

from __future__ import annotations

import pytest

from tactilemake.core.relations import parse_relation
from tactilemake.stages.heights import DepthCycleError, solve_heights


def solve(names: str, *relations: str, floors=None) -> dict[str, int]:
    return solve_heights(
        names.split(), [r for text in relations for r in parse_relation(text)], floors=floors
    )


def test_no_relations_puts_everything_on_layer_0():
    assert solve("a b c") == {"a": 0, "b": 0, "c": 0}


def test_push_up():
    assert solve("floor foot dress", "foot > floor", "dress >2 foot") == {"floor": 0, "foot": 1, "dress": 3}


def test_push_ups_take_the_largest():
    assert solve("a b c", "b >3 a", "c > a", "c > b") == {"a": 0, "b": 3, "c": 4}


def test_result_follows_the_order_of_names_not_the_solve_order():
    assert list(solve("top mid low", "top > mid", "mid > low")) == ["top", "mid", "low"]
    assert solve("top mid low", "top > mid", "mid > low") == {"top": 2, "mid": 1, "low": 0}


def test_pull_up_places_an_area_below_another():
    assert solve("floor face eyes", "face >3 floor", "eyes <1 face") == {"floor": 0, "face": 3, "eyes": 2}


def test_pull_ups_take_the_smallest():
    heights = solve("floor face hat eyes", "face >3 floor", "hat >5 floor", "eyes <1 face", "eyes <1 hat")
    assert heights == {"floor": 0, "face": 3, "hat": 5, "eyes": 2}


def test_push_that_asks_for_more_beats_a_pull():
    # pull alone: 3 - 1 = 2; push alone: 0 + 4 = 4; max(4, 2) = 4.
    heights = solve("floor face eyes", "face >3 floor", "eyes <1 face", "eyes >4 floor")
    assert heights == {"floor": 0, "face": 3, "eyes": 4}


def test_pull_that_asks_for_more_beats_a_push():
    # push alone: 0 + 1 = 1; pull alone: 3 - 1 = 2; max(1, 2) = 2.
    heights = solve("floor face eyes", "face >3 floor", "eyes <1 face", "eyes > floor")
    assert heights == {"floor": 0, "face": 3, "eyes": 2}


def test_pull_never_goes_below_the_floor():
    assert solve("floor face eyes", "face >2 floor", "eyes <5 face") == {"floor": 0, "face": 2, "eyes": 0}


def test_floors_raise_areas_and_what_rests_on_them():
    heights = solve("sky hill tree", "tree > hill", floors={"hill": 2, "sky": 1})
    assert heights == {"sky": 1, "hill": 2, "tree": 3}


def test_a_floor_above_the_pull_wins():
    heights = solve("face eyes", "eyes <1 face", floors={"face": 2, "eyes": 2})
    assert heights == {"face": 2, "eyes": 2}


def test_same_height_merges_areas():
    heights = solve("floor arm body hand", "arm = body", "body >2 floor", "hand > arm")
    assert heights == {"floor": 0, "arm": 2, "body": 2, "hand": 3}


def test_same_height_chain_and_merged_floor():
    heights = solve("a b c d", "a = b = c", "d > c", floors={"b": 3})
    assert heights == {"a": 3, "b": 3, "c": 3, "d": 4}


def test_push_into_any_member_lifts_the_whole_merged_node():
    heights = solve("floor arm body", "arm = body", "arm >2 floor", "body > floor")
    assert heights == {"floor": 0, "arm": 2, "body": 2}


def test_two_area_cycle():
    with pytest.raises(DepthCycleError) as info:
        solve("a b c", "a > b", "b > a", "c > a")
    assert str(info.value) == "depth relations form a cycle through a, b"
    assert info.value.cycles == [("a", "b")]
    assert info.value.components == [("a", "b")]


def test_three_area_cycle_named_in_placement_order():
    """Each area is followed by the one it was placed against: a > b, b > c, c > a."""
    with pytest.raises(DepthCycleError) as info:
        solve("z a b c", "a > b", "b > c", "c <1 a")
    assert str(info.value) == "depth relations form a cycle through a, b, c"
    assert info.value.cycles == [("a", "b", "c")]


def test_cycle_through_a_merged_node_names_every_area_in_it():
    with pytest.raises(DepthCycleError) as info:
        solve("a b c", "a = b", "b > c", "c > a")
    assert info.value.cycles == [("a", "b", "c")]
    assert info.value.components == [("a", "b", "c")]


def test_two_cycles_are_both_reported():
    with pytest.raises(DepthCycleError) as info:
        solve("a b c d e", "a > b", "b > a", "d > c", "c > d", "e > a")
    assert info.value.cycles == [("a", "b"), ("c", "d")]
    assert str(info.value) == "depth relations form a cycle through a, b; c, d"


def test_component_larger_than_its_first_cycle():
    with pytest.raises(DepthCycleError) as info:
        solve("a b c", "a > b", "b > a", "b > c", "c > b")
    assert info.value.components == [("a", "b", "c")]
    assert len(info.value.cycles) == 1
    assert set(info.value.cycles[0]) < {"a", "b", "c"}


def test_unknown_area():
    with pytest.raises(ValueError) as info:
        solve("a b", "a > zz")
    assert str(info.value) == "relation 'a > zz' names unknown area 'zz'"
