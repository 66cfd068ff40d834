"""A height field as a closed solid: adaptive top surface, side walls and a flat bottom.

The top is triangulated by greedy insertion (Garland & Heckbert's "Fast polygonal approximation of
terrains and height fields", through pydelatin): points are added where the surface is farthest
from the current triangulation until no grid sample lies more than ``max_error_mm`` from it. The
triangulation spans the whole grid rectangle, so its border vertices lie on the rectangle's four
sides; a wall drops from each border edge to ``z = 0`` and the bottom is a fan around its centre.
Every edge of the result is shared by exactly two triangles, consistently wound (normals out).

Coordinates follow :mod:`tactilemake.core.surface`: sample ``(row, col)`` at
``x = col * pixel_mm``, ``y = (rows - 1 - row) * pixel_mm``.
"""

from __future__ import annotations

import numpy as np


def mesh_surface(
    z_mm: np.ndarray, pixel_mm: float, max_error_mm: float = 0.05
) -> tuple[np.ndarray, np.ndarray, float]:
    """The solid under ``z_mm``: vertices (N, 3) float64 in mm, faces (M, 3) int32 wound
    counter-clockwise seen from outside, and the largest vertical distance of a grid sample from
    the top surface (at most ``max_error_mm``)."""
    from pydelatin import Delatin

    z = np.asarray(z_mm, dtype=np.float64)
    rows, cols = z.shape
    if rows < 2 or cols < 2:
        raise ValueError(f"a relief needs at least 2 x 2 samples, got {rows} x {cols}")
    if not np.isfinite(z).all() or z.min() <= 0:
        raise ValueError("relief heights must be finite and above the bed (z > 0)")
    tin = Delatin(z, height=rows, width=cols, max_error=max_error_mm)
    # pydelatin gives (col, rows - 1 - row, z) in float32; exact grid positions come from the
    # integer coordinates and the heights from the samples themselves.
    grid = np.rint(tin.vertices[:, :2]).astype(np.int64)
    heights = z[rows - 1 - grid[:, 1], grid[:, 0]]
    vertices, faces = close_top(
        grid, heights, np.asarray(tin.triangles, dtype=np.int64), (rows, cols), pixel_mm
    )
    return vertices, faces, float(tin.error)


def grid_mesh(z_mm: np.ndarray, pixel_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """The full-resolution solid: two triangles per grid cell (the reference the adaptive mesh is
    measured against). Cells are split along the diagonal from (row, col) to (row + 1, col + 1)."""
    z = np.asarray(z_mm, dtype=np.float64)
    rows, cols = z.shape
    r, c = np.mgrid[0:rows, 0:cols]
    grid = np.column_stack([c.ravel(), (rows - 1 - r).ravel()])
    idx = np.arange(rows * cols).reshape(rows, cols)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()  # (row, col), (row, col + 1)
    d, e = idx[1:, :-1].ravel(), idx[1:, 1:].ravel()  # (row + 1, col), (row + 1, col + 1)
    faces = np.concatenate([np.column_stack([a, d, e]), np.column_stack([a, e, b])])
    return close_top(grid, z.ravel(), faces, (rows, cols), pixel_mm)


def close_top(
    grid: np.ndarray, heights: np.ndarray, faces: np.ndarray, shape: tuple[int, int], pixel_mm: float
) -> tuple[np.ndarray, np.ndarray]:
    """Walls and a bottom under a top triangulation of the grid rectangle.

    ``grid``: (N, 2) integer (x, y) grid positions of the top vertices (y up), ``heights`` their z.
    Every top vertex on the rectangle's border must be a vertex of the border edges, as in any
    triangulation that covers the rectangle without T-junctions."""
    rows, cols = shape
    x, y = grid[:, 0], grid[:, 1]
    # Wind the top counter-clockwise seen from above (+z normals).
    p = grid[faces]
    area2 = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 2, 0] - p[:, 0, 0]) * (
        p[:, 1, 1] - p[:, 0, 1]
    )
    if (area2 == 0).any():
        raise ValueError("the top triangulation has a degenerate triangle")
    top = np.where((area2 > 0)[:, None], faces, faces[:, ::-1])
    # The border loop, counter-clockwise: along y = 0 rightwards, x = max upwards, y = max
    # leftwards, x = 0 downwards; each side without its last corner.
    xm, ym = cols - 1, rows - 1
    sides = [
        (np.flatnonzero((y == 0) & (x < xm)), x, 1),
        (np.flatnonzero((x == xm) & (y < ym)), y, 1),
        (np.flatnonzero((y == ym) & (x > 0)), x, -1),
        (np.flatnonzero((x == 0) & (y > 0)), y, -1),
    ]
    loop = np.concatenate([ids[np.argsort(sign * key[ids], kind="stable")] for ids, key, sign in sides])
    n, k = len(grid), len(loop)
    below = n + np.arange(k)  # the border vertices, copied to z = 0
    centre = n + k
    nxt = np.roll(np.arange(k), -1)
    a, b = loop, loop[nxt]
    a0, b0 = below, below[nxt]
    walls = np.concatenate([np.column_stack([a, a0, b0]), np.column_stack([a, b0, b])])
    bottom = np.column_stack([np.full(k, centre), b0, a0])
    xy = grid.astype(np.float64) * pixel_mm
    vertices = np.concatenate(
        [
            np.column_stack([xy, heights]),
            np.column_stack([xy[loop], np.zeros(k)]),
            [[xm * pixel_mm / 2, ym * pixel_mm / 2, 0.0]],
        ]
    )
    faces_out = np.concatenate([top, walls, bottom]).astype(np.int32)
    return vertices, faces_out


