"""Texture from a painting's brightness (Reichinger et al. 2011, section 5.1).

The luminance is split into :data:`BANDS` difference-of-Gaussian bands on log-spaced scales
(each scale twice the one before): band 0 is the image less its finest blur, band k the blur at
scale k - 1 less the blur at scale k, so the steady component (the coarsest blur) drops out.
Each band is soft-clipped (``clip * tanh(x / clip)``), weighted by its gain and the weighted sum
scaled to millimetres.

The blurs are *height-guided*: a joint (cross) bilateral filter whose range weight compares the
height map, not the image, so brightness does not bleed from one object into another one at
another height,

    B(p) = sum_q G_s(p - q) R(h(p) - h(q)) L(q) / sum_q G_s(p - q) R(h(p) - h(q)),

with ``R(d) = exp(-d^2 / (2 sigma_r^2))``, cut to 0 beyond ``3 sigma_r`` (so objects 1.5 layers
apart and more never mix, exactly), and sigma_r half the mean layer thickness as in the paper.

No per-pixel kernel loop computes it. Fine scales (sigma under :data:`DIRECT_BELOW_PX` pixels):
a plain separable Gaussian wherever the footprint has one height, and the exact sum above,
vectorised over the kernel's offsets, on the pixels near a change of height only. Coarse scales:
a bilateral grid (Chen, Paris and Durand 2007) whose range samples are the height levels found
in the map (every flat layer exactly, bends and imported depth maps filled in at steps of at
most sigma_r): pixels are splatted into (level, coarse cell) by ``bincount``, each level slice
blurred at the coarse resolution, the levels mixed by the range weights, and each pixel reads its
own level's slice (linearly between two levels on a slope), tile by tile.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

#: Number of difference-of-Gaussian bands.
BANDS = 8
#: Ratio of one band's scale to the next finer one's (log spacing).
BAND_RATIO = 2.0
#: Scales below this many pixels are filtered at full resolution.
DIRECT_BELOW_PX = 3.0
#: Gaussians reach this many sigmas (spatial) and the range weight is 0 beyond it (range).
TRUNCATE = 3.0
#: Heights are binned at sigma_r / this to find the levels of the map.
LEVEL_BINS_PER_SIGMA = 16
#: Rows of the strips the coarse scales are read back in.
TILE_PX = 256


def band_sigmas_px(pixel_mm: float, finest_mm: float, bands: int = BANDS) -> tuple[float, ...]:
    """Gaussian sigma (pixels) of each band's blur: ``finest_mm`` doubling per band.

    Parameters
    ----------
    pixel_mm : float
        Grid spacing.
    finest_mm : float
        Sigma of the finest blur, mm.
    bands : int
        Number of bands.
    """
    if not pixel_mm > 0 or not finest_mm > 0:
        raise ValueError(f"pixel_mm and finest_mm must be > 0, got {pixel_mm!r}, {finest_mm!r}")
    return tuple(finest_mm * BAND_RATIO**k / pixel_mm for k in range(bands))


def luminance(image: np.ndarray) -> np.ndarray:
    """(H, W) float32 luma in [0, 1] (Rec. 709 weights on the encoded values) of an (H, W) grey
    or (H, W, 3|4) colour image of integers (full scale by dtype) or floats in [0, 1]."""
    a = np.asarray(image)
    scale = float(np.iinfo(a.dtype).max) if np.issubdtype(a.dtype, np.integer) else 1.0
    a = a.astype(np.float32) / np.float32(scale)
    if a.ndim == 3:
        a = a[..., 0] * np.float32(0.2126) + a[..., 1] * np.float32(0.7152) + a[..., 2] * np.float32(0.0722)
    if a.ndim != 2:
        raise ValueError(f"image must be (H, W) or (H, W, 3), got shape {np.shape(image)}")
    return np.ascontiguousarray(a, dtype=np.float32)


def soft_clip(x: np.ndarray, limit: float) -> np.ndarray:
    """``limit * tanh(x / limit)``: the identity near 0, never beyond +-limit."""
    return (np.float32(limit) * np.tanh(x / np.float32(limit))).astype(np.float32)


def range_weight(d: np.ndarray, sigma_r: float) -> np.ndarray:
    """The range kernel R(d) on height differences, 0 beyond TRUNCATE * sigma_r."""
    d = np.asarray(d, dtype=np.float64)
    return np.where(np.abs(d) <= TRUNCATE * sigma_r, np.exp(-0.5 * (d / sigma_r) ** 2), 0.0)


@dataclass(frozen=True, eq=False)
class Levels:
    """The height levels of a guide and where each pixel lies between two of them."""

    values: np.ndarray  # (K,) float64, ascending
    index: np.ndarray  # (H, W) int32: the level at or below each pixel
    frac: np.ndarray  # (H, W) float32 in [0, 1]: how far towards the next level

    @cached_property
    def sloped(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Rows, columns, levels and fractions of the pixels between two levels."""
        r, c = np.nonzero(self.frac > 0)
        return r, c, self.index[r, c], self.frac[r, c]


