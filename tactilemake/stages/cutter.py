"""Milling tools as the CAM sees them: a solid of revolution given by its lower profile.

A tool stands on its tip; ``profile(r)`` is the height of its lower surface above the tip at
the distance ``r`` (mm) from its axis, for ``0 <= r <= radius_mm``; above and outside that
profile the tool is solid up to the shank (a cylinder of the tool's full radius).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SHAPES = ("ball", "flat", "tapered")


@dataclass(frozen=True)
class Tool:
    """One milling tool. Lengths in mm, feeds in mm/min.

    ``shape`` is ``ball`` (ball end: a hemisphere of ``diameter_mm``), ``flat`` (flat end) or
    ``tapered`` (tapered ball: a ball of ``tip_diameter_mm`` and a cone of half-angle
    ``taper_deg`` tangent to it, widening up to ``diameter_mm``).
    """

    name: str
    shape: str
    diameter_mm: float
    flute_mm: float  # cutting length: the deepest the tool may cut below the stock top
    stepover_mm: float  # distance between raster lines
    stepdown_mm: float  # depth of one roughing level
    feed_mm_min: float
    plunge_mm_min: float
    spindle_rpm: float
    tip_diameter_mm: float = 0.0  # tapered only
    taper_deg: float = 0.0  # tapered only: half-angle of the cone

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ValueError(f"tool shape {self.shape!r} is none of {', '.join(SHAPES)}")
        if self.shape == "tapered" and not (
            0 < self.tip_diameter_mm < self.diameter_mm and 0 < self.taper_deg < 90
        ):
            raise ValueError("a tapered tool needs 0 < tip_diameter_mm < diameter_mm and 0 < taper_deg < 90")

    @property
    def radius_mm(self) -> float:
        return self.diameter_mm / 2

    @property
    def ball_mm(self) -> float:
        """Radius of the tool's ball tip (0 for a flat end)."""
        if self.shape == "ball":
            return self.radius_mm
        if self.shape == "tapered":
            return self.tip_diameter_mm / 2
        return 0.0

    @property
    def sphere_mm(self) -> float:
        """Radius within which the lower surface is the tip ball (the rest is cone or flat)."""
        if self.shape == "ball":
            return self.radius_mm
        if self.shape == "tapered":
            return self.ball_mm * math.cos(math.radians(self.taper_deg))
        return 0.0

    def profile(self, r: np.ndarray | float) -> np.ndarray:
        """Height of the lower surface above the tip at distance ``r`` from the axis (mm)."""
        r = np.minimum(np.asarray(r, dtype=float), self.radius_mm)
        if self.shape == "flat":
            return np.zeros_like(r)
        rb = self.ball_mm
        ball = rb - np.sqrt(np.maximum(rb * rb - np.minimum(r, rb) ** 2, 0.0))
        if self.shape == "ball":
            return ball
        rt = self.sphere_mm
        ht = rb - math.sqrt(rb * rb - rt * rt)
        cone = ht + (r - rt) / math.tan(math.radians(self.taper_deg))
        return np.where(r <= rt, ball, cone)

    def widened(self, by_mm: float) -> Tool:
        """The same tool with a radius larger by ``by_mm`` (a flat end; for a stock allowance)."""
        if self.shape != "flat":
            raise ValueError("only a flat end mill is widened")
        return Tool(**{**self.__dict__, "diameter_mm": self.diameter_mm + 2 * by_mm})
