"""Texture assignment by colouring the area adjacency graph."""

from __future__ import annotations

import itertools

from tactilemake.stages.texture_choice import choose_textures

PALETTE = ("dots", "lines_45", "grid", "basket", "waves", "lines_135", "solid")


def test_touching_areas_differ_and_few_textures_are_used():
    # A wheel: hub 1 touching a ring of 6; the ring alternates, the hub takes a third texture.
    ring = [(k, k + 1) for k in range(2, 7)] + [(7, 2)]
    edges = ring + [(1, k) for k in range(2, 8)]
    choice = choose_textures(7, edges, palette=PALETTE, max_textures=5)
    assert all(choice.textures[a - 1] != choice.textures[b - 1] for a, b in edges)
    assert len(set(choice.textures)) == 3
    assert choice.clashes == () and choice.extra == ()


def test_the_spec_s_choices_stay_and_clashes_are_reported():
    choice = choose_textures(
        3, [(1, 2), (2, 3)], given={1: "waves", 2: "waves"}, palette=PALETTE, max_textures=5
    )
    assert choice.textures[:2] == ("waves", "waves")
    assert choice.textures[2] != "waves"
    assert choice.clashes == ((1, 2),)


def test_a_graph_that_needs_more_than_the_limit_gets_extra_textures():
    edges = list(itertools.combinations(range(1, 7), 2))  # six areas all touching each other
    choice = choose_textures(6, edges, palette=PALETTE, max_textures=5)
    assert len(set(choice.textures)) == 6
    assert choice.extra == ("lines_135",)


def test_the_limit_counts_the_spec_s_textures():
    choice = choose_textures(4, [], given={1: "solid", 2: "waves"}, palette=PALETTE, max_textures=2)
    assert set(choice.textures) == {"solid", "waves"}
