"""The tool-offset (cutter-location) surface: how low a tool's tip may go over each sample.

The target solid is the height field triangulated through its samples: each grid cell
(rows ``r, r+1``, columns ``c, c+1``) is split into two triangles along one of its diagonals.
``diagonal`` chooses which: ``"main"`` joins ``(r, c)`` and ``(r+1, c+1)``, ``"anti"`` joins
``(r, c+1)`` and ``(r+1, c)``, and ``"upper"`` (the default) takes in each cell the diagonal
whose midpoint is higher, which gives the upper convex hull of the cell's four corners: it lies
on or above both triangulations and above the bilinear patch through the corners, so a cutter
location for it gouges none of them. In the machine frame of
:class:`~tactilemake.core.surface.ReliefSurface` (``x = col * pixel_mm``, ``y = (rows - 1 - row)
* pixel_mm``) ``"main"`` runs from ``(x, y)`` to ``(x + pixel_mm, y - pixel_mm)``.

The cutter location over a sample is the highest tip height at which the tool touches the
surface without entering it (OpenCAMLib's drop-cutter), a grayscale dilation of the height map
with the tool's profile that also sees the surface between samples. For a ball it is exact:
the maximum of three vectorised contact terms,

* vertices: a maximum of shifted arrays, one per grid offset within the tool radius;
* edges: a ball resting on the inside of an edge touches it where the edge's slope meets the
  ball's, one column (or row) per perpendicular offset; only convex edges count (a ball cannot
  rest on a concave or flat edge without touching a facet);
* facets: a ball resting on a plane of gradient ``g`` touches it ``R g / sqrt(1 + |g|^2)`` uphill
  of its axis, so each sloped triangle gives the few lattice points inside its translated copy.

A flat end and the cone of a tapered ball get the vertex term plus a conservative bound over the
cells they reach (the cell's highest corner at the cell's nearest point): never too low, and too
high by at most the rise of the surface or the tool across one cell.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from tactilemake.stages.cutter import Tool

DIAGONALS = ("upper", "main", "anti")
#: Below this fold (mm per mm of slope) an edge counts as flat: a facet contact covers it.
FOLD_TOL = 1e-9
THREADS = 2


def main_diagonals(z: np.ndarray, diagonal: str = "upper") -> np.ndarray:
    """(H-1, W-1) bool: True where a cell is split along its main diagonal ``(r, c)-(r+1, c+1)``."""
    if diagonal not in DIAGONALS:
        raise ValueError(f"diagonal {diagonal!r} is none of {', '.join(DIAGONALS)}")
    shape = (z.shape[0] - 1, z.shape[1] - 1)
    if diagonal == "main":
        return np.ones(shape, dtype=bool)
    if diagonal == "anti":
        return np.zeros(shape, dtype=bool)
    return (z[:-1, :-1] + z[1:, 1:]) >= (z[:-1, 1:] + z[1:, :-1])


def _check(z: np.ndarray, pixel_mm: float) -> np.ndarray:
    z = np.asarray(z, dtype=np.float64)
    if z.ndim != 2 or min(z.shape) < 2:
        raise ValueError(f"z must be a 2-D height map of at least 2x2 samples, got shape {z.shape}")
    if not np.isfinite(z).all():
        raise ValueError("z holds a value that is not finite")
    if not (pixel_mm > 0 and math.isfinite(pixel_mm)):
        raise ValueError(f"pixel_mm must be positive, got {pixel_mm}")
    return z


def _shifted_max(src: np.ndarray, out: np.ndarray, k: int, offsets: list[tuple[int, int, float]]) -> None:
    """``out[r, c] = max(out[r, c], src[r + a + k, c + b + k] - h)`` over ``offsets`` (a, b, h),
    ``src`` padded by ``k`` with -inf. Done in bands of rows that stay in the cache, shared by
    threads (a maximum does not depend on the order)."""
    rows, cols = out.shape
    band = max(1, 24_000 // cols)
    starts = list(range(0, rows, band))

    def work(part: int) -> None:
        tmp = np.empty((band, cols))
        for r0 in starts[part::THREADS]:
            r1 = min(rows, r0 + band)
            dst, t = out[r0:r1], tmp[: r1 - r0]
            for a, b, h in offsets:
                np.subtract(src[r0 + a + k : r1 + a + k, b + k : b + k + cols], h, out=t)
                np.maximum(dst, t, out=dst)

    if rows * cols < 200_000:
        for part in range(THREADS):
            work(part)
        return
    with ThreadPoolExecutor(THREADS) as pool:
        list(pool.map(work, range(THREADS)))


def _vertex_offsets(tool: Tool, pixel_mm: float, k: int) -> list[tuple[int, int, float]]:
    a = np.arange(-k, k + 1)
    aa, bb = np.meshgrid(a, a, indexing="ij")
    d = np.hypot(aa, bb) * pixel_mm
    keep = d <= tool.radius_mm * (1 + 1e-12)
    h = tool.profile(d)
    return [(int(i), int(j), float(v)) for i, j, v in zip(aa[keep], bb[keep], h[keep], strict=True)]


def _cell_offsets(tool: Tool, pixel_mm: float, k: int, slack_mm: float) -> list[tuple[int, int, float]]:
    """Cells (by their top-left corner, relative to the centre) that the tool reaches outside its
    ball, with the profile at the cell's nearest point pulled in by ``slack_mm``."""
    a = np.arange(-k - 1, k + 1)
    aa, bb = np.meshgrid(a, a, indexing="ij")
    near = np.hypot(np.maximum.reduce([aa, -(aa + 1), 0 * aa]), np.maximum.reduce([bb, -(bb + 1), 0 * bb]))
    far = np.hypot(np.maximum(abs(aa), abs(aa + 1)), np.maximum(abs(bb), abs(bb + 1)))
    near, far = near * pixel_mm, far * pixel_mm
    keep = (near <= tool.radius_mm + slack_mm) & (far > tool.sphere_mm)
    h = tool.profile(np.maximum(near - slack_mm, 0.0))
    return [(int(i), int(j), float(v)) for i, j, v in zip(aa[keep], bb[keep], h[keep], strict=True)]


