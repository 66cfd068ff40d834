"""Height maps of the two tactile diagrams of Furferi et al. (2014): the tactile outline (3.1)
and the texturised pattern (3.2, eq. 2), from labelled areas.

Both raise the borders between areas as lines ``line_mm`` wide (the contour image C dilated
to C'), over a flat base; the pattern also raises a texture T_i in every area L_i, the area
first eroded so that the texture keeps ``gap_mm`` from the outline's edge. A Gaussian of
``smooth_mm`` rounds the sharp edges last, as the paper does. Pixels are antialiased: a pixel
the line's edge crosses rises by the part of it the line covers, so a straight line measures
``line_mm`` at half its height whatever the pixel size.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactilemake.stages.boundaries import band_coverage, border_distance


def _check(pixel_mm: float, **lengths: float) -> None:
    if not pixel_mm > 0:
        raise ValueError(f"pixel_mm must be greater than 0, got {pixel_mm!r}")
    for name, value in lengths.items():
        if not value >= 0:
            raise ValueError(f"{name} must be at least 0, got {value!r}")


def _smooth(height: np.ndarray, smooth_mm: float, pixel_mm: float) -> np.ndarray:
    from scipy.ndimage import gaussian_filter

    if smooth_mm <= 0:
        return height
    return gaussian_filter(height, smooth_mm / pixel_mm, mode="nearest", truncate=3.0)


def outline_coverage(
    labels: np.ndarray, pixel_mm: float, *, line_mm: float, frame: bool
) -> tuple[np.ndarray, np.ndarray]:
    """(coverage of the raised outline 0..1, distance to the border lines in mm), both (H, W) float32."""
    dist = border_distance(labels, pixel_mm, frame_mm=line_mm / 2 if frame else None)
    return band_coverage(dist, line_mm / 2, pixel_mm), dist


def outline_surface(
    labels: np.ndarray,
    pixel_mm: float,
    *,
    line_mm: float = 1.0,
    relief_mm: float = 0.8,
    base_mm: float = 2.0,
    smooth_mm: float = 0.15,
    frame: bool = True,
) -> np.ndarray:
    """The tactile outline (3.1): borders raised ``relief_mm`` over a ``base_mm`` plate.

    Parameters
    ----------
    labels : (H, W) integer ndarray
        Area label per pixel.
    pixel_mm : float
        Pixel size on the model.
    line_mm : float
        Width of a raised line (at half its height).
    relief_mm : float
        Height of the lines above the base.
    base_mm : float
        Thickness of the plate under them (> 0).
    smooth_mm : float
        Sigma of the Gaussian that rounds the lines' edges (0: sharp).
    frame : bool
        Also raise a frame line along the inside of the picture's edge.

    Returns
    -------
    (H, W) float32 ndarray
        Height of the top surface above the bed, mm (``base_mm`` where nothing is raised).
    """
    _check(pixel_mm, line_mm=line_mm, relief_mm=relief_mm, smooth_mm=smooth_mm)
    if not base_mm > 0:
        raise ValueError(f"base_mm must be greater than 0, got {base_mm!r}")
    cover, _ = outline_coverage(labels, pixel_mm, line_mm=line_mm, frame=frame)
    z = _smooth(cover * np.float32(relief_mm), smooth_mm, pixel_mm)
    return (z + np.float32(base_mm)).astype(np.float32)


def pattern_surface(
    labels: np.ndarray,
    textures: Sequence[str | None],
    pixel_mm: float,
    *,
    line_mm: float = 1.0,
    gap_mm: float = 2.0,
    outline_mm: float = 0.78,
    texture_mm: float = 0.6,
    base_mm: float = 2.0,
    smooth_mm: float = 0.15,
    frame: bool = True,
) -> np.ndarray:
    """The texturised pattern (3.2, eq. 2): outlines ``outline_mm`` high, textures ``texture_mm``.

    Parameters
    ----------
    labels : (H, W) integer ndarray
        Area label per pixel, 1..n.
    textures : sequence of str or None
        ``textures[k - 1]`` names the texture of label k (see
        :data:`tactilemake.stages.textures.TEXTURES`); None leaves the area flat.
    pixel_mm, line_mm, base_mm, smooth_mm, frame
        As for :func:`outline_surface`.
    gap_mm : float
        Free distance between a texture and the edge of the outline around it.
    outline_mm, texture_mm : float
        Heights of the outlines and of the textures above the base.

    Returns
    -------
    (H, W) float32 ndarray
        Height above the bed, mm.
    """
    from tactilemake.stages.textures import texture

    _check(
        pixel_mm,
        line_mm=line_mm,
        gap_mm=gap_mm,
        outline_mm=outline_mm,
        texture_mm=texture_mm,
        smooth_mm=smooth_mm,
    )
    if not base_mm > 0:
        raise ValueError(f"base_mm must be greater than 0, got {base_mm!r}")
    n = int(labels.max()) if labels.size else 0
    if len(textures) < n:
        raise ValueError(f"textures names {len(textures)} areas, but labels go up to {n}")
    cover, dist = outline_coverage(labels, pixel_mm, line_mm=line_mm, frame=frame)
    height = cover * np.float32(outline_mm)
    # L'_i: each area eroded so its texture keeps gap_mm from the outline's edge.
    room = band_coverage(-dist, -(line_mm / 2 + gap_mm), pixel_mm)  # 1 where dist >= line/2 + gap
    names = sorted({t for t in textures if t is not None})
    index = np.zeros(n + 1, dtype=np.int16)
    for k, t in enumerate(textures[:n], start=1):
        index[k] = names.index(t) + 1 if t is not None else 0
    which = index[labels]
    for i, name in enumerate(names, start=1):
        rows, cols = np.nonzero((which == i) & (room > 0))
        if not len(rows):
            continue
        x = (cols + 0.5) * pixel_mm
        y = (rows + 0.5) * pixel_mm
        t = texture(name).coverage(x, y, pixel_mm) * room[rows, cols]
        height[rows, cols] = np.maximum(height[rows, cols], t * np.float32(texture_mm))
    z = _smooth(height, smooth_mm, pixel_mm)
    return (z + np.float32(base_mm)).astype(np.float32)
