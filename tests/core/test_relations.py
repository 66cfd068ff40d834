"""parse_relation: the compact depth strings of a spec."""

from __future__ import annotations

import pytest

from tactilemake.core.relations import Relation, parse_relation


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("dress > foot", (Relation("push", "dress", "foot", 1),)),
        ("dress >2 foot", (Relation("push", "dress", "foot", 2),)),
        ("dress >12 foot", (Relation("push", "dress", "foot", 12),)),
        ("eyes <1 face", (Relation("pull", "eyes", "face", 1),)),
        ("eyes < face", (Relation("pull", "eyes", "face", 1),)),
        ("arm = body", (Relation("same", "arm", "body", 0),)),
        ("a>b", (Relation("push", "a", "b", 1),)),
        ("a<3b", (Relation("pull", "a", "b", 3),)),
        ("  Sky_2 >3 _ground  ", (Relation("push", "Sky_2", "_ground", 3),)),
        (
            "c > b > a",
            (Relation("push", "c", "b", 1), Relation("push", "b", "a", 1)),
        ),
        (
            "a = b = c",
            (Relation("same", "a", "b", 0), Relation("same", "b", "c", 0)),
        ),
        (
            "hat >2 head = face <1 hair",
            (
                Relation("push", "hat", "head", 2),
                Relation("same", "head", "face", 0),
                Relation("pull", "face", "hair", 1),
            ),
        ),
    ],
)
def test_parse(text, expected):
    assert parse_relation(text) == expected


@pytest.mark.parametrize(
    ("relation", "text"),
    [
        (Relation("push", "a", "b", 1), "a > b"),
        (Relation("push", "a", "b", 2), "a >2 b"),
        (Relation("pull", "a", "b", 1), "a < b"),
        (Relation("pull", "a", "b", 3), "a <3 b"),
        (Relation("same", "a", "b", 0), "a = b"),
    ],
)
def test_str_reads_back(relation, text):
    assert str(relation) == text
    assert parse_relation(text) == (relation,)


HINT = "write 'a > b', 'a >2 b', 'a <1 b' or 'a = b'"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a >> b", f"cannot read 'a >> b'; {HINT} with area names on both sides"),
        ("a b", f"cannot read 'a b'; {HINT} with area names on both sides"),
        ("a >", f"cannot read 'a >'; {HINT} with area names on both sides"),
        ("> b", f"cannot read '> b'; {HINT} with area names on both sides"),
        ("a", f"cannot read 'a'; {HINT} with area names on both sides"),
        ("", f"cannot read ''; {HINT} with area names on both sides"),
        ("a > b c", f"cannot read 'a > b c'; {HINT} with area names on both sides"),
        ("a - b", f"cannot read 'a - b' at '- b'; {HINT}"),
        ("a >-1 b", f"cannot read 'a >-1 b' at '-1 b'; {HINT}"),
        ("a ≥ b", f"cannot read 'a ≥ b' at '≥ b'; {HINT}"),
        ("2a > b", f"cannot read '2a > b' at '2a > b'; {HINT}"),
        ("a >0 b", "depth difference in 'a >0 b' must be at least 1 layer; use '=' for same height"),
    ],
)
def test_malformed(text, message):
    with pytest.raises(ValueError) as info:
        parse_relation(text)
    assert str(info.value) == message


def test_not_a_string():
    with pytest.raises(ValueError) as info:
        parse_relation(3)  # type: ignore[arg-type]
    assert str(info.value) == "expected a relation such as 'dress > foot', got 3"
