"""Nesting: place the pieces of every layer on as few sheets of material as practical.

Raster bottom-left fill. Each piece, grown by half the gap, is rasterised conservatively
(every cell whose inside its grown outline reaches is marked), so two pieces whose cells do
not overlap are at least ``gap_mm`` apart. Pieces go largest first onto the first sheet
where they fit (first-fit decreasing); on a sheet every rotation is tried, and the free
positions of each are found for the whole sheet at once by an FFT cross-correlation of the
piece's cells with the sheet's occupied cells. On a nearly full sheet, where most pieces
fail, the few positions that leave room around the piece's deepest cell are tested one by
one instead, which gives the same answer for less. The finished layout is checked exactly
with shapely.

Sheet coordinates are millimetres with the origin at the sheet's top-left corner, x to the
right and y down, as in the piece outlines and in SVG.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from tactilemake.core.artifacts import Nesting, Piece, Placement, Sheet, cos_sin

#: Slack, in mm, of the final exact check (floating-point noise of buffers and transforms).
TOL_MM = 1e-6
#: Contact smaller than this, in mm, between a grown piece and a cell does not mark the cell:
#: a piece edge lying on a grid line must not claim the next row of cells.
EPS_MM = 1e-9


def _move(geom, deg: float, shift: tuple[float, float] = (0.0, 0.0)):
    """A shapely geometry rotated like :func:`place`, then shifted."""
    import shapely

    c, s = cos_sin(deg)
    dx, dy = shift
    return shapely.transform(
        geom, lambda p: np.column_stack([c * p[:, 0] - s * p[:, 1] + dx, s * p[:, 0] + c * p[:, 1] + dy])
    )


def _geometry(piece: Piece, index: int):
    """Valid shapely (Multi)Polygon of a piece; ValueError naming the piece otherwise."""
    import shapely
    from shapely.geometry import Polygon

    rings = [np.asarray(piece.outer, dtype=float), *(np.asarray(h, dtype=float) for h in piece.holes)]
    for k, ring in enumerate(rings):
        what = "outer" if k == 0 else f"holes[{k - 1}]"
        if ring.ndim != 2 or ring.shape[1] != 2 or ring.shape[0] < 3:
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} must be (n >= 3, 2), got {ring.shape}")
        if not np.isfinite(ring).all():
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} has non-finite coordinates")
    geom = Polygon(rings[0], rings[1:])
    if not geom.is_valid:
        # Simplified traced outlines can touch themselves; keep the polygonal parts.
        parts = [g for g in shapely.get_parts(shapely.make_valid(geom)) if g.geom_type == "Polygon"]
        geom = shapely.union_all(parts) if parts else Polygon()
    if geom.area <= 0:
        raise ValueError(f"pieces[{index}] ({piece.id!r}): outline has no area")
    return geom


def _raster(geom, res: float) -> tuple[np.ndarray, int, int]:
    """Cells of the grid of pitch ``res`` (lines at multiples of res) that ``geom`` reaches into.

    Returns the (h, w) bool mask and the (row, col) index of its first cell; cell (i, j)
    covers x in [j*res, (j+1)*res], y in [i*res, (i+1)*res]. A cell is marked when its
    centre is inside ``geom`` or ``geom`` meets the cell shrunk by EPS_MM: since a cell
    whose centre is outside can only be reached across ``geom``'s boundary, only cells
    near the boundary need the exact test.
    """
    import shapely

    minx, miny, maxx, maxy = geom.bounds
    j0, i0 = math.floor(minx / res) - 1, math.floor(miny / res) - 1
    w, h = math.ceil(maxx / res) + 1 - j0, math.ceil(maxy / res) + 1 - i0
    xs = (np.arange(w) + j0 + 0.5) * res
    ys = (np.arange(h) + i0 + 0.5) * res
    shapely.prepare(geom)
    mask = shapely.contains_xy(geom, xs[None, :], ys[:, None])  # (h, w) bool
    # Candidates: centres within a half diagonal of the boundary (buffer enlarged so its
    # polygon contains the round offset).
    reach = res * math.sqrt(0.5) / math.cos(math.pi / 32) + 1e-6
    near = geom.boundary.buffer(reach, quad_segs=8)
    shapely.prepare(near)
    ii, jj = np.nonzero(shapely.contains_xy(near, xs[None, :], ys[:, None]) & ~mask)
    x0, y0 = (jj + j0) * res, (ii + i0) * res
    boxes = shapely.box(x0 + EPS_MM, y0 + EPS_MM, x0 + res - EPS_MM, y0 + res - EPS_MM)
    hit = shapely.intersects(geom, boxes)
    mask[ii[hit], jj[hit]] = True
    rows, cols = np.nonzero(mask.any(axis=1))[0], np.nonzero(mask.any(axis=0))[0]
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    return mask[r0:r1, c0:c1].copy(), i0 + int(r0), j0 + int(c0)


def _quarter_turn(mask: np.ndarray, i0: int, j0: int) -> tuple[np.ndarray, int, int]:
    """The raster of a shape turned by +90 degrees, from the raster of the shape.

    The turn maps (x, y) to (-y, x), so cell (i, j) goes to cell (j, -i - 1).
    """
    return np.ascontiguousarray(np.rot90(mask, -1)), j0, -i0 - mask.shape[0]


@dataclass
class _Shape:
    """One rotation of one grown piece, rasterised.

    The raster is of the rotated piece shifted by ``shift`` (mm), which puts the corner of
    its bounding box on a grid line so a straight edge wastes no partial cell.
    """

    rotation_deg: float
    mask: np.ndarray  # (h, w) bool
    i0: int  # grid (row, col) of mask[0, 0]
    j0: int
    shift: tuple[float, float]
    half_turn_of: _Shape | None = None  # set when mask is that shape's mask turned by 180 degrees
    spectrum: np.ndarray | None = None  # FFT of the mask on the sheet's FFT grid
    core: tuple[int, int, int] = field(init=False)  # (d, row, col): a mask cell of greatest depth

    def __post_init__(self) -> None:
        depth = _depth(self.mask)
        r, c = np.unravel_index(int(np.argmax(depth)), depth.shape)
        self.core = (int(depth[r, c]), int(r), int(c))


@dataclass
class _Open:
    """A standard sheet being filled."""

    occ: np.ndarray  # (rows, cols) bool, occupied cells
    placements: list[Placement]
    areas_mm2: list[float] = field(default_factory=list)
    used: int = 0  # occupied cells
    spectrum: np.ndarray | None = None  # FFT of occ, None when stale
    # Free cells by depth (see _depth), deepest first, from some earlier state of the sheet:
    # cells only ever fill, so a stale list still holds every cell that is deep enough now.
    # None until a piece fails here.
    room: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # rows, cols, -depths
    room_stale: bool = False


def _shapes(grown, angles: Sequence[float], res: float) -> list[_Shape]:
    """Distinct rasters of a grown piece in each allowed rotation, in the order of ``angles``."""
    shapes: list[_Shape] = []
    # One raster per angle within a quarter turn; whole quarter turns of it are exact.
    rasters: dict[float, tuple[np.ndarray, int, int, tuple[float, float]]] = {}
    for deg in angles:
        q = math.floor(deg / 90.0)
        f = deg - 90.0 * q
        if f not in rasters:
            minx, miny, _, _ = _move(grown, f).bounds
            shift = (math.floor(minx / res) * res - minx, math.floor(miny / res) * res - miny)
            rasters[f] = (*_raster(_move(grown, f, shift), res), shift)
        mask, i0, j0, (sx, sy) = rasters[f]
        for _ in range(q % 4):
            mask, i0, j0 = _quarter_turn(mask, i0, j0)
            sx, sy = -sy, sx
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
        shapes.append(_Shape(deg, mask, i0, j0, (sx, sy), half))
    return shapes


def _spectrum(mask: np.ndarray, fft_shape: tuple[int, int], dtype: type) -> np.ndarray:
    """rfft2 of a mask zero-padded to ``fft_shape``; rows first, so zero rows cost nothing."""
    import scipy.fft as sf

    rows_done = sf.rfft(mask.astype(dtype), n=fft_shape[1], axis=1, workers=-1)
    return sf.fft(rows_done, n=fft_shape[0], axis=0, workers=-1)


def _hits(occ: np.ndarray, shape: _Shape, fft_shape: tuple[int, int], occ_f, mask_f) -> np.ndarray:
    """(rows - h + 1, cols - w + 1) float: occupied cells under the mask at each position.

    Only positions with the mask wholly on the sheet; the FFT grid is at least the sheet, so
    none of them wraps around.
    """
    import scipy.fft as sf

    rows, cols = occ.shape
    h, w = shape.mask.shape
    if shape.half_turn_of is None:  # cross-correlation with the mask
        return sf.irfft2(occ_f * np.conj(mask_f), s=fft_shape, workers=-1)[: rows - h + 1, : cols - w + 1]
    # Correlating with a mask turned by 180 degrees is convolving with the unturned one,
    # read off (h - 1, w - 1) further on: one mask FFT serves two rotations.
    return sf.irfft2(occ_f * mask_f, s=fft_shape, workers=-1)[h - 1 : rows, w - 1 : cols]


def _depth(mask: np.ndarray) -> np.ndarray:
    """Per cell of a mask, the chessboard distance to the nearest cell outside it (0 outside).

    A cell of depth d has the whole (2d - 1)-cell square around it in the mask. So where a
    mask fits, its cell of depth d lies on a free cell of depth at least d.
    """
    from scipy import ndimage

    return ndimage.distance_transform_cdt(np.pad(mask, 1), metric="chessboard")[1:-1, 1:-1]


def _room(occ: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Free cells of a sheet as (rows, cols, -depths), deepest first (ties in raster order)."""
    neg = -_depth(~occ).ravel()
    order = np.argsort(neg, kind="stable")
    r, c = np.unravel_index(order, occ.shape)
    return r, c, neg[order]


