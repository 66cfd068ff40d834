"""Nesting: place the pieces of every layer on as few sheets of material as practical.

Raster bottom-left fill. Each piece, grown by half the gap, is rasterised conservatively
(every cell its grown outline touches is marked), so two pieces whose cells do not overlap
are at least ``gap_mm`` apart. Pieces go largest first onto the first sheet where they fit
(first-fit decreasing); on a sheet, every rotation is tried and the position of each is
found at once for the whole sheet by an FFT cross-correlation of the piece's cells with the
sheet's occupied cells. The finished layout is checked exactly with shapely.

Sheet coordinates are millimetres with the origin at the sheet's top-left corner, x to the
right and y down, as in the piece outlines and in SVG.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: Segments per quarter circle in shapely buffers; the grown outline is enlarged so that its
#: polygon contains the true round offset rather than being inscribed in it.
QUAD_SEGS = 8
#: Slack, in mm, in every geometric guarantee (raster cover, final check).
TOL_MM = 1e-6


@dataclass(frozen=True)
class NestPiece:
    """One piece to nest: an outline with holes, in the piece's own mm coordinates."""

    id: str
    outer: np.ndarray  # (n, 2) float, (x, y) mm, closed implicitly
    holes: tuple[np.ndarray, ...] = ()  # each (m, 2) float, (x, y) mm


@dataclass(frozen=True)
class Placement:
    """Where a piece goes: rotate about the origin by ``rotation_deg``, then translate.

    A point ``p`` of the piece lands at ``R @ p + (dx_mm, dy_mm)`` on sheet ``sheet``, with
    ``R = [[cos a, -sin a], [sin a, cos a]]``. In the y-down sheet frame a positive angle
    turns the piece clockwise as seen on screen. See :func:`place`.
    """

    id: str
    sheet: int  # 0-based index into Nesting.sheets
    rotation_deg: float
    dx_mm: float
    dy_mm: float


@dataclass(frozen=True)
class Sheet:
    """One sheet of material and the pieces on it, in placing order."""

    index: int
    width_mm: float
    height_mm: float
    placements: tuple[Placement, ...]
    utilisation: float  # piece area (holes subtracted) / sheet area
    oversized: bool  # a sheet made to measure for one piece too big for the standard sheet


@dataclass(frozen=True)
class Nesting:
    """Result of :func:`nest_pieces`."""

    sheets: tuple[Sheet, ...]
    utilisation: float  # all piece area / all sheet area, made-to-measure sheets included
    oversized: tuple[str, ...]  # ids of pieces that fit no standard sheet in any rotation
    gap_mm: float
    margin_mm: float

    def placement(self, piece_id: str) -> Placement:
        """The placement of one piece."""
        for sheet in self.sheets:
            for p in sheet.placements:
                if p.id == piece_id:
                    return p
        raise KeyError(piece_id)


def _cos_sin(deg: float) -> tuple[float, float]:
    """cos and sin of an angle: the part beyond whole quarter turns, then the quarter turns exactly.

    Quarter turns must be exact so a rotated grid-aligned raster stays grid-aligned; the
    same split is used when rasterising and when placing, so both agree to the last bit.
    """
    q = math.floor(deg / 90.0)
    f = math.radians(deg - 90.0 * q)
    c, s = (1.0, 0.0) if f == 0 else (math.cos(f), math.sin(f))
    for _ in range(q % 4):
        c, s = -s, c
    return c, s


