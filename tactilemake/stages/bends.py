"""Bend areas: smooth height interpolation between neighbours (Reichinger et al. 2011, 4.3-4.4).

For each bend group the surrounding flat pixels are grouped by height; a geodesic
distance transform inside the bend (so a spiral bend climbs along the spiral) gives
each bend pixel its distance to each height group, and the heights are blended with
inverse-distance weights of power ``t``. A planar bend fits one plane through the
surrounding pixels instead. Discontinuities inside a bend (areas separated by bend
borders, with relative heights) are handled on the ground layer: neighbours' heights
less the offset of the bend area they touch are interpolated, and the offsets added back.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from tactilemake.core.constants import MIN_CONTACT_MM
from tactilemake.core.errors import AreaProblem, DrawingProblem, InputProblem

__all__ = ["MIN_CONTACT_MM", "BendSetting", "interpolate_bends"]
#: Largest deviation (in layers) of a surrounding pixel from the fitted plane of a planar bend.
PLANE_TOLERANCE = 0.5
_SHIFTS = ((-1, 0), (1, 0), (0, -1), (0, 1))


@dataclass(frozen=True)
class BendSetting:
    t: float = 1.0
    planar: bool = False


def _shift(a: np.ndarray, dr: int, dc: int, fill) -> np.ndarray:
    """``out[r, c] = a[r + dr, c + dc]``, with ``fill`` outside."""
    out = np.full_like(a, fill)
    rs = slice(max(dr, 0), a.shape[0] + min(dr, 0))
    rd = slice(max(-dr, 0), a.shape[0] + min(-dr, 0))
    cs = slice(max(dc, 0), a.shape[1] + min(dc, 0))
    cd = slice(max(-dc, 0), a.shape[1] + min(-dc, 0))
    out[rd, cd] = a[rs, cs]
    return out


def interpolate_bends(
    labels: np.ndarray,
    heights: np.ndarray,
    is_bend: np.ndarray,
    group: np.ndarray,
    *,
    settings: Mapping[int, BendSetting] | None = None,
    cut: np.ndarray | None = None,
    names: Sequence[str] = (),
    min_contact_px: int = 0,
) -> np.ndarray:
    """Height map of a layered depth diagram, bends interpolated.

    Parameters
    ----------
    labels : (H, W) int ndarray
        Area label per pixel, borders filled (see :func:`label_areas`).
    heights : (n_labels + 1,) int ndarray
        Height in layers of each flat area; relative height (offset) of each bend area.
    is_bend, group : (n_labels + 1,) ndarrays
        Whether a label is a bend area, and its bend group (1..; 0 for flat areas).
    settings : mapping of int to BendSetting, optional
        Interpolation per bend group (default: ``t = 1``).
    cut : (H, W) bool ndarray, optional
        Black border pixels: a bend does not bend towards areas it meets across one.
    names : sequence of str, optional
        Names of labels 1..; errors name the areas of a bend by them.
    min_contact_px : int, optional
        Flat areas touching a bend along fewer pixels are not its neighbours.

    Returns
    -------
    (H, W) float32 ndarray
        Height in layers of the top surface at every pixel.

    Raises
    ------
    AreaProblem
        Naming the first named area of the bend (DrawingProblem if none is named): a bend
        with no flat neighbours, or a planar bend whose surroundings fit no plane.
    """
    from scipy import ndimage

    if labels.ndim != 2:
        raise ValueError(f"labels must be 2-D, got shape {labels.shape}")
    for arg, arr in (("heights", heights), ("is_bend", is_bend), ("group", group)):
        if arr.shape != (int(labels.max()) + 1,) and arr.shape[0] <= int(labels.max()):
            raise ValueError(f"{arg} needs one value per label, got shape {arr.shape}")
    settings = settings or {}
    cut = np.zeros(labels.shape, dtype=bool) if cut is None else cut
    relief = heights.astype(np.float32)[labels]
    gmap = group.astype(np.int32)[labels]  # (H, W) bend group per pixel, 0 on flat areas
    boxes = ndimage.find_objects(gmap)
    for g, box in enumerate(boxes, start=1):
        if box is None:
            continue
        rs = slice(max(box[0].start - 1, 0), box[0].stop + 1)
        cs = slice(max(box[1].start - 1, 0), box[1].stop + 1)
        lab = labels[rs, cs]
        region = gmap[rs, cs] == g
        open_ = ~cut[rs, cs]
        members = np.flatnonzero(group == g)
        title = ", ".join(names[k - 1] if k - 1 < len(names) else f"unnamed-{k}" for k in members.tolist())
        area = next((names[k - 1] for k in members.tolist() if k - 1 < len(names)), None)
        # Surrounding flat pixels and the largest offset among the bend areas each one touches.
        offset = heights.astype(np.float64)[lab]
        touch = np.full(lab.shape, -np.inf)
        for dr, dc in _SHIFTS:
            nb_in = _shift(region & open_, dr, dc, False)
            touch = np.where(nb_in, np.maximum(touch, _shift(offset, dr, dc, 0.0)), touch)
        ext = ~region & open_ & np.isfinite(touch) & ~is_bend[lab]
        if min_contact_px > 1 and ext.any():
            contact = np.bincount(lab[ext], minlength=len(heights))
            ext &= contact[lab] >= min_contact_px
        if not ext.any():
            raise _problem(
                area,
                f"the bend of {title} touches no flat area directly; a bend bends between the flat areas "
                "it meets without a black border (cyan against white, or across a red line)",
            )
        ground = offset[ext] - touch[ext]  # (n,) ground-layer heights of the surrounding pixels
        setting = settings.get(g, BendSetting())
        rows, cols = np.nonzero(region)
        if setting.planar:
            surface = _plane(ext, ground, rows, cols, title, area)
        else:
            # Distances run along the sheet, never across a black border inside the bend.
            surface = _blend(region & open_, ext, ground, setting.t, rows, cols)
        relief[rs, cs][rows, cols] = (surface + offset[rows, cols]).astype(np.float32)
    return relief


def _problem(area: str | None, message: str) -> InputProblem:
    return DrawingProblem(message) if area is None else AreaProblem(area, message)


def _plane(ext, ground, rows, cols, title: str, area: str | None) -> np.ndarray:
    """Least-squares plane h = a x + b y + c through the surrounding pixels (SVD)."""
    er, ec = np.nonzero(ext)
    design = np.column_stack([ec, er, np.ones_like(ec)]).astype(np.float64)
    coef, _, rank, _ = np.linalg.lstsq(design, ground, rcond=None)
    if rank < 3:
        raise _problem(
            area,
            f"planar bend of {title}: its surroundings lie on one line, so no plane is determined; "
            "use 't' instead of 'planar'",
        )
    misfit = float(np.abs(design @ coef - ground).max())
    if misfit > PLANE_TOLERANCE:
        raise _problem(
            area,
            f"planar bend of {title}: no plane fits its surroundings (they stray up to "
            f"{misfit:.2f} layers from the best plane, over the {PLANE_TOLERANCE} allowed); "
            "use 't' instead of 'planar', or change the neighbours' heights",
        )
    return coef[0] * cols + coef[1] * rows + coef[2]


def _blend(walk, ext, ground, t: float, rows, cols) -> np.ndarray:
    """Inverse-distance blend of height groups, distances measured on ``walk`` (the open bend)."""
    from scipy import ndimage
    from skimage.graph import MCP_Geometric

    levels = np.unique(ground)
    if len(levels) == 1:
        return np.full(len(rows), levels[0])
    er, ec = np.nonzero(ext)
    num = np.zeros(len(rows))
    den = np.zeros(len(rows))
    for level in levels:
        pick = ground == level
        starts = np.column_stack([er[pick], ec[pick]])
        passable = walk.copy()
        passable[er[pick], ec[pick]] = True
        costs = np.where(passable, 1.0, np.inf)
        dist, _ = MCP_Geometric(costs, fully_connected=True).find_costs(starts)
        f = dist[rows, cols]
        w = np.where(np.isfinite(f) & (f > 0), np.power(np.maximum(f, 1e-9), -t), 0.0)
        num += level * w
        den += w
    lost = den == 0
    if not lost.any():
        return num / den
    # Pixels no height group reaches (black border pixels in the bend, or a part the border
    # cuts off): the nearest pixel that is reached decides.
    if lost.all():
        return np.full(len(rows), levels[0])
    value = np.zeros(walk.shape)
    value[rows[~lost], cols[~lost]] = num[~lost] / den[~lost]
    unreached = np.ones(walk.shape, dtype=bool)
    unreached[rows[~lost], cols[~lost]] = False
    idx = ndimage.distance_transform_edt(unreached, return_distances=False, return_indices=True)
    return value[idx[0], idx[1]][rows, cols]
