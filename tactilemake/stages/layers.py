"""Layers of a flat layered depth diagram (Reichinger et al. 2011, section 4.5, flat areas).

Layer ``l`` is every pixel whose height is at least ``l``; each 4-connected piece
of it is cut along its outline. Outlines are traced between pixel centres
(marching squares) and simplified to a tolerance well under a laser's kerf.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactilemake.stages.areas import FOUR

#: Narrowest label, as a fraction of the requested label height, before a piece goes unlabelled.
MIN_LABEL_FRACTION = 0.4
#: Width of one character of the engraving font, relative to its height (with spacing).
CHAR_WIDTH = 0.75


@dataclass(frozen=True)
class Piece:
    """One piece to cut: an outline with holes, and where its number is engraved."""

    number: int  # 1-based within its layer
    outer: np.ndarray  # (n, 2) float, (x, y) mm, closed implicitly
    holes: tuple[np.ndarray, ...]  # each (m, 2) float, (x, y) mm
    areas: tuple[int, ...]  # labels of the areas the piece shows
    area_mm2: float
    label_xy: tuple[float, float] | None  # centre of the engraved number, mm
    label_mm: float  # text height of the engraved number (0 when unlabelled)


@dataclass(frozen=True)
class Layer:
    index: int  # 0 is the base sheet
    pieces: tuple[Piece, ...]


def _rings(mask: np.ndarray, tolerance_px: float) -> list[np.ndarray]:
    """Closed boundary rings (row, col) of a padded bool mask, simplified."""
    from skimage.measure import approximate_polygon, find_contours

    rings = []
    for ring in find_contours(mask.astype(np.uint8), 0.5):
        if len(ring) < 4:
            continue
        simple = approximate_polygon(ring, tolerance_px) if tolerance_px > 0 else ring
        rings.append(simple[:-1] if np.array_equal(simple[0], simple[-1]) else simple)
    return rings


def _signed_area(ring: np.ndarray) -> float:
    x, y = ring[:, 1], ring[:, 0]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _label_spot(
    inside: np.ndarray, covered: np.ndarray, need_px: float
) -> tuple[tuple[float, float] | None, float]:
    """Best engraving spot in a piece: under the next layer if room, else anywhere inside.

    Returns the (row, col) of the spot and the radius (px) available there.
    """
    from scipy import ndimage

    # Half resolution is plenty to place a label and keeps big pieces cheap.
    step = 2 if inside.size > 40_000 else 1
    best: tuple[tuple[float, float] | None, float] = (None, 0.0)
    for region in (inside & covered, inside):
        sub = region[::step, ::step]
        if not sub.any():
            continue
        dist = ndimage.distance_transform_edt(np.pad(sub, 1))[1:-1, 1:-1]
        i = int(np.argmax(dist))
        r, c = np.unravel_index(i, dist.shape)
        radius = float(dist[r, c]) * step - step
        spot = ((r * step) + (step - 1) / 2, (c * step) + (step - 1) / 2)
        if radius >= need_px:
            return spot, radius
        if radius > best[1]:
            best = (spot, radius)
    return best


def extract_layers(
    labels: np.ndarray,
    heights: np.ndarray,
    *,
    pixel_mm: float,
    simplify_mm: float = 0.05,
    label_mm: float = 4.0,
) -> list[Layer]:
    """Cut outlines of every layer of a flat layered depth diagram.

    Parameters
    ----------
    labels : (H, W) int ndarray
        Area label per pixel (no zeros: borders filled), as from :func:`label_areas`.
    heights : (n_labels + 1,) int ndarray
        Height in layers per label; ``heights[0]`` is unused.
    pixel_mm : float
        Size of one pixel on the object.
    simplify_mm : float, optional
        Largest distance a simplified outline may stray from the traced one.
    label_mm : float, optional
        Height of the engraved piece number; smaller where a piece is narrow.

    Returns
    -------
    list of Layer
        Layers 0 .. max height; layer 0 is the full base sheet.
    """
    from scipy import ndimage

    if labels.ndim != 2:
        raise ValueError(f"labels must be 2-D, got shape {labels.shape}")
    if heights.ndim != 1 or heights.shape[0] <= int(labels.max()):
        raise ValueError(f"heights needs one value per label, got shape {heights.shape}")
    if pixel_mm <= 0:
        raise ValueError(f"pixel_mm must be positive, got {pixel_mm}")
    hmap = heights.astype(np.int32)[labels]  # (H, W) int
    top = int(hmap.max())
    tolerance_px = simplify_mm / pixel_mm
    layers = []
    for level in range(top + 1):
        mask = hmap >= level
        covered = hmap >= level + 1
        pieces_lab, _n = ndimage.label(mask, structure=FOUR)
        pieces = []
        for k, sl in enumerate(ndimage.find_objects(pieces_lab), start=1):
            rs = slice(max(sl[0].start - 1, 0), sl[0].stop + 1)
            cs = slice(max(sl[1].start - 1, 0), sl[1].stop + 1)
            inside = pieces_lab[rs, cs] == k
            rings = _rings(np.pad(inside, 1), tolerance_px)
            offset = np.array([rs.start - 1, cs.start - 1], dtype=float)
            rings = [ring + offset for ring in rings]
            areas = [abs(_signed_area(r)) for r in rings]
            outer_i = int(np.argmax(areas))
            to_mm = lambda ring: np.column_stack(  # noqa: E731
                [(ring[:, 1] + 0.5) * pixel_mm, (ring[:, 0] + 0.5) * pixel_mm]
            )
            label_text_px = label_mm / pixel_mm
            need = 0.5 * label_text_px * max(1.0, CHAR_WIDTH * len(f"{level}.{k}")) + 1
            spot, radius = _label_spot(inside, covered[rs, cs], need)
            size = label_mm * min(1.0, radius / need) if spot is not None else 0.0
            if size < MIN_LABEL_FRACTION * label_mm:
                spot, size = None, 0.0
            pieces.append(
                Piece(
                    number=k,
                    outer=to_mm(rings[outer_i]),
                    holes=tuple(to_mm(r) for i, r in enumerate(rings) if i != outer_i),
                    areas=tuple(int(a) for a in np.unique(labels[rs, cs][inside])),
                    area_mm2=float(inside.sum()) * pixel_mm**2,
                    label_xy=None
                    if spot is None
                    else ((spot[1] + cs.start + 0.5) * pixel_mm, (spot[0] + rs.start + 0.5) * pixel_mm),
                    label_mm=size,
                )
            )
        layers.append(Layer(level, tuple(pieces)))
    return layers
