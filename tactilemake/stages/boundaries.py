"""Where labelled areas meet: the border links, the distance to the borders, the border lines
and each area's shape, for drawings that raise the outlines (tactile outline, texturised pattern).

The border between two areas runs along the pixel edges between differently labelled
4-neighbours (not through pixels), so an area map from an edge drawing and one from a
segmentation give the same kind of line. Image (row, col); lengths mm, (x, y) with y down,
pixel (r, c) covering ``[c, c + 1] x [r, r + 1] * pixel_mm``.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def border_links(labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(cut_h, cut_v): True where horizontal, vertical neighbours belong to different areas.

    ``cut_h`` is (H, W - 1) (pixel (r, c) against (r, c + 1)), ``cut_v`` is (H - 1, W).
    """
    if labels.ndim != 2:
        raise ValueError(f"labels must be a 2-D array, got shape {labels.shape}")
    return labels[:, :-1] != labels[:, 1:], labels[:-1, :] != labels[1:, :]


def border_distance(labels: np.ndarray, pixel_mm: float, *, frame_mm: float | None = None) -> np.ndarray:
    """Distance (mm) from every pixel centre to the nearest border between areas, float32 (H, W).

    A pixel next to a border is half a pixel from it; farther pixels measure to the centre of
    the nearest such pixel plus that half pixel. With ``frame_mm``, a frame line running
    ``frame_mm`` inside the picture's edge counts as a border too.
    """
    from scipy import ndimage

    if pixel_mm <= 0:
        raise ValueError(f"pixel_mm must be greater than 0, got {pixel_mm!r}")
    cut_h, cut_v = border_links(labels)
    near = np.zeros(labels.shape, dtype=bool)
    near[:, :-1] |= cut_h
    near[:, 1:] |= cut_h
    near[:-1, :] |= cut_v
    near[1:, :] |= cut_v
    if near.any():
        dist = ndimage.distance_transform_edt(~near).astype(np.float32)
        dist = (dist + np.float32(0.5)) * np.float32(pixel_mm)
    else:
        dist = np.full(labels.shape, np.inf, dtype=np.float32)
    if frame_mm is not None:
        rows, cols = labels.shape
        r = (np.arange(rows, dtype=np.float32) + 0.5) * pixel_mm
        c = (np.arange(cols, dtype=np.float32) + 0.5) * pixel_mm
        edge_r = np.minimum(r, rows * pixel_mm - r)[:, None]
        edge_c = np.minimum(c, cols * pixel_mm - c)[None, :]
        frame = np.abs(np.minimum(edge_r, edge_c) - np.float32(frame_mm))
        dist = np.minimum(dist, frame.astype(np.float32))
    return dist


def band_coverage(dist_mm: np.ndarray, half_mm: float, pixel_mm: float) -> np.ndarray:
    """Part (0..1) of each pixel within ``half_mm`` of the line it measures to, float32."""
    return np.clip((half_mm - dist_mm) / np.float32(pixel_mm) + np.float32(0.5), 0.0, 1.0).astype(np.float32)


def border_lines(
    labels: np.ndarray, pixel_mm: float, *, tolerance_mm: float = 0.05, smooth_px: float = 1.0
) -> list[np.ndarray]:
    """The borders between areas as polylines, (n, 2) (x, y) mm, smoothed and simplified.

    Lines run from junction to junction (or round a loop); the picture's own edge is no border.
    """
    from tactilemake.stages.outlines import trace_slits

    cut_h, cut_v = border_links(labels)
    return trace_slits(
        cut_h, cut_v, pixel_mm=pixel_mm, tolerance_mm=tolerance_mm, min_mm=0.0, smooth_px=smooth_px
    )


def area_shapes(labels: np.ndarray, pixel_mm: float, *, tolerance_mm: float = 0.05) -> dict[int, Any]:
    """Label -> the area as a shapely (Multi)Polygon in mm, traced along its pixel edges.

    Labels are 1.. (0 is no area); each 4-connected part of an area becomes one polygon with its
    holes. The outlines are smoothed and simplified as cut outlines are
    (:func:`tactilemake.stages.outlines.trace_rings`), so they stay within about a pixel of the
    border lines.
    """
    import shapely
    from scipy import ndimage

    from tactilemake.stages.outlines import trace_rings

    out: dict[int, Any] = {}
    boxes = ndimage.find_objects(labels)
    four = ndimage.generate_binary_structure(2, 1)
    for k, box in enumerate(boxes, start=1):
        if box is None:
            continue
        r0, c0 = box[0].start, box[1].start
        mine = np.pad(labels[box] == k, 1)
        parts, n = ndimage.label(mine, structure=four)
        polys = []
        for p in range(1, n + 1):
            try:
                outer, holes = trace_rings(
                    parts == p, pixel_mm=pixel_mm, origin=(r0 - 1, c0 - 1), tolerance_mm=tolerance_mm
                )
            except ValueError:  # a part too small to trace
                continue
            poly = shapely.Polygon(outer, holes).buffer(0)
            if not poly.is_empty:
                polys.append(poly)
        if polys:
            out[k] = shapely.union_all(polys)
    return out


def adjacency(labels: np.ndarray, *, min_contact_px: int = 1) -> list[tuple[int, int, int]]:
    """(a, b, contact) for every pair of areas a < b that share at least ``min_contact_px``
    pixel edges; ``contact`` is how many. Sorted, so the order is the same every run."""
    cut_h, cut_v = border_links(labels)
    a = np.concatenate([labels[:, :-1][cut_h], labels[:-1, :][cut_v]]).astype(np.int64)
    b = np.concatenate([labels[:, 1:][cut_h], labels[1:, :][cut_v]]).astype(np.int64)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    keep = lo > 0
    if not keep.any():
        return []
    top = int(hi.max()) + 1
    pairs, counts = np.unique(lo[keep] * top + hi[keep], return_counts=True)
    return [
        (int(p // top), int(p % top), int(n))
        for p, n in zip(pairs.tolist(), counts.tolist(), strict=True)
        if n >= min_contact_px
    ]
