"""Orthographic views of triangle meshes: a vectorised z-buffer at the grid's sample points, the
camera frame of a view direction, and the automatic view that maximises the silhouette length
(Panotopoulou et al. 2020, 4.2: the master camera on a ring about the up axis, after Secord et
al. 2011).

Sample ``(row, col)`` of a view lies at image ``x = x0 + col * pixel_mm``,
``y = y0 + (rows - 1 - row) * pixel_mm``, as on a ``ReliefSurface``; heights grow towards the
viewer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactilemake.core.errors import DrawingProblem

#: Candidate (triangle, sample) pairs handled at once: bounds the memory to some 400 MB.
CHUNK = 1 << 22
#: Named view directions: where the camera looks (the object's front faces -y, z is up).
NAMED_VIEWS = {
    "front": (0.0, 1.0, 0.0),
    "back": (0.0, -1.0, 0.0),
    "left": (1.0, 0.0, 0.0),
    "right": (-1.0, 0.0, 0.0),
    "top": (0.0, 0.0, -1.0),
    "bottom": (0.0, 0.0, 1.0),
}


def rasterise(triangles: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The nearest surface at every sample of a grid: a z-buffer of the triangles.

    Parameters
    ----------
    triangles : (m, 3, 3) float64
        Corners as (col, row, height) in sample units: sample (r, c) lies at col = c, row = r.
        Larger heights are nearer the viewer.
    shape : (rows, cols)

    Returns
    -------
    height : (rows, cols) float64, the largest height of a triangle covering the sample
        (interpolated on its plane), ``-inf`` where none covers it.
    face : (rows, cols) int64, the index of that triangle (the largest index on a tie), -1 where none.

    A sample on a shared edge or corner belongs to every triangle that touches it; triangles seen
    edge-on cover nothing.
    """
    rows, cols = shape
    tri = np.asarray(triangles, dtype=np.float64)
    if tri.ndim != 3 or tri.shape[1:] != (3, 3):
        raise ValueError(f"triangles must be (m, 3, 3), got {tri.shape}")
    height = np.full(rows * cols, -np.inf)
    face = np.full(rows * cols, -1, dtype=np.int64)
    if len(tri) == 0 or rows == 0 or cols == 0:
        return height.reshape(shape), face.reshape(shape)
    x, y, z = tri[:, :, 0], tri[:, :, 1], tri[:, :, 2]
    area2 = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    c0 = np.maximum(np.ceil(x.min(axis=1) - 1e-9), 0)
    c1 = np.minimum(np.floor(x.max(axis=1) + 1e-9), cols - 1)
    r0 = np.maximum(np.ceil(y.min(axis=1) - 1e-9), 0)
    r1 = np.minimum(np.floor(y.max(axis=1) + 1e-9), rows - 1)
    ok = (np.abs(area2) > 1e-12) & (c1 >= c0) & (r1 >= r0)
    idx = np.flatnonzero(ok)
    if len(idx) == 0:
        return height.reshape(shape), face.reshape(shape)
    # Barycentric weights of corners 1 and 2, and the height, as linear functions a*col + b*row + c.
    inv = 1.0 / area2[idx]
    X, Y, Z = x[idx], y[idx], z[idx]
    a1, b1 = (Y[:, 2] - Y[:, 0]) * inv, -(X[:, 2] - X[:, 0]) * inv
    a2, b2 = -(Y[:, 1] - Y[:, 0]) * inv, (X[:, 1] - X[:, 0]) * inv
    k1 = -(a1 * X[:, 0] + b1 * Y[:, 0])
    k2 = -(a2 * X[:, 0] + b2 * Y[:, 0])
    dz1, dz2 = Z[:, 1] - Z[:, 0], Z[:, 2] - Z[:, 0]
    az, bz = a1 * dz1 + a2 * dz2, b1 * dz1 + b2 * dz2
    kz = Z[:, 0] + k1 * dz1 + k2 * dz2
    r0 = r0[idx].astype(np.int64)
    nrows = r1[idx].astype(np.int64) - r0 + 1
    eps = 1e-9

    def draw(t: np.ndarray, col: np.ndarray, row: np.ndarray) -> None:
        """Put the candidates (triangle t at col, row) into the buffer, nearest winning."""
        l1 = a1[t] * col + b1[t] * row + k1[t]
        l2 = a2[t] * col + b2[t] * row + k2[t]
        inside = (l1 >= -eps) & (l2 >= -eps) & (l1 + l2 <= 1 + eps)
        t, col, row = t[inside], col[inside], row[inside]
        zz = az[t] * col + bz[t] * row + kz[t]
        pix = row * cols + col
        best = np.full(rows * cols, -np.inf)
        np.maximum.at(best, pix, zz)
        won = zz == best[pix]
        winner = np.full(rows * cols, -1, dtype=np.int64)
        np.maximum.at(winner, pix[won], idx[t[won]])
        nearer = best > height
        tie = (best == height) & (best > -np.inf)
        height[nearer] = best[nearer]
        face[nearer] = winner[nearer]
        face[tie] = np.maximum(face[tie], winner[tie])

    # Scan lines: each triangle's rows, and on each row the span of columns between its edges,
    # so the work follows the area covered, not the bounding box (long thin triangles).
    for tris in _chunks(nrows):
        t = np.repeat(tris, nrows[tris])
        row = r0[t] + _ramp(nrows[tris])
        xl = np.full(len(t), np.inf)
        xr = np.full(len(t), -np.inf)
        for i, j in ((0, 1), (1, 2), (2, 0)):
            xa, ya, xb, yb = X[t, i], Y[t, i], X[t, j], Y[t, j]
            lo, hi = np.minimum(ya, yb), np.maximum(ya, yb)
            dy = yb - ya
            hit = (row >= lo - 1e-7) & (row <= hi + 1e-7) & (np.abs(dy) > 1e-12)
            at = xa + (np.clip(row, lo, hi) - ya) * (xb - xa) / np.where(hit, dy, 1.0)
            xl = np.where(hit, np.minimum(xl, at), xl)
            xr = np.where(hit, np.maximum(xr, at), xr)
        seen = np.isfinite(xl) & np.isfinite(xr)  # a row through a corner only may meet no edge
        first = np.where(seen, np.maximum(np.ceil(xl - 1e-7), 0), 0).astype(np.int64)
        last = np.where(seen, np.minimum(np.floor(xr + 1e-7), cols - 1), -1).astype(np.int64)
        span = np.maximum(last - first + 1, 0)
        for pairs in _chunks(span):
            draw(
                np.repeat(t[pairs], span[pairs]),
                np.repeat(first[pairs], span[pairs]) + _ramp(span[pairs]),
                np.repeat(row[pairs], span[pairs]),
            )
    return height.reshape(shape), face.reshape(shape)