class _Grid:
    """The height map padded by ``k`` samples of -inf, and a flat output of the same shape."""

    def __init__(self, z: np.ndarray, pixel_mm: float, k: int):
        self.z, self.p, self.k = z, pixel_mm, k
        self.rows, self.cols = z.shape
        self.wp = self.cols + 2 * k
        self.out = np.full((self.rows + 2 * k, self.wp), -np.inf)

    def flat(self, r: np.ndarray, c: np.ndarray) -> np.ndarray:
        return (r.astype(np.int64) + self.k) * self.wp + (c.astype(np.int64) + self.k)

    def centre(self) -> np.ndarray:
        k = self.k
        return self.out[k : k + self.rows, k : k + self.cols]


def _triangles(z: np.ndarray, main: np.ndarray, p: float) -> dict[str, dict[str, np.ndarray]]:
    """Per cell, its two triangles: ``a`` holds the cell's top edge ``(r, c)-(r, c+1)``, ``b``
    its bottom edge. For each, the gradient ``gr``, ``gc`` (mm/mm along rows and columns) and
    the horizontal components ``nr``, ``nc`` of its upward unit normal."""
    z00, z01, z10, z11 = z[:-1, :-1], z[:-1, 1:], z[1:, :-1], z[1:, 1:]
    out = {
        "a": {"gr": np.where(main, z11 - z01, z10 - z00) / p, "gc": (z01 - z00) / p},
        "b": {"gr": np.where(main, z10 - z00, z11 - z01) / p, "gc": (z11 - z10) / p},
    }
    for t in out.values():
        q = np.sqrt(1.0 + t["gr"] ** 2 + t["gc"] ** 2)
        t["q"] = q
        t["nr"] = -t["gr"] / q
        t["nc"] = -t["gc"] / q
    return out


def _normal(tri: dict[str, np.ndarray], nu: tuple[float, float]) -> np.ndarray:
    """Component along the horizontal direction ``nu`` (rows, columns) of a triangle's unit normal."""
    return nu[0] * tri["nr"] + nu[1] * tri["nc"]


