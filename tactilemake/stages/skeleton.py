"""The 1D skeleton of a part: a principal curve through its surface, or its axis of revolution.

Panotopoulou et al. (2020, 4.3) take CGAL's mean curvature skeleton. Here the skeleton is a
*principal curve* (Hastie and Stuetzle 1989): a polyline that passes through the middle of the
part's surface samples. It starts as the segment along the first principal axis and is refined
by alternating two steps: every sample is projected onto the curve (its arc length there), and
every node moves to the kernel-weighted mean of the samples projecting near its arc length. The
ends are then stretched to the outermost projections, so the curve spans the whole part, and the
polyline is resampled to equal spacing. A bent tube (a mug handle) gives a bent curve, a straight
one its axis.

A body of revolution (the two largest principal variances equal within ``REVOLUTION`` and the
extent the same in every direction of their plane) has no
preferred direction across its axis; its skeleton is the axis of revolution itself, a straight
segment through the centroid spanning the part. That is what the paper's figures show for
turned parts (the lamp, the mug's body), and what the cross sections of such parts need: circles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The skeleton of a part with three equal variances (a sphere, a cube): the object's up axis.
_UP = np.array([0.0, 0.0, 1.0])
#: A principal curve replaces the straight principal axis only if it brings the samples this much
#: nearer (mean squared distance, as a fraction of the axis's).
BEND_GAIN = 0.3
#: At most this many samples shape the curve (the rest add time, not shape).
CURVE_SAMPLES = 2000
#: In-plane extents within this ratio in every direction: round (a body of revolution).
ROUND = 0.95
#: Two principal variances closer than this ratio count as equal (a turned part, a square plate).
REVOLUTION = 0.97


@dataclass(frozen=True)
class Skeleton:
    """A polyline through the part, nodes equally spaced along it."""

    points: np.ndarray  # (k, 3) float64 mm
    kind: str  # "principal-curve", "principal-axis" or "axis" (of revolution)

    @property
    def length_mm(self) -> float:
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())

    @property
    def direction(self) -> np.ndarray:
        """(3,) unit vector: the dominant direction of the curve's tangents (sign-free, the
        first eigenvector of the length-weighted tangent scatter)."""
        d = np.diff(self.points, axis=0)
        scatter = d.T @ d
        _, vecs = np.linalg.eigh(scatter)
        out = vecs[:, -1]
        return out * (1.0 if out[np.argmax(np.abs(out))] > 0 else -1.0)

    def at(self, s_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points (n, 3) and unit tangents (n, 3) at arc lengths ``s_mm`` along the curve."""
        seg = np.diff(self.points, axis=0)
        seg_len = np.linalg.norm(seg, axis=1)
        cum = np.concatenate([[0.0], np.cumsum(seg_len)])
        s = np.clip(np.asarray(s_mm, dtype=np.float64), 0.0, cum[-1])
        k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
        t = (s - cum[k]) / np.maximum(seg_len[k], 1e-12)
        pts = self.points[k] + t[:, None] * seg[k]
        # Tangents: central differences over the neighbouring segments, smoother than one segment.
        lo, hi = np.maximum(k - 1, 0), np.minimum(k + 1, len(seg) - 1)
        tan = seg[lo] + 2 * seg[k] + seg[hi]
        tan /= np.maximum(np.linalg.norm(tan, axis=1, keepdims=True), 1e-12)
        return pts, tan


def principal_axes(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """PCA of the surface itself (exact area integrals over the triangles, no sampling noise).

    Returns the area centroid (3,), the variances (3,), largest first, and the unit axes (3, 3)
    as rows, each with its largest component positive.
    """
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)]  # (m, 3, 3)
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    total = float(area.sum())
    if not total > 0:
        raise ValueError("the surface has no area")
    centre = (area[:, None] * tri.mean(axis=1)).sum(axis=0) / total
    q = tri - centre
    s = q.sum(axis=1)
    # Over a triangle: integral of x x^T dA = A / 12 (a a^T + b b^T + c c^T + s s^T), s = a + b + c.
    second = np.einsum("m,mki,mkj->ij", area, q, q) + np.einsum("m,mi,mj->ij", area, s, s)
    cov = second / (12.0 * total)
    var, vecs = np.linalg.eigh(cov)
    order = np.argsort(var)[::-1]
    axes = vecs[:, order].T
    signs = np.where(axes[np.arange(3), np.argmax(np.abs(axes), axis=1)] < 0, -1.0, 1.0)
    return centre, var[order], axes * signs[:, None]


