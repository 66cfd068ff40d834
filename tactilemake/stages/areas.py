"""Areas of an edge image (Reichinger et al. 2011, sections 4.1 and 4.4).

Areas are the 4-connected components of flat-interior pixels and of bend-interior
pixels; a named area is the component holding its seed. Bend-interior and
bend-border pixels that touch form one bend group: a sheet that bends smoothly
between its neighbours. Border pixels, and unnamed specks too small to matter, take
the label of the nearest area, so the height map has no gaps and cut lines run
along the middle of each drawn border.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np

from tactilemake.core.errors import AreaProblem, DrawingProblem
from tactilemake.core.pixels import BEND, BEND_BORDER, BORDER, FLAT, FOUR


@dataclass(frozen=True)
class Areas:
    """Result of :func:`label_areas`."""

    labels: np.ndarray  # (H, W) int32: 1..n_named for named areas, then unnamed ones
    names: tuple[str, ...]  # names[k - 1] is label k for named areas
    unnamed: tuple[tuple[int, int, int], ...]  # (label, row, col) of an inner pixel of each unnamed area
    bend: np.ndarray  # (n_labels + 1,) bool: the label is a bend area
    cut: np.ndarray  # (H, W) bool: black border pixels, across which nothing is continuous
    group: np.ndarray  # (n_labels + 1,) int32: bend group of a bend area (1..), 0 for flat areas


def interiors(state: np.ndarray) -> tuple[np.ndarray, int, int]:
    """4-connected components of flat interiors, then of bend interiors, in one id space.

    Returns the (H, W) int32 component map (0 on borders), the number of flat components
    and the number of all components.
    """
    from scipy import ndimage

    flat_comp, n_flat = ndimage.label(state == FLAT, structure=FOUR)
    bend_comp, n_bend = ndimage.label(state == BEND, structure=FOUR)
    comp = np.where(bend_comp > 0, bend_comp + n_flat, flat_comp).astype(np.int32)
    return comp, n_flat, n_flat + n_bend


def seed_problem(state: np.ndarray, comp: np.ndarray, r: int, c: int, owner: Mapping[int, str]) -> str | None:
    """Why a seed pixel cannot name an area, or None if it can."""
    rows, cols = state.shape
    if not (0 <= r < rows and 0 <= c < cols):
        return f"seed lies outside the edge image ({cols} x {rows} pixels); move it inside"
    k = int(comp[r, c])
    if k == 0:
        kind = "bend border" if state[r, c] == BEND_BORDER else "border"
        return f"seed lies on a {kind} pixel; move it into the interior of the area"
    if k in owner:
        return f"seed lies in the same area as {owner[k]!r}; an unbroken border must separate them"
    return None


def _inner_pixel(comp: np.ndarray, k: int, sl: tuple[slice, slice]) -> tuple[int, int]:
    """The pixel of component ``k`` farthest from its edge: a good seed to name it by."""
    from scipy import ndimage

    sub = np.pad(comp[sl] == k, 1)
    dist = ndimage.distance_transform_cdt(sub)
    r, c = np.unravel_index(int(np.argmax(dist)), dist.shape)
    return int(r - 1 + sl[0].start), int(c - 1 + sl[1].start)


def label_areas(
    state: np.ndarray,
    seeds: Mapping[str, tuple[int, int]],
    *,
    merge_below_px: int = 0,
    bend_names: Collection[str] = (),
) -> Areas:
    """Label the areas of an edge image, group bends and fill borders.

    Parameters
    ----------
    state : (H, W) bool or uint8 ndarray
        True on border pixels (a plain edge image), or pixel states FLAT, BORDER,
        BEND, BEND_BORDER as in :mod:`tactilemake.core.pixels`.
    seeds : mapping of str to (row, col)
        One seed pixel per named area, in spec order.
    merge_below_px : int, optional
        Unnamed components with fewer pixels join the nearest area like borders do;
        larger unnamed components become areas of their own (flat ones on layer 0).
    bend_names : collection of str, optional
        Named areas drawn flat that are to be bend areas.

    Returns
    -------
    Areas

    Raises
    ------
    AreaProblem
        A seed outside the image, on a border pixel, or in the same component as another
        seed.
    """
    from scipy import ndimage

    if state.ndim != 2 or state.dtype not in (np.bool_, np.uint8):
        raise ValueError(
            f"state must be a 2-D bool or uint8 array, got {state.dtype} with shape {state.shape}"
        )
    if state.dtype == np.bool_:
        state = np.where(state, BORDER, FLAT).astype(np.uint8)
    comp, n_flat, n_comp = interiors(state)
    owner: dict[int, str] = {}
    for name, (r, c) in seeds.items():
        problem = seed_problem(state, comp, r, c, owner)
        if problem:
            raise AreaProblem(name, problem)
        owner[int(comp[r, c])] = name
    by_name = {v: k for k, v in owner.items()}
    names = tuple(seeds)
    sizes = np.bincount(comp.ravel(), minlength=n_comp + 1)
    remap = np.zeros(n_comp + 1, dtype=np.int32)
    for i, name in enumerate(names):
        remap[by_name[name]] = i + 1
    unnamed_ids = [k for k in range(1, n_comp + 1) if k not in owner and sizes[k] >= merge_below_px]
    remap[unnamed_ids] = np.arange(len(names) + 1, len(names) + 1 + len(unnamed_ids), dtype=np.int32)
    n_labels = len(names) + len(unnamed_ids)
    labels = remap[comp]

    is_bend = np.zeros(n_labels + 1, dtype=bool)
    is_bend[remap[n_flat + 1 :]] = True
    for name in bend_names:
        is_bend[remap[by_name[name]]] = True
    is_bend[0] = False
    # Bend groups: bend interiors (drawn or named) and bend borders that touch.
    red = state == BEND_BORDER
    group = np.zeros(n_labels + 1, dtype=np.int32)
    bend_px = is_bend[labels]
    if is_bend.any():
        groups, _ = ndimage.label(bend_px | red, structure=FOUR)
        group[labels[bend_px]] = groups[bend_px]
    # Renumber groups 1.. in label order, so numbering does not depend on raster order.
    order = {g: i + 1 for i, g in enumerate(dict.fromkeys(int(g) for g in group[1:] if g))}
    group = np.array([order.get(int(g), 0) for g in group], dtype=np.int32)

    unnamed = []
    if unnamed_ids:
        where = ndimage.find_objects(comp)
        for k in unnamed_ids:
            unnamed.append((int(remap[k]), *_inner_pixel(comp, k, where[k - 1])))

    # Bend borders go to the nearest bend area (a bend border inside no bend is a plain border),
    # then every other gap to the nearest area of any kind.
    bend_labels = np.where(bend_px, labels, 0)
    red &= labels == 0
    if red.any() and bend_px.any():
        red &= np.isin(groups, np.unique(groups[bend_px]))  # only the red lines that touch a bend
        labels = labels.copy()
        labels[red] = nearest_label(bend_labels, red)
    labels = fill_borders(labels)
    return Areas(labels, names, tuple(unnamed), is_bend, state == BORDER, group)


def nearest_label(labels: np.ndarray, where: np.ndarray, *, tile: int = 64, margin: int = 8) -> np.ndarray:
    """``fill_borders(labels)[where]``, computed in small windows around the pixels ``where``.

    Parameters
    ----------
    labels : (H, W) integer ndarray
        0 where a label is wanted, the label elsewhere.
    where : (H, W) bool ndarray
        The pixels asked about (the red bend borders: a small part of the image).
    tile : int, optional
        The pixels asked about are taken ``tile`` x ``tile`` pixels at a time.
    margin : int, optional
        First margin around the asked pixels of a tile, in pixels; doubled while too small.

    Returns
    -------
    (n,) ndarray
        The label of the nearest non-zero pixel at each ``where`` pixel, in row-major order,
        ties broken exactly as :func:`fill_borders` breaks them.

    A window's exact distance transform gives the whole image's answer at a pixel whose nearest
    non-zero pixel in the window is nearer than any pixel outside the window: every pixel that
    near lies inside, and scipy's transform chooses among the nearest by their order along rows
    and columns alone, which a window keeps. Where that is not shown, the window doubles its
    margin, up to the whole image.
    """
    from scipy import ndimage

    rows, cols = labels.shape
    rr, cc = np.nonzero(where)  # row-major, as labels[where]
    out = np.empty(rr.size, dtype=labels.dtype)
    if rr.size == 0:
        return out
    key = (rr // tile) * (cols // tile + 1) + cc // tile
    order = np.argsort(key, kind="stable")
    for part in np.split(order, np.flatnonzero(np.diff(key[order])) + 1):
        qr, qc = rr[part], cc[part]
        m = margin
        while True:
            r0, r1 = max(0, int(qr.min()) - m), min(rows, int(qr.max()) + 1 + m)
            c0, c1 = max(0, int(qc.min()) - m), min(cols, int(qc.max()) + 1 + m)
            whole = (r0, r1, c0, c1) == (0, rows, 0, cols)
            window = labels[r0:r1, c0:c1]
            if window.any():
                ft = ndimage.distance_transform_edt(window == 0, return_distances=False, return_indices=True)
                lr, lc = qr - r0, qc - c0
                nr, nc = ft[0][lr, lc], ft[1][lr, lc]
                d2 = (nr - lr) ** 2 + (nc - lc) ** 2
                # Distance to the nearest row or column the window cuts off (none at the image edge).
                room = np.full(lr.shape, rows + cols)
                if r0 > 0:
                    room = np.minimum(room, lr + 1)
                if r1 < rows:
                    room = np.minimum(room, (r1 - r0) - lr)
                if c0 > 0:
                    room = np.minimum(room, lc + 1)
                if c1 < cols:
                    room = np.minimum(room, (c1 - c0) - lc)
                if whole or bool((d2 < room**2).all()):
                    out[part] = window[nr, nc]
                    break
            elif whole:
                raise DrawingProblem("the edge image has no area interiors (every pixel is a border)")
            m *= 2
    return out


def fill_borders(labels: np.ndarray) -> np.ndarray:
    """Give every 0 pixel the label of the nearest non-zero pixel (ties: scipy's EDT order)."""
    from scipy import ndimage

    gaps = labels == 0
    if not gaps.any():
        return labels
    if gaps.all():
        raise DrawingProblem("the edge image has no area interiors (every pixel is a border)")
    idx = ndimage.distance_transform_edt(gaps, return_distances=False, return_indices=True)
    return labels[idx[0], idx[1]]
