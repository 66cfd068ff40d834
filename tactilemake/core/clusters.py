"""The clusters of a painting's automatic segmentation, before the spec's corrections.

Made by the ``clusters`` stage (Furferi et al. 2014, 3.1: watershed, small clusters merged) and
read by ``segment``, which applies the corrections and names the areas. A stage of its own, so
that editing a correction reruns only what follows the watershed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class Clusters(Artifact):
    """The label image L of a painting: cluster 1..n per pixel, (row, col) as the painting."""

    name = "clusters"
    arrays = ("labels",)

    labels: np.ndarray  # (H, W) int32, 1..count, numbered in raster order of first pixels
    beta_px: float  # radius of the disk of the opening and closing (eq. 1), pixels
    raw_count: int  # clusters of the watershed before the small ones were merged

    @property
    def count(self) -> int:
        return int(self.labels.max())

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.labels.shape[0]), int(self.labels.shape[1]))

    def to_json(self) -> dict[str, Any]:
        return {
            "shape": list(self.shape),
            "beta_px": self.beta_px,
            "raw_count": self.raw_count,
            "count": self.count,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> Clusters:
        return cls(
            np.asarray(arrays["labels"], dtype=np.int32), float(data["beta_px"]), int(data["raw_count"])
        )
