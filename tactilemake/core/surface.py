"""The relief surface: a height field in millimetres that meshers and CAM read.

Every output kind that ends in a solid (textured relief, tactile outline, texturised pattern,
flat layered bas-relief, CAD bas-relief) makes one :class:`ReliefSurface`; the ``mesh`` stage
turns it into STL/3MF and the ``cam`` stage into G-code, whatever made it.

Coordinates: sample ``(row, col)`` lies at ``x = col * pixel_mm``,
``y = (rows - 1 - row) * pixel_mm`` (row 0 is the far edge, y points away from the viewer as
on a machine bed), ``z = z_mm[row, col]`` above the bed. The solid is the region under the
bilinear surface through the samples, over ``[0, (cols - 1) * pixel_mm] x
[0, (rows - 1) * pixel_mm]``, down to ``z = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class ReliefSurface(Artifact):
    """Height of the top surface above the bed, mm, on a regular grid."""

    name = "surface"
    arrays = ("z_mm",)

    z_mm: np.ndarray  # (H, W) float32, every value >= base_mm > 0
    pixel_mm: float  # grid spacing
    base_mm: float  # thickness of the flat base under the relief (the lowest the surface goes)

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.z_mm.shape[0]), int(self.z_mm.shape[1]))

    @property
    def size_mm(self) -> tuple[float, float]:
        """(x, y) extent of the solid."""
        rows, cols = self.shape
        return ((cols - 1) * self.pixel_mm, (rows - 1) * self.pixel_mm)

    def to_json(self) -> dict[str, Any]:
        return {
            "pixel_mm": self.pixel_mm,
            "base_mm": self.base_mm,
            "max_mm": float(self.z_mm.max()),
            "min_mm": float(self.z_mm.min()),
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> ReliefSurface:
        return cls(
            np.asarray(arrays["z_mm"], dtype=np.float32), float(data["pixel_mm"]), float(data["base_mm"])
        )
