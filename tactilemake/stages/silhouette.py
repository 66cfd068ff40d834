"""The silhouette of a triangle mesh under an orthographic projection, as exact polygons.

The outline of a projected mesh runs along its *contour edges*: edges on the mesh's border (one
triangle) and edges whose two triangles fold onto the same side of them in the image (the
surface turns away from the viewer there). The contour edges are noded into an arrangement;
every face of the arrangement lies wholly inside or wholly outside the union of the projected
triangles, which one point of it tells. The silhouette is the union of the inside faces.

This finds the same region as the union of every projected triangle, with work that grows with
the contour's length instead of the triangle count (a finely tessellated cylinder has a few
hundred contour edges among tens of thousands of triangles). Which side a fold lies on is
decided from the two opposite corners, so it holds whatever the triangles' orientation.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: Twice a triangle's area below this fraction of the squared image extent: seen edge-on.
FLAT = 1e-12
#: The silhouette's corners are snapped to this grid (the unit of the points given).
GRID_MM = 1e-4


def contour_edges(xy: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(k, 2) vertex index pairs of the contour edges of projected points ``xy`` (n, 2); the
    triangles must not be seen edge-on."""
    f = np.asarray(faces, dtype=np.int64)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])  # (3m, 2)
    opp = np.concatenate([f[:, 2], f[:, 0], f[:, 1]])
    key = np.sort(e, axis=1)
    uniq, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    a, b = xy[key[:, 0]], xy[key[:, 1]]
    c = xy[opp]
    cross = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    # A triangle seen edge-on has its corner on the edge's line up to rounding: count it flat,
    # not on a side picked by rounding noise.
    extent = float(np.ptp(xy, axis=0).max()) if len(xy) else 0.0
    side = np.where(np.abs(cross) <= FLAT * extent * extent, 0.0, np.sign(cross))
    # Per unique edge: the sum and the count of its triangles' sides. Two triangles on opposite
    # sides sum to 0; on one side (a fold) to +-2; an edge of one triangle is a border.
    total = np.zeros(len(uniq))
    np.add.at(total, inverse, side)
    keep = (counts != 2) | (np.abs(total) == 2)
    return uniq[keep]


def silhouette(xy: np.ndarray, faces: np.ndarray) -> Any:
    """The region covered by the projected triangles, a shapely (Multi)Polygon.

    Parameters
    ----------
    xy : (n, 2) float64 projected vertices
    faces : (m, 3) int triangles
    """
    import shapely

    # On an integer grid of GRID_MM every side test below is exact, and segments that rounding
    # would leave nearly (not exactly) collinear are collinear: the noding closes every ring.
    grid = np.round(np.asarray(xy, dtype=np.float64) / GRID_MM)
    origin = grid.min(axis=0) if len(grid) else np.zeros(2)
    xy = grid - origin
    f = np.asarray(faces, dtype=np.int64)
    tri = xy[f]
    a2 = (tri[:, 1, 0] - tri[:, 0, 0]) * (tri[:, 2, 1] - tri[:, 0, 1]) - (tri[:, 2, 0] - tri[:, 0, 0]) * (
        tri[:, 1, 1] - tri[:, 0, 1]
    )
    extent = float(np.ptp(xy, axis=0).max()) if len(xy) else 0.0
    solid_mask = np.abs(a2) > FLAT * extent * extent
    if not solid_mask.any():
        return shapely.Polygon()
    # Triangles seen edge-on cover nothing: the silhouette is that of the others, whose borders
    # with them become border edges (keeping them would node thousands of collinear edges: a
    # cylinder's side seen end-on).
    edges = contour_edges(xy, f[solid_mask])
    segments = shapely.linestrings(xy[edges])
    noded = shapely.union_all(segments)
    faces_2d = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    if len(faces_2d) == 0:
        return shapely.Polygon()
    probe = shapely.point_on_surface(faces_2d)
    solid = tri[solid_mask]
    tree = shapely.STRtree(shapely.polygons(np.concatenate([solid, solid[:, :1]], axis=1)))
    # "intersects", not "within": a probe may fall on an edge between two triangles of a face
    # (a rectangle's centre on its diagonal); no triangle's edge crosses a face outside them all.
    hit_probe, _ = tree.query(probe, predicate="intersects")
    inside = np.zeros(len(faces_2d), dtype=bool)
    inside[hit_probe] = True
    if not inside.any():
        return shapely.Polygon()
    whole = shapely.union_all(faces_2d[inside])
    return shapely.transform(whole, lambda c: (c + origin) * GRID_MM)