def _ramp(counts: np.ndarray) -> np.ndarray:
    """0, 1, ..., counts[0] - 1, 0, 1, ..., counts[1] - 1, ... (int64)."""
    total = int(counts.sum())
    starts = np.repeat(np.cumsum(counts) - counts, counts)
    return np.arange(total, dtype=np.int64) - starts


def _chunks(counts: np.ndarray) -> list[np.ndarray]:
    """Consecutive index ranges whose counts sum to about CHUNK each (one item at least)."""
    ends = np.cumsum(counts)
    out, start = [], 0
    while start < len(counts):
        base = int(ends[start - 1]) if start else 0
        stop = max(int(np.searchsorted(ends, base + CHUNK, side="right")), start + 1)
        out.append(np.arange(start, stop))
        start = stop
    return out


def camera(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(right, up, forward) unit vectors of an orthographic camera looking along ``direction``,
    its up as near +z as it can be (+y for views straight down, -y straight up)."""
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    ref = np.array([0.0, 0.0, 1.0])
    if abs(d @ ref) > 0.999:
        ref = np.array([0.0, 1.0, 0.0]) if d[2] < 0 else np.array([0.0, -1.0, 0.0])
    right = np.cross(d, ref)
    right /= np.linalg.norm(right)
    up = np.cross(right, d)
    return right, up, d


@dataclass(frozen=True)
class View:
    """An orthographic view rasterised on a grid."""

    #: (rows, cols) float64, towards the viewer from the object's farthest point; -inf: background
    height_mm: np.ndarray
    face: np.ndarray  # (rows, cols) int64, visible triangle, -1: background
    origin_mm: tuple[float, float]  # image (x, y) of sample (rows - 1, 0)
    frame: tuple[np.ndarray, np.ndarray, np.ndarray]  # right, up, forward


def render(
    vertices: np.ndarray,
    faces: np.ndarray,
    direction: np.ndarray,
    *,
    pixel_mm: float,
    margin_mm: float,
    cull: np.ndarray | None = None,
    max_samples: int = 60_000_000,
) -> View:
    """The view of a mesh along ``direction``, framed with ``margin_mm`` on every side.

    Parameters
    ----------
    vertices : (n, 3) float64 mm
    faces : (m, 3) int
    direction : (3,) where the camera looks
    pixel_mm : sample spacing
    margin_mm : flat border around the object's outline
    cull : (m,) bool, faces that may be skipped when they face away from the camera (those of
        closed, outward-wound parts: a front face always hides them); None culls nothing
    max_samples : refuse grids larger than this (a DrawingProblem: the source's size is at fault)
    """
    right, up, fwd = camera(direction)
    p = np.asarray(vertices, dtype=np.float64)
    u, v, h = p @ right, p @ up, -(p @ fwd)
    x0, y0 = float(u.min()) - margin_mm, float(v.min()) - margin_mm
    cols = int(np.ceil((float(u.max()) + margin_mm - x0) / pixel_mm)) + 1
    rows = int(np.ceil((float(v.max()) + margin_mm - y0) / pixel_mm)) + 1
    if rows * cols > max_samples:
        raise DrawingProblem(
            f"the view is {(cols - 1) * pixel_mm:.0f} x {(rows - 1) * pixel_mm:.0f} mm, "
            f"{cols} x {rows} samples at {pixel_mm:g} mm, more than {max_samples:,}; "
            "raise pixel_mm or make the object smaller"
        )
    col = (u - x0) / pixel_mm
    row = (rows - 1) - (v - y0) / pixel_mm
    f = np.asarray(faces, dtype=np.int64)
    keep = np.arange(len(f))
    if cull is not None and len(f):
        t = p[f]
        normal = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        keep = np.flatnonzero(~(np.asarray(cull, dtype=bool) & (normal @ fwd > 0)))
    tri = np.stack([col[f[keep]], row[f[keep]], (h - h.min())[f[keep]]], axis=2)
    height, face = rasterise(tri, (rows, cols))
    face = np.where(face >= 0, keep[np.maximum(face, 0)], -1)
    return View(height, face, (x0, y0), (right, up, fwd))


def ring_direction(azimuth_deg: float, elevation_deg: float) -> np.ndarray:
    """Where a camera on the ring about +z looks: azimuth 0 is the front view (+y), 90 the left
    view (+x); a positive elevation looks down on the object."""
    a, e = np.radians(azimuth_deg), np.radians(elevation_deg)
    return np.array([np.sin(a) * np.cos(e), np.cos(a) * np.cos(e), -np.sin(e)])


def silhouette_length(height: np.ndarray, pixel_mm: float, *, jump_mm: float) -> float:
    """Length of the silhouette in the image plane, mm: the outline against the background plus
    the inner occluding contours (height jumps of more than ``jump_mm`` between neighbours).

    Counted on the grid's sample edges, times pi/4, the mean ratio of a curve's length to its
    city-block length over all directions (Cauchy-Crofton)."""
    covered = np.isfinite(height)
    z = np.where(covered, height, 0.0)
    edges = 0
    for axis in (0, 1):
        a = np.swapaxes(covered, 0, axis)
        za = np.swapaxes(z, 0, axis)
        out = a[1:] != a[:-1]
        inner = a[1:] & a[:-1] & (np.abs(za[1:] - za[:-1]) > jump_mm)
        edges += int(out.sum() + inner.sum())
    return edges * pixel_mm * np.pi / 4


def best_view(
    vertices: np.ndarray,
    faces: np.ndarray,
    *,
    elevation_deg: float,
    step_deg: float,
    cull: np.ndarray | None = None,
    samples: int = 256,
) -> tuple[float, list[tuple[float, float]]]:
    """The azimuth of the ring view with the longest silhouette, and (azimuth, length mm) of
    every view tried, each rendered with ``samples`` samples along the object's longest side.
    The first of equal lengths wins, so a symmetric object keeps its front."""
    p = np.asarray(vertices, dtype=np.float64)
    size = float(np.max(p.max(axis=0) - p.min(axis=0)))
    px = size / samples
    tried = []
    for k in range(int(np.ceil(360.0 / step_deg - 1e-9))):
        az = k * step_deg
        view = render(p, faces, ring_direction(az, elevation_deg), pixel_mm=px, margin_mm=2 * px, cull=cull)
        tried.append((az, silhouette_length(view.height_mm, px, jump_mm=4 * px)))
    best = max(tried, key=lambda t: (round(t[1], 6), -t[0]))
    return best[0], tried
