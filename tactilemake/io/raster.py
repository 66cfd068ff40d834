"""Scan conversion of vector drawings: polylines and filled polygons to pixels.

Coordinates are (x, y) in pixel units, y down; pixel (row, col) covers [col, col + 1) x
[row, row + 1), so its centre is (col + 0.5, row + 0.5).
"""

from __future__ import annotations

import numpy as np


def line_pixels(points: np.ndarray) -> np.ndarray:
    """(m, 2) int64 (x, y) of the 8-connected pixels of the polyline through ``points`` (n, 2).

    Every segment is walked in steps of at most one pixel along x and y, so consecutive
    pixels touch (8-connected) and a closed polyline separates 4-connected regions.
    """
    if len(points) == 1:
        return np.floor(points).astype(np.int64)
    delta = np.diff(points, axis=0)
    steps = np.maximum(np.ceil(np.abs(delta).max(axis=1)), 1).astype(np.int64)  # (n-1,)
    seg = np.repeat(np.arange(len(delta)), steps)
    start = np.cumsum(steps) - steps
    frac = (np.arange(steps.sum()) - np.repeat(start, steps)) / np.repeat(steps, steps)
    pts = points[seg] + delta[seg] * frac[:, None]
    pts = np.vstack([pts, points[-1:]])
    return np.floor(pts).astype(np.int64)


def closed(ring: np.ndarray) -> np.ndarray:
    """``ring`` (n, 2) with its first point repeated at the end, unless it already ends there."""
    if len(ring) and np.array_equal(ring[0], ring[-1]):
        return ring
    return np.vstack([ring, ring[:1]])


def polygon_pixels(
    rings: list[np.ndarray], shape: tuple[int, int], *, evenodd: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) int64 of the pixels whose centres lie inside the polygon with ``rings``.

    ``rings`` are (n, 2) (x, y) polylines, each closed implicitly, together one polygon: a
    hole is a ring inside another. A pixel is inside by the SVG fill rule: its centre's
    winding number is not zero (``nonzero``, the default), or it is odd (``evenodd``). A
    centre exactly on a left or top edge is inside, on a right or bottom edge outside (the
    half-open rule of scanline fills), so two polygons that share an edge share no pixel
    and leave no gap between them.

    A scanline fill: every edge is cut with the horizontal lines through the pixel centres
    it spans; along each line the crossings, sorted by x, step the winding number up for
    edges going down and down for edges going up; the spans between crossings where the
    rule holds are filled. Time and memory grow with the crossings and the polygon's
    bounding box, not with the raster.
    """
    rows, cols = shape
    empty = np.zeros(0, dtype=np.int64)
    edges = [np.hstack([r[:-1], r[1:]]) for r in map(closed, rings) if len(r) > 2]
    if not edges:
        return empty, empty
    x0, y0, x1, y1 = np.vstack(edges).astype(float).T  # (m,) each
    # Rows whose centre y = row + 0.5 lies in [min(y0, y1), max(y0, y1)): a horizontal edge
    # spans none, and a vertex shared by two edges is counted once.
    lo = np.clip(np.ceil(np.minimum(y0, y1) - 0.5), 0, rows).astype(np.int64)
    hi = np.clip(np.ceil(np.maximum(y0, y1) - 0.5), 0, rows).astype(np.int64)
    n = hi - lo  # (m,) crossings per edge
    if not n.any():
        return empty, empty
    seg = np.repeat(np.arange(len(n)), n)
    row = np.repeat(lo, n) + np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    t = (row + 0.5 - y0[seg]) / (y1[seg] - y0[seg])
    x = x0[seg] + t * (x1[seg] - x0[seg])
    order = np.lexsort((x, row))
    row, x = row[order], x[order]
    # Each ring crosses every line as often going up as going down, so the running sums
    # over all crossings come back to zero (even) at the end of every line.
    if evenodd:
        inside = np.arange(1, len(x) + 1) % 2 == 1
    else:
        inside = np.cumsum(np.where(y1[seg] > y0[seg], 1, -1)[order]) != 0
    span = np.flatnonzero(inside[:-1])  # the span from crossing i to crossing i + 1 is filled
    # Pixel col is filled when x[i] <= col + 0.5 < x[i + 1].
    first = np.clip(np.ceil(x[span] - 0.5), 0, cols).astype(np.int64)
    stop = np.clip(np.ceil(x[span + 1] - 0.5), 0, cols).astype(np.int64)
    keep = stop > first
    span_row, first, stop = row[span][keep], first[keep], stop[keep]
    if not len(first):
        return empty, empty
    # Spans of one polygon do not overlap: mark their ends within the bounding box and sum.
    top, left = int(span_row.min()), int(first.min())
    marks = np.zeros((int(span_row.max()) - top + 1, int(stop.max()) - left + 1), dtype=np.int32)
    np.add.at(marks, (span_row - top, first - left), 1)
    np.add.at(marks, (span_row - top, stop - left), -1)
    rr, cc = np.nonzero(np.cumsum(marks, axis=1) > 0)
    return rr + top, cc + left


def near_line_pixels(
    points: np.ndarray, radius: float, shape: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) int64 of the pixels whose centres lie within ``radius`` (< 0.5) of a polyline.

    The polyline through ``points`` (n, 2) is cut into pieces at most one pixel long; a centre
    within ``radius`` of a piece lies in the 3 x 3 pixels around the piece's first point.
    Pixels are listed once per piece that reaches them.
    """
    rows, cols = shape
    if not 0 <= radius < 0.5:
        raise ValueError(f"radius must lie in [0, 0.5), got {radius}")
    empty = np.zeros(0, dtype=np.int64)
    if len(points) < 2:
        points = np.vstack([points, points])  # a dot: a piece of length 0
    delta = np.diff(points, axis=0)
    steps = np.maximum(np.ceil(np.abs(delta).max(axis=1)), 1).astype(np.int64)  # (n-1,)
    seg = np.repeat(np.arange(len(delta)), steps)
    start = np.cumsum(steps) - steps
    frac = (np.arange(steps.sum()) - np.repeat(start, steps)) / np.repeat(steps, steps)
    a = points[seg] + delta[seg] * frac[:, None]  # (m, 2) piece starts
    d = delta[seg] / np.repeat(steps, steps)[:, None]  # (m, 2) piece vectors, each coordinate <= 1
    # Candidate centres: the pixel holding a piece's start and its 8 neighbours. A centre within
    # radius < 0.5 of a piece whose coordinates change by at most 1 lies within 1.5 of its start.
    base = np.floor(a).astype(np.int64)
    offsets = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], dtype=np.int64)  # (9, 2)
    cand = (base[:, None, :] + offsets[None]).reshape(-1, 2)  # (9m, 2) (x, y) pixel
    pa = np.repeat(a, 9, axis=0)
    pd = np.repeat(d, 9, axis=0)
    rel = cand + 0.5 - pa
    length2 = (pd**2).sum(axis=1)
    t = np.clip(np.divide((rel * pd).sum(axis=1), length2, out=np.zeros(len(rel)), where=length2 > 0), 0, 1)
    dist2 = ((rel - t[:, None] * pd) ** 2).sum(axis=1)
    keep = (dist2 <= radius * radius) & (cand[:, 0] >= 0) & (cand[:, 0] < cols)
    keep &= (cand[:, 1] >= 0) & (cand[:, 1] < rows)
    if not keep.any():
        return empty, empty
    return cand[keep, 1], cand[keep, 0]
