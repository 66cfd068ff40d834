"""The relief height field of a textured relief (Reichinger et al. 2011, section 5): the solved
layers of a depth diagram, thinned toward the back, in millimetres above the base, with the
correction layers mixed in; the texture stage adds the painting's texture on top of it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class ReliefHeights(Artifact):
    """Height of the relief above its base, mm, on the areas' pixel grid (row 0 at the top of
    the picture, as in the edge drawing)."""

    name = "heightfield"
    arrays = ("height_mm",)

    height_mm: np.ndarray  # (H, W) float32, >= 0
    pixel_mm: float  # grid spacing
    base_mm: float  # thickness of the flat base under the relief
    layer_mm: float  # mean thickness of one layer (relief_mm / highest layer): sets sigma_r

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.height_mm.shape[0]), int(self.height_mm.shape[1]))

    def to_json(self) -> dict[str, Any]:
        return {
            "pixel_mm": self.pixel_mm,
            "base_mm": self.base_mm,
            "layer_mm": self.layer_mm,
            "max_mm": float(self.height_mm.max()),
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> ReliefHeights:
        return cls(
            np.asarray(arrays["height_mm"], dtype=np.float32),
            float(data["pixel_mm"]),
            float(data["base_mm"]),
            float(data["layer_mm"]),
        )
