"""Cross-section textures (Panotopoulou et al. 2020, 4.4, Algorithm 1).

Sections are taken at points spaced evenly along the part's skeleton, each in the plane through
the point normal to the skeleton's local tangent. Each section is then *flattened*: turned about
its skeleton point, on the axis ``d_P x n``, until it lies parallel to the part camera's view
plane, so the camera sees its true shape. Seen from the camera, later sections along the skeleton
lie in front of earlier ones (Algorithm 1, line 14), so each section's outline is drawn where
the sections in front of it leave it visible.

On paper two raised lines must stay ``gap_mm`` apart to be told apart by touch (BANA's 2-3 mm):
a section's visible line is cut back wherever it comes within ``gap_mm + line_mm`` of a section
in front (edge to edge, ``gap_mm``), so no two texture lines of a part come closer than that.
A section too thin to hold its outline without its two sides closing up is drawn as one line
along its length.

Sections are computed exactly: the plane cuts each triangle edge it crosses at one point,
computed from the edge's two vertices in a fixed order, so the segments of neighbouring
triangles share their ends and merge into closed loops. Of the loops, the silhouette (the outer
boundary of what they enclose) of the piece nearest the skeleton point is the section; a plane
may also cut a far branch of a bent part, which belongs to another stretch of its skeleton.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: Grid of the union of a section's loops (page mm).
GRID_MM = 1e-3


def flatten_rotation(normal: np.ndarray, view_direction: np.ndarray) -> np.ndarray:
    """(3, 3) rotation turning ``normal`` onto ``-view_direction`` about ``d_P x n``.

    The normal's sign is free (a plane has two); it is taken towards the camera first, so the
    rotation is at most 90 degrees and the section is never turned over.
    """
    d = np.asarray(view_direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    if n @ -d < 0:
        n = -n
    axis = np.cross(d, n)
    s = float(np.linalg.norm(axis))
    c = float(n @ -d)
    if s < 1e-12:
        return np.eye(3)
    k = axis / s
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * kx + (1 - c) * (kx @ kx)


def section_segments(
    vertices: np.ndarray, faces: np.ndarray, point: np.ndarray, normal: np.ndarray
) -> np.ndarray:
    """(k, 2, 3) float64: the segments where the plane through ``point`` normal to ``normal``
    cuts the mesh, one per triangle it crosses."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    s = (v - point) @ normal
    above = s > 0
    e = np.stack([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]], axis=1)  # (m, 3, 2)
    cross = above[e[..., 0]] != above[e[..., 1]]
    hit = cross.sum(axis=1) == 2
    if not hit.any():
        return np.zeros((0, 2, 3))
    e, cross = e[hit], cross[hit]
    lo, hi = np.minimum(e[..., 0], e[..., 1]), np.maximum(e[..., 0], e[..., 1])
    # The two crossed edges of each triangle, in edge order.
    first = np.argmax(cross, axis=1)
    second = 2 - np.argmax(cross[:, ::-1], axis=1)
    rows = np.arange(len(e))
    ends = []
    for which in (first, second):
        a, b = lo[rows, which], hi[rows, which]
        t = s[a] / (s[a] - s[b])
        ends.append(v[a] + t[:, None] * (v[b] - v[a]))
    return np.stack(ends, axis=1)


def flattened_section(
    vertices: np.ndarray,
    faces: np.ndarray,
    point: np.ndarray,
    tangent: np.ndarray,
    view_direction: np.ndarray,
    project: Any,
) -> Any:
    """The flattened section at one skeleton point, as a shapely Polygon in the picture, or None.

    ``project`` maps (n, 3) object points to (n, 2) picture points (the part's composed view).
    """
    import shapely

    seg = section_segments(vertices, faces, point, tangent)
    if len(seg) == 0:
        return None
    rot = flatten_rotation(tangent, view_direction)
    flat = (seg.reshape(-1, 3) - point) @ rot.T + point
    xy = project(flat).reshape(-1, 2, 2)
    lines = shapely.line_merge(shapely.multilinestrings(list(xy)))
    centre = shapely.points(project(np.asarray(point)[None])[0])
    polys = [p for p in shapely.get_parts(shapely.polygonize(shapely.get_parts(lines))) if p.area > 0]
    if polys:
        # A mesh that passes through itself (a real model's overlapping shells) cuts into loops
        # that cross: repair them, and unite on a 1 micrometre grid (snap rounding never fails).
        whole = shapely.union_all(shapely.make_valid(np.array(polys, dtype=object)), grid_size=GRID_MM)
    else:  # an open surface: what its cut encloses, as its hull
        whole = shapely.convex_hull(lines)
        if whole.geom_type != "Polygon" or whole.area <= 0:
            return None
    pieces = [p for p in shapely.get_parts(whole) if p.geom_type == "Polygon"]
    if not pieces:
        return None
    near = min(pieces, key=lambda p: (0.0 if p.covers(centre) else p.distance(centre), -p.area))
    return shapely.Polygon(near.exterior)


def section_lines(fills: list[Any], *, gap_mm: float, line_mm: float) -> list[Any]:
    """The visible line of each flattened section, back (first) to front (last), cut back so no
    two come closer than ``gap_mm`` edge to edge at width ``line_mm``.

    Parameters
    ----------
    fills : shapely Polygons (or None) on the page, mm, in skeleton order
    gap_mm : least free space between two lines
    line_mm : line width

    Returns
    -------
    One shapely line geometry (possibly empty) per fill: centre lines of the raised lines.
    """
    import shapely

    reach = gap_mm + line_mm
    out: list[Any] = [shapely.LineString() for _ in fills]
    cover = shapely.Polygon()
    for k in range(len(fills) - 1, -1, -1):
        fill = fills[k]
        if fill is None or fill.is_empty:
            continue
        line = _centre_line(fill, reach)
        if not cover.is_empty:
            line = line.difference(cover)
        out[k] = line
        # Grown a little past the reach: the buffer's chords cut inside its true round ends.
        cover = shapely.union(cover, fill.buffer(reach + 0.03, quad_segs=16))
    return out


def _centre_line(fill: Any, reach: float) -> Any:
    """The outline of a section, or, for a section too thin for both its sides, its long midline."""
    import shapely

    if not fill.buffer(-reach / 2).is_empty:
        return fill.exterior
    box = np.asarray(shapely.get_coordinates(fill.minimum_rotated_rectangle))[:4]
    if len(box) < 4:
        return shapely.LineString()
    e1, e2 = box[1] - box[0], box[2] - box[1]
    if np.linalg.norm(e1) >= np.linalg.norm(e2):
        a, b = (box[0] + box[3]) / 2, (box[1] + box[2]) / 2
    else:
        a, b = (box[0] + box[1]) / 2, (box[3] + box[2]) / 2
    return shapely.LineString([a, b]).intersection(fill)