def _edges(z: np.ndarray, main: np.ndarray, tri: dict[str, dict[str, np.ndarray]]):
    """The convex edges, per family (row, col, main, anti): rows and columns of the end A, zA, zB,
    and the range of the normal component along the family's perpendicular ``nu`` that a ball
    resting on the edge may have (between the normals of the two triangles that share it; a
    border edge falls off the grid, like a vertical wall)."""
    rows, cols = z.shape
    out = []
    r2 = math.sqrt(0.5)
    # Row edges (r, c)-(r, c+1), nu = +rows: the cell below holds them in triangle a, above in b.
    nu = (1.0, 0.0)
    lo = np.full((rows, cols - 1), -1.0)
    hi = np.full((rows, cols - 1), 1.0)
    below, above = tri["a"], tri["b"]
    hi[:-1] = _normal(below, nu)
    lo[1:] = _normal(above, nu)
    keep = np.ones((rows, cols - 1), dtype=bool)
    keep[1:-1] = below["gr"][1:] < above["gr"][:-1] - FOLD_TOL
    r, c = np.nonzero(keep)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    out.append(("row", r, c, z[r, c], z[r, c + 1], lo[r, c], hi[r, c]))
    # Column edges (r, c)-(r+1, c), nu = +columns: the cell right of them holds them in b (main)
    # or a (anti), the cell left of them in a (main) or b (anti).
    nu = (0.0, 1.0)
    right = {key: np.where(main, tri["b"][key], tri["a"][key]) for key in ("gc", "nr", "nc")}
    left = {key: np.where(main, tri["a"][key], tri["b"][key]) for key in ("gc", "nr", "nc")}
    lo = np.full((rows - 1, cols), -1.0)
    hi = np.full((rows - 1, cols), 1.0)
    hi[:, :-1] = _normal(right, nu)
    lo[:, 1:] = _normal(left, nu)
    keep = np.ones((rows - 1, cols), dtype=bool)
    keep[:, 1:-1] = right["gc"][:, 1:] < left["gc"][:, :-1] - FOLD_TOL
    r, c = np.nonzero(keep)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    out.append(("col", r, c, z[r, c], z[r + 1, c], lo[r, c], hi[r, c]))
    # Diagonals: convex where the diagonal's midpoint lies above the other one's.
    fold = (z[:-1, :-1] + z[1:, 1:]) - (z[:-1, 1:] + z[1:, :-1])
    for family, sel, nu, dc in (
        ("main", main & (fold > FOLD_TOL), (r2, -r2), 0),
        ("anti", ~main & (fold < -FOLD_TOL), (r2, r2), 1),
    ):
        r, c = np.nonzero(sel)
        na = _normal(tri["a"], nu)[r, c]
        nb = _normal(tri["b"], nu)[r, c]
        out.append(
            (family, r, c + dc, z[r, c + dc], z[r + 1, c + 1 - dc], np.minimum(na, nb), np.maximum(na, nb))
        )
    return out


def _edge_term(g: _Grid, edges, radius: float) -> None:
    """Ball resting on the inside of each convex edge, scattered to the lattice centres.

    For a perpendicular offset ``w`` of the centre from the edge line the ball's cross-section
    is a circle of radius ``rho``, which touches the edge where its slope is the edge's: at
    ``rho * sigma`` along the edge, ``sigma = m / sqrt(1 + m^2)``. That picks one lattice centre
    per ``w``; only the offsets whose ball normal lies between the normals of the edge's two
    triangles are tried, the others enter a triangle and lose to a facet contact.
    """
    p = g.p
    out = g.out.reshape(-1)
    r2 = math.sqrt(2.0)
    for family, ra, ca, za, zb, nlo, nhi in edges:
        if len(ra) == 0:
            continue
        diag = family in ("main", "anti")
        step = p / r2 if diag else p  # perpendicular distance of one step of w
        wlo = np.ceil(nlo * radius / step - 1e-9).astype(np.int64)
        whi = np.floor(nhi * radius / step + 1e-9).astype(np.int64)
        count = np.maximum(whi - wlo + 1, 0)
        edge = np.repeat(np.arange(len(ra)), count)
        if len(edge) == 0:
            continue
        first = np.cumsum(count) - count
        w = wlo[edge] + (np.arange(len(edge)) - first[edge])
        rho2 = radius * radius - (w * step) ** 2
        ok = rho2 > 0
        edge, w, rho = edge[ok], w[ok], np.sqrt(rho2[ok])
        za_e = za[edge]
        m = (zb[edge] - za_e) / (step * 2 if diag else p)
        s = np.sqrt(1.0 + m * m)
        if diag:
            t = w + 2 * np.floor_divide(np.ceil(-r2 * rho * m / (s * p)).astype(np.int64) - w + 1, 2)
            along = t * (p / r2)
            a = (t + w) // 2
            b = (t - w) // 2 if family == "main" else (w - t) // 2
        else:
            t = np.ceil(-rho * m / (s * p)).astype(np.int64)
            along = t * p
            a, b = (w, t) if family == "row" else (t, w)
        val = za_e + m * along + rho * s - radius
        tgt = g.flat(ra[edge], ca[edge]) + a * g.wp + b
        np.maximum.at(out, tgt, val)


