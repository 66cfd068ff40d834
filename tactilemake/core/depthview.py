"""The depth view: an orthographic view of a part-segmented object, sampled on a grid.

Made by the ``view`` stage from a ``PartedObject``, read by the bas-relief stage (and by
whatever later draws the parts as seen). Sample ``(row, col)`` lies at image
``x = col * pixel_mm``, ``y = (rows - 1 - row) * pixel_mm``, as on a ``ReliefSurface``, so a
relief made from the view keeps its grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class DepthView(Artifact):
    """Height of the visible surface towards the viewer, and which part is seen, per sample."""

    name = "view"
    arrays = ("height_mm", "part")

    height_mm: np.ndarray  # (H, W) float32, >= 0, from the object's farthest point; 0 on the background
    part: np.ndarray  # (H, W) int16, index into ``names`` of the part seen, -1 on the background
    pixel_mm: float
    names: tuple[str, ...]  # the object's part names
    direction: tuple[float, float, float]  # where the camera looks, object coordinates (z up)
    right: tuple[float, float, float]  # the image's +x, object coordinates
    up: tuple[float, float, float]  # the image's +y
    depth_mm: float  # the object's extent along the view (the largest height possible)
    #: Image (x, y) of sample (rows - 1, 0), along ``right`` and ``up``, in object mm.
    origin_mm: tuple[float, float] = (0.0, 0.0)
    #: Coordinate along ``direction`` of the object's farthest point, where heights are 0.
    far_mm: float = 0.0

    def points_mm(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(n, 3) object coordinates, mm, of the surface seen at samples (rows[i], cols[i])."""
        r, c = np.asarray(rows), np.asarray(cols)
        n = self.height_mm.shape[0]
        x = self.origin_mm[0] + c * self.pixel_mm
        y = self.origin_mm[1] + (n - 1 - r) * self.pixel_mm
        along = self.far_mm - self.height_mm[r, c].astype(np.float64)
        return (
            x[:, None] * np.asarray(self.right)
            + y[:, None] * np.asarray(self.up)
            + along[:, None] * np.asarray(self.direction)
        )

    @property
    def covered(self) -> np.ndarray:
        """(H, W) bool: the object is seen there."""
        return np.asarray(self.part >= 0)

    def to_json(self) -> dict[str, Any]:
        return {
            "pixel_mm": self.pixel_mm,
            "names": list(self.names),
            "direction": list(self.direction),
            "right": list(self.right),
            "up": list(self.up),
            "depth_mm": self.depth_mm,
            "origin_mm": list(self.origin_mm),
            "far_mm": self.far_mm,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> DepthView:
        def vec(key: str) -> tuple[float, float, float]:
            x, y, z = (float(a) for a in data[key])
            return (x, y, z)

        return cls(
            np.asarray(arrays["height_mm"], dtype=np.float32),
            np.asarray(arrays["part"], dtype=np.int16),
            float(data["pixel_mm"]),
            tuple(data["names"]),
            vec("direction"),
            vec("right"),
            vec("up"),
            float(data["depth_mm"]),
            (float(data["origin_mm"][0]), float(data["origin_mm"][1])),
            float(data["far_mm"]),
        )
