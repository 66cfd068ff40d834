"""Design rules of a relief: what a finger feels and what a printer or mill can form.

Every function reads a height field ``z_mm`` (H, W) of a
:class:`~tactilemake.core.surface.ReliefSurface` (row 0 at the far edge, which is the top of the
picture) and returns places in the picture frame: (x, y) mm, x right, y down from the top-left
sample, so sample ``(row, col)`` lies at ``(col * pixel_mm, row * pixel_mm)``. Vectorised numpy
and scipy.ndimage throughout (scipy imported inside the functions).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Step:
    """The border between two neighbouring flat regions and the height step across it."""

    at_mm: tuple[float, float]  # a border sample near the border's centroid, picture frame
    step_mm: float  # median height difference across the border
    length_mm: float  # length of the border


@dataclass(frozen=True)
class Blob:
    """A connected region a rule flags: where, how large, and the figure that broke the rule."""

    at_mm: tuple[float, float]  # the region's sample nearest its centroid, picture frame
    area_mm2: float
    value: float  # the rule's figure (width, depth, height...) in mm


def _check(z_mm: np.ndarray, pixel_mm: float) -> np.ndarray:
    z = np.asarray(z_mm, dtype=np.float64)
    if z.ndim != 2 or min(z.shape) < 2:
        raise ValueError(f"z_mm must be a 2-D height field of at least 2 x 2 samples, got shape {z.shape}")
    if not np.isfinite(z).all():
        raise ValueError("z_mm has samples that are not finite")
    if not pixel_mm > 0:
        raise ValueError(f"pixel_mm must be > 0, got {pixel_mm}")
    return z


def _near_centroid(labels: np.ndarray, index: np.ndarray) -> np.ndarray:
    """(len(index), 2) int: for each label of ``index``, its sample (row, col) nearest its centroid."""
    rr, cc = np.nonzero(np.isin(labels, index))
    lab = labels[rr, cc]
    order = np.searchsorted(index, lab)
    count = np.bincount(order, minlength=len(index)).astype(float)
    mr = np.bincount(order, rr, minlength=len(index)) / count
    mc = np.bincount(order, cc, minlength=len(index)) / count
    d = (rr - mr[order]) ** 2 + (cc - mc[order]) ** 2
    pick = np.lexsort((cc, rr, d, order))  # nearest first, ties by row then column
    first = pick[np.searchsorted(order[pick], np.arange(len(index)))]
    return np.stack([rr[first], cc[first]], axis=1)


def slope_deg(z_mm: np.ndarray, pixel_mm: float) -> np.ndarray:
    """(H, W) float64: steepest slope of each sample's triangle fan, degrees (90 = vertical).

    The larger of the forward and backward differences along rows and columns, so a step from
    one sample to the next is as steep at both its samples."""
    z = _check(z_mm, pixel_mm)
    dx = np.abs(np.diff(z, axis=1))
    dy = np.abs(np.diff(z, axis=0))
    gx = np.zeros_like(z)
    gy = np.zeros_like(z)
    gx[:, :-1] = dx
    gx[:, 1:] = np.maximum(gx[:, 1:], dx)
    gy[:-1] = dy
    gy[1:] = np.maximum(gy[1:], dy)
    return np.degrees(np.arctan(np.hypot(gx, gy) / pixel_mm))


def height_steps(
    z_mm: np.ndarray,
    pixel_mm: float,
    *,
    median_mm: float = 1.0,
    flat_deg: float = 10.0,
    plateau_mm: float = 2.0,
    band_mm: float = 2.0,
    min_border_mm: float = 2.0,
    same_level_mm: float = 0.05,
    min_step_mm: float = 0.25,
    step_deg: float = 20.0,
) -> tuple[list[Step], dict[str, float]]:
    """Steps between neighbouring flat regions (plateaus) too low to feel, one per stretch of
    border where the step stays below ``min_step_mm``.

    Parameters
    ----------
    z_mm : (H, W) float
        Height field, mm.
    pixel_mm : float
        Sample spacing.
    median_mm : float
        Width of the median filter applied first: it removes texture finer than this and keeps
        steps sharp (0: none).
    flat_deg : float
        Samples at most this steep (central differences) are flat.
    plateau_mm : float
        A plateau is a connected flat region that holds a disk of this diameter; narrower
        flat strips (the top of a lip along a wall) belong to the wall.
    band_mm : float
        Walls up to twice this wide join two plateaus; each sample within it of a plateau takes
        that plateau's nearest height.
    min_border_mm : float
        Borders shorter than this (corners where plateaus just touch) are left out.
    same_level_mm : float
        A border counts as a step only where, along at least half its length, the wall's middle
        lies between the two sides' heights, give or take this: a ridge or groove between two
        plateaus (a raised outline, a texture stroke) is no step.
    min_step_mm : float
        Steps lower than this (and higher than ``same_level_mm``) are returned.
    step_deg : float
        ... where the wall is at least this steep (:func:`slope_deg` of the unfiltered
        ``z_mm``) at the border: a rise spread over a wide slope is felt as a slope, not a step.

    Returns
    -------
    steps : list of Step
        Sorted by step, then place. At each pair of neighbouring samples nearest to two
        different plateaus the step is the difference between the heights of those nearest
        plateau samples (a ramp meeting a plane is measured where they meet); a stretch of such
        low steps (8-connected) at least ``min_border_mm`` long is one Step, its step the median.
    figures : dict
        ``plateaus`` (count), ``step_border_mm`` (length of all steps between plateaus, any
        height) and ``step_p05_mm`` (the height that 5 % of that length steps less; 0 if none).
    """
    from scipy import ndimage

    z = _check(z_mm, pixel_mm)
    p = pixel_mm
    size = 2 * round(median_mm / p / 2) + 1
    zs = ndimage.median_filter(z, size=size, mode="nearest") if size > 1 else z
    gr, gc = np.gradient(zs, p)
    flat = np.hypot(gr, gc) <= math.tan(math.radians(flat_deg))
    labels, n = ndimage.label(flat)
    figures = {"plateaus": float(n), "step_border_mm": 0.0, "step_p05_mm": 0.0}
    if n < 2:
        return [], figures
    # a plateau holds a disk of plateau_mm: narrower flat strips (the top of a lip) are walls
    core = ndimage.distance_transform_edt(np.pad(flat, 1, mode="edge"))[1:-1, 1:-1] * p >= plateau_mm / 2
    keep = np.zeros(n + 1, dtype=bool)
    keep[np.unique(labels[core])] = True
    keep[0] = False
    renum = np.zeros(n + 1, dtype=np.int64)
    renum[keep] = np.arange(1, int(keep.sum()) + 1)
    labels = renum[labels]
    n = int(keep.sum())
    figures["plateaus"] = float(n)
    if n < 2:
        return [], figures
    dist, (ir, ic) = ndimage.distance_transform_edt(labels == 0, return_indices=True)
    near = np.where(dist * p <= band_mm, labels[ir, ic], 0)
    height = zs[ir, ic]
    # every pair of neighbouring samples nearest to two different plateaus is a border sample
    # pair; it is weak where its step is felt as none (between the two limits) and the wall
    # between is a step, not a ridge or groove: its middle lies between the two sides
    steep = slope_deg(z, p) >= step_deg
    weak = np.zeros(z.shape, dtype=bool)
    step = np.zeros(z.shape)
    every = []
    for a, b, ha, hb, ma, mb, ta, tb, wa, sa in (
        (
            near[:, :-1],
            near[:, 1:],
            height[:, :-1],
            height[:, 1:],
            zs[:, :-1],
            zs[:, 1:],
            steep[:, :-1],
            steep[:, 1:],
            weak[:, :-1],
            step[:, :-1],
        ),
        (
            near[:-1],
            near[1:],
            height[:-1],
            height[1:],
            zs[:-1],
            zs[1:],
            steep[:-1],
            steep[1:],
            weak[:-1],
            step[:-1],
        ),
    ):
        d = np.abs(ha - hb)
        mid = (ma + mb) / 2
        between = (mid >= np.minimum(ha, hb) - same_level_mm) & (mid <= np.maximum(ha, hb) + same_level_mm)
        border = (a != b) & (a > 0) & (b > 0) & between & (ta | tb) & (d > same_level_mm)
        every.append(d[border])
        sel = border & (d < min_step_mm)
        wa |= sel
        sa[sel] = np.maximum(sa[sel], d[sel])
    heights = np.concatenate(every)
    if len(heights):
        figures["step_border_mm"] = float(len(heights) * p)
        figures["step_p05_mm"] = float(np.percentile(heights, 5))
    runs, m = ndimage.label(weak, structure=np.ones((3, 3)))
    if m == 0:
        return [], figures
    index = np.arange(1, m + 1)
    count = np.bincount(runs.ravel(), minlength=m + 1)[1:]
    long = count * p >= min_border_mm
    if not long.any():
        return [], figures
    index, count = index[long], count[long]
    median = np.asarray(ndimage.median(step, runs, index))
    at = _near_centroid(runs, index)
    out = [
        Step((round(float(c) * p, 3), round(float(r) * p, 3)), float(v), float(k * p))
        for (r, c), v, k in zip(at, median, count, strict=True)
    ]
    return sorted(out, key=lambda s: (s.step_mm, s.at_mm[1], s.at_mm[0])), figures


def _disk(radius_px: float) -> np.ndarray:
    k = math.floor(radius_px)
    r, c = np.mgrid[-k : k + 1, -k : k + 1]
    return np.asarray(r * r + c * c <= radius_px * radius_px + 1e-9)


def thin_features(
    z_mm: np.ndarray, pixel_mm: float, *, min_feature_mm: float, height_mm: float
) -> list[Blob]:
    """Raised features narrower than ``min_feature_mm``: what a grey opening of the height field
    by a flat disk of that diameter takes away, by more than ``height_mm``.

    A nozzle or tool of ``min_feature_mm`` cannot form a ridge or peak narrower than itself: the
    opening keeps, at every sample, the highest level a disk of that diameter fits under. Each
    connected region that loses more than ``height_mm`` and is at least as large as the disk
    (smaller losses are the rounding of corners) is one :class:`Blob`, ``value`` its width
    (mm across its widest point), sorted narrowest first.
    """
    from scipy import ndimage

    z = _check(z_mm, pixel_mm)
    radius_px = min_feature_mm / 2 / pixel_mm
    disk = _disk(radius_px)
    if disk.size == 1:
        return []
    opened = ndimage.grey_opening(z, footprint=disk, mode="nearest")
    lost = (z - opened) > height_mm
    labels, n = ndimage.label(lost)
    if n == 0:
        return []
    index = np.arange(1, n + 1)
    area = ndimage.sum_labels(np.ones_like(z), labels, index) * pixel_mm**2
    big = area >= math.pi * (min_feature_mm / 2) ** 2
    if not big.any():
        return []
    index, area = index[big], area[big]
    inner = ndimage.distance_transform_edt(np.pad(lost, 1))[1:-1, 1:-1]
    width = (2 * np.asarray(ndimage.maximum(inner, labels, index)) - 1) * pixel_mm
    at = _near_centroid(labels, index)
    out = [
        Blob((round(float(c) * pixel_mm, 3), round(float(r) * pixel_mm, 3)), float(a), float(w))
        for (r, c), a, w in zip(at, area, width, strict=True)
    ]
    return sorted(out, key=lambda b: (b.value, b.at_mm[1], b.at_mm[0]))


def steep_walls(z_mm: np.ndarray, pixel_mm: float, *, wall_deg: float, max_wall_mm: float) -> list[Blob]:
    """Walls steeper than ``wall_deg`` that rise more than ``max_wall_mm``: each connected region
    of such steep samples whose height range exceeds it, ``value`` that range, tallest first."""
    from scipy import ndimage

    z = _check(z_mm, pixel_mm)
    steep = slope_deg(z, pixel_mm) > wall_deg
    labels, n = ndimage.label(steep, structure=np.ones((3, 3)))
    if n == 0:
        return []
    index = np.arange(1, n + 1)
    rise = np.asarray(ndimage.maximum(z, labels, index)) - np.asarray(ndimage.minimum(z, labels, index))
    tall = rise > max_wall_mm
    if not tall.any():
        return []
    index, rise = index[tall], rise[tall]
    area = ndimage.sum_labels(np.ones_like(z), labels, index) * pixel_mm**2
    at = _near_centroid(labels, index)
    out = [
        Blob((round(float(c) * pixel_mm, 3), round(float(r) * pixel_mm, 3)), float(a), float(h))
        for (r, c), a, h in zip(at, area, rise, strict=True)
    ]
    return sorted(out, key=lambda b: (-b.value, b.at_mm[1], b.at_mm[0]))


def highest_at(z_mm: np.ndarray, pixel_mm: float) -> tuple[float, float]:
    """The picture-frame place (mm) of the highest sample (the first in row order)."""
    r, c = divmod(int(np.argmax(z_mm)), int(np.shape(z_mm)[1]))
    return (round(c * pixel_mm, 3), round(r * pixel_mm, 3))


def fits_bed(size_mm: tuple[float, float, float], bed_mm: tuple[float, float, float]) -> bool:
    """Whether a solid of ``size_mm`` (x, y, z) fits a bed of ``bed_mm``, turned by 90 degrees if
    that helps."""
    x, y, z = size_mm
    bx, by, bz = bed_mm
    return z <= bz and ((x <= bx and y <= by) or (y <= bx and x <= by))
