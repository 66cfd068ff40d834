"""Labels of a spec's areas and parts, translated to braille (stand-in for the lead's "labels core";
main's version replaces this file at the merge)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True)
class LabelText:
    name: str
    text: str
    braille: str


@dataclass(frozen=True, eq=False)
class LabelSet(Artifact):
    name = "labels"

    labels: tuple[LabelText, ...]
    show: str = "both"
    table: str = "ueb-grade1"
    language: str = "en"

    def get(self, name: str) -> LabelText | None:
        return next((t for t in self.labels if t.name == name), None)

    def to_json(self) -> dict[str, Any]:
        return {
            "labels": [[t.name, t.text, t.braille] for t in self.labels],
            "show": self.show,
            "table": self.table,
            "language": self.language,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> LabelSet:
        return cls(
            tuple(LabelText(*t) for t in data["labels"]), data["show"], data["table"], data["language"]
        )
