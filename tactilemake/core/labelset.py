"""The labels of an exhibit: each named area's or part's text and its braille, as one artifact.

Made by the ``labels`` stage from the spec (``label:`` on areas and CAD parts, the top-level
``labels:`` table, ``language``) and the recipe (``show``, ``table``); read by the stages that
place labels in their medium (pages, reliefs, laser tags).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from tactilemake.core.artifact import Artifact

#: What a label shows: braille for the finger, print for a sighted helper, or both.
Show = Literal["print", "braille", "both"]


@dataclass(frozen=True)
class LabelText:
    """One label: the area or part it names, its print text and its braille cells."""

    name: str
    text: str
    braille: str  # Unicode braille (U+2800..U+28FF), U+2800 between words


@dataclass(frozen=True, eq=False)
class LabelSet(Artifact):
    """Every label of a spec, sorted by name, and how they are shown."""

    name = "labels"

    labels: tuple[LabelText, ...]
    show: Show
    table: str  # the braille table: "ueb-grade1" (built in) or a liblouis table
    language: str

    @property
    def braille(self) -> bool:
        return self.show in ("braille", "both")

    @property
    def print(self) -> bool:
        return self.show in ("print", "both")

    def get(self, name: str) -> LabelText | None:
        return next((label for label in self.labels if label.name == name), None)

    def to_json(self) -> dict[str, Any]:
        return {
            "labels": [[lb.name, lb.text, lb.braille] for lb in self.labels],
            "show": self.show,
            "table": self.table,
            "language": self.language,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> LabelSet:
        return cls(
            tuple(LabelText(str(n), str(t), str(b)) for n, t, b in data["labels"]),
            data["show"],
            str(data["table"]),
            str(data["language"]),
        )