#: Most cells (candidates x mask cells) worth testing one by one instead of by FFT.
DIRECT_CELLS = 2_000_000


def _fit_direct(sheet: _Open, shape: _Shape) -> tuple[int, int] | Literal[False] | None:
    """Like :func:`_fit`, testing only positions that put the mask's core on deep free cells.

    Returns False when there are too many such positions to be worth it.
    """
    from numpy.lib.stride_tricks import sliding_window_view

    assert sheet.room is not None
    rows, cols = sheet.occ.shape
    h, w = shape.mask.shape
    d, a, b = shape.core
    room_r, room_c, neg = sheet.room
    n = int(np.searchsorted(neg, -d, side="right"))  # cells of depth >= d
    if n * h * w > 4 * DIRECT_CELLS:  # most will not be valid positions, but not that many
        return False
    r, c = room_r[:n] - a, room_c[:n] - b
    ok = (r >= 0) & (c >= 0) & (r <= rows - h) & (c <= cols - w)
    r, c = r[ok], c[ok]
    if len(r) * h * w > DIRECT_CELLS:
        return False
    order = np.lexsort((r, c))  # left-most column, then top-most row, as _fit
    r, c = r[order], c[order]
    windows = sliding_window_view(sheet.occ, (h, w))
    step = max(1, 20_000 // (h * w))
    for k in range(0, len(r), step):
        clash = (windows[r[k : k + step], c[k : k + step]] & shape.mask).any(axis=(1, 2))
        if not clash.all():
            first = k + int(np.argmin(clash))
            return int(r[first]), int(c[first])
    return None


def _fit(sheet: _Open, shape: _Shape, fft_shape: tuple[int, int]) -> tuple[int, int] | None:
    """Left-most, then top-most, free (row, col) for a shape's mask on a sheet, or None."""
    rows, cols = sheet.occ.shape
    h, w = shape.mask.shape
    if h > rows or w > cols:
        return None
    if sheet.room is not None:
        # A nearly full sheet has few deep free cells; testing the positions they allow is
        # far cheaper than an FFT of the whole sheet, and finds the same spot.
        found = _fit_direct(sheet, shape)
        if found is not False:
            return found
    source = shape.half_turn_of or shape
    if sheet.spectrum is None:
        sheet.spectrum = _spectrum(sheet.occ, fft_shape, np.float32)
    if source.spectrum is None:
        source.spectrum = _spectrum(source.mask, fft_shape, np.float32)
    # float32 FFTs are twice as fast and their rounding (< 0.05 cells even for a sheet-sized
    # piece) stays well under 0.5; the chosen spot is checked exactly all the same, with
    # float64 as the fallback.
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


def _best_spot(sheet: _Open, shapes: list[_Shape], fft_shape: tuple[int, int]):
    """(shape, row, col) of the best rotation's spot on a sheet, or None where none fits."""
    best = None
    for shape in shapes:
        found = _fit(sheet, shape, fft_shape)
        if found is not None:
            h, w = shape.mask.shape
            # Of the rotations, keep the one reaching least far right, then down.
            key = (found[1] + w, found[0] + h)
            if best is None or key < best[0]:
                best = (key, shape, *found)
    return None if best is None else best[1:]


def _check_args(pieces, sheet_width_mm, sheet_height_mm, gap_mm, margin_mm, rotations, resolution_mm):
    """ValueError for a bad argument; returns the distinct rotation angles, in order."""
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
    return angles


def nest_pieces(
    pieces: Sequence[Piece],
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
    pieces : sequence of Piece
        Outlines (n, 2) float mm with holes, in any coordinates; ids must be unique.
    sheet_width_mm, sheet_height_mm : float, optional
        Size of one standard sheet.
    gap_mm : float, optional
        Least distance between two pieces (kerf plus the web that holds the sheet together).
    margin_mm : float, optional
        Least distance between a piece and the sheet edge.
    rotations : sequence of float, optional
        Angles in degrees a piece may be turned by; on a tie the first listed wins. Quarter
        turns are exact; other angles work too.
    resolution_mm : float, optional
        Raster pitch. Neighbours end up between ``gap_mm`` and ``gap_mm + 2 *
        resolution_mm`` apart (about ``gap_mm + resolution_mm`` on average); halving it
        packs tighter and takes about 4x the time.
    fill_holes : bool, optional
        Let small pieces go inside the holes of larger ones. The inner piece must then be
        cut before the hole around it; :mod:`tactilemake.io.sheets` orders cuts so.

    Returns
    -------
    Nesting
        Standard sheets in the order they were opened, then one made-to-measure sheet
        (piece plus margins, in its rotation with the smallest bounding box) per oversized
        piece, in input order.

    Raises
    ------
    ValueError
        On a bad parameter, an empty or repeated id, or an outline that is not an
        (n >= 3, 2) finite array with positive area.
    """
    import scipy.fft as sf
    import shapely
    from shapely.geometry import Polygon

    angles = _check_args(pieces, sheet_width_mm, sheet_height_mm, gap_mm, margin_mm, rotations, resolution_mm)
    geoms = [_geometry(p, i) for i, p in enumerate(pieces)]

    res = resolution_mm
    # The grid covers the usable area grown by half the gap, because that is what the
    # rasterised (grown) pieces must stay inside.
    origin = margin_mm - gap_mm / 2
    rows = math.floor((sheet_height_mm - 2 * margin_mm + gap_mm) / res + 1e-9)
    cols = math.floor((sheet_width_mm - 2 * margin_mm + gap_mm) / res + 1e-9)
    if rows < 1 or cols < 1:
        raise ValueError(f"resolution_mm {res} is coarser than the usable part of the sheet")
    fft_shape = (sf.next_fast_len(rows, real=True), sf.next_fast_len(cols, real=True))

    open_sheets: list[_Open] = []
    oversized: list[int] = []
    # Largest first; equal areas in id order, so the result does not hang on input order.
    order = sorted(range(len(pieces)), key=lambda i: (-round(geoms[i].area, 6), pieces[i].id))
    for i in order:
        base = geoms[i]
        if not fill_holes:
            base = shapely.union_all([Polygon(g.exterior) for g in shapely.get_parts(base)])
        # A mitred offset holds the round one (its bevels stand off a full half gap) and
        # keeps straight edges straight, so a rectangle's raster is exactly its cells.
        grown = base.buffer(gap_mm / 2, join_style="mitre", mitre_limit=1.0) if gap_mm > 0 else base
        shapes = _shapes(grown, angles, res)
        cells = min(int(s.mask.sum()) for s in shapes)
        spot = None
        for k, sheet in enumerate([*open_sheets, _Open(np.zeros((rows, cols), dtype=bool), [])]):
            if sheet.occ.size - sheet.used < cells:
                continue
            best = _best_spot(sheet, shapes, fft_shape)
            if best is not None:
                shape, row, col = best
                dx = origin + (col - shape.j0) * res + shape.shift[0]
                dy = origin + (row - shape.i0) * res + shape.shift[1]
                spot = (k, sheet, shape.rotation_deg, dx, dy, shape.mask, row, col)
                break
            if sheet.room is None or sheet.room_stale:
                # The sheet is getting full: from now on try the shortcut of _fit_direct.
                sheet.room, sheet.room_stale = _room(sheet.occ), False
        if spot is None:
            found_exact = _exact_fit(
                geoms[i], grown, angles, origin, (rows, cols), res, margin_mm, sheet_width_mm, sheet_height_mm
            )
            if found_exact is None:
                oversized.append(i)
                continue
            spot = (len(open_sheets), _Open(np.zeros((rows, cols), dtype=bool), []), *found_exact)
        k, sheet, deg, dx, dy, mask, row, col = spot
        if k == len(open_sheets):
            open_sheets.append(sheet)
        sheet.occ[row : row + mask.shape[0], col : col + mask.shape[1]] |= mask
        sheet.used = int(sheet.occ.sum())
        sheet.spectrum = None
        sheet.room_stale = True
        sheet.areas_mm2.append(geoms[i].area)
        sheet.placements.append(Placement(pieces[i].id, k, deg, dx, dy))

    sheet_area = sheet_width_mm * sheet_height_mm
    sheets = [
        Sheet(
            k,
            sheet_width_mm,
            sheet_height_mm,
            tuple(s.placements),
            math.fsum(s.areas_mm2) / sheet_area,
            False,
        )
        for k, s in enumerate(open_sheets)
    ]
    for i in sorted(oversized):
        sheets.append(_own_sheet(pieces[i].id, geoms[i], angles, len(sheets), margin_mm))
    index = {p.id: i for i, p in enumerate(pieces)}
    placements = [p for s in sheets for p in s.placements]
    _check([geoms[index[p.id]] for p in placements], placements, sheets, gap_mm, margin_mm)
    total = sum(s.width_mm * s.height_mm for s in sheets)
    return Nesting(
        sheets=tuple(sheets),
        # fsum: exact, so the figure does not depend on the order pieces came in.
        utilisation=math.fsum(g.area for g in geoms) / total if total else 0.0,
        oversized=tuple(pieces[i].id for i in sorted(oversized)),
        gap_mm=gap_mm,
        margin_mm=margin_mm,
    )


def _exact_fit(geom, grown, angles, origin, grid, res, margin, width, height):
    """A piece with too many cells for an empty sheet may still fit it exactly.

    Returns (rotation, dx, dy, cells, 0, 0) for the piece at the top-left corner of the
    usable area of a new sheet, ``cells`` (the whole grid) marking its cells there; or None.
    """
    for deg in angles:
        minx, miny, maxx, maxy = _move(geom, deg).bounds
        if maxx - minx <= width - 2 * margin + TOL_MM and maxy - miny <= height - 2 * margin + TOL_MM:
            dx, dy = margin - minx, margin - miny
            cells, i0, j0 = _raster(_move(grown, deg, (dx - origin, dy - origin)), res)
            mask = np.zeros(grid, dtype=bool)
            r0, c0 = max(i0, 0), max(j0, 0)
            r1, c1 = min(i0 + cells.shape[0], grid[0]), min(j0 + cells.shape[1], grid[1])
            mask[r0:r1, c0:c1] = cells[r0 - i0 : r1 - i0, c0 - j0 : c1 - j0]
            return deg, dx, dy, mask, 0, 0
    return None


def _own_sheet(piece_id: str, geom, angles: Sequence[float], index: int, margin: float) -> Sheet:
    """A sheet made to measure for one piece, in its rotation with the smallest bounding box."""
    best = None
    for deg in angles:
        minx, miny, maxx, maxy = _move(geom, deg).bounds
        w, h = maxx - minx + 2 * margin, maxy - miny + 2 * margin
        if best is None or w * h < best[0] * best[1] - TOL_MM:
            best = (w, h, deg, margin - minx, margin - miny)
    assert best is not None
    w, h, deg, dx, dy = best
    return Sheet(index, w, h, (Placement(piece_id, index, deg, dx, dy),), geom.area / (w * h), True)


def _check(geoms, placements, sheets, gap: float, margin: float) -> None:
    """Exact check of a finished layout; a failure is a bug in this module."""
    import shapely

    placed = [_move(g, p.rotation_deg, (p.dx_mm, p.dy_mm)) for g, p in zip(geoms, placements, strict=True)]
    for g, p in zip(placed, placements, strict=True):
        s = sheets[p.sheet]
        minx, miny, maxx, maxy = g.bounds
        lo, hx, hy = margin - TOL_MM, s.width_mm - margin + TOL_MM, s.height_mm - margin + TOL_MM
        if minx < lo or miny < lo or maxx > hx or maxy > hy:
            raise AssertionError(f"nesting: piece {p.id!r} leaves the margins of sheet {p.sheet}")
    if not placed:
        return
    tree = shapely.STRtree(placed)
    near = tree.query(placed, predicate="dwithin", distance=max(gap - TOL_MM, 0.0))
    for a, b in near.T:
        if a >= b or placements[a].sheet != placements[b].sheet:
            continue
        # With no gap, touching is allowed and only overlap is an error.
        if gap > TOL_MM or placed[a].intersection(placed[b]).area > TOL_MM:
            raise AssertionError(
                f"nesting: pieces {placements[a].id!r} and {placements[b].id!r} on sheet "
                f"{placements[a].sheet} are {placed[a].distance(placed[b]):.6f} mm apart (gap {gap})"
            )