def extract_skeleton(
    samples: np.ndarray,
    *,
    axes: np.ndarray,
    variances: np.ndarray,
    nodes: int = 24,
    iterations: int = 30,
    span: float = 0.12,
) -> Skeleton:
    """The skeleton of a part from its surface samples.

    Parameters
    ----------
    samples : (n, 3) float64 mm, points on the part's surface (``mesh_samples.sample_surface``)
    axes : (3, 3) principal axes as rows, largest variance first (``principal_axes``)
    variances : (3,) their variances
    nodes : nodes of the polyline
    iterations : projection-expectation rounds
    span : kernel bandwidth as a fraction of the curve's length

    Returns
    -------
    Skeleton: ``kind`` "axis" for a body of revolution, "principal-curve" for a bent part,
    "principal-axis" where the curve is no real gain over the straight first axis.
    """
    p = np.asarray(samples, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ValueError(f"samples must be (n >= 2, 3), got shape {p.shape}")
    if len(p) > CURVE_SAMPLES:  # every k-th: the samples are in random order already
        p = p[:: -(-len(p) // CURVE_SAMPLES)]
    if nodes < 2:
        raise ValueError(f"nodes must be at least 2, got {nodes}")
    centre = p.mean(axis=0)
    if variances[0] <= 0 or (variances[1] / variances[0] >= REVOLUTION and _round(p - centre, axes[:2])):
        axis = axes[2] if variances[0] > 0 and variances[2] / variances[1] < REVOLUTION else _UP
        t = (p - centre) @ axis
        line = centre + np.linspace(t.min(), t.max(), nodes)[:, None] * axis
        return Skeleton(line, "axis")
    t = (p - centre) @ axes[0]
    line = centre + np.linspace(t.min(), t.max(), nodes)[:, None] * axes[0]
    curve = line
    for _ in range(iterations):
        s, length = _project(p, curve)
        if length <= 0:
            break
        h = span * length
        grid = np.linspace(0.0, length, nodes)
        w = np.exp(-0.5 * ((s[None, :] - grid[:, None]) / h) ** 2)  # (nodes, n)
        new = (w @ p) / np.maximum(w.sum(axis=1, keepdims=True), 1e-300)
        # Kernel means shrink the ends inwards: push the end nodes out to the farthest projections.
        new = _stretch(new, p)
        new = _resample(new, nodes)
        moved = float(np.abs(new - curve).max())
        curve = new
        if moved < 1e-4 * length:
            break
    # A bend is kept only where it explains the part much better than the straight axis does (a
    # handle, not a plate, whose best curve fans out without coming nearer its samples).
    if _spread(p, curve) > BEND_GAIN * _spread(p, line):
        return Skeleton(line, "principal-axis")
    return Skeleton(curve, "principal-curve")


def _round(q: np.ndarray, plane: np.ndarray) -> bool:
    """Whether the points' extent is the same in every direction of ``plane`` (two rows): a
    disc or a ring, not a square plate with equal variances along its sides."""
    a = np.radians(np.arange(0.0, 180.0, 11.25))
    dirs = np.cos(a)[:, None] * plane[0] + np.sin(a)[:, None] * plane[1]  # (16, 3)
    proj = q @ dirs.T
    extent = proj.max(axis=0) - proj.min(axis=0)
    return bool(extent.min() >= ROUND * extent.max())


def _spread(p: np.ndarray, curve: np.ndarray) -> float:
    """Mean squared distance of the points from the polyline."""
    a, b = curve[:-1], curve[1:]
    ab = b - a
    denom = np.maximum((ab * ab).sum(axis=1), 1e-300)
    t = np.clip(((p[:, None, :] - a[None]) * ab[None]).sum(axis=2) / denom[None], 0.0, 1.0)
    d2 = ((p[:, None, :] - (a[None] + t[..., None] * ab[None])) ** 2).sum(axis=2)
    return float(d2.min(axis=1).mean())


def _project(p: np.ndarray, curve: np.ndarray) -> tuple[np.ndarray, float]:
    """Arc length of every point's nearest point on the polyline, and the polyline's length."""
    a, b = curve[:-1], curve[1:]
    ab = b - a
    seg_len = np.linalg.norm(ab, axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg_len)])
    denom = np.maximum((ab * ab).sum(axis=1), 1e-300)
    t = np.clip(((p[:, None, :] - a[None]) * ab[None]).sum(axis=2) / denom[None], 0.0, 1.0)  # (n, k-1)
    near = a[None] + t[..., None] * ab[None]
    d2 = ((p[:, None, :] - near) ** 2).sum(axis=2)
    k = np.argmin(d2, axis=1)
    rows = np.arange(len(p))
    return cum[k] + t[rows, k] * seg_len[k], float(cum[-1])


def _stretch(curve: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Extend the first and last segments to the farthest sample projections beyond them."""
    out = curve.copy()
    for end, nxt in ((0, 1), (-1, -2)):
        d = out[end] - out[nxt]
        n = np.linalg.norm(d)
        if n <= 0:
            continue
        d /= n
        reach = float(((p - out[end]) @ d).max())
        if reach > 0:
            out[end] = out[end] + reach * d
    return out


def _resample(curve: np.ndarray, nodes: int) -> np.ndarray:
    seg = np.linalg.norm(np.diff(curve, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    if cum[-1] <= 0:
        return curve
    s = np.linspace(0.0, cum[-1], nodes)
    return np.column_stack([np.interp(s, cum, curve[:, k]) for k in range(3)])
