"""Simulated carving: what a program's moves leave of the stock, sampled on the target's grid.

Every straight move is sampled every ``step_mm`` (and at both ends); at each sample the tool
takes away everything above its lower surface. The result is the stock's height over every
sample of the grid, to compare with the target (:func:`compare`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tactilemake.stages.cutter import Tool
from tactilemake.stages.tooloffset import _shifted_max


def _samples(points: np.ndarray, step_mm: float) -> np.ndarray:
    """(m, 3): every move from one point to the next sampled at most ``step_mm`` apart in xy."""
    if len(points) < 2:
        return points.copy()
    a, b = points[:-1], points[1:]
    n = np.maximum(1, np.ceil(np.hypot(*(b - a)[:, :2].T) / step_mm - 1e-9)).astype(np.int64)
    move = np.repeat(np.arange(len(a)), n)
    t = (np.arange(len(move)) - np.repeat(np.cumsum(n) - n, n)) / n[move]
    out = a[move] + (b - a)[move] * t[:, None]
    return np.vstack([out, points[-1:]])


def carve(
    block: np.ndarray, pixel_mm: float, cuts: list[tuple[Tool, np.ndarray]], *, step_mm: float
) -> np.ndarray:
    """Heights (H, W) of ``block`` (heights over the grid, mm) after each tool of ``cuts`` has
    followed its points ((n, 3) mm, the tip, in the frame of ReliefSurface) in order."""
    rows, cols = block.shape
    carved = np.array(block, dtype=float)
    top_mm = float(carved.max())
    for tool, points in cuts:
        s = _samples(np.asarray(points, dtype=float), step_mm)
        s = s[s[:, 2] < top_mm]
        if len(s) == 0:
            continue
        fr_full = (rows - 1) - s[:, 1] / pixel_mm
        fc_full = s[:, 0] / pixel_mm
        ar, ac = np.floor(fr_full + 0.5), np.floor(fc_full + 0.5)  # fractions in [-0.5, 0.5)
        fr, fc = np.round(fr_full - ar, 9), np.round(fc_full - ac, 9)
        k = math.ceil(tool.radius_mm / pixel_mm) + 2
        inside = (ar > -k) & (ar < rows + k - 1) & (ac > -k) & (ac < cols + k - 1)
        ar, ac, fr, fc, tip = ar[inside], ac[inside], fr[inside], fc[inside], s[inside, 2]
        # group the samples by their place between grid points (a fraction in whole nanosamples)
        key = np.round(fr * 1e9).astype(np.int64) * 2_000_000_001 + np.round(fc * 1e9).astype(np.int64)
        _, which, counts = np.unique(key, return_inverse=True, return_counts=True)
        which = which.reshape(-1)
        # an image costs the grid once per offset (a flat end: once per row of its disc), a
        # stamp each sample's offsets, several times slower each
        weight = 7 * (2 * k + 1) if tool.shape == "flat" else 25
        dense = counts * weight >= rows * cols
        for g in np.flatnonzero(dense):
            sel = which == g
            i = np.flatnonzero(sel)[0]
            img = np.full((rows + 2 * k, cols + 2 * k), np.inf)
            np.minimum.at(img, ((ar[sel] + k).astype(np.int64), (ac[sel] + k).astype(np.int64)), tip[sel])
            _erode(img, carved, tool, pixel_mm, k, float(fr[i]), float(fc[i]))
        few = ~dense[which]
        _stamp(carved, tool, pixel_mm, k, ar[few], ac[few], fr[few], fc[few], tip[few])
    return carved


def _offsets(tool: Tool, pixel_mm: float, k: int, fr: float, fc: float):
    o = np.arange(-k, k + 1)
    oa, ob = np.meshgrid(o, o, indexing="ij")
    d = np.hypot(oa - fr, ob - fc) * pixel_mm
    keep = d <= tool.radius_mm
    return oa[keep], ob[keep], tool.profile(d[keep])


def _erode(
    img: np.ndarray, carved: np.ndarray, tool: Tool, pixel_mm: float, k: int, fr: float, fc: float
) -> None:
    """carved[q] = min(carved[q], min over offsets o of img[q - o] + h(o - f)), as an image."""
    rows, cols = carved.shape
    if tool.shape == "flat":
        from scipy.ndimage import minimum_filter1d

        reach = tool.radius_mm / pixel_mm
        for oa in range(-k, k + 1):
            dr = oa - fr
            if abs(dr) > reach:
                continue
            half = math.sqrt(reach * reach - dr * dr)
            lo, hi = math.ceil(fc - half - 1e-12), math.floor(fc + half + 1e-12)
            if lo > hi:
                continue
            # columns q - hi .. q - lo of the image: a window of hi - lo + 1 starting at -hi
            size = hi - lo + 1
            band = img[k - oa : k - oa + rows]
            run = minimum_filter1d(band, size=size, axis=1, mode="constant", cval=np.inf)
            start = k - hi + size // 2
            np.minimum(carved, run[:, start : start + cols], out=carved)
        return
    oa, ob, h = _offsets(tool, pixel_mm, k, fr, fc)
    neg = -img
    out = -carved
    _shifted_max(neg, out, k, [(-int(a), -int(b), float(v)) for a, b, v in zip(oa, ob, h, strict=True)])
    np.negative(out, out=carved)


def _stamp(carved, tool: Tool, pixel_mm: float, k: int, ar, ac, fr, fc, tip) -> None:
    """The same as :func:`_erode` for samples anywhere: each stamps the tool around itself."""
    rows, cols = carved.shape
    o = np.arange(-k, k + 1)
    oa, ob = (v.reshape(-1) for v in np.meshgrid(o, o, indexing="ij"))
    pad = np.full((rows + 2 * k, cols + 2 * k), np.inf)
    pad[k : k + rows, k : k + cols] = carved
    chunk = max(1, 2_000_000 // len(oa))
    for i in range(0, len(tip), chunk):
        sl = slice(i, i + chunk)
        d = np.hypot(oa[None, :] - fr[sl, None], ob[None, :] - fc[sl, None]) * pixel_mm
        ok = d <= tool.radius_mm
        tr = (ar[sl, None] + k + oa[None, :]).astype(np.int64)
        tc = (ac[sl, None] + k + ob[None, :]).astype(np.int64)
        ok &= (tr >= 0) & (tr < pad.shape[0]) & (tc >= 0) & (tc < pad.shape[1])
        val = tip[sl, None] + tool.profile(d)
        np.minimum.at(pad, (tr[ok], tc[ok]), val[ok])
    carved[:] = pad[k : k + rows, k : k + cols]


def deepest_entry(
    points: np.ndarray, clear: np.ndarray, pixel_mm: float, *, step_mm: float
) -> tuple[float, tuple[float, float]]:
    """How far below the lowest it may go the tool gets on its moves, and where (x, y mm).

    ``clear`` (3, H, W): the lowest tip height over each sample, and on the moves to the next
    sample along x and along y (see :class:`~tactilemake.core.toolpath.Toolpaths`). Samples of
    the moves on grid points and halfway along grid lines are checked; the others (moves off
    the grid lines) are left to :func:`carve`.
    """
    rows, cols = clear.shape[1:]
    s = _samples(np.asarray(points, dtype=float), step_mm)
    fr_full, fc_full = (rows - 1) - s[:, 1] / pixel_mm, s[:, 0] / pixel_mm
    r0, c0 = np.floor(fr_full + 1e-6), np.floor(fc_full + 1e-6)
    dr, dc = np.round(fr_full - r0, 6), np.round(fc_full - c0, 6)
    inside = (r0 >= 0) & (r0 < rows) & (c0 >= 0) & (c0 < cols)
    need = np.full(len(s), -np.inf)
    for layer, sel in (
        (0, (dr == 0) & (dc == 0)),
        (1, (dr == 0) & (dc == 0.5)),
        (2, (dr == 0.5) & (dc == 0)),
    ):
        sel &= inside
        need[sel] = clear[layer, r0[sel].astype(np.int64), c0[sel].astype(np.int64)]
    below = need - s[:, 2]
    i = int(np.argmax(below))
    if not np.isfinite(below[i]) or below[i] <= 0:
        return 0.0, (0.0, 0.0)
    return float(below[i]), (round(float(s[i, 0]), 3), round(float(s[i, 1]), 3))


@dataclass(frozen=True)
class CarveCheck:
    """How the carved block compares with the target (mm; places as (x, y) mm)."""

    gouge_mm: float  # deepest point below the target (0 if none)
    gouge_at: tuple[float, float]
    excess_mm: float  # most material left above the target anywhere
    excess_at: tuple[float, float]
    excess_p99_mm: float  # left above the target at 99 % of the samples or fewer


def compare(target: np.ndarray, carved: np.ndarray, pixel_mm: float) -> CarveCheck:
    """Where and by how much ``carved`` lies below and above ``target`` (both (H, W) mm)."""
    rows = target.shape[0]
    diff = carved - target

    def at(i: int) -> tuple[float, float]:
        r, c = divmod(i, target.shape[1])
        return (round(c * pixel_mm, 3), round((rows - 1 - r) * pixel_mm, 3))

    low, high = int(np.argmin(diff)), int(np.argmax(diff))
    return CarveCheck(
        gouge_mm=max(0.0, -float(diff.flat[low])),
        gouge_at=at(low),
        excess_mm=float(diff.flat[high]),
        excess_at=at(high),
        excess_p99_mm=float(np.percentile(diff, 99)),
    )
