"""Braille labels on a relief surface: where the ground is too rough for a block, and the flat
pads, domed dots and raised lead lines that render placed labels into the height field.

Coordinates are picture mm with y pointing down from the grid's first row: sample ``(row, col)``
sits at ``x = col * pixel_mm``, ``y = row * pixel_mm`` (the surface's row 0 is the far edge, so a
block at the top of the picture is at the far edge of the solid, as a sighted visitor sees it).
Numbers (BANA): domes of 1.44 mm base and 0.48 mm height on flat ground, lead lines at least
0.5 mm wide.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactilemake.stages.braille_cells import Cells, domes, dot_centres

#: The coarsest grid that holds a domed dot: a 1.44 mm dot is then about 6 samples across.
COARSEST_DOT_MM = 0.25

#: The BANA cell the labels use (dot base 1.44 mm, height 0.48 mm, pitches 2.5 / 6.2 / 10 mm).
BANA = Cells()


@dataclass(frozen=True)
class Block:
    """One block to render: braille ``lines`` at top-left ``at_mm`` of ``size_mm``, and the raised
    lead line ``lead_mm`` ((x, y) points, empty when the block sits in its area)."""

    lines: tuple[str, ...]
    at_mm: tuple[float, float]
    size_mm: tuple[float, float]
    lead_mm: tuple[tuple[float, float], ...] = ()


def rough_ground(z_mm: np.ndarray, pixel_mm: float, *, bump_mm: float, window_mm: float) -> np.ndarray:
    """(H, W) bool, True where the ground is not flat enough for braille: the heights within a
    ``window_mm`` square around the sample span more than ``bump_mm`` (raised lines, steps
    between layers, strong texture).

    Parameters
    ----------
    z_mm : (H, W) float array, heights in mm.
    pixel_mm : grid spacing, mm.
    bump_mm : largest height range, mm, that a label's flat pad may level.
    window_mm : side of the square the range is taken over, mm.
    """
    from scipy import ndimage

    if pixel_mm <= 0:
        raise ValueError(f"pixel_mm must be positive, got {pixel_mm}")
    z = np.asarray(z_mm, dtype=np.float32)
    size = max(3, round(window_mm / pixel_mm) | 1)
    span = ndimage.maximum_filter(z, size=size, mode="nearest") - ndimage.minimum_filter(
        z, size=size, mode="nearest"
    )
    return np.asarray(span > bump_mm)


def _window(
    shape: tuple[int, int], pixel_mm: float, lo_mm: tuple[float, float], hi_mm: tuple[float, float]
) -> tuple[slice, slice]:
    """Rows and columns of the samples within the (x, y) box from ``lo_mm`` to ``hi_mm``."""
    r0 = max(0, int(np.floor(lo_mm[1] / pixel_mm)))
    r1 = min(shape[0], int(np.ceil(hi_mm[1] / pixel_mm)) + 1)
    c0 = max(0, int(np.floor(lo_mm[0] / pixel_mm)))
    c1 = min(shape[1], int(np.ceil(hi_mm[0] / pixel_mm)) + 1)
    return slice(r0, max(r0, r1)), slice(c0, max(c0, c1))


def _box_distance(
    rows: slice, cols: slice, pixel_mm: float, lo_mm: tuple[float, float], hi_mm: tuple[float, float]
) -> np.ndarray:
    """Distance, mm, of each sample of the window from the box (0 inside it)."""
    y = np.arange(rows.start, rows.stop) * pixel_mm
    x = np.arange(cols.start, cols.stop) * pixel_mm
    dy = np.maximum(np.maximum(lo_mm[1] - y, y - hi_mm[1]), 0.0)
    dx = np.maximum(np.maximum(lo_mm[0] - x, x - hi_mm[0]), 0.0)
    return np.asarray(np.hypot(dy[:, None], dx[None, :]))


def _segment_distance(
    rows: slice, cols: slice, pixel_mm: float, a: tuple[float, float], b: tuple[float, float]
) -> np.ndarray:
    """Distance, mm, of each sample of the window from the segment a-b."""
    y = np.arange(rows.start, rows.stop)[:, None] * pixel_mm
    x = np.arange(cols.start, cols.stop)[None, :] * pixel_mm
    ax, ay = a
    vx, vy = b[0] - ax, b[1] - ay
    length2 = vx * vx + vy * vy
    t = np.zeros_like(x * y) if length2 == 0 else np.clip(((x - ax) * vx + (y - ay) * vy) / length2, 0, 1)
    return np.asarray(np.hypot(x - (ax + t * vx), y - (ay + t * vy)))


def label_surface(
    z_mm: np.ndarray,
    pixel_mm: float,
    base_mm: float,
    blocks: Sequence[Block],
    *,
    cells: Cells = BANA,
    pad_mm: float = 0.75,
    blend_mm: float = 0.75,
    lead_width_mm: float = 0.8,
    lead_height_mm: float = 0.5,
) -> np.ndarray:
    """The surface with every block rendered: a flat pad ``pad_mm`` beyond the block's dots, at
    the median height of the ground under it and blended into the ground over ``blend_mm``
    (smoothstep), domed dots on the pad, and each lead line raised ``lead_height_mm`` above the
    ground, ``lead_width_mm`` wide at half its height, stopping at the pad.

    Parameters
    ----------
    z_mm : (H, W) float array, heights in mm, every value >= ``base_mm``.
    pixel_mm : grid spacing, mm.
    base_mm : the plate under the relief; nothing is cut below it.
    blocks : the blocks, in picture mm (x right, y down from row 0).

    Returns
    -------
    (H, W) float32 heights, mm.
    """
    if pixel_mm <= 0:
        raise ValueError(f"pixel_mm must be positive, got {pixel_mm}")
    if lead_width_mm < 0.5:
        raise ValueError(
            f"lead_width_mm must be at least 0.5 (a line a finger can follow), got {lead_width_mm}"
        )
    ground = np.asarray(z_mm, dtype=np.float32)
    out = ground.copy()
    shape = (int(out.shape[0]), int(out.shape[1]))
    pads: list[tuple[tuple[float, float], tuple[float, float]]] = []
    for block in blocks:
        lo = (block.at_mm[0] - pad_mm, block.at_mm[1] - pad_mm)
        hi = (block.at_mm[0] + block.size_mm[0] + pad_mm, block.at_mm[1] + block.size_mm[1] + pad_mm)
        pads.append((lo, hi))
        inner = _window(shape, pixel_mm, lo, hi)
        if inner[0].stop <= inner[0].start or inner[1].stop <= inner[1].start:
            continue
        level = max(float(np.median(ground[inner])), base_mm)  # from the ground, not earlier pads
        reach = blend_mm + pixel_mm
        rows, cols = _window(shape, pixel_mm, (lo[0] - reach, lo[1] - reach), (hi[0] + reach, hi[1] + reach))
        d = _box_distance(rows, cols, pixel_mm, lo, hi)
        s = np.clip(1.0 - d / blend_mm, 0.0, 1.0) if blend_mm > 0 else (d == 0).astype(np.float64)
        w = s * s * (3.0 - 2.0 * s)  # smoothstep: no crease where the pad meets the ground
        out[rows, cols] = (out[rows, cols] * (1.0 - w) + level * w).astype(np.float32)
    half, soft = lead_width_mm / 2, min(0.15, lead_width_mm / 4)
    for block, (lo, hi) in zip(blocks, pads, strict=True):
        raised: np.ndarray | None = None
        for a, b in zip(block.lead_mm, block.lead_mm[1:], strict=False):
            reach = half + soft + pixel_mm
            rows, cols = _window(
                shape,
                pixel_mm,
                (min(a[0], b[0]) - reach, min(a[1], b[1]) - reach),
                (max(a[0], b[0]) + reach, max(a[1], b[1]) + reach),
            )
            d = _segment_distance(rows, cols, pixel_mm, a, b)
            # Half height at d = half: a rounded edge 2 * soft wide.
            h = lead_height_mm * np.clip((half + soft - d) / (2 * soft), 0.0, 1.0)
            h[_box_distance(rows, cols, pixel_mm, lo, hi) == 0] = 0.0  # the pad stays flat
            if raised is None:
                raised = np.zeros(shape, dtype=np.float32)
            raised[rows, cols] = np.maximum(raised[rows, cols], h)
        if raised is not None:
            out += raised
    dome_reach = cells.dot_base_mm
    for block in blocks:
        centres = dot_centres(list(block.lines), *block.at_mm, cells)
        if len(centres) == 0:
            continue
        lo = (float(centres[:, 0].min()) - dome_reach, float(centres[:, 1].min()) - dome_reach)
        hi = (float(centres[:, 0].max()) + dome_reach, float(centres[:, 1].max()) + dome_reach)
        rows, cols = _window(shape, pixel_mm, lo, hi)
        local = centres - np.array([cols.start * pixel_mm, rows.start * pixel_mm])
        out[rows, cols] += domes((rows.stop - rows.start, cols.stop - cols.start), pixel_mm, local, cells)
    return np.maximum(out, np.float32(base_mm))
