"""Automatic segmentation of a painting (Furferi et al. 2014, section 3.1).

The painting ``I`` becomes a grey image ``G``, cleaned by a 3x3 median filter and then a
morphological opening followed by a closing with a disk of radius beta = 0.02 * min(rows, cols)
(the paper's eq. 1). The Prewitt gradient magnitude ``G_m`` of the cleaned image is flooded by
a marker-controlled watershed, the markers being the flat zones the cleaning leaves (pixels
where ``G_m`` is at most ``marker_level``, 4-connected). Clusters smaller than an area threshold
are merged into the cluster whose centroid is nearest to theirs, as the paper does, and the
person's corrections (groups of seed points whose clusters become one, extra contour pixels)
apply on top. The result is a label image ``L`` and a contour image ``C``.

Everything works on whole arrays with no randomness; equal inputs give equal outputs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactilemake.core.errors import InputProblem
from tactilemake.core.pixels import BORDER, FLAT

#: beta = BETA_FRACTION * min(rows, cols): the radius of the disk of eq. 1.
BETA_FRACTION = 0.02


class CorrectionProblem(InputProblem):
    """About correction ``index`` of ``kind`` ("merge" or "contours"): ``where`` names it,
    e.g. ``merge[0][1]``, the second seed of the first group."""

    def __init__(self, kind: str, index: Sequence[int], message: str):
        self.kind = kind
        self.index = tuple(index)
        self.where = kind + "".join(f"[{i}]" for i in self.index)
        super().__init__(message)


# -- cleaning -----------------------------------------------------------------------------------------


def grey(rgb: np.ndarray) -> np.ndarray:
    """(H, W) uint8 luma of an (H, W, 3) uint8 image (ITU-R BT.601 weights, rounded half up).

    An (H, W) image is returned as it is.
    """
    if rgb.ndim == 2:
        return np.ascontiguousarray(rgb, dtype=np.uint8)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"rgb must be an (H, W, 3) uint8 array, got {rgb.dtype} with shape {rgb.shape}")
    # Integer weights summing to 2**16: exact and the same on every machine.
    r, g, b = (rgb[..., i].astype(np.uint32) for i in range(3))
    return ((19595 * r + 38470 * g + 7471 * b + 32768) >> 16).astype(np.uint8)


def median3(image: np.ndarray) -> np.ndarray:
    """3x3 median of an (H, W) uint8 image, edges mirrored (``scipy.ndimage.median_filter(image,
    size=3)``, mode ``reflect``, exactly).

    A sorting network over the nine shifted copies: about ten times faster than the generic filter.
    """
    if image.ndim != 2 or image.dtype != np.uint8:
        raise ValueError(f"image must be an (H, W) uint8 array, got {image.dtype} with shape {image.shape}")
    rows, cols = image.shape
    p = np.pad(image, 1, mode="symmetric")
    # Median of each column triple first, then the median of the three sorted columns:
    # the classic 19-comparison network (Paeth, Graphics Gems 1990, "median of nine").
    v = [p[i : i + rows, :] for i in range(3)]
    lo = np.minimum(v[0], v[1])
    hi = np.maximum(v[0], v[1])
    mid = np.maximum(lo, np.minimum(hi, v[2]))
    lo3 = np.minimum(lo, v[2])
    hi3 = np.maximum(hi, v[2])
    del lo, hi
    # For each output column: max of the three column minima, min of the three maxima,
    # median of the three medians; the median of nine is the median of those three.
    a = np.maximum(np.maximum(lo3[:, 0:cols], lo3[:, 1 : cols + 1]), lo3[:, 2 : cols + 2])
    c = np.minimum(np.minimum(hi3[:, 0:cols], hi3[:, 1 : cols + 1]), hi3[:, 2 : cols + 2])
    m0, m1, m2 = mid[:, 0:cols], mid[:, 1 : cols + 1], mid[:, 2 : cols + 2]
    b = np.maximum(np.minimum(m0, m1), np.minimum(np.maximum(m0, m1), m2))
    return np.maximum(np.minimum(a, b), np.minimum(np.maximum(a, b), c))


def disk_chords(radius: float) -> np.ndarray:
    """(2 * floor(radius) + 1,) int: half-width of the disk's row chord at each row offset
    -floor(radius)..floor(radius); the disk is the pixels (dy, dx) with dx² + dy² <= radius²."""
    if not (radius >= 0 and math.isfinite(radius)):
        raise ValueError(f"radius must be finite and non-negative, got {radius}")
    n = math.floor(radius)
    dy = np.arange(-n, n + 1)
    return np.floor(np.sqrt(np.maximum(radius * radius - dy * dy, 0.0)) + 1e-9).astype(np.int64)


def disk_footprint(radius: float) -> np.ndarray:
    """(2n + 1, 2n + 1) bool disk of :func:`disk_chords`, n = floor(radius)."""
    half = disk_chords(radius)
    n = len(half) // 2
    dx = np.abs(np.arange(-n, n + 1))
    return dx[None, :] <= half[:, None]


def _rank_disk(image: np.ndarray, radius: float, *, dilate: bool) -> np.ndarray:
    """Grey dilation (max) or erosion (min) of ``image`` by the disk of ``radius``; pixels
    outside the image do not count.

    The disk is the union of its row chords, so the max over it is the max, over row offsets
    dy, of the row-wise running max over the chord's width shifted by dy. The running maxima
    grow by two shifted comparisons per unit of width, from the narrowest chord (the disk's
    top and bottom rows) to the widest (its middle row): about 4 * radius whole-array
    comparisons, exact, instead of (2 * radius)² for the footprint.
    """
    op = np.maximum if dilate else np.minimum
    rows, cols = image.shape
    half = disk_chords(radius)
    n = len(half) // 2
    out = image.copy()  # dy = 0, width 0 so far; the middle row comes last
    run = image.copy()  # running max over [x - w, x + w] along rows
    w = 0
    # Row offsets by increasing chord half-width: |dy| = n, n - 1, ..., 0.
    for d in range(n, -1, -1):
        target = int(half[n + d])
        while w < target:
            w += 1
            if w < cols:
                op(run[:, w:], image[:, :-w], out=run[:, w:])
                op(run[:, :-w], image[:, w:], out=run[:, :-w])
        if d == 0:
            op(out, run, out=out)
        elif d < rows:
            op(out[d:], run[:-d], out=out[d:])
            op(out[:-d], run[d:], out=out[:-d])
    return out


def dilate_disk(image: np.ndarray, radius: float) -> np.ndarray:
    """Grey dilation of an (H, W) image by a flat disk (see :func:`disk_footprint`); pixels
    outside the image do not count (``scipy.ndimage.grey_dilation(image, footprint=disk,
    mode="constant", cval=image.min())``, exactly)."""
    return _rank_disk(image, radius, dilate=True)


def erode_disk(image: np.ndarray, radius: float) -> np.ndarray:
    """Grey erosion of an (H, W) image by a flat disk; pixels outside the image do not count."""
    return _rank_disk(image, radius, dilate=False)


def open_close(image: np.ndarray, radius: float) -> np.ndarray:
    """Morphological opening, then closing, with the disk of ``radius``."""
    opened = dilate_disk(erode_disk(image, radius), radius)
    return erode_disk(dilate_disk(opened, radius), radius)


def prewitt_magnitude(image: np.ndarray) -> np.ndarray:
    """(H, W) float32 Prewitt gradient magnitude, edges mirrored: sqrt(gx² + gy²) with the
    3x3 kernels [-1 0 1] x [1 1 1] (not normalised, so an 8-bit step of 1 gives 3)."""
    from scipy import ndimage

    f = image.astype(np.float32)
    gx = ndimage.prewitt(f, axis=1, mode="reflect")
    gy = ndimage.prewitt(f, axis=0, mode="reflect")
    return np.hypot(gx, gy, out=gx)


# -- watershed and merging ----------------------------------------------------------------------------


def watershed_clusters(gradient: np.ndarray, *, marker_level: float) -> np.ndarray:
    """(H, W) int32 clusters 1..n of a marker-controlled watershed of ``gradient``.

    The markers are the 4-connected components of pixels where ``gradient <= marker_level``;
    every pixel gets the label of the marker that floods it first (no watershed lines).
    Labels are numbered in raster order of the markers' first pixels.
    """
    from scipy import ndimage
    from skimage.segmentation import watershed

    markers, n = ndimage.label(gradient <= marker_level)
    if n == 0:  # a gradient with no flat zone at all: its global minimum is the one marker
        markers = np.zeros(gradient.shape, dtype=np.int32)
        markers.flat[int(np.argmin(gradient))] = 1
    return watershed(gradient, markers.astype(np.int32), connectivity=1).astype(np.int32)


def _centroids(labels: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n + 1,) pixel counts and (n + 1, 2) float64 (row, col) centroids per label."""
    counts = np.bincount(labels.ravel(), minlength=n + 1).astype(np.float64)
    rr, cc = np.indices(labels.shape, dtype=np.float64)
    sr = np.bincount(labels.ravel(), weights=rr.ravel(), minlength=n + 1)
    sc = np.bincount(labels.ravel(), weights=cc.ravel(), minlength=n + 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cent = np.stack([sr / counts, sc / counts], axis=1)
    return counts, cent


def renumber(labels: np.ndarray) -> np.ndarray:
    """Labels 1..n in raster order of each label's first pixel (int32)."""
    flat = labels.ravel()
    _, first, inverse = np.unique(flat, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(1, len(order) + 1)
    return rank[inverse].reshape(labels.shape).astype(np.int32)


def _touching(labels: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(a, b) label pairs, a != b, of every two 4-neighbour pixels, both ways, each pair once."""
    h = labels[:, :-1] != labels[:, 1:]
    v = labels[:-1, :] != labels[1:, :]
    a = np.concatenate([labels[:, :-1][h], labels[:-1, :][v]]).astype(np.int64)
    b = np.concatenate([labels[:, 1:][h], labels[1:, :][v]]).astype(np.int64)
    code = np.unique(np.concatenate([a * (n + 1) + b, b * (n + 1) + a]))
    return code // (n + 1), code % (n + 1)


def _find(parent: np.ndarray, k: int) -> int:
    """Root of ``k`` in the union-find array ``parent``, halving the path on the way."""
    while parent[k] != k:
        parent[k] = parent[parent[k]]
        k = int(parent[k])
    return k


def merge_small(labels: np.ndarray, min_px: float) -> np.ndarray:
    """Merge every cluster of fewer than ``min_px`` pixels into the cluster it touches whose
    centroid is nearest to its own (ties: the lower label), until none is left.

    The paper merges small clusters "with the nearest cluster (i.e., the one whose centroid is
    located at the minimum distance with respect to the small area centroid)"; only touching
    clusters are candidates here, so every cluster stays in one piece. All small clusters of a
    round merge at once (a union-find joins chains), then sizes and centroids are taken again.
    Returns labels renumbered 1..m in raster order of their first pixels.
    """
    labels = renumber(labels)
    while True:
        n = int(labels.max())
        counts, cent = _centroids(labels, n)
        small = counts < min_px
        small[0] = False
        if n <= 1 or not small.any():
            return labels
        a, b = _touching(labels, n)
        keep = small[a]
        a, b = a[keep], b[keep]
        d2 = ((cent[a] - cent[b]) ** 2).sum(axis=1)
        order = np.lexsort((b, d2, a))  # per a: nearest first, then the lower label
        a, b = a[order], b[order]
        first = np.flatnonzero(np.r_[True, a[1:] != a[:-1]])
        parent = np.arange(n + 1)
        for s, t in zip(a[first].tolist(), b[first].tolist(), strict=True):
            rs, rt = _find(parent, s), _find(parent, t)
            if rs != rt:
                parent[max(rs, rt)] = min(rs, rt)
        table = np.array([_find(parent, k) for k in range(n + 1)])
        labels = renumber(table[labels])


def merge_groups(labels: np.ndarray, groups: Sequence[Sequence[tuple[int, int]]]) -> np.ndarray:
    """Join the clusters under each group's seed pixels (row, col) into one; renumbered 1..m.

    Raises
    ------
    CorrectionProblem
        A seed outside the image (``merge[i][j]``).
    """
    rows, cols = labels.shape
    n = int(labels.max())
    parent = np.arange(n + 1)
    for i, group in enumerate(groups):
        roots = []
        for j, (r, c) in enumerate(group):
            if not (0 <= r < rows and 0 <= c < cols):
                raise CorrectionProblem(
                    "merge",
                    (i, j),
                    f"seed lies outside the painting ({cols} x {rows} pixels); move it inside",
                )
            roots.append(_find(parent, int(labels[r, c])))
        for k in roots[1:]:
            a, b = sorted((_find(parent, roots[0]), _find(parent, k)))
            parent[b] = a
    if all(parent[k] == k for k in range(n + 1)):
        return labels
    table = np.array([_find(parent, k) for k in range(n + 1)])
    return renumber(table[labels])


def contour_image(labels: np.ndarray) -> np.ndarray:
    """(H, W) bool: pixels whose right or lower neighbour has another label.

    One pixel wide, on the upper and left side of each border, so no two 4-neighbours outside
    it differ in label: the contour separates the clusters as a drawn border does.
    """
    c = np.zeros(labels.shape, dtype=bool)
    c[:, :-1] |= labels[:, :-1] != labels[:, 1:]
    c[:-1, :] |= labels[:-1, :] != labels[1:, :]
    return c


# -- the whole procedure ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Clusters:
    """Result of :func:`segment_painting`."""

    labels: np.ndarray  # (H, W) int32 clusters 1..n (L), small ones merged
    beta_px: float  # the radius of the disk used
    raw_count: int  # clusters the watershed found before the small ones were merged


def segment_painting(
    image: np.ndarray,
    *,
    beta_fraction: float = BETA_FRACTION,
    marker_level: float = 20.0,
    merge_below: float = 1 / 16,
) -> Clusters:
    """Segment a painting into clusters (Furferi et al. 2014, 3.1).

    Parameters
    ----------
    image : (H, W, 3) or (H, W) uint8 ndarray
        The painting, RGB or grey.
    beta_fraction : float, optional
        beta = beta_fraction * min(H, W) pixels, the radius of the disk of the opening and the
        closing (the paper's eq. 1: 0.02).
    marker_level : float, optional
        Pixels whose Prewitt magnitude (8-bit grey, unnormalised kernels) is at most this are
        markers; 0 takes only the exactly flat zones the opening and closing leave.
    merge_below : float, optional
        Clusters smaller than ``merge_below * beta²`` pixels join the cluster with the nearest
        centroid (the paper's threshold "lower than beta/4²", read as (beta / 4)² = beta² / 16).

    Returns
    -------
    Clusters
    """
    if image.ndim not in (2, 3) or image.dtype != np.uint8 or min(image.shape[:2]) < 1:
        raise ValueError(
            f"image must be an (H, W[, 3]) uint8 array, got {image.dtype} with shape {image.shape}"
        )
    if not (0 < beta_fraction <= 0.5):
        raise ValueError(f"beta_fraction must be in (0, 0.5], got {beta_fraction}")
    g = grey(image)
    beta = beta_fraction * min(g.shape)
    cleaned = open_close(median3(g), beta)
    gradient = prewitt_magnitude(cleaned)
    del cleaned
    raw = watershed_clusters(gradient, marker_level=marker_level)
    del gradient
    raw_count = int(raw.max())
    labels = merge_small(raw, merge_below * beta * beta)
    return Clusters(labels, float(beta), raw_count)


def corrected_border(
    labels: np.ndarray,
    *,
    merge: Sequence[Sequence[tuple[int, int]]] = (),
    extra: np.ndarray | None = None,
) -> np.ndarray:
    """The contour image C after the corrections: (H, W) bool, True on border pixels.

    The clusters under each group of ``merge`` seed pixels (row, col) become one (the contours
    between them go), then the ``extra`` contour pixels are added (a fruit stem, a border the
    watershed missed). The result is read as an edge drawing is: areas are the 4-connected
    regions between border pixels.
    """
    border = contour_image(merge_groups(labels, merge))
    if extra is not None:
        if extra.shape != border.shape or extra.dtype != np.bool_:
            raise ValueError(
                f"extra must be an (H, W) bool array like labels, got {extra.dtype} {extra.shape}"
            )
        border |= extra
    return border


def seed_problem(border: np.ndarray, comp: np.ndarray, r: int, c: int, owner: dict[int, str]) -> str | None:
    """Why seed pixel (r, c) cannot name an area of the corrected segmentation, or None."""
    rows, cols = border.shape
    if not (0 <= r < rows and 0 <= c < cols):
        return f"seed lies outside the painting ({cols} x {rows} pixels); move it inside"
    k = int(comp[r, c])
    if k == 0:
        return "seed lies on a contour of the segmentation (see segments.png); move it into the area"
    if k in owner:
        return (
            f"seed lies in the same area as {owner[k]!r}; merge them, or draw a contour between "
            "them under source.contours"
        )
    return None


def check_seeds(border: np.ndarray, seeds: dict[str, tuple[int, int]]) -> None:
    """Raise the AreaProblem of the first seed (in spec order) that names no area of its own."""
    from tactilemake.core.errors import AreaProblem
    from tactilemake.stages.areas import interiors

    comp, _, _ = interiors(np.where(border, BORDER, FLAT).astype(np.uint8))
    owner: dict[int, str] = {}
    for name, (r, c) in seeds.items():
        problem = seed_problem(border, comp, r, c, owner)
        if problem:
            raise AreaProblem(name, problem)
        owner[int(comp[r, c])] = name
