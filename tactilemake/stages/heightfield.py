"""The relief height field of a textured relief (Reichinger et al. 2011, sections 5 and 5.2).

The solved height map (layers, bends interpolated) is scaled to millimetres, optionally through a
biased gamma that thins the layers toward the back to mimic perspective,

    v(u) = ((u + b)^g - b^g) / ((1 + b)^g - b^g),    u = layer / highest layer,

which keeps 0 and the top where they are; g > 1 makes back layers thinner and front layers
thicker, and the bias b > 0 bounds how thin the backmost layer gets (v'(0) > 0). Correction
layers (external depth maps, e.g. a face modelled elsewhere) are then mixed in, each resampled
into its box on the grid, with its mask feathered over ``blend_px`` pixels (a smoothstep from the
mask's edge inwards), so the seams are blended.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def biased_gamma(u: np.ndarray, gamma: float, bias: float) -> np.ndarray:
    """``v(u)`` of the module docstring on u in [0, 1]; the identity for gamma 1."""
    if not gamma > 0 or not bias >= 0:
        raise ValueError(f"gamma must be > 0 and bias >= 0, got {gamma!r}, {bias!r}")
    u = np.clip(np.asarray(u, dtype=np.float64), 0.0, 1.0)
    if gamma == 1.0:
        return u
    lo = bias**gamma
    return ((u + bias) ** gamma - lo) / ((1.0 + bias) ** gamma - lo)


def scale_layers(
    layers: np.ndarray, *, relief_mm: float, gamma: float = 1.0, bias: float = 0.25
) -> tuple[np.ndarray, float]:
    """Height above the base, mm, of a height map in layers, and the mean layer thickness.

    Parameters
    ----------
    layers : (H, W) float ndarray
        Height in layers (0 at the back).
    relief_mm : float
        Height the highest layer reaches.
    gamma, bias : float
        The biased gamma (1: layers of equal thickness).

    Returns
    -------
    (H, W) float32 ndarray, float
        Height in mm, and ``relief_mm / highest layer`` (``relief_mm`` for a flat map).
    """
    layers = np.asarray(layers, dtype=np.float64)
    top = float(layers.max()) if layers.size else 0.0
    if top <= 0:
        return np.zeros(layers.shape, dtype=np.float32), float(relief_mm)
    v = biased_gamma(layers / top, gamma, bias)
    return (relief_mm * v).astype(np.float32), float(relief_mm / top)


@dataclass(frozen=True, eq=False)
class Correction:
    """One external depth map, placed on the grid.

    ``box`` is (row, col, rows, cols) of the map's extent in grid pixels (floats: the map's
    top-left corner and size); ``depth`` and ``mask`` are in [0, 1] on the map's own pixels.
    """

    depth: np.ndarray  # (h, w) float, 0..1
    mask: np.ndarray | None  # (h, w) float, 0..1, or None: the whole map
    box: tuple[float, float, float, float]
    depth_mm: float  # height of a map value 1
    weight: float = 1.0
    blend_px: float = 0.0


def _resample(values: np.ndarray, box: tuple[float, float, float, float], rows, cols) -> np.ndarray:
    """Bilinear samples of a map stretched over ``box`` at grid pixel centres ``rows`` x ``cols``."""
    from scipy import ndimage

    r0, c0, h, w = box
    src_h, src_w = values.shape
    sy = (rows + 0.5 - r0) / h * src_h - 0.5
    sx = (cols + 0.5 - c0) / w * src_w - 0.5
    yy, xx = np.meshgrid(sy, sx, indexing="ij")
    return ndimage.map_coordinates(values.astype(np.float64), [yy, xx], order=1, mode="nearest")


def correction_layer(correction: Correction, shape: tuple[int, int]) -> np.ndarray:
    """(H, W) float32 height a correction adds, mm: weight * feathered mask * depth * depth_mm."""
    from scipy import ndimage

    c = correction
    r0, c0, h, w = c.box
    if not (h > 0 and w > 0):
        raise ValueError(f"box size must be > 0, got {h!r} x {w!r}")
    out = np.zeros(shape, dtype=np.float32)
    top, left = max(int(np.floor(r0)), 0), max(int(np.floor(c0)), 0)
    bottom, right = min(int(np.ceil(r0 + h)), shape[0]), min(int(np.ceil(c0 + w)), shape[1])
    if top >= bottom or left >= right:
        return out
    rows = np.arange(top, bottom, dtype=np.float64)
    cols = np.arange(left, right, dtype=np.float64)
    # Pixel centres inside the box only.
    inside = ((rows + 0.5 > r0) & (rows + 0.5 < r0 + h))[:, None] & (
        (cols + 0.5 > c0) & (cols + 0.5 < c0 + w)
    )[None, :]
    depth = _resample(np.asarray(c.depth, dtype=np.float64), c.box, rows, cols)
    mask = np.ones_like(depth) if c.mask is None else np.clip(_resample(c.mask, c.box, rows, cols), 0, 1)
    mask = np.where(inside, mask, 0.0)
    if c.blend_px > 0:
        # Distance from the mask's edge inwards (the crop padded, so the box edge counts).
        solid = np.pad(mask > 0.5, 1)
        dist = ndimage.distance_transform_edt(solid)[1:-1, 1:-1]
        ramp = np.clip(dist / c.blend_px, 0.0, 1.0)
        mask = mask * ramp * ramp * (3.0 - 2.0 * ramp)
    out[top:bottom, left:right] = (c.weight * c.depth_mm * mask * depth).astype(np.float32)
    return out