def _facet_term(g: _Grid, main: np.ndarray, tri: dict[str, dict[str, np.ndarray]], radius: float) -> None:
    """Ball resting on the inside of each sloped triangle, scattered to the lattice centres.

    The contact lies ``radius * g / q`` uphill of the axis, so the centres that touch a
    triangle inside are the lattice points of its copy shifted back by that much: a half
    cell, which holds one lattice point at most away from its border (a point on the border
    touches an edge or a vertex as well, which the other terms see).
    """
    p, z = g.p, g.z
    targets, values = [], []
    for which in ("a", "b"):
        t = tri[which]
        r0, c0 = np.nonzero((t["gr"] != 0) | (t["gc"] != 0))
        gr, gc, q, mn = t["gr"][r0, c0], t["gc"][r0, c0], t["q"][r0, c0], main[r0, c0]
        dr, dc = radius * gr / (q * p), radius * gc / (q * p)
        cr, cc = np.ceil(r0 - dr), np.ceil(c0 - dc)
        u, v = cr - r0 + dr, cc - c0 + dc  # where the contact falls in the cell, in [0, 1)
        eps = 1e-9
        if which == "a":
            ok = np.where(mn, u <= v + eps, u + v <= 1 + eps)
        else:
            ok = np.where(mn, u >= v - eps, u + v >= 1 - eps)
        # a reference corner on the plane: (0, 0), except triangle b of an anti cell: (0, 1)
        ref = 1 if which == "b" else 0
        ref_c = np.where(mn, 0, ref)
        val = z[r0, c0 + ref_c] + (gr * (cr - r0) + gc * (cc - c0 - ref_c)) * p + radius * (q - 1.0)
        targets.append(g.flat(cr[ok], cc[ok]))
        values.append(val[ok])
    np.maximum.at(g.out.reshape(-1), np.concatenate(targets), np.concatenate(values))


def cutter_location(
    z: np.ndarray, pixel_mm: float, tool: Tool, *, diagonal: str = "upper", slack_mm: float = 0.0
) -> np.ndarray:
    """Cutter location (tip height, mm) of ``tool`` over every sample of ``z``.

    Parameters
    ----------
    z : (H, W) float array
        Surface heights, mm, on a square grid of spacing ``pixel_mm``.
    pixel_mm : float
        Grid spacing, mm.
    tool : Tool
        The cutter.
    diagonal : {"upper", "main", "anti"}
        How cells are split into triangles (see the module docstring).
    slack_mm : float
        Widen the conservative cell bound (flat ends, cones) by this much: the result then
        also holds for the tool anywhere within ``slack_mm`` of a sample.

    Returns
    -------
    (H, W) float64
        The lowest tip height that does not enter the surface; exact for a ball (up to
        rounding), never lower than exact for the other shapes. Outside the grid there is no
        surface.
    """
    z = _check(z, pixel_mm)
    if tool.shape == "flat":
        return _flat_location(z, pixel_mm, tool.radius_mm + slack_mm)
    main = main_diagonals(z, diagonal)
    k = math.ceil((tool.radius_mm + slack_mm) / pixel_mm) + 2
    g = _Grid(z, pixel_mm, k)
    zpad = np.pad(z, k, constant_values=-np.inf)
    centre = g.centre()
    _shifted_max(zpad, centre, k, _vertex_offsets(tool, pixel_mm, k))
    if tool.ball_mm > 0:
        tri = _triangles(z, main, pixel_mm)
        _edge_term(g, _edges(z, main, tri), tool.ball_mm)
        _facet_term(g, main, tri, tool.ball_mm)
    if tool.shape != "ball":
        top = np.maximum.reduce([z[:-1, :-1], z[:-1, 1:], z[1:, :-1], z[1:, 1:]])
        cpad = np.pad(top, ((k, k + 1), (k, k + 1)), constant_values=-np.inf)
        _shifted_max(cpad, centre, k, _cell_offsets(tool, pixel_mm, k - 1, slack_mm))
    return np.array(centre)


def _flat_location(z: np.ndarray, pixel_mm: float, radius: float) -> np.ndarray:
    """A flat end: the highest corner of every cell its disc reaches, a row of cells at a time
    with a running maximum (a cell is reached when its nearest point is within ``radius``)."""
    from scipy.ndimage import maximum_filter1d

    rows, cols = z.shape
    k = math.ceil(radius / pixel_mm) + 1
    top = np.maximum.reduce([z[:-1, :-1], z[:-1, 1:], z[1:, :-1], z[1:, 1:]])
    # cell (r + a, c + b) spans [a, a + 1] x [b, b + 1] around the centre (r, c)
    cells = np.pad(top, ((k, k + 1), (k, k + 1)), constant_values=-np.inf)
    out = np.full((rows, cols), -np.inf)
    reach = radius / pixel_mm * (1 + 1e-12)
    for a in range(-k, k):
        da = max(a, -(a + 1), 0)
        if da > reach:
            continue
        half = math.floor(math.sqrt(reach * reach - da * da))  # cells b in [-half - 1, half]
        # an even window of 2 * half + 2 at origin 0 covers [i - half - 1, i + half]
        run = maximum_filter1d(
            cells[a + k : a + k + rows], size=2 * half + 2, axis=1, mode="constant", cval=-np.inf
        )
        np.maximum(out, run[:, k : k + cols], out=out)
    return out


