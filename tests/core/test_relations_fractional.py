"""Fractional depth steps (``dress >0.5 foot``), for textured reliefs (Reichinger et al. 2011, 5)."""

from __future__ import annotations

import pytest

from tactilemake.core.relations import Relation, parse_relation
from tactilemake.stages.heights import solve_heights


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("dress >0.5 foot", Relation("push", "dress", "foot", 0.5)),
        ("dress >.25 foot", Relation("push", "dress", "foot", 0.25)),
        ("eyes <1.5 face", Relation("pull", "eyes", "face", 1.5)),
        ("a>2.75b", Relation("push", "a", "b", 2.75)),
    ],
)
def test_a_fractional_step_parses_as_a_float(text, expected):
    (rel,) = parse_relation(text)
    assert rel == expected
    assert isinstance(rel.d, float)
    assert not rel.whole


def test_a_whole_step_written_with_a_decimal_point_is_a_whole_step():
    (rel,) = parse_relation("a >2.0 b")
    assert rel == Relation("push", "a", "b", 2)
    assert isinstance(rel.d, int)
    assert rel.whole
    assert str(rel) == "a >2 b"


def test_str_of_a_fractional_step_reads_back():
    rel = Relation("pull", "a", "b", 0.5)
    assert str(rel) == "a <0.5 b"
    assert parse_relation(str(rel)) == (rel,)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a >0.0 b", "depth difference in 'a >0.0 b' must be more than 0 layers; use '=' for same height"),
        ("a >0 b", "depth difference in 'a >0 b' must be at least 1 layer; use '=' for same height"),
        ("a >2. b", "cannot read 'a >2. b' at '. b'; write 'a > b', 'a >2 b', 'a <1 b' or 'a = b'"),
    ],
)
def test_zero_and_malformed_steps(text, message):
    with pytest.raises(ValueError) as info:
        parse_relation(text)
    assert str(info.value) == message


def test_solve_with_fractional_steps():
    relations = [
        r for t in ("foot >0.5 floor", "dress >0.25 foot", "eyes <0.75 dress") for r in parse_relation(t)
    ]
    solved = solve_heights(["floor", "foot", "dress", "eyes"], relations)
    assert solved == {"floor": 0, "foot": 0.5, "dress": 0.75, "eyes": 0.0}


def test_whole_steps_stay_ints():
    solved = solve_heights(["a", "b"], parse_relation("b >2 a"))
    assert solved == {"a": 0, "b": 2}
    assert all(isinstance(v, int) for v in solved.values())
