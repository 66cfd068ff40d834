"""Flat layered bas-relief (Furferi et al. 2014, section 3.3): each area a front, horizontal or
side plane, told apart by its grey-level gradients, and a depth map built from the planes.

The paper's rules: an area on a horizontal plane (a table top, a floor) has a constant vertical
grey-level gradient and no horizontal one; an area on a side plane (the side of a box, a wall
receding) a constant horizontal gradient and no vertical one; an area on a front plane
(facing the viewer) a constant grey level. A least-squares plane through each area's grey
levels gives both gradients at once, and how much of the area's variance that plane explains
tells a constant gradient from shading that only averages out to one.

Depth (mm above the deepest point, larger is nearer): horizontal planes ramp with the rows,
as perspective puts nearer ground lower in the picture (ceilings above the horizon the other
way); side planes ramp with the columns, nearer away from the vanishing column; a front plane
takes the constant depth of the plane it stands on, where it stands on it, plus ``step_mm`` so
that it stands out as its own layer. What an area stands on is the horizontal or side plane
below its lower edge (the one it shares most border with there); without one, the picture's
bottom edge, or else the front plane below it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

FRONT, HORIZONTAL, SIDE = "front", "horizontal", "side"
PLANES = (FRONT, HORIZONTAL, SIDE)


@dataclass(frozen=True)
class PlaneFit:
    """The grey-level plane through one area: g = mean + gx * x + gy * y (grey 0..1, x, y mm)."""

    gx: float  # grey per mm, to the right
    gy: float  # grey per mm, downwards
    change_x: float  # grey change the plane makes across the area's width
    change_y: float  # ... and across its height
    fit: float  # share of the area's grey variance the plane explains (0..1)
    pixels: int  # pixels the fit used


def fit_planes(
    grey: np.ndarray, labels: np.ndarray, pixel_mm: float, *, inside: np.ndarray | None = None
) -> list[PlaneFit]:
    """A grey-level plane per label 1..n, by least squares over the label's pixels.

    Parameters
    ----------
    grey : (H, W) float ndarray
        Grey levels 0..1 on the labels' grid.
    labels : (H, W) integer ndarray
        Area label per pixel, 1..n.
    pixel_mm : float
        Pixel size.
    inside : (H, W) bool ndarray, optional
        Pixels to use (e.g. away from the borders, where the painting's edges would bend the fit).

    Returns
    -------
    list of PlaneFit
        ``[k - 1]`` for label k; an area with fewer than 3 usable pixels gets a flat plane.
    """
    if grey.shape != labels.shape:
        raise ValueError(f"grey is {grey.shape} but labels are {labels.shape}")
    n = int(labels.max()) if labels.size else 0
    use = np.ones(labels.shape, dtype=bool) if inside is None else inside
    r, c = np.nonzero(use & (labels > 0))
    lab = labels[r, c].astype(np.int64)
    x = (c + 0.5) * pixel_mm
    y = (r + 0.5) * pixel_mm
    g = grey[r, c].astype(np.float64)

    def total(v: np.ndarray | None) -> np.ndarray:
        return np.bincount(lab, weights=v, minlength=n + 1)[1:]

    count = total(None)
    safe = np.maximum(count, 1)
    mx, my, mg = total(x) / safe, total(y) / safe, total(g) / safe
    # Centred second moments, per label.
    xc, yc, gc = x - mx[lab - 1], y - my[lab - 1], g - mg[lab - 1]
    sxx, syy, sxy = total(xc * xc), total(yc * yc), total(xc * yc)
    sxg, syg, sgg = total(xc * gc), total(yc * gc), total(gc * gc)
    xmin = np.full(n, np.inf)
    xmax = np.full(n, -np.inf)
    ymin = np.full(n, np.inf)
    ymax = np.full(n, -np.inf)
    np.minimum.at(xmin, lab - 1, x)
    np.maximum.at(xmax, lab - 1, x)
    np.minimum.at(ymin, lab - 1, y)
    np.maximum.at(ymax, lab - 1, y)
    out = []
    for k in range(n):
        det = sxx[k] * syy[k] - sxy[k] ** 2
        if count[k] < 3 or det <= 1e-12 * max(sxx[k] * syy[k], 1e-30):
            out.append(PlaneFit(0.0, 0.0, 0.0, 0.0, 0.0, int(count[k])))
            continue
        gx = (syy[k] * sxg[k] - sxy[k] * syg[k]) / det
        gy = (sxx[k] * syg[k] - sxy[k] * sxg[k]) / det
        explained = gx * sxg[k] + gy * syg[k]
        fit = float(explained / sgg[k]) if sgg[k] > 0 else 0.0
        out.append(
            PlaneFit(
                float(gx),
                float(gy),
                float(abs(gx) * (xmax[k] - xmin[k])),
                float(abs(gy) * (ymax[k] - ymin[k])),
                min(max(fit, 0.0), 1.0),
                int(count[k]),
            )
        )
    return out


def classify_plane(p: PlaneFit, *, min_change: float, min_fit: float, dominance: float) -> str:
    """front, horizontal or side for one area's grey-level plane.

    A plane that changes the grey by less than ``min_change`` across the area, or explains less
    than ``min_fit`` of its variance (shading, not a gradient), is a front plane; otherwise the
    direction whose change is ``dominance`` times the other's decides, and neither is front.
    """
    if max(p.change_x, p.change_y) < min_change or p.fit < min_fit:
        return FRONT
    if p.change_y >= dominance * p.change_x:
        return HORIZONTAL
    if p.change_x >= dominance * p.change_y:
        return SIDE
    return FRONT


def _supports(labels: np.ndarray) -> tuple[dict[int, dict[int, np.ndarray]], dict[int, int]]:
    """For each label: the labels right below its pixels, with the (row, col) of each pixel
    below the contact, and how many of its pixels sit on the picture's bottom row."""
    up, down = labels[:-1, :], labels[1:, :]
    r, c = np.nonzero(up != down)
    a, b = up[r, c].astype(np.int64), down[r, c].astype(np.int64)
    order = np.lexsort((c, r, b, a))
    a, b, r, c = a[order], b[order], r[order] + 1, c[order]
    below: dict[int, dict[int, np.ndarray]] = {}
    if len(a):
        cuts = np.flatnonzero((np.diff(a) != 0) | (np.diff(b) != 0)) + 1
        for lo, hi in zip([0, *cuts.tolist()], [*cuts.tolist(), len(a)], strict=True):
            below.setdefault(int(a[lo]), {})[int(b[lo])] = np.column_stack([r[lo:hi], c[lo:hi]])
    bottom = np.bincount(labels[-1, :].astype(np.int64))
    return below, {k: int(v) for k, v in enumerate(bottom.tolist()) if v}


def plane_depths(
    labels: np.ndarray,
    planes: Sequence[str],
    *,
    relief_mm: float,
    step_mm: float,
    horizon: float = 0.5,
    vanishing: float = 0.5,
) -> np.ndarray:
    """The depth map of the flat layered bas-relief, mm above the deepest point, float32 (H, W).

    Parameters
    ----------
    labels : (H, W) integer ndarray
        Area label per pixel, 1..n.
    planes : sequence of str
        ``planes[k - 1]``: front, horizontal or side, for label k.
    relief_mm : float
        Depth range of the ground: a horizontal plane at the picture's bottom edge lies this
        much above one at the horizon.
    step_mm : float
        How far a front plane stands out from the plane it stands on.
    horizon : float
        Height of the horizon, as a fraction of the picture's height from its top edge.
    vanishing : float
        Column side planes recede towards, as a fraction of the width from the left edge.

    Returns
    -------
    (H, W) float32 ndarray
    """
    rows, cols = labels.shape
    n = int(labels.max()) if labels.size else 0
    if len(planes) < n:
        raise ValueError(f"planes names {len(planes)} areas, but labels go up to {n}")
    for k, p in enumerate(planes[:n], start=1):
        if p not in PLANES:
            raise ValueError(f"plane of label {k} is {p!r}; expected one of {', '.join(PLANES)}")
    if not 0 <= horizon < 1:
        raise ValueError(f"horizon must lie in [0, 1), got {horizon!r}")
    h_row = horizon * (rows - 1)

    def ground(r: np.ndarray) -> np.ndarray:
        """Depth of a horizontal plane at rows ``r``: 0 on the horizon, relief_mm at the bottom edge."""
        below = (r - h_row) / max(rows - 1 - h_row, 1e-9)
        above = (h_row - r) / max(h_row, 1e-9)
        return relief_mm * np.clip(np.where(r >= h_row, below, above), 0.0, 1.0)

    v_col = vanishing * (cols - 1)
    side_rate = relief_mm / max(cols / 2, 1.0)  # depth per column of a side plane
    ground_rate = relief_mm / max(rows - 1 - h_row, 1e-9)  # depth per row of the ground
    depth = np.zeros(labels.shape, dtype=np.float64)
    flat = labels.ravel()
    order = np.argsort(flat, kind="stable")
    bounds = np.searchsorted(flat[order], np.arange(1, n + 2))
    pixels = {k: order[bounds[k - 1] : bounds[k]] for k in range(1, n + 1)}
    below, bottom = _supports(labels)

    def support(k: int) -> tuple[int, np.ndarray]:
        """What area k stands on (0: the picture's bottom edge) and the (row, col) pixels below it."""
        under = below.get(k, {})
        # What it stands on is a horizontal or side plane below it, as the paper picks it; an
        # area below that is a front plane is more likely in front of it (the bowl before the jar).
        planar = {b: at for b, at in under.items() if planes[b - 1] != FRONT}
        best = max((planar or under).items(), key=lambda kv: (len(kv[1]), -kv[0]), default=None)
        if best is None or (bottom.get(k, 0) > 0 and not planar):
            on_edge = np.flatnonzero(labels[-1, :] == k)
            return 0, np.column_stack([np.full(len(on_edge), rows - 1), on_edge])
        return best

    def place(k: int, z_c: float, at: np.ndarray) -> None:
        """Area k from the depth ``z_c`` of what it stands on at the contact pixels ``at``."""
        idx = pixels[k]
        r, c = np.divmod(idx, cols)
        kind = planes[k - 1]
        if kind == FRONT:
            depth.flat[idx] = z_c + step_mm
        elif kind == SIDE:  # nearer away from the vanishing column, through the contact's depth
            at_col = float(at[:, 1].mean()) if len(at) else v_col
            depth.flat[idx] = np.maximum(
                z_c + step_mm + side_rate * (np.abs(c - v_col) - abs(at_col - v_col)), 0.0
            )
        else:  # a horizontal plane on a raised plane: the ground's slope, through the contact
            r_c = float(at[:, 0].mean()) - 1 if len(at) else rows - 1.0
            depth.flat[idx] = np.maximum(z_c + ground_rate * (r - r_c), 0.0)

    todo = []
    for k in range(1, n + 1):
        on, at = support(k)
        if planes[k - 1] == HORIZONTAL and (on == 0 or planes[on - 1] == HORIZONTAL or len(at) == 0):
            # On the ground: the perspective ramp itself.
            idx = pixels[k]
            depth.flat[idx] = ground((idx // cols).astype(np.float64))
        else:
            todo.append((k, on, at))
    done = {k for k in range(1, n + 1)} - {k for k, _, _ in todo}
    while todo:
        ready = [(k, on, at) for k, on, at in todo if on == 0 or on in done]
        if not ready:
            # Areas standing on each other in a ring: the lowest of them stands on the ground there.
            k, _, _ = max(
                todo, key=lambda t: (int(pixels[t[0]].max() // cols) if len(pixels[t[0]]) else -1, -t[0])
            )
            r_low = int(pixels[k].max() // cols) if len(pixels[k]) else rows - 1
            ready = [(k, -1, np.array([[min(r_low + 1, rows - 1), int(v_col)]]))]
        for k, on, at in ready:
            if on > 0:
                z_c = float(depth[at[:, 0], at[:, 1]].mean())
            else:
                z_c = float(ground(np.array(float(rows - 1) if on == 0 else float(at[0, 0]))))
            place(k, z_c, at)
            done.add(k)
        finished = {k for k, _, _ in ready}
        todo = [t for t in todo if t[0] not in finished]
    if depth.size:
        depth -= depth.min()  # the deepest point on the plate: no material wasted under it
    return depth.astype(np.float32)


def classify_planes(
    grey: np.ndarray,
    labels: np.ndarray,
    pixel_mm: float,
    *,
    given: Mapping[int, str] | None = None,
    inside: np.ndarray | None = None,
    min_change: float = 0.08,
    min_fit: float = 0.6,
    dominance: float = 2.0,
) -> tuple[list[str], list[PlaneFit]]:
    """The plane of every label: ``given`` ones as they are, the rest from the grey levels."""
    fits = fit_planes(grey, labels, pixel_mm, inside=inside)
    given = dict(given or {})
    kinds = [
        given.get(k, classify_plane(f, min_change=min_change, min_fit=min_fit, dominance=dominance))
        for k, f in enumerate(fits, start=1)
    ]
    return kinds, fits
