"""Depth relations: the compact strings of a spec's ``depth`` list.

    "dress > foot"    push-up: dress at least 1 layer above foot
    "dress >2 foot"   push-up: dress at least 2 layers above foot
    "eyes <1 face"    pull-up: eyes 1 layer below face (unless a push-up asks for more)
    "arm = body"      same height
    "dress >0.5 foot" a fractional step: half a layer (textured reliefs; a layered depth
                      diagram stacks whole sheets and refuses it, see tasks/layers.py)

A chain such as ``"a = b = c"`` or ``"c > b > a"`` stands for its consecutive pairs.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Literal

NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_TOKEN = re.compile(rf"\s*(?:(?P<name>{NAME})|(?P<op>[<>])(?P<d>\d+(?:\.\d+)?|\.\d+)?|(?P<eq>=))\s*")

Kind = Literal["push", "pull", "same"]


@dataclass(frozen=True)
class Relation:
    """``target`` relative to ``source``: push (>= source + d), pull (source - d) or same.

    ``d`` is an int when written as a whole number (``>2``, ``>2.0``), a float otherwise.
    """

    kind: Kind
    target: str
    source: str
    d: int | float

    @property
    def whole(self) -> bool:
        return isinstance(self.d, int)

    def __str__(self) -> str:
        op = {"push": ">", "pull": "<", "same": "="}[self.kind]
        d = "" if self.kind == "same" or self.d == 1 else str(self.d)
        return f"{self.target} {op}{d} {self.source}"


@dataclass(frozen=True)
class DepthEntry:
    """One entry of a spec's ``depth`` list as written, and the relations it stands for."""

    text: str
    relations: tuple[Relation, ...]

    @classmethod
    def parse(cls, text: str) -> DepthEntry:
        return cls(text, parse_relation(text))


def parse_relation(text: str) -> tuple[Relation, ...]:
    """Parse one ``depth`` entry; raises ValueError with a message for the user."""
    if not isinstance(text, str):
        raise ValueError(f"expected a relation such as 'dress > foot', got {text!r}")
    tokens: list[tuple[str, str | None]] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if not match or match.end() == pos:
            raise ValueError(
                f"cannot read {text!r} at {text[pos:]!r}; write 'a > b', 'a >2 b', 'a <1 b' or 'a = b'"
            )
        if match["name"]:
            tokens.append(("name", match["name"]))
        elif match["eq"]:
            tokens.append(("=", None))
        else:
            tokens.append((match["op"], match["d"]))
        pos = match.end()
    kinds = [t[0] for t in tokens]
    well_formed = (
        len(tokens) >= 3
        and len(tokens) % 2 == 1
        and all(k == "name" for k in kinds[::2])
        and all(k != "name" for k in kinds[1::2])
    )
    if not well_formed:
        raise ValueError(
            f"cannot read {text!r}; write 'a > b', 'a >2 b', 'a <1 b' or 'a = b' "
            "with area names on both sides"
        )
    relations = []
    for i in range(1, len(tokens), 2):
        target, (op, d) = tokens[i - 1][1], tokens[i]
        source = tokens[i + 1][1]
        assert target is not None and source is not None
        if op == "=":
            relations.append(Relation("same", target, source, 0))
            continue
        depth = 1 if d is None else _step(d)
        if depth == 0:
            least = "more than 0 layers" if "." in (d or "") else "at least 1 layer"
            raise ValueError(f"depth difference in {text!r} must be {least}; use '=' for same height")
        relations.append(Relation("push" if op == ">" else "pull", target, source, depth))
    return tuple(relations)


def _step(text: str) -> int | float:
    """A written step: whole numbers (``2``, ``2.0``) as int, so whole-layer specs stay exact."""
    value = float(text)
    return int(value) if value.is_integer() else value