def _segment_max(z: np.ndarray, main: np.ndarray, pixel_mm: float, radius: float) -> np.ndarray:
    """(H, W-1): the highest contact of a ball of ``radius`` with a diagonal edge while its centre
    moves along a row between two samples, where that is higher inside the move than at its ends.
    Along a row every other contact is highest at a sample or at a move's end."""
    p = pixel_mm
    r2 = math.sqrt(2.0)
    rows, cols = z.shape
    out = np.full((rows + 4, cols + 4), -np.inf)
    tri = _triangles(z, main, p)
    for family, ra, ca, za, zb, nlo, nhi in _edges(z, main, tri)[2:]:
        if len(ra) == 0:
            continue
        m = (zb - za) / (p * r2)
        s = np.sqrt(1.0 + m * m)
        sigma = m / s
        w = -m * radius / np.sqrt(s * s + m * m)  # perpendicular offset (mm) of the stationary point
        rho = radius * s / np.sqrt(s * s + m * m)
        a = np.ceil((w - rho * sigma) / (r2 * p))
        if family == "main":
            x = a - w * r2 / p
            along = (a + x) * p / r2
        else:
            x = w * r2 / p - a
            along = (a - x) * p / r2
        val = za + m * along + s * rho - radius
        tr = ra + a.astype(np.int64)
        tc = ca + np.floor(x).astype(np.int64)
        ok = (tr >= 0) & (tr < rows) & (tc >= 0) & (tc < cols - 1)
        ok &= (w >= nlo * radius - 1e-9) & (w <= nhi * radius + 1e-9)  # else a facet is higher
        np.maximum.at(out, (tr[ok], tc[ok]), val[ok])
    return out[:rows, : cols - 1]


def raster_heights(
    z: np.ndarray, pixel_mm: float, tool: Tool, *, diagonal: str = "upper", along: str = "x"
) -> tuple[np.ndarray, np.ndarray]:
    """Cutter locations for raster moves along rows (``along="x"``, the machine's X) or columns.

    Returns ``(cl, seg)``: ``cl`` (H, W) the cutter locations over the samples (for cones and
    flat ends widened by half a sample: they then hold half a sample either side), and ``seg``
    the highest cutter location on each straight move between two neighbours of a line, (H,
    W-1) along x or (H-1, W) along y. Along a row every contact is highest at a sample or at a
    move's end, except a ball's on a diagonal edge (:func:`_segment_max`).
    """
    if along not in ("x", "y"):
        raise ValueError(f"along must be 'x' or 'y', got {along!r}")
    z = _check(z, pixel_mm)
    if along == "y":
        cl, seg = raster_heights(z.T, pixel_mm, tool, diagonal=diagonal, along="x")
        return cl.T.copy(), seg.T.copy()
    slack = pixel_mm / 2 if tool.shape != "ball" else 0.0
    cl = cutter_location(z, pixel_mm, tool, diagonal=diagonal, slack_mm=slack)
    seg = np.maximum(cl[:, :-1], cl[:, 1:])
    if tool.ball_mm > 0:
        seg = np.maximum(seg, _segment_max(z, main_diagonals(z, diagonal), pixel_mm, tool.ball_mm))
    return cl, seg


def path_heights(
    z: np.ndarray, pixel_mm: float, tool: Tool, *, diagonal: str = "upper", along: str = "x"
) -> np.ndarray:
    """(H, W) tip heights for raster moves: a straight move between two neighbouring samples
    of a row (``along="x"``) or of a column (``"y"``) at these heights never enters the surface.
    Each is the highest of the moves that end at the sample (see :func:`raster_heights`)."""
    cl, seg = raster_heights(z, pixel_mm, tool, diagonal=diagonal, along=along)
    if along == "y":
        return both_ends(cl.T, seg.T).T.copy()
    return both_ends(cl, seg)


def both_ends(cl: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """(H, W): at each sample of a row the higher of the two moves that end there."""
    out = np.empty_like(cl)
    out[:, 0] = seg[:, 0]
    out[:, -1] = seg[:, -1]
    out[:, 1:-1] = np.maximum(seg[:, :-1], seg[:, 1:])
    return out