def surface_error(z_mm: np.ndarray, vertices: np.ndarray, faces: np.ndarray, pixel_mm: float) -> float:
    """The largest vertical distance between the grid samples and the mesh's top surface, mm.

    Every sample is located in its top triangle (faces whose normal points up) and compared with
    the plane through it: an exact check over all samples, in chunks of triangles."""
    z = np.asarray(z_mm, dtype=np.float64)
    rows, cols = z.shape
    v = vertices[faces]
    up = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])[:, 2] > 1e-12
    tri = np.rint(v[up][:, :, :2] / pixel_mm).astype(np.int64)  # grid (x, y) of each corner
    tz = v[up][:, :, 2]
    worst = 0.0
    seen = np.zeros(rows * cols, dtype=bool)
    for start in range(0, len(tri), 20000):
        t, h = tri[start : start + 20000], tz[start : start + 20000]
        lo, hi = t.min(axis=1), t.max(axis=1)
        w = hi[:, 0] - lo[:, 0] + 1
        count = w * (hi[:, 1] - lo[:, 1] + 1)
        owner = np.repeat(np.arange(len(t)), count)
        offset = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        px = lo[owner, 0] + offset % w[owner]
        py = lo[owner, 1] + offset // w[owner]
        a, b, c = t[owner, 0], t[owner, 1], t[owner, 2]
        det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
        l1 = ((px - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (py - a[:, 1])) / det
        l2 = ((b[:, 0] - a[:, 0]) * (py - a[:, 1]) - (px - a[:, 0]) * (b[:, 1] - a[:, 1])) / det
        inside = (l1 >= 0) & (l2 >= 0) & (l1 + l2 <= 1)
        l1, l2, own, px, py = l1[inside], l2[inside], owner[inside], px[inside], py[inside]
        hz = h[own]
        at = hz[:, 0] + l1 * (hz[:, 1] - hz[:, 0]) + l2 * (hz[:, 2] - hz[:, 0])
        sample = z[rows - 1 - py, px]
        if len(at):
            worst = max(worst, float(np.abs(at - sample).max()))
        seen[(rows - 1 - py) * cols + px] = True
    if not seen.all():
        raise ValueError(f"{int((~seen).sum())} grid samples lie under no top triangle")
    return worst


def check_solid(vertices: np.ndarray, faces: np.ndarray) -> float:
    """The solid's volume in mm^3, after manifold3d has accepted it as a valid manifold."""
    import manifold3d

    mesh = manifold3d.Mesh(
        vert_properties=np.ascontiguousarray(vertices, dtype=np.float32),
        tri_verts=np.ascontiguousarray(faces, dtype=np.uint32),
    )
    try:
        solid = manifold3d.Manifold(mesh)
    except manifold3d.ManifoldError as exc:  # manifold3d 3+ raises where 2 set a status
        raise ValueError(f"the relief mesh is not a valid closed manifold ({exc})") from None
    status = solid.status()
    if status != manifold3d.Error.NoError:
        raise ValueError(f"the relief mesh is not a valid closed manifold ({status.name})")
    return float(solid.volume())
