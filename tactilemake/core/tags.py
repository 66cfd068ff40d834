"""Braille label tags of a laser-cut layered depth diagram: small plates glued on the top pieces.

Made by the ``label-tags`` stage, read by its writers and by ``drc-laser``. Each labelled area
gets a tag: its braille label when that fits on the top piece over the area with the clearance,
otherwise a key (a letter) whose full text is on the key plate. Picture mm, x right, y down.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True)
class Tag:
    """One tag: a plate of ``size_mm`` with the braille ``lines``, glued at ``at_mm`` (top-left)
    on piece ``piece`` ("" when even its key found no room there: it then lies beside the
    diagram, its key on the key plate)."""

    name: str  # the area it labels
    text: str  # the label's print text
    key: str  # "" inline; else the print key ("a", "b", ...) whose full text is on the key plate
    lines: tuple[str, ...]  # braille lines on the tag (the label's own, or its key's)
    full: tuple[str, ...]  # the label's own braille lines, for the key plate
    piece: str
    at_mm: tuple[float, float]
    size_mm: tuple[float, float]

    @property
    def inline(self) -> bool:
        return not self.key


@dataclass(frozen=True, eq=False)
class TagSet(Artifact):
    """Every tag, the key plate's lines, and the braille and plate numbers they were made with."""

    name = "tags"

    tags: tuple[Tag, ...]  # in placing order: larger areas first
    #: The key plate: one block per keyed label, "key, blank cell, text", lines of braille.
    key_lines: tuple[str, ...]
    width_mm: float  # the picture
    height_mm: float
    pad_mm: float  # plate edge to the braille block's box
    corner_mm: float  # corner radius of a plate
    plate_mm: float  # thickness of a printed plate
    dot_base_mm: float = 1.44
    dot_height_mm: float = 0.48
    dot_pitch_mm: float = 2.5
    cell_pitch_mm: float = 6.2
    line_pitch_mm: float = 10.0

    @property
    def inline(self) -> list[Tag]:
        return [t for t in self.tags if t.inline]

    @property
    def keyed(self) -> list[Tag]:
        return [t for t in self.tags if not t.inline]

    def to_json(self) -> dict[str, Any]:
        return {
            "width_mm": self.width_mm,
            "height_mm": self.height_mm,
            "pad_mm": self.pad_mm,
            "corner_mm": self.corner_mm,
            "plate_mm": self.plate_mm,
            "cells": [
                self.dot_base_mm,
                self.dot_height_mm,
                self.dot_pitch_mm,
                self.cell_pitch_mm,
                self.line_pitch_mm,
            ],
            "key_lines": list(self.key_lines),
            "tags": [
                {
                    "name": t.name,
                    "text": t.text,
                    "key": t.key,
                    "lines": list(t.lines),
                    "full": list(t.full),
                    "piece": t.piece,
                    "at_mm": [round(t.at_mm[0], 3), round(t.at_mm[1], 3)],
                    "size_mm": [round(t.size_mm[0], 3), round(t.size_mm[1], 3)],
                }
                for t in self.tags
            ],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> TagSet:
        tags = tuple(
            Tag(
                d["name"],
                d["text"],
                d["key"],
                tuple(d["lines"]),
                tuple(d["full"]),
                d["piece"],
                (float(d["at_mm"][0]), float(d["at_mm"][1])),
                (float(d["size_mm"][0]), float(d["size_mm"][1])),
            )
            for d in data["tags"]
        )
        base, height, dot, cell, line = (float(v) for v in data["cells"])
        return cls(
            tags,
            tuple(data["key_lines"]),
            float(data["width_mm"]),
            float(data["height_mm"]),
            float(data["pad_mm"]),
            float(data["corner_mm"]),
            float(data["plate_mm"]),
            base,
            height,
            dot,
            cell,
            line,
        )
