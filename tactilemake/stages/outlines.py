"""Cut outlines of a piece mask: traced, smoothed and simplified closed paths in mm."""

from __future__ import annotations

import numpy as np

#: Smoothing of traced outlines, in pixels along the outline: removes pixel stair-steps.
SMOOTH_PX = 1.0


def signed_area(ring: np.ndarray) -> float:
    """Shoelace area of an (n, 2) ring; positive when counter-clockwise in (x, y)."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def _simplify(xy: np.ndarray, tolerance_mm: float, make) -> np.ndarray:
    """Douglas-Peucker through shapely (GEOS); rings come back without the repeated point."""
    import shapely

    geom = shapely.simplify(make(xy), tolerance_mm, preserve_topology=False)
    out = shapely.get_coordinates(geom)
    if make is shapely.linearrings:
        out = out[:-1]
    return out if len(out) >= (3 if make is shapely.linearrings else 2) else xy


def _smooth(ring: np.ndarray, sigma_px: float) -> np.ndarray:
    """Gaussian smoothing along a closed (n, 2) ring, by arc length."""
    from scipy.ndimage import gaussian_filter1d

    if sigma_px <= 0 or len(ring) < 8:
        return ring
    step = float(np.mean(np.linalg.norm(np.diff(ring, axis=0, append=ring[:1]), axis=1)))
    sigma = sigma_px / max(step, 1e-9)
    return np.column_stack([gaussian_filter1d(ring[:, i], sigma, mode="wrap") for i in range(2)])


def trace_rings(
    mask: np.ndarray,
    *,
    pixel_mm: float,
    origin: tuple[int, int] = (0, 0),
    tolerance_mm: float = 0.05,
    smooth_px: float = SMOOTH_PX,
) -> tuple[np.ndarray, list[np.ndarray]]:
    """Outer ring and holes of a single 4-connected piece.

    Parameters
    ----------
    mask : (h, w) bool ndarray
        The piece; it must not touch the array edge (pad it).
    pixel_mm : float
        Pixel size.
    origin : (row, col)
        Image position of ``mask[0, 0]``.
    tolerance_mm : float
        Largest distance of the simplified path from the smoothed outline.
    smooth_px : float
        Gaussian smoothing along the outline, in pixels (0 keeps pixel steps).

    Returns
    -------
    outer : (n, 2) float ndarray
        (x, y) mm, counter-clockwise on screen (y down), not repeating its first point.
    holes : list of (m, 2) float ndarray
        Clockwise on screen.
    """
    import shapely
    from skimage.measure import find_contours

    rings = []
    for ring in find_contours(mask.astype(np.uint8), 0.5):  # (n, 2) (row, col), closed
        if len(ring) < 4:
            continue
        xy = np.column_stack(
            [(ring[:-1, 1] + origin[1] + 0.5) * pixel_mm, (ring[:-1, 0] + origin[0] + 0.5) * pixel_mm]
        )
        xy = _smooth(xy, smooth_px * pixel_mm)
        simple = _simplify(xy, tolerance_mm, shapely.linearrings) if tolerance_mm > 0 else xy
        if len(simple) >= 3:
            rings.append(simple)
    if not rings:
        raise ValueError("mask holds no piece")
    areas = [signed_area(r) for r in rings]
    outer_i = int(np.argmax(np.abs(areas)))
    outer = rings[outer_i]
    if signed_area(outer) > 0:  # y points down on screen: make it counter-clockwise there
        outer = outer[::-1]
    holes = []
    for i, ring in enumerate(rings):
        if i != outer_i:
            holes.append(ring if signed_area(ring) > 0 else ring[::-1])
    return outer, holes


def label_spot(
    inside: np.ndarray, covered: np.ndarray, need_px: float
) -> tuple[tuple[float, float] | None, float]:
    """Where to engrave a piece's number: the roomiest spot the layer above will cover.

    A number on a surface that stays exposed would be felt by every visitor, so there is no
    spot when nothing covers the piece. Returns the (row, col) of the spot and the free
    radius (px) there, or (None, 0).
    """
    from scipy import ndimage

    # A coarser grid is plenty to place a label and keeps big pieces cheap.
    step = 4 if inside.size > 1_000_000 else 2 if inside.size > 40_000 else 1
    sub = (inside & covered)[::step, ::step]
    if not sub.any():
        return None, 0.0
    dist = ndimage.distance_transform_edt(np.pad(sub, 1))[1:-1, 1:-1]
    r, c = np.unravel_index(int(np.argmax(dist)), dist.shape)
    radius = float(dist[r, c]) * step - step
    return (r * step + (step - 1) / 2, c * step + (step - 1) / 2), radius


def _smooth_open(line: np.ndarray, sigma_px: float) -> np.ndarray:
    """Gaussian smoothing along an (n, 2) polyline of unit steps; ends stay put, loops stay closed.

    Open lines are extended by their point reflection at each end, so the ends do not move
    and the line's direction carries on through them (no hook at the ends).
    """
    from scipy.ndimage import gaussian_filter1d

    if sigma_px <= 0 or len(line) < 4:
        return line
    if np.array_equal(line[0], line[-1]):
        ring = np.column_stack([gaussian_filter1d(line[:-1, i], sigma_px, mode="wrap") for i in range(2)])
        return np.vstack([ring, ring[:1]])
    pad = min(len(line) - 1, int(4 * sigma_px) + 1)
    ext = np.vstack([2 * line[0] - line[pad:0:-1], line, 2 * line[-1] - line[-2 : -pad - 2 : -1]])
    out = np.column_stack([gaussian_filter1d(ext[:, i], sigma_px, mode="nearest") for i in range(2)])
    out = out[pad : pad + len(line)]
    out[0], out[-1] = line[0], line[-1]  # exact despite the kernel's truncation at the padding
    return out


def trace_slits(
    cut_h: np.ndarray,
    cut_v: np.ndarray,
    *,
    pixel_mm: float,
    origin: tuple[int, int] = (0, 0),
    tolerance_mm: float = 0.05,
    min_mm: float = 2.0,
    min_black_mm: float = 1.0,
    keep_h: np.ndarray | None = None,
    keep_v: np.ndarray | None = None,
    inside: np.ndarray | None = None,
    smooth_px: float = SMOOTH_PX,
) -> list[np.ndarray]:
    """Inner cuts of a piece: open paths along the pixel edges of its cut links.

    A cut that does not split a piece (it ends inside the piece) is still cut, so the sheet
    can step up there, or come apart along a black border. Paths are smoothed along their
    length like outlines (the pixel stair-steps go), then simplified.

    Parameters
    ----------
    cut_h, cut_v : (h, w - 1) and (h - 1, w) bool ndarrays
        Links between horizontal and vertical neighbours of the piece that are cut.
    pixel_mm : float
        Pixel size.
    origin : (row, col)
        Image position of pixel (0, 0).
    tolerance_mm : float
        Largest distance of the simplified path from the smoothed one.
    min_mm : float
        Paths shorter than this are dropped (a corner where a bend meets two heights, not a
        step) unless one of their links is in ``keep_h`` / ``keep_v`` (a black border).
    min_black_mm : float
        Paths along a black border shorter than this with an end that meets nothing (no
        other path, not the piece's edge, see ``inside``) are dropped: a stray spur where a
        border's middle is ambiguous, not a border.
    inside : (h, w) bool ndarray, optional
        The piece, to tell ends on its edge; without it every unshared end counts as free.
    smooth_px : float
        Gaussian smoothing along the path, in pixels (0 keeps the pixel steps).

    Returns
    -------
    list of (n, 2) float ndarray
        Polylines (x, y) in mm.
    """
    import shapely

    if not (cut_h.any() or cut_v.any()):
        return []
    min_px = min_mm / pixel_mm
    # Each cut link is one unit segment of the pixel-corner grid: (row, col) corner points.
    r, c = np.nonzero(cut_h)
    segs = [((a, b + 1), (a + 1, b + 1)) for a, b in zip(r.tolist(), c.tolist(), strict=True)]
    kept = [False] * len(segs) if keep_h is None else keep_h[r, c].tolist()
    r, c = np.nonzero(cut_v)
    segs += [((a + 1, b), (a + 1, b + 1)) for a, b in zip(r.tolist(), c.tolist(), strict=True)]
    kept += [False] * len(r) if keep_v is None else keep_v[r, c].tolist()
    at: dict[tuple[int, int], list[int]] = {}
    for i, (p, q) in enumerate(segs):
        at.setdefault(p, []).append(i)
        at.setdefault(q, []).append(i)
    used = [False] * len(segs)

    def walk(start: tuple[int, int], i: int) -> tuple[list[tuple[int, int]], bool]:
        path = [start]
        point = start
        keep = False
        while True:
            used[i] = True
            keep |= kept[i]
            p, q = segs[i]
            point = q if p == point else p
            path.append(point)
            nxt = [j for j in at[point] if not used[j]]
            if len(at[point]) != 2 or not nxt:  # stop at ends and junctions
                return path, keep
            i = nxt[0]

    lines = []
    # Start at ends and junctions first, then close the remaining loops.
    starts = sorted(p for p, ids in at.items() if len(ids) != 2)
    for p in starts + sorted(at):
        for i in at[p]:
            if not used[i]:
                lines.append(walk(p, i))

    def free(point: tuple[int, int]) -> bool:
        """An end of a path that meets no other path and not the piece's edge."""
        if len(at[point]) != 1:
            return False
        if inside is None:
            return True
        r, c = point
        around = inside[max(r - 1, 0) : r + 1, max(c - 1, 0) : c + 1]
        return around.size == 4 and bool(around.all())

    out = []
    for line, keep in lines:
        if len(line) - 1 < min_px and not keep:
            continue
        if keep and len(line) - 1 < min_black_mm / pixel_mm and (free(line[0]) or free(line[-1])):
            continue  # a stray spur where a border's middle is ambiguous, not a border
        pts = _smooth_open(np.array(line, dtype=float), smooth_px)
        xy = np.column_stack([(pts[:, 1] + origin[1]) * pixel_mm, (pts[:, 0] + origin[0]) * pixel_mm])
        if len(xy) > 2:
            xy = _simplify(xy, tolerance_mm, shapely.linestrings)
        out.append(xy)
    return out
