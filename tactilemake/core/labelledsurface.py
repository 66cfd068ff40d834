"""A relief surface with braille labels on it, and a record of where each label went.

``braille-relief`` makes it; it is a :class:`~tactilemake.core.surface.ReliefSurface` (same
files, same grid), so ``mesh``, ``shade`` and ``cam`` read it as the surface, and ``key-plate``
reads the record to put the keyed labels on a plate of their own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from tactilemake.core.surface import ReliefSurface

#: inline: the label's braille sits in its area; key: a short key sits on the relief (in the area,
#: or beside it with a lead line) and the label on the key plate; plate: on the key plate only.
Where = Literal["inline", "key", "plate"]


@dataclass(frozen=True)
class ReliefLabel:
    """Where one label went. Lengths in picture mm, x right, y down from the grid's first row."""

    name: str  # the area or part
    text: str  # the label in print
    full: tuple[str, ...]  # the label's braille lines
    where: Where
    key: str = ""  # the key in print ("a"), "" when inline or on the plate only
    key_braille: str = ""  # the key's braille cells, as drawn on the relief
    at_mm: tuple[float, float] = (0.0, 0.0)  # top-left of the block on the relief
    size_mm: tuple[float, float] = (0.0, 0.0)
    lead_mm: tuple[tuple[float, float], ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "text": self.text,
            "full": list(self.full),
            "where": self.where,
            "key": self.key,
            "key_braille": self.key_braille,
            "at_mm": list(self.at_mm),
            "size_mm": list(self.size_mm),
            "lead_mm": [list(point) for point in self.lead_mm],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> ReliefLabel:
        return cls(
            data["name"],
            data["text"],
            tuple(data["full"]),
            data["where"],
            data["key"],
            data["key_braille"],
            (float(data["at_mm"][0]), float(data["at_mm"][1])),
            (float(data["size_mm"][0]), float(data["size_mm"][1])),
            tuple((float(x), float(y)) for x, y in data["lead_mm"]),
        )


@dataclass(frozen=True, eq=False)
class LabelledSurface(ReliefSurface):
    """The relief surface with its labels rendered, and where each label went."""

    labels: tuple[ReliefLabel, ...] = ()
    show: str = "both"  # the LabelSet's: "print", "braille" or "both"

    def count(self, where: Where) -> int:
        return sum(1 for label in self.labels if label.where == where)

    def to_json(self) -> dict[str, Any]:
        return {
            **super().to_json(),
            "show": self.show,
            "labels": [label.to_json() for label in self.labels],
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> LabelledSurface:
        return cls(
            np.asarray(arrays["z_mm"], dtype=np.float32),
            float(data["pixel_mm"]),
            float(data["base_mm"]),
            tuple(ReliefLabel.from_json(d) for d in data["labels"]),
            str(data["show"]),
        )
