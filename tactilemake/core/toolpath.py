"""The toolpaths artifact: the moves of every pass of a CNC job, with its tools and stock."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifact import Artifact


@dataclass(frozen=True, eq=False)
class Toolpaths(Artifact):
    """Passes in machining order. Point ``i`` of pass ``k`` is ``points[starts[k] + i]``: (x, y,
    z) mm in the frame of :class:`~tactilemake.core.surface.ReliefSurface` (``z`` is the tip
    height above the bed), reached by a rapid (0), a feed move (1) or a plunge (2), ``moves``."""

    name = "toolpaths"
    arrays = ("points", "moves", "starts", "clear")

    points: np.ndarray  # (N, 3) float64 mm, whole micrometres
    moves: np.ndarray  # (N,) uint8
    starts: np.ndarray  # (passes + 1,) int64
    #: (tools, 3, H, W) float32: per tool of ``clear_tools``, the lowest its tip may go over each
    #: sample, and on the move from each sample to the next along x and along y (last column,
    #: last row: none); -inf where no pass of the tool runs that way.
    clear: np.ndarray
    clear_tools: tuple[str, ...]
    passes: tuple[dict[str, Any], ...]  # {"name", "tool": {field: value}, "minutes"}
    stock_mm: tuple[float, float, float]  # x, y extent and height of the block (z 0 is the bed)
    safe_z_mm: float  # rapids above the stock happen at this height

    def pass_points(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = int(self.starts[k]), int(self.starts[k + 1])
        return self.points[lo:hi], self.moves[lo:hi]

    def to_json(self) -> dict[str, Any]:
        return {
            "passes": list(self.passes),
            "clear_tools": list(self.clear_tools),
            "stock_mm": list(self.stock_mm),
            "safe_z_mm": self.safe_z_mm,
        }

    @classmethod
    def from_json(cls, data: dict[str, Any], arrays: dict[str, Any]) -> Toolpaths:
        return cls(
            np.asarray(arrays["points"], dtype=np.float64),
            np.asarray(arrays["moves"], dtype=np.uint8),
            np.asarray(arrays["starts"], dtype=np.int64),
            np.asarray(arrays["clear"], dtype=np.float32),
            tuple(data["clear_tools"]),
            tuple(data["passes"]),
            tuple(float(v) for v in data["stock_mm"]),  # type: ignore[arg-type]
            float(data["safe_z_mm"]),
        )