def place(points: np.ndarray, placement: Placement) -> np.ndarray:
    """Points (n, 2) mm in piece coordinates -> (n, 2) mm on the placement's sheet."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    c, s = _cos_sin(placement.rotation_deg)
    x, y = pts[:, 0], pts[:, 1]
    return np.column_stack([c * x - s * y + placement.dx_mm, s * x + c * y + placement.dy_mm])


def _geometry(piece: NestPiece, index: int):
    """Valid shapely (Multi)Polygon of a piece; raises ValueError naming the piece."""
    import shapely
    from shapely.geometry import Polygon

    outer = np.asarray(piece.outer, dtype=float)
    rings = [outer, *(np.asarray(h, dtype=float) for h in piece.holes)]
    for k, ring in enumerate(rings):
        what = "outer" if k == 0 else f"holes[{k - 1}]"
        if ring.ndim != 2 or ring.shape[1] != 2 or ring.shape[0] < 3:
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} must be (n >= 3, 2), got {ring.shape}")
        if not np.isfinite(ring).all():
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} has non-finite coordinates")
    geom = Polygon(rings[0], rings[1:])
    if not geom.is_valid:
        # Simplified traced outlines can touch themselves; keep the polygonal parts.
        geom = shapely.make_valid(geom)
        parts = [g for g in shapely.get_parts(geom) if g.geom_type in ("Polygon", "MultiPolygon")]
        geom = shapely.union_all(parts) if parts else Polygon()
    if geom.area <= 0:
        raise ValueError(f"pieces[{index}] ({piece.id!r}): outline has no area")
    return geom


def _rotate(geom, deg: float):
    import shapely

    c, s = _cos_sin(deg)
    return shapely.transform(
        geom, lambda p: np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]])
    )


def _raster(geom, res: float) -> tuple[np.ndarray, int, int]:
    """Cells of the grid of pitch ``res`` (aligned to the origin) that touch ``geom``.

    Returns the (h, w) bool mask and the (row, col) index of its first cell: cell (i, j)
    covers x in [j*res, (j+1)*res], y in [i*res, (i+1)*res]. A cell touches ``geom`` iff its
    centre is inside or its square meets the boundary, which is what is computed.
    """
    import shapely

    minx, miny, maxx, maxy = geom.bounds
    j0, i0 = math.floor(minx / res - 1e-9) - 1, math.floor(miny / res - 1e-9) - 1
    w, h = math.ceil(maxx / res + 1e-9) + 1 - j0, math.ceil(maxy / res + 1e-9) + 1 - i0
    xs = (np.arange(w) + j0 + 0.5) * res
    ys = (np.arange(h) + i0 + 0.5) * res
    shapely.prepare(geom)
    mask = shapely.contains_xy(geom, xs[None, :], ys[:, None])  # (h, w) bool
    # Only cells near the boundary can touch it with their centre outside: find those
    # within a half diagonal (enlarged like the gap buffer), then test their squares exactly.
    boundary = geom.boundary
    near = boundary.buffer(res * math.sqrt(0.5) / math.cos(math.pi / (4 * QUAD_SEGS)) + TOL_MM, QUAD_SEGS)
    shapely.prepare(near)
    ii, jj = np.nonzero(shapely.contains_xy(near, xs[None, :], ys[:, None]) & ~mask)
    boxes = shapely.box((jj + j0) * res, (ii + i0) * res, (jj + j0 + 1) * res, (ii + i0 + 1) * res)
    shapely.prepare(boundary)
    hit = shapely.intersects(boundary, boxes)
    mask[ii[hit], jj[hit]] = True
    # Trim the empty frame the generous bounds left.
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    return mask[r0:r1, c0:c1].copy(), i0 + int(r0), j0 + int(c0)


def _quarter_turn(mask: np.ndarray, i0: int, j0: int) -> tuple[np.ndarray, int, int]:
    """The raster of a shape turned by +90 degrees, from the raster of the shape.

    The turn maps (x, y) to (-y, x), so cell (i, j) goes to cell (j, -i - 1).
    """
    h = mask.shape[0]
    return np.ascontiguousarray(np.rot90(mask, -1)), j0, -i0 - h


@dataclass
class _Shape:
    """One rotation of one piece, rasterised."""

    rotation_deg: float
    mask: np.ndarray  # (h, w) bool
    i0: int  # grid (row, col) of mask[0, 0] in piece coordinates, rotated
    j0: int
    half_turn_of: _Shape | None = None  # when mask is that shape's mask turned by 180 degrees
    spectrum: np.ndarray | None = None  # FFT of the mask on the sheet's FFT grid


@dataclass
class _Open:
    """A standard sheet being filled."""

    occ: np.ndarray  # (rows, cols) bool, occupied cells
    placements: list[Placement]
    area_mm2: float = 0.0
    spectrum: np.ndarray | None = None  # FFT of occ, None when stale


def _spectrum(mask: np.ndarray, fft_shape: tuple[int, int], dtype: type) -> np.ndarray:
    """rfft2 of a small mask zero-padded to fft_shape; rows first, skipping the zero rows."""
    import scipy.fft as sf

    rows_done = sf.rfft(mask.astype(dtype), n=fft_shape[1], axis=1, workers=-1)
    return sf.fft(rows_done, n=fft_shape[0], axis=0, workers=-1)


def _hits(occ: np.ndarray, shape: _Shape, fft_shape: tuple[int, int], occ_f, mask_f) -> np.ndarray:
    """Occupied cells under the shape's mask for every position wholly on the sheet.

    ``(rows - h + 1, cols - w + 1)`` float. The FFT grid is at least the sheet, so no such
    position wraps around.
    """
    import scipy.fft as sf

    rows, cols = occ.shape
    h, w = shape.mask.shape
    if shape.half_turn_of is None:  # cross-correlation with the mask
        full = sf.irfft2(occ_f * np.conj(mask_f), s=fft_shape, workers=-1)
        return full[: rows - h + 1, : cols - w + 1]
    # Correlating with a mask turned by 180 degrees is convolving with the unturned one,
    # read off (h - 1, w - 1) further on: one FFT per piece serves two rotations.
    full = sf.irfft2(occ_f * mask_f, s=fft_shape, workers=-1)
    return full[h - 1 : rows, w - 1 : cols]


def _fit(sheet: _Open, shape: _Shape, fft_shape: tuple[int, int]) -> tuple[int, int] | None:
    """Left-most, then top-most, free (row, col) for a shape's mask on a sheet, or None."""
    rows, cols = sheet.occ.shape
    h, w = shape.mask.shape
    if h > rows or w > cols:
        return None
    source = shape.half_turn_of or shape
    if sheet.spectrum is None:
        sheet.spectrum = _spectrum(sheet.occ, fft_shape, np.float32)
    if source.spectrum is None:
        source.spectrum = _spectrum(source.mask, fft_shape, np.float32)
    # float32 FFTs are twice as fast; their rounding (~1e-3 cells here) cannot reach 0.5,
    # but the chosen spot is checked exactly and float64 is the fallback all the same.
    for spectra in (
        lambda: (sheet.spectrum, source.spectrum),
        lambda: (_spectrum(sheet.occ, fft_shape, np.float64), _spectrum(source.mask, fft_shape, np.float64)),
    ):
        free = _hits(sheet.occ, shape, fft_shape, *spectra()) < 0.5
        if not free.any():
            return None
        # Left-most column, then top-most row: pieces pile up against the left edge.
        col = int(np.argmax(free.any(axis=0)))
        row = int(np.argmax(free[:, col]))
        if not (sheet.occ[row : row + h, col : col + w] & shape.mask).any():
            return row, col
    raise AssertionError("nesting: the FFT collision test disagrees with the occupancy grid")


