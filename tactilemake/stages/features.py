"""Fragile features of a piece: parts narrower than the smallest feature a sheet keeps.

A hook or sliver of 1 mm cardboard narrower than about its thickness breaks when the piece
is handled. The parts of a piece that a disc of diameter ``min_feature`` cannot reach (the
residue of a morphological opening) are such features, unless they are only the tip of a
corner, which the opening trims by a few pixels. Inner cuts (slits) count as edges.
"""

from __future__ import annotations

import functools

import numpy as np

#: Residue pieces up to this many times what the opening trims off a right angle are corner
#: tips, not features (in the continuum a right angle loses (1 - pi / 4) r^2 = 0.21 r^2).
CORNER_TIP = 1.5


def _chords(radius_px: float) -> list[tuple[int, int]]:
    """(row offset, half width) of the pixel rows of a disc of ``radius_px``."""
    reach = int(np.floor(radius_px))
    return [(dr, int(np.floor(np.sqrt(radius_px**2 - dr * dr)))) for dr in range(-reach, reach + 1)]


@functools.lru_cache(maxsize=64)
def corner_tip_px(radius_px: float) -> float:
    """Largest residue (pixels) counted as a corner's tip: CORNER_TIP times a right angle's."""
    side = int(4 * radius_px) + 4
    square = np.zeros((side + 4, side + 4), dtype=bool)
    square[2:-2, 2:-2] = True
    right_angle = (square & ~open_disc(square, radius_px)).sum() / 4
    return CORNER_TIP * max(float(right_angle), 0.21 * radius_px**2)


def _shift_rows(a: np.ndarray, dr: int) -> np.ndarray:
    """``out[r] = a[r + dr]``, False outside."""
    out = np.zeros_like(a)
    if dr >= 0:
        out[: a.shape[0] - dr] = a[dr:]
    else:
        out[-dr:] = a[: a.shape[0] + dr]
    return out


def open_disc(mask: np.ndarray, radius_px: float) -> np.ndarray:
    """Morphological opening of a bool mask by a disc: the union of the discs that fit in it.

    Erosion and dilation run as minimum and maximum filters along the disc's rows (exact for
    the pixel disc ``dr^2 + dc^2 <= radius^2``), outside the array counting as empty.
    """
    from scipy import ndimage

    if radius_px < 1:
        return mask.copy()
    m = mask.astype(np.uint8)
    chords = _chords(radius_px)
    eroded = np.ones_like(m)
    for dr, w in chords:
        eroded &= _shift_rows(ndimage.minimum_filter1d(m, 2 * w + 1, axis=1, mode="constant", cval=0), dr)
    opened = np.zeros_like(m)
    for dr, w in chords:
        opened |= _shift_rows(ndimage.maximum_filter1d(eroded, 2 * w + 1, axis=1, mode="constant"), -dr)
    return opened.astype(bool) & mask


def fragile_parts(
    mask: np.ndarray,
    radius_px: float,
    cut_h: np.ndarray | None = None,
    cut_v: np.ndarray | None = None,
) -> np.ndarray:
    """Pixels of a piece that lie in a feature narrower than ``2 * radius_px``.

    Parameters
    ----------
    mask : (h, w) bool ndarray
        The piece.
    radius_px : float
        Half the smallest feature width, in pixels.
    cut_h, cut_v : (h, w - 1) and (h - 1, w) bool ndarrays, optional
        Inner cuts of the piece (links between neighbouring pixels that are cut): edges too.

    Returns
    -------
    (h, w) bool ndarray
        The pixels to remove: the residue of the opening, without corner tips.
    """
    from scipy import ndimage

    if radius_px < 1 or not mask.any():
        return np.zeros_like(mask)
    h, w = mask.shape
    cut_h = np.zeros((h, w - 1), dtype=bool) if cut_h is None else cut_h
    cut_v = np.zeros((h - 1, w), dtype=bool) if cut_v is None else cut_v
    # An inner cut becomes an edge by leaving out the pixel on one side of it (above or left).
    side = np.zeros_like(mask)
    side[:, :-1] |= cut_h
    side[:-1, :] |= cut_v
    opened = open_disc(mask & ~side, radius_px)
    residue = mask & ~opened
    if side.any():
        # A left-out pixel beside the opened body (not across its cut) belongs to the body.
        near = np.zeros_like(mask)
        near[:, :-1] |= opened[:, 1:] & ~cut_h
        near[:, 1:] |= opened[:, :-1] & ~cut_h
        near[:-1, :] |= opened[1:, :] & ~cut_v
        near[1:, :] |= opened[:-1, :] & ~cut_v
        residue &= ~(side & near)
    if not residue.any():
        return residue
    # 8-connected: a thin spike running diagonally is one feature, not a row of corner tips.
    parts, n = ndimage.label(residue, structure=np.ones((3, 3), dtype=bool))
    sizes = np.bincount(parts.ravel(), minlength=n + 1)
    big = sizes > corner_tip_px(radius_px)
    # Only features on the piece's edge: one between inner cuts alone would leave a speck of a
    # hole whose smoothed outline no longer meets the cuts.
    edge = mask & ~ndimage.binary_erosion(mask, structure=np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], bool))
    touching = np.zeros(n + 1, dtype=bool)
    touching[np.unique(parts[edge])] = True
    big &= touching
    big[0] = False
    return big[parts]
