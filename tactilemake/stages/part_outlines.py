"""Outlines and gaps, automatically (Panotopoulou et al. 2020, 4.6 and 6, done by hand there):
a raised outline ``outline_mm`` wide around every part, and ``gap_mm`` of flat paper between
parts, the front part keeping its outline and the part behind cut back. All shapely geometry
on the page, mm.

Parts are handled front to back. Part ``k`` is cut back by the *keep-out zone* of every part in
front of it: that part's silhouette grown by half an outline and the gap, so whatever of ``k``
stays raised is at least ``gap_mm`` from the front part's outline and texture, edge to edge.

Measured here, for the manifest: the share of each part's outline that stays raised (its centre
line outside the zones in front), the smallest distance between raised geometry of two parts,
and the smallest free space between two texture lines of one part.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: Zones are polygons inscribed in their true round ends; grow them by this to stay outside.
SLACK_MM = 0.05


@dataclass(frozen=True)
class PartInk:
    """What of one part is raised."""

    outline: Any  # shapely (Multi)Polygon
    texture: Any  # shapely (Multi)Polygon
    texture_lines: list[Any]  # centre lines left of each texture line (for the spacing measure)
    visible_fraction: float  # of the outline's length


def outlines_and_gaps(
    silhouettes: list[Any],
    textures: list[list[Any]],
    order: list[int],
    *,
    outline_mm: float,
    gap_mm: float,
    line_mm: float,
    fills: list[Any] | None = None,
) -> list[PartInk]:
    """Raised outline and texture of every part.

    Parameters
    ----------
    silhouettes : per part, its silhouette (shapely Polygon or MultiPolygon), page mm
    textures : per part, centre lines of its texture lines (shapely lines), page mm
    order : part indices, farthest first (the last is in front of all)
    outline_mm, gap_mm, line_mm : outline width, gap between parts, texture line width
    fills : per part, raised texture shapes already at their width (a pattern), or None
    """
    import shapely

    n = len(silhouettes)
    ink: list[PartInk | None] = [None] * n
    zone = shapely.Polygon()
    for k in reversed(order):
        sil = silhouettes[k]
        edge = sil.boundary
        total = edge.length
        kept_edge = edge.difference(zone) if not zone.is_empty else edge
        outline = edge.buffer(outline_mm / 2, quad_segs=8)
        lines = [t.difference(zone) if not zone.is_empty else t for t in textures[k]]
        texture = shapely.union_all([t.buffer(line_mm / 2, quad_segs=8) for t in lines if not t.is_empty])
        if fills is not None and fills[k] is not None:
            texture = shapely.union(texture, fills[k])
        if not zone.is_empty:
            outline = outline.difference(zone)
            texture = texture.difference(zone)
        ink[k] = PartInk(outline, texture, lines, kept_edge.length / total if total > 0 else 0.0)
        zone = shapely.union(zone, sil.buffer(outline_mm / 2 + gap_mm + SLACK_MM, quad_segs=16))
    return [i for i in ink if i is not None]


def smallest_gap(raised: list[Any], *, reach_mm: float) -> float | None:
    """Smallest distance between the raised geometry of two different parts (None: no two parts
    come within ``reach_mm``)."""
    import shapely

    best: float | None = None
    for i in range(len(raised)):
        for j in range(i + 1, len(raised)):
            a, b = raised[i], raised[j]
            if a.is_empty or b.is_empty or not shapely.dwithin(a, b, reach_mm):
                continue
            d = float(shapely.distance(a, b))
            best = d if best is None else min(best, d)
    return best


def smallest_spacing(lines: list[Any], *, line_mm: float, reach_mm: float) -> float | None:
    """Smallest free space (edge to edge at width ``line_mm``) between two texture lines of one
    part, the lines given as one geometry per section (None: no two within ``reach_mm``)."""
    import numpy as np
    import shapely

    geoms = [g for g in lines if g is not None and not g.is_empty]
    if len(geoms) < 2:
        return None
    arr = np.array(geoms, dtype=object)
    tree = shapely.STRtree(arr)
    left, right = tree.query(arr, predicate="dwithin", distance=reach_mm + line_mm)
    pairs = left < right
    if not pairs.any():
        return None
    d = shapely.distance(arr[left[pairs]], arr[right[pairs]])
    return float(d.min()) - line_mm
