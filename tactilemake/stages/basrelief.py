"""Depth compression of a view into a bas-relief, in the gradient domain (after Weyrich et al. 2007,
"Digital bas-relief from 3D scenes", and Kerber et al. 2009, "Feature sensitive bas relief
generation"), and the plain linear scale it is measured against.

The gradient method works on the slopes of the visible surface, the background filled with
the height of the nearest object sample (so the outline carries no jump); slopes steeper than
``max_slope`` (occluding contours: a seat in front of a leg) are clipped, every slope is attenuated by
``log(1 + a s) / a`` (small slopes nearly kept, large ones strongly reduced, Weyrich's
compression), and the fine part of the field (what a Gaussian of ``detail_mm`` does not keep) is
boosted by ``detail_gain`` (Kerber's unsharp masking of the gradients). The Poisson equation
``laplace(r) = div(g)`` is solved back with a DCT (Neumann boundary), and the result scaled into
``relief_mm``. The outline then rises by at most ``wall_mm`` (a low, feelable step, never a
cliff), climbing on at ``outline_slope`` inside it.
"""

from __future__ import annotations

import numpy as np


def solve_poisson(gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """The least-squares surface of given forward differences, by DCT (Neumann boundary).

    Parameters
    ----------
    gx : (H, W - 1) float64, wanted ``r[:, 1:] - r[:, :-1]``
    gy : (H - 1, W) float64, wanted ``r[1:, :] - r[:-1, :]``

    Returns
    -------
    (H, W) float64, mean 0.
    """
    from scipy.fft import dctn, idctn

    rows, cols = gy.shape[0] + 1, gx.shape[1] + 1
    div = np.zeros((rows, cols))
    div[:, :-1] += gx
    div[:, 1:] -= gx
    div[:-1, :] += gy
    div[1:, :] -= gy
    spec = dctn(div, type=2, norm="ortho", workers=1)
    ky = 2.0 * np.cos(np.pi * np.arange(rows) / rows) - 2.0
    kx = 2.0 * np.cos(np.pi * np.arange(cols) / cols) - 2.0
    denom = ky[:, None] + kx[None, :]
    denom[0, 0] = 1.0
    spec /= denom
    spec[0, 0] = 0.0
    return np.asarray(idctn(spec, type=2, norm="ortho", workers=1))


def compress_gradients(
    height_mm: np.ndarray,
    covered: np.ndarray,
    *,
    pixel_mm: float,
    compression: float,
    max_slope: float,
    detail_gain: float,
    detail_mm: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The attenuated and detail-boosted gradient field of a view, in mm per sample.

    Returns ``(gx (H, W - 1), gy (H - 1, W))``.
    """
    from scipy.ndimage import distance_transform_edt, gaussian_filter

    h = np.asarray(height_mm, dtype=np.float64)
    if not covered.all():
        # The background takes the height of the nearest object sample: a scalar field, so its
        # gradient stays integrable, the outline carries no jump and every part of the object
        # keeps its place in depth against the others (jumps across the background are
        # occluding contours like any other).
        _, (ri, ci) = distance_transform_edt(~covered, return_indices=True)
        h = h[ri, ci]
    out = []
    for axis in (1, 0):
        s = np.diff(h, axis=axis) / pixel_mm  # slope, dimensionless
        s = np.sign(s) * np.log1p(compression * np.minimum(np.abs(s), max_slope)) / compression
        if detail_gain != 1.0 and detail_mm > 0:
            smooth = gaussian_filter(s, detail_mm / pixel_mm, mode="nearest", truncate=3.0)
            s = smooth + detail_gain * (s - smooth)
        out.append(s * pixel_mm)
    return out[0], out[1]


def _shape_relief(
    core: np.ndarray,
    covered: np.ndarray,
    *,
    pixel_mm: float,
    relief_mm: float,
    wall_mm: float,
    outline_slope: float,
) -> np.ndarray:
    """Heights above the base: 0 on the background; on the object ``wall_mm`` plus ``core``
    (0..1) scaled into the rest of ``relief_mm``, held under a ramp that rises from ``wall_mm``
    at the outline by ``outline_slope``, so no wall at the outline is taller than ``wall_mm``."""
    from scipy.ndimage import distance_transform_edt

    wall = min(wall_mm, relief_mm)
    z = wall + (relief_mm - wall) * np.clip(core, 0.0, 1.0)
    if not covered.all():
        inside = distance_transform_edt(covered) * pixel_mm  # distance to the nearest background sample
        z = np.minimum(z, wall + outline_slope * np.maximum(inside - pixel_mm, 0.0))
    return np.where(covered, z, 0.0)


def gradient_relief(
    height_mm: np.ndarray,
    covered: np.ndarray,
    *,
    pixel_mm: float,
    relief_mm: float,
    wall_mm: float,
    outline_slope: float = 1.0,
    compression: float = 5.0,
    max_slope: float = 5.0,
    detail_gain: float = 2.0,
    detail_mm: float = 3.0,
) -> np.ndarray:
    """A bas-relief of a view by gradient-domain compression (see the module docstring).

    Parameters
    ----------
    height_mm : (H, W) float, the visible surface's height towards the viewer, mm
    covered : (H, W) bool, where the object is seen
    pixel_mm : sample spacing
    relief_mm : height of the relief's highest point above the background
    wall_mm : the highest step allowed at the outline
    outline_slope : the steepest rise (mm per mm) of the relief inside the outline beyond ``wall_mm``
    compression : Weyrich's attenuation ``a``: larger flattens steep slopes more
    max_slope : slopes beyond this are occluding contours, clipped to it before attenuation
    detail_gain : factor on the fine part of the slopes (1: none)
    detail_mm : size of what counts as fine detail (Gaussian sigma)

    Returns
    -------
    (H, W) float64 heights above the base, 0 on the background, at most ``relief_mm``.
    """
    height_mm = np.asarray(height_mm, dtype=np.float64)
    covered = np.asarray(covered, dtype=bool)
    if height_mm.shape != covered.shape or height_mm.ndim != 2:
        raise ValueError(f"height_mm {height_mm.shape} and covered {covered.shape} must be one (H, W) shape")
    if not covered.any():
        return np.zeros(height_mm.shape)
    gx, gy = compress_gradients(
        height_mm,
        covered,
        pixel_mm=pixel_mm,
        compression=compression,
        max_slope=max_slope,
        detail_gain=detail_gain,
        detail_mm=detail_mm,
    )
    r = solve_poisson(gx, gy)
    r = r - float(r[covered].min())
    top = float(r[covered].max())
    core = r / top if top > 0 else np.zeros_like(r)
    return _shape_relief(
        core, covered, pixel_mm=pixel_mm, relief_mm=relief_mm, wall_mm=wall_mm, outline_slope=outline_slope
    )


def linear_relief(
    height_mm: np.ndarray,
    covered: np.ndarray,
    *,
    pixel_mm: float,
    relief_mm: float,
    wall_mm: float,
    outline_slope: float = 1.0,
) -> np.ndarray:
    """The plain linear scale of the visible heights into ``relief_mm``, with the same outline
    handling as :func:`gradient_relief` (the baseline it is compared with)."""
    height_mm = np.asarray(height_mm, dtype=np.float64)
    covered = np.asarray(covered, dtype=bool)
    if not covered.any():
        return np.zeros(height_mm.shape)
    lo, hi = float(height_mm[covered].min()), float(height_mm[covered].max())
    core = (height_mm - lo) / (hi - lo) if hi > lo else np.ones_like(height_mm)
    return _shape_relief(
        core, covered, pixel_mm=pixel_mm, relief_mm=relief_mm, wall_mm=wall_mm, outline_slope=outline_slope
    )