def _shapes(grown, angles: Sequence[float], res: float) -> list[_Shape]:
    """Distinct rasters of a grown piece in each allowed rotation, in the order of ``angles``."""
    shapes: list[_Shape] = []
    rasters: dict[float, tuple[np.ndarray, int, int]] = {}  # by angle within a quarter turn
    for deg in angles:
        q = math.floor(deg / 90.0)
        f = deg - 90.0 * q
        if f not in rasters:
            rasters[f] = _raster(_rotate(grown, f), res)
        mask, i0, j0 = rasters[f]
        for _ in range(q % 4):
            mask, i0, j0 = _quarter_turn(mask, i0, j0)
        if any(s.mask.shape == mask.shape and np.array_equal(s.mask, mask) for s in shapes):
            continue  # a symmetric piece: this rotation finds nothing new
        half = next(
            (
                s
                for s in shapes
                if s.half_turn_of is None
                and s.mask.shape == mask.shape
                and np.array_equal(s.mask[::-1, ::-1], mask)
            ),
            None,
        )
        shapes.append(_Shape(deg, mask, i0, j0, half))
    return shapes


def nest_pieces(
    pieces: Sequence[NestPiece],
    *,
    sheet_width_mm: float = 600.0,
    sheet_height_mm: float = 400.0,
    gap_mm: float = 3.0,
    margin_mm: float = 5.0,
    rotations: Sequence[float] = (0, 90, 180, 270),
    resolution_mm: float = 1.0,
    fill_holes: bool = True,
) -> Nesting:
    """Place pieces on sheets without overlap, first-fit decreasing by area.

    Parameters
    ----------
    pieces : sequence of NestPiece
        Outlines (n, 2) float mm with holes, in any coordinates; ids must be unique.
    sheet_width_mm, sheet_height_mm : float, optional
        Size of one standard sheet.
    gap_mm : float, optional
        Least distance between two pieces (kerf plus a web that holds the sheet together).
    margin_mm : float, optional
        Least distance between a piece and the sheet edge.
    rotations : sequence of float, optional
        Angles in degrees a piece may be turned by, tried in this order (ties go to the
        first). Quarter turns are exact; other angles are allowed.
    resolution_mm : float, optional
        Raster pitch. Pieces end up between ``gap_mm`` and about ``gap_mm + 2 *
        resolution_mm`` apart; halving it packs a little tighter and costs about 4x time.
    fill_holes : bool, optional
        Let small pieces go inside the holes of larger ones (cutters must then cut the
        inner piece before the hole around it; :mod:`tactilemake.io.sheets` does).

    Returns
    -------
    Nesting
        Standard sheets in the order they were opened, then one made-to-measure sheet
        (piece plus margins) per oversized piece, in input order.

    Raises
    ------
    ValueError
        On a bad parameter, a duplicate or empty id, or an outline that is not an
        (n >= 3, 2) finite array with positive area.
    """
    import shapely
    from shapely.geometry import Polygon

    for name, value in (
        ("sheet_width_mm", sheet_width_mm),
        ("sheet_height_mm", sheet_height_mm),
        ("resolution_mm", resolution_mm),
    ):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be positive, got {value}")
    for name, value in (("gap_mm", gap_mm), ("margin_mm", margin_mm)):
        if not (math.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be >= 0, got {value}")
    if 2 * margin_mm >= min(sheet_width_mm, sheet_height_mm):
        raise ValueError(
            f"margin_mm {margin_mm} leaves no room on a {sheet_width_mm} x {sheet_height_mm} mm sheet"
        )
    angles: list[float] = []
    for a in rotations:
        if not math.isfinite(a):
            raise ValueError(f"rotations must be finite angles in degrees, got {tuple(rotations)}")
        if float(a) % 360.0 not in [b % 360.0 for b in angles]:
            angles.append(float(a))
    if not angles:
        raise ValueError("rotations must name at least one angle, got ()")
    seen: dict[str, int] = {}
    for i, p in enumerate(pieces):
        if not isinstance(p.id, str) or not p.id:
            raise ValueError(f"pieces[{i}]: id must be a non-empty string, got {p.id!r}")
        if p.id in seen:
            raise ValueError(f"pieces[{i}]: id {p.id!r} repeats pieces[{seen[p.id]}]")
        seen[p.id] = i
    geoms = [_geometry(p, i) for i, p in enumerate(pieces)]

    import scipy.fft as sf

    res = resolution_mm
    # The grid covers the usable area grown by half the gap, because that is what the
    # rasterised (grown) pieces must stay inside.
    origin = margin_mm - gap_mm / 2
    rows = math.floor((sheet_height_mm - 2 * margin_mm + gap_mm) / res + 1e-9)
    cols = math.floor((sheet_width_mm - 2 * margin_mm + gap_mm) / res + 1e-9)
    fft_shape = (sf.next_fast_len(rows, real=True), sf.next_fast_len(cols, real=True))
    grow = gap_mm / 2 / math.cos(math.pi / (4 * QUAD_SEGS)) + TOL_MM

    open_sheets: list[_Open] = []
    oversized: list[int] = []
    # Largest first; equal areas in id order so the result does not depend on input order.
    order = sorted(range(len(pieces)), key=lambda i: (-round(geoms[i].area, 6), pieces[i].id))
    for i in order:
        base = (
            geoms[i]
            if fill_holes
            else shapely.union_all([Polygon(g.exterior) for g in shapely.get_parts(geoms[i])])
        )
        grown = base.buffer(grow, QUAD_SEGS) if gap_mm > 0 else base
        shapes = _shapes(grown, angles, res)
        cells = min(int(s.mask.sum()) for s in shapes)
        spot = None
        for k, sheet in enumerate([*open_sheets, None]):
            if sheet is None:  # open a new sheet
                sheet = _Open(np.zeros((rows, cols), dtype=bool), [])
            elif sheet.occ.size - int(sheet.occ.sum()) < cells:
                continue
            best = None
            for shape in shapes:
                found = _fit(sheet, shape, fft_shape)
                if found is not None:
                    h, w = shape.mask.shape
                    # Of the rotations, keep the one reaching least far right, then down.
                    key = (found[1] + w, found[0] + h)
                    if best is None or key < best[0]:
                        best = (key, shape, found)
            if best is not None:
                _key, shape, (row, col) = best
                dx, dy = origin + (col - shape.j0) * res, origin + (row - shape.i0) * res
                spot = (k, sheet, shape.rotation_deg, dx, dy, shape.mask, row, col)
                break
        if spot is None:
            spot = _exact_fit(
                geoms[i], grown, angles, origin, rows, cols, res, sheet_width_mm, sheet_height_mm, margin_mm
            )
            if spot is None:
                oversized.append(i)
                continue
            spot = (len(open_sheets), *spot)
        k, sheet, deg, dx, dy, mask, row, col = spot
        if k == len(open_sheets):
            open_sheets.append(sheet)
        sheet.occ[row : row + mask.shape[0], col : col + mask.shape[1]] |= mask
        sheet.spectrum = None
        sheet.area_mm2 += geoms[i].area
        sheet.placements.append(Placement(pieces[i].id, k, deg, dx, dy))

    sheet_area = sheet_width_mm * sheet_height_mm
    sheets = [
        Sheet(k, sheet_width_mm, sheet_height_mm, tuple(s.placements), s.area_mm2 / sheet_area, False)
        for k, s in enumerate(open_sheets)
    ]
    for i in sorted(oversized):
        sheets.append(_own_sheet(pieces[i].id, geoms[i], angles, len(sheets), margin_mm))
    placed = {p.id: p for s in sheets for p in s.placements}
    _check([geoms[seen[pid]] for pid in placed], list(placed.values()), sheets, gap_mm, margin_mm)
    total = sum(s.width_mm * s.height_mm for s in sheets)
    return Nesting(
        sheets=tuple(sheets),
        utilisation=sum(g.area for g in geoms) / total if total else 0.0,
        oversized=tuple(pieces[i].id for i in sorted(oversized)),
        gap_mm=gap_mm,
        margin_mm=margin_mm,
    )


def _exact_fit(geom, grown, angles, origin, rows, cols, res, width, height, margin):
    """A piece with too many cells for an empty sheet may still fit it exactly.

    Returns (new sheet, rotation, dx, dy, mask, row, col) with the piece at the top-left
    corner of the usable area and ``mask`` its cells there, clipped to the grid; or None.
    """
    import shapely

    for deg in angles:
        minx, miny, maxx, maxy = _rotate(geom, deg).bounds
        if maxx - minx <= width - 2 * margin + TOL_MM and maxy - miny <= height - 2 * margin + TOL_MM:
            dx, dy = margin - minx, margin - miny
            shift = np.array([dx - origin, dy - origin])
            moved = shapely.transform(_rotate(grown, deg), lambda p, shift=shift: p + shift)
            cells, i0, j0 = _raster(moved, res)
            mask = np.zeros((rows, cols), dtype=bool)
            r0, c0 = max(i0, 0), max(j0, 0)
            r1, c1 = min(i0 + cells.shape[0], rows), min(j0 + cells.shape[1], cols)
            mask[r0:r1, c0:c1] = cells[r0 - i0 : r1 - i0, c0 - j0 : c1 - j0]
            return _Open(np.zeros((rows, cols), dtype=bool), []), deg, dx, dy, mask, 0, 0
    return None


def _own_sheet(piece_id: str, geom, angles: Sequence[float], index: int, margin: float) -> Sheet:
    """A sheet made to measure for one piece, in its rotation with the smallest bounding box."""
    best = None
    for deg in angles:
        minx, miny, maxx, maxy = _rotate(geom, deg).bounds
        size = (maxx - minx + 2 * margin, maxy - miny + 2 * margin)
        if best is None or size[0] * size[1] < best[0][0] * best[0][1] - TOL_MM:
            best = (size, deg, margin - minx, margin - miny)
    assert best is not None
    (w, h), deg, dx, dy = best
    return Sheet(index, w, h, (Placement(piece_id, index, deg, dx, dy),), geom.area / (w * h), True)


def _check(geoms, placements, sheets, gap: float, margin: float) -> None:
    """Exact check of a finished layout; a failure is a bug in this module."""
    import shapely

    placed = [
        shapely.transform(g, lambda pts, p=p: place(pts, p)) for g, p in zip(geoms, placements, strict=True)
    ]
    for g, p in zip(placed, placements, strict=True):
        s = sheets[p.sheet]
        minx, miny, maxx, maxy = g.bounds
        lo, hx, hy = margin - TOL_MM, s.width_mm - margin + TOL_MM, s.height_mm - margin + TOL_MM
        if minx < lo or miny < lo or maxx > hx or maxy > hy:
            raise AssertionError(f"nesting: piece {p.id!r} leaves the margins of sheet {p.sheet}")
    tree = shapely.STRtree(placed)
    near = tree.query(placed, predicate="dwithin", distance=max(gap - TOL_MM, 0.0))
    for a, b in near.T:
        if a >= b or placements[a].sheet != placements[b].sheet:
            continue
        # With no gap, touching is allowed and only overlap is an error.
        if gap > TOL_MM or placed[a].intersection(placed[b]).area > TOL_MM:
            d = placed[a].distance(placed[b])
            raise AssertionError(
                f"nesting: pieces {placements[a].id!r} and {placements[b].id!r} are {d:.4f} mm apart"
            )
