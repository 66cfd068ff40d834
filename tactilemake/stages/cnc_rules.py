"""Design rules of a CNC job: where the finishing tools cannot reach the target surface, and
cuts deeper than a tool's flutes.

Heights and places as in :class:`~tactilemake.core.toolpath.Toolpaths` (the frame of
:class:`~tactilemake.core.surface.ReliefSurface`, y away from the viewer) on input; every place
returned is in the picture frame: (x, y) mm, x right, y down from the top-left sample (row 0),
so sample ``(row, col)`` lies at ``(col * pixel_mm, row * pixel_mm)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tactilemake.stages.cutter import Tool


@dataclass(frozen=True)
class Residue:
    """A connected region where the tools leave material above the target."""

    at_mm: tuple[float, float]  # the region's sample nearest its centroid, picture frame
    area_mm2: float
    depth_mm: float  # most material left above the target in it


def reach(clear: np.ndarray, pixel_mm: float, tool: Tool) -> np.ndarray:
    """(H, W) float64: the lowest the tool's lower surface comes over each sample, with its tip
    at ``clear`` ((H, W) mm; -inf where the tool never goes) at every sample it goes to: the
    grey erosion of ``clear`` by the tool's profile (+inf where the tool never comes near).

    A sample stands for the square of ``pixel_mm`` around it, so tool axes up to one sample
    beyond the tool's radius still reach it, at the height of the profile's rim: at the foot of
    a vertical wall a ball of radius R then leaves R, its fillet, and not the wall's height, as
    a tool confined to the grid's axes would."""
    cl = np.asarray(clear, dtype=np.float64)
    if cl.ndim != 2:
        raise ValueError(f"clear must be (H, W), got shape {cl.shape}")
    if not pixel_mm > 0:
        raise ValueError(f"pixel_mm must be > 0, got {pixel_mm}")
    rows, cols = cl.shape
    reach_mm = tool.radius_mm + pixel_mm
    k = math.floor(reach_mm / pixel_mm + 1e-9)
    pad = np.full((rows + 2 * k, cols + 2 * k), np.inf)
    pad[k : k + rows, k : k + cols] = np.where(np.isfinite(cl), cl, np.inf)
    out = np.full(cl.shape, np.inf)
    dr, dc = np.mgrid[-k : k + 1, -k : k + 1]
    r_mm = np.hypot(dr, dc) * pixel_mm
    inside = r_mm <= reach_mm + 1e-9
    lift = tool.profile(r_mm)
    for i, j, h in zip(dr[inside], dc[inside], lift[inside], strict=True):
        window = pad[k + i : k + i + rows, k + j : k + j + cols]
        np.minimum(out, window + h, out=out)
    return out


def residues(
    target: np.ndarray, carved: np.ndarray, pixel_mm: float, *, tolerance_mm: float, min_area_mm2: float
) -> tuple[list[Residue], np.ndarray]:
    """The regions where ``carved`` lies more than ``tolerance_mm`` above ``target`` (both (H, W)
    mm), each at least ``min_area_mm2``, deepest first; and the residual ``carved - target``."""
    from scipy import ndimage

    z = np.asarray(target, dtype=np.float64)
    left = np.asarray(carved, dtype=np.float64) - z
    high = left > tolerance_mm
    labels, n = ndimage.label(high, structure=np.ones((3, 3)))
    if n == 0:
        return [], left
    index = np.arange(1, n + 1)
    area = np.bincount(labels.ravel(), minlength=n + 1)[1:] * pixel_mm**2
    big = area >= min_area_mm2
    index, area = index[big], area[big]
    if len(index) == 0:
        return [], left
    depth = np.asarray(ndimage.maximum(left, labels, index))
    rr, cc = np.nonzero(np.isin(labels, index))
    order = np.searchsorted(index, labels[rr, cc])
    count = np.bincount(order, minlength=len(index)).astype(float)
    mr = np.bincount(order, rr, minlength=len(index)) / count
    mc = np.bincount(order, cc, minlength=len(index)) / count
    d = (rr - mr[order]) ** 2 + (cc - mc[order]) ** 2
    pick = np.lexsort((cc, rr, d, order))
    first = pick[np.searchsorted(order[pick], np.arange(len(index)))]
    out = [
        Residue((round(float(cc[i]) * pixel_mm, 3), round(float(rr[i]) * pixel_mm, 3)), float(a), float(h))
        for i, a, h in zip(first, area, depth, strict=True)
    ]
    return sorted(out, key=lambda r: (-r.depth_mm, r.at_mm[1], r.at_mm[0])), left


def deepest_cut(points: np.ndarray, moves: np.ndarray, top_mm: float) -> tuple[float, int]:
    """How far below ``top_mm`` the lowest cutting move (feed or plunge: ``moves`` != 0) of a
    pass reaches, and the index of that point (-1 and 0.0 when the pass never cuts)."""
    cutting = np.flatnonzero(np.asarray(moves) != 0)
    if len(cutting) == 0:
        return 0.0, -1
    i = int(cutting[np.argmin(points[cutting, 2])])
    return float(top_mm - points[i, 2]), i


def scallop_mm(tool: Tool, stepover_mm: float) -> float:
    """Height of the cusp a ball-ended tool leaves between raster lines ``stepover_mm`` apart on
    a flat floor (0 for a flat end; the full ball radius when the lines do not overlap)."""
    rb = tool.ball_mm
    if rb == 0:
        return 0.0
    half = stepover_mm / 2
    if half >= rb:
        return rb
    return rb - math.sqrt(rb * rb - half * half)