def find_levels(guide: np.ndarray, sigma_r: float) -> Levels:
    """Range samples for the bilateral grid: every height that many pixels share (flat layers,
    exactly), the lowest and highest, and samples at most ``sigma_r`` apart wherever pixels lie
    between two of those (bends, imported depth maps).

    Heights are binned at ``q = sigma_r / LEVEL_BINS_PER_SIGMA``; the samples between flat
    levels lie on bin edges, so every pixel of a bin finds its level from a table of bins.
    """
    g = np.asarray(guide, dtype=np.float32)
    lo, hi = float(g.min()), float(g.max())
    q = sigma_r / LEVEL_BINS_PER_SIGMA
    grid_bins = ((g - np.float32(lo)) * np.float32(1 / q) + np.float32(0.5)).astype(np.int32)
    bins = grid_bins.ravel()
    counts = np.bincount(bins)
    occupied = np.flatnonzero(counts)
    # Flat areas: pixels equal to their right and lower neighbours (a slope never is, in both
    # directions), at least 16 of one height in a bin (and 0.01 % of all pixels).
    inner = (g[:-1, :-1] == g[1:, :-1]) & (g[:-1, :-1] == g[:-1, 1:])
    ib = grid_bins[:-1, :-1][inner]
    iv = g[:-1, :-1][inner]
    off = iv - (np.float32(lo) + ib.astype(np.float32) * np.float32(q))  # within +-q/2
    n = np.bincount(ib, minlength=len(counts))
    sums = np.bincount(ib, weights=off, minlength=len(counts))
    squares = np.bincount(ib, weights=off.astype(np.float64) ** 2, minlength=len(counts))
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_off = sums / n
        spread = np.sqrt(np.maximum(squares / n - mean_off**2, 0.0))
    flat_bins = np.flatnonzero((n >= max(16, g.size // 10_000)) & (spread < q * 1e-3))
    first = np.zeros(len(counts), dtype=np.int64)
    first[ib] = np.arange(len(ib), dtype=np.int32)  # a pixel of each bin (any: the bin is one height)
    flat_vals = {int(b): float(iv[first[b]]) for b in flat_bins}
    anchors = sorted({lo, hi, *flat_vals.values()})
    values = [anchors[0]]
    occ_lo = lo + (occupied - 0.5) * q  # lower edge of each occupied bin
    for a, b in itertools.pairwise(anchors):
        # Bins strictly between two anchors that hold pixels: fill at bin edges, <= sigma_r apart.
        inner = occupied[(occ_lo + q > a) & (occ_lo < b)]
        inner = np.setdiff1d(inner, flat_bins)
        if b - a > sigma_r and len(inner):
            steps = math.ceil((b - a) / (sigma_r - q))  # snapped to bin edges: still <= sigma_r
            for j in range(1, steps):
                edge = lo + (round((a + (b - a) * j / steps - lo) / q) - 0.5) * q
                if a < edge < b:
                    values.append(edge)
        values.append(b)
    levels = np.asarray(sorted(set(values)), dtype=np.float64)
    # Per bin: the level at or below its pixels (a flat bin: its own level).
    edges = lo + (np.arange(len(counts)) - 0.5) * q
    table = np.clip(np.searchsorted(levels, edges, side="right") - 1, 0, len(levels) - 1)
    for b, v in flat_vals.items():
        table[b] = int(np.searchsorted(levels, v))
    index = table.astype(np.int32)[bins]
    last = len(levels) - 1
    base = levels.astype(np.float32)
    gap = np.diff(levels, append=levels[-1]).astype(np.float32)
    inv = np.where(gap > 0, 1 / np.where(gap > 0, gap, 1), 0).astype(np.float32)
    frac = np.clip((g.ravel() - base[index]) * inv[index], 0, 1)
    frac[index == last] = 0
    shape = g.shape
    return Levels(levels, index.reshape(shape), frac.astype(np.float32).reshape(shape))


def _gaussian_1d(sigma: float) -> np.ndarray:
    """The taps scipy.ndimage.gaussian_filter1d uses (radius int(TRUNCATE * sigma + 0.5))."""
    r = int(TRUNCATE * sigma + 0.5)
    x = np.arange(-r, r + 1, dtype=np.float64)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    return k / k.sum()


def _plain(image: np.ndarray, sigma: float) -> np.ndarray:
    """Gaussian blur normalised at the borders (nothing outside the image counts)."""
    from scipy import ndimage

    blur = ndimage.gaussian_filter(image, sigma, mode="constant", truncate=TRUNCATE)
    rows, cols = image.shape
    k = _gaussian_1d(sigma)
    wr = np.convolve(np.ones(rows), k, mode="same")  # mass of the kernel inside, per row
    wc = np.convolve(np.ones(cols), k, mode="same")
    return (blur / np.outer(wr, wc)).astype(np.float32)


def _near_changes(guide: np.ndarray, radius: int, tolerance: float) -> np.ndarray:
    """(H, W) bool: pixels within ``radius`` (square) of a step of the guide above ``tolerance``."""
    from scipy import ndimage

    step = np.zeros(guide.shape, dtype=np.uint8)
    dr = np.abs(np.diff(guide, axis=0)) > tolerance
    dc = np.abs(np.diff(guide, axis=1)) > tolerance
    step[:-1] |= dr
    step[1:] |= dr
    step[:, :-1] |= dc
    step[:, 1:] |= dc
    size = 2 * radius + 1
    step = ndimage.maximum_filter1d(step, size, axis=0, mode="constant")
    step = ndimage.maximum_filter1d(step, size, axis=1, mode="constant")
    return step.astype(bool)


def _direct(image: np.ndarray, guide: np.ndarray, sigma: float, sigma_r: float) -> np.ndarray:
    """The joint bilateral blur at full resolution, separably (a row pass, then a column pass
    that carries the row pass's weights, as Pham and van Vliet 2005): plain where the footprint
    is level, sums over the kernel's offsets, vectorised over pixels, near changes of height.

    A pixel reaches another through a path whose two legs each pay the range weight, so heights
    more than ``TRUNCATE * sigma_r`` apart never mix, as in the two-dimensional filter.
    """
    from scipy import ndimage

    out = _plain(image, sigma)
    k = _gaussian_1d(sigma)
    r = len(k) // 2
    near = _near_changes(guide, r, 0.05 * sigma_r)
    if not near.any():
        return out
    cols = image.shape[1]
    inv = np.float32(-0.5 / sigma_r**2)
    reach = np.float32((TRUNCATE * sigma_r) ** 2)
    lum = image.astype(np.float32)
    wide = cols + 2 * r
    height = np.pad(guide.astype(np.float32), r, constant_values=np.inf).ravel()
    taps = k.astype(np.float32)
    # Row pass everywhere, plain; then with range weights on the band.
    num = ndimage.correlate1d(lum, taps, axis=1, mode="constant")
    den = np.empty_like(lum)
    den[:] = np.convolve(np.ones(cols), k, mode="same").astype(np.float32)
    br, bc = np.nonzero(near)
    at = (br + r) * wide + (bc + r)  # each band pixel in the padded arrays
    hp = height[at]
    lpad = np.pad(lum, r).ravel()

    def weight(there: np.ndarray, tap: np.float32) -> np.ndarray:
        d2 = np.take(height, there) - hp
        d2 *= d2
        w = np.exp(d2 * inv)
        w[d2 > reach] = 0
        w *= tap
        return w

    n1 = np.zeros(len(at), dtype=np.float32)
    d1 = np.zeros(len(at), dtype=np.float32)
    for dx in range(-r, r + 1):
        w = weight(at + dx, taps[dx + r])
        n1 += w * np.take(lpad, at + dx)
        d1 += w
    num[br, bc] = n1
    den[br, bc] = d1
    # Column pass on the band, over the row pass's sums (outside the image they are 0).
    npad = np.pad(num, ((r, r), (0, 0))).ravel()
    dpad = np.pad(den, ((r, r), (0, 0))).ravel()
    mine = (br + r) * cols + bc
    n2 = np.zeros(len(at), dtype=np.float32)
    d2sum = np.zeros(len(at), dtype=np.float32)
    for dy in range(-r, r + 1):
        w = weight(at + dy * wide, taps[dy + r])
        n2 += w * np.take(npad, mine + dy * cols)
        d2sum += w * np.take(dpad, mine + dy * cols)
    out[br, bc] = n2 / d2sum
    return out


def _splat(levels: Levels, image: np.ndarray, f: int) -> tuple[np.ndarray, np.ndarray]:
    """(K, Hc, Wc) float64 sums over f x f cells of each level's weight and weighted luminance,
    each pixel split between its two levels."""
    rows, cols = image.shape
    hc, wc = -(-rows // f), -(-cols // f)
    k = len(levels.values)
    size = k * hc * wc
    kind: Any = np.int32 if size < 2**31 else np.int64
    cell = (np.arange(rows, dtype=kind) // f * wc)[:, None] + (np.arange(cols, dtype=kind) // f)[None, :]
    key = (levels.index.astype(kind) * (hc * wc) + cell).ravel()
    t = levels.frac.ravel()
    lum = image.ravel()
    keep = (1 - t).astype(np.float64)
    w = np.bincount(key, weights=keep, minlength=size)
    s = np.bincount(key, weights=keep * lum, minlength=size)
    up = np.flatnonzero(t > 0)
    if len(up):
        w += np.bincount(key[up] + hc * wc, weights=t[up], minlength=size)
        s += np.bincount(key[up] + hc * wc, weights=t[up] * lum[up], minlength=size)
    return w.reshape(k, hc, wc), s.reshape(k, hc, wc)


def _halve(grid: np.ndarray) -> np.ndarray:
    """Sum 2 x 2 cells of a (K, Hc, Wc) grid."""
    _, hc, wc = grid.shape
    g = np.pad(grid, ((0, 0), (0, hc % 2), (0, wc % 2)))
    return g[:, 0::2, 0::2] + g[:, 1::2, 0::2] + g[:, 0::2, 1::2] + g[:, 1::2, 1::2]


def _axis_lerp(n: int, f: int, cells: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For pixel positions 0..n-1: the coarse cells on either side and the weight of the second
    (cell c's centre lies at pixel c * f + (f - 1) / 2)."""
    x = np.clip((np.arange(n, dtype=np.float64) - (f - 1) / 2) / f, 0, cells - 1)
    i0 = np.floor(x).astype(np.int32)
    i1 = np.minimum(i0 + 1, cells - 1).astype(np.int32)
    return i0, i1, (x - i0).astype(np.float32)


def _mix(levels: Levels, grid: np.ndarray, sigma_r: float) -> np.ndarray:
    """Each level's slice plus its neighbours' times their range weight (no BLAS: it spins its
    threads on a busy machine). Linear, so it commutes with blurring and halving the grid."""
    vals = levels.values
    out = np.zeros_like(grid)
    for a in range(len(vals)):
        weights = range_weight(vals - vals[a], sigma_r)
        for b in np.flatnonzero(weights).tolist():
            out[a] += grid[b] if b == a else weights[b] * grid[b]
    return out


def _grid_blur(levels: Levels, sigma: float, f: int, w: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The height-guided blur at one coarse scale from the splatted, range-mixed (K, Hc, Wc)
    sums at cell size f."""
    from scipy import ndimage

    # Box splat (variance (f^2 - 1) / 12) and linear read-back (about f^2 / 6) blur too.
    var = sigma**2 - (f * f - 1) / 12.0 - f * f / 6.0
    sg = math.sqrt(max(var, 0.0)) / f
    _, hc, wc = w.shape
    reach = int(TRUNCATE * sg + 0.5) if sg > 0 else 0
    value = np.zeros(w.shape, dtype=np.float32)
    for a in range(w.shape[0]):
        # Each level only where its cells hold weight, and as far as the kernel reaches.
        rows_in, cols_in = np.flatnonzero(w[a].any(axis=1)), np.flatnonzero(w[a].any(axis=0))
        if not len(rows_in):
            continue
        ys = slice(max(int(rows_in[0]) - reach, 0), min(int(rows_in[-1]) + reach + 1, hc))
        xs = slice(max(int(cols_in[0]) - reach, 0), min(int(cols_in[-1]) + reach + 1, wc))
        wa, sa = w[a, ys, xs], s[a, ys, xs]
        if sg > 0:
            wa = ndimage.gaussian_filter(wa, sg, mode="constant", truncate=TRUNCATE)
            sa = ndimage.gaussian_filter(sa, sg, mode="constant", truncate=TRUNCATE)
        value[a, ys, xs] = np.divide(sa, wa, out=np.zeros_like(sa), where=wa > 1e-12)
    rows, cols = levels.index.shape
    r0, r1, fy = _axis_lerp(rows, f, hc)
    c0, c1, fx = _axis_lerp(cols, f, wc)
    out = np.empty((rows, cols), dtype=np.float32)
    for y in range(0, rows, TILE_PX):
        # A strip of rows: each level read there, interpolated along the rows at the coarse
        # columns, then each pixel takes its own level between two coarse columns.
        ys = slice(y, min(y + TILE_PX, rows))
        n = ys.stop - y
        idx = levels.index[ys]
        lo, hi = int(idx.min()), int(idx.max())
        byrow = value[lo : hi + 1, r0[ys], :] * (1 - fy[ys])[None, :, None]
        byrow += value[lo : hi + 1, r1[ys], :] * fy[ys][None, :, None]
        flat = byrow.ravel()
        base = (idx - np.int32(lo)) * np.int32(n * wc) + (np.arange(n, dtype=np.int32) * np.int32(wc))[
            :, None
        ]
        left = flat[base + c0]
        strip = flat[base + c1]
        strip -= left
        strip *= fx
        strip += left
        out[ys] = strip
    # Pixels between two levels (slopes) blend the two levels' values.
    sr, sc, si, st = levels.sloped
    if len(sr):
        flat = value.ravel()
        ra, rb = r0[sr] * wc, r1[sr] * wc
        ca, cb, wx, wy = c0[sc], c1[sc], fx[sc], fy[sr]

        def at(offset: np.ndarray) -> np.ndarray:
            top = np.take(flat, offset + ra + ca) * (1 - wx) + np.take(flat, offset + ra + cb) * wx
            bottom = np.take(flat, offset + rb + ca) * (1 - wx) + np.take(flat, offset + rb + cb) * wx
            return top * (1 - wy) + bottom * wy

        below = si * np.int32(hc * wc)
        out[sr, sc] = at(below) * (1 - st) + at(below + np.int32(hc * wc)) * st
    return out


def guided_gaussians(
    image: np.ndarray, guide: np.ndarray, sigmas_px: Sequence[float], sigma_r: float
) -> list[np.ndarray]:
    """Height-guided Gaussian blurs of ``image``, one per sigma.

    Parameters
    ----------
    image : (H, W) float ndarray
        What is blurred (luminance).
    guide : (H, W) float ndarray
        The height map whose similarity weights the blur, mm.
    sigmas_px : sequence of float
        Spatial sigmas, pixels, ascending.
    sigma_r : float
        Range sigma, mm (half the mean layer thickness).

    Returns
    -------
    list of (H, W) float32 ndarray
    """
    image = np.asarray(image, dtype=np.float32)
    guide = np.asarray(guide, dtype=np.float32)
    if image.ndim != 2 or guide.shape != image.shape:
        raise ValueError(f"image and guide must be (H, W) of one shape, got {image.shape} and {guide.shape}")
    if not sigma_r > 0:
        raise ValueError(f"sigma_r must be > 0, got {sigma_r!r}")
    if list(sigmas_px) != sorted(sigmas_px) or not all(s > 0 for s in sigmas_px):
        raise ValueError(f"sigmas_px must be positive and ascending, got {list(sigmas_px)}")
    levels = find_levels(guide, sigma_r)
    grids: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    out: list[np.ndarray] = []
    for sigma in sigmas_px:
        if sigma < DIRECT_BELOW_PX:
            out.append(_direct(image, guide, sigma, sigma_r))
            continue
        f = max(2, 2 ** math.floor(math.log2(sigma)))  # sigma / f in [1, 2)
        while f > 2 and -(-min(image.shape) // f) < 2:  # keep two cells a side at least
            f //= 2
        if f not in grids:
            smaller = [g for g in grids if g < f]
            if smaller:
                g0 = max(smaller)
                w, s = grids[g0]
                while g0 < f:
                    w, s, g0 = _halve(w), _halve(s), g0 * 2
                grids[f] = (w, s)
            else:
                w, s = _splat(levels, image, f)
                grids[f] = (
                    _mix(levels, w, sigma_r).astype(np.float32),
                    _mix(levels, s, sigma_r).astype(np.float32),
                )
        w, s = grids[f]
        out.append(_grid_blur(levels, sigma, f, w, s))
    return out


def dog_bands(
    image: np.ndarray, guide: np.ndarray, sigmas_px: Sequence[float], sigma_r: float
) -> list[np.ndarray]:
    """The difference-of-Gaussian bands: ``image - B_0``, then ``B_{k-1} - B_k``."""
    blurs = guided_gaussians(image, guide, sigmas_px, sigma_r)
    previous = np.asarray(image, dtype=np.float32)
    bands = []
    for b in blurs:
        bands.append(previous - b)
        previous = b
    return bands


def texture_mm(
    image: np.ndarray,
    guide_mm: np.ndarray,
    *,
    pixel_mm: float,
    sigma_r_mm: float,
    finest_mm: float,
    gains: Sequence[float],
    clip: float,
    amplitude_mm: float,
) -> np.ndarray:
    """The texture relief of a luminance image over a height map (section 5.1).

    Parameters
    ----------
    image : (H, W) float ndarray
        Luminance in [0, 1] on the height map's grid.
    guide_mm : (H, W) float ndarray
        Height map, mm: similar heights are one object.
    pixel_mm : float
        Grid spacing.
    sigma_r_mm : float
        Range sigma of the height-guided blur (half the mean layer thickness).
    finest_mm : float
        Sigma of the finest band's blur; each band doubles it.
    gains : sequence of BANDS floats
        Weight of each band, finest first.
    clip : float
        Luminance contrast at which each band is soft-clipped.
    amplitude_mm : float
        Height of a band at its clip level with gain 1; band k adds at most
        ``gains[k] * amplitude_mm`` either way. Brighter is higher.

    Returns
    -------
    (H, W) float32 ndarray
        Height to add, mm.
    """
    if len(gains) != BANDS:
        raise ValueError(f"gains must hold {BANDS} values, got {len(gains)}")
    if not clip > 0:
        raise ValueError(f"clip must be > 0, got {clip!r}")
    sigmas = band_sigmas_px(pixel_mm, finest_mm)
    total = np.zeros(np.shape(image), dtype=np.float32)
    for gain, band in zip(gains, dog_bands(image, guide_mm, sigmas, sigma_r_mm), strict=True):
        if gain:
            total += np.float32(gain / clip) * soft_clip(band, clip)
    return total * np.float32(amplitude_mm)
