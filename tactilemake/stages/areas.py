"""Areas of an edge image (Reichinger et al. 2011, section 4.1).

Areas are the 4-connected components of non-border pixels; a named area is the
component holding its seed. Border pixels, and unnamed specks too small to matter,
take the label of the nearest area, so the height map has no gaps and cut lines run
along the middle of each drawn border.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from tactilemake.errors import InputError

FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)


@dataclass(frozen=True)
class Areas:
    """Result of :func:`label_areas`."""

    labels: np.ndarray  # (H, W) int32: 1..n_named for named areas, then unnamed ones
    names: tuple[str, ...]  # names[k - 1] is label k for named areas
    unnamed: tuple[tuple[int, int, int], ...]  # (label, row, col) of a pixel in each unnamed area


def label_areas(
    border: np.ndarray,
    seeds: Mapping[str, tuple[int, int]],
    *,
    merge_below_px: int = 0,
) -> Areas:
    """Label the areas of an edge image and fill its borders.

    Parameters
    ----------
    border : (H, W) bool ndarray
        True on border pixels.
    seeds : mapping of str to (row, col)
        One seed pixel per named area, in spec order.
    merge_below_px : int, optional
        Unnamed components with fewer pixels join the nearest area like borders do;
        larger unnamed components become areas of their own (on layer 0).

    Returns
    -------
    Areas

    Raises
    ------
    InputError
        With field ``areas.<name>``: a seed outside the image, on a border pixel, or in
        the same component as another seed.
    """
    from scipy import ndimage

    if border.ndim != 2 or border.dtype != bool:
        raise ValueError(f"border must be a 2-D bool array, got {border.dtype} with shape {border.shape}")
    rows, cols = border.shape
    comp, n_comp = ndimage.label(~border, structure=FOUR)
    owner: dict[int, str] = {}
    for name, (r, c) in seeds.items():
        if not (0 <= r < rows and 0 <= c < cols):
            raise InputError(
                f"areas.{name}",
                f"seed lies outside the edge image ({cols} x {rows} pixels); move it inside",
            )
        k = int(comp[r, c])
        if k == 0:
            raise InputError(
                f"areas.{name}", "seed lies on a border pixel; move it into the interior of the area"
            )
        if k in owner:
            raise InputError(
                f"areas.{name}",
                f"seed lies in the same area as {owner[k]!r}; an unbroken border must separate them",
            )
        owner[k] = name
    sizes = np.bincount(comp.ravel(), minlength=n_comp + 1)
    remap = np.zeros(n_comp + 1, dtype=np.int32)
    names = tuple(seeds)
    for i, name in enumerate(names):
        remap[next(k for k, v in owner.items() if v == name)] = i + 1
    unnamed_ids = [k for k in range(1, n_comp + 1) if k not in owner and sizes[k] >= merge_below_px]
    remap[unnamed_ids] = np.arange(len(names) + 1, len(names) + 1 + len(unnamed_ids), dtype=np.int32)
    labels = remap[comp]
    unnamed = []
    if unnamed_ids:
        where = ndimage.find_objects(comp)
        for k in unnamed_ids:
            sl = where[k - 1]
            sub = comp[sl] == k
            r, c = np.unravel_index(int(np.argmax(sub)), sub.shape)
            unnamed.append((int(remap[k]), int(r + sl[0].start), int(c + sl[1].start)))
    labels = fill_borders(labels)
    return Areas(labels, names, tuple(unnamed))


def fill_borders(labels: np.ndarray) -> np.ndarray:
    """Give every 0 pixel the label of the nearest non-zero pixel (ties: scipy's EDT order)."""
    from scipy import ndimage

    gaps = labels == 0
    if not gaps.any():
        return labels
    if gaps.all():
        raise InputError("source.edges", "the edge image has no area interiors (every pixel is a border)")
    # Only pixels near a gap matter: work on the gaps' bounding boxes would not bound
    # thick borders, so take the exact nearest-neighbour map once.
    idx = ndimage.distance_transform_edt(gaps, return_distances=False, return_indices=True)
    return labels[idx[0], idx[1]]
