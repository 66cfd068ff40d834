"""Nesting: place the pieces of every layer on as few sheets of material as practical.

Raster first-fit decreasing on the pieces' true shapes. Each piece, grown by half the gap,
is rasterised conservatively (every cell whose inside its grown outline reaches is marked),
so two pieces whose cells do not overlap are at least ``gap_mm`` apart, and a piece may lie
in another's hole or concavity. Pieces go largest first onto the first sheet where they fit;
on a sheet every allowed rotation is tried, and the free positions of each are found for
the whole sheet at once by an FFT cross-correlation of the piece's cells with the sheet's
occupied cells (on a nearly full sheet, where most pieces fail, the few positions that
leave room around the piece's deepest cell are tested one by one instead, which gives the
same answer for less).

Three choices beyond plain first fit save sheets:

* A piece too large for the standard sheet in every rotation gets a sheet made to measure
  (its bounding box plus margins), and those sheets are filled first: the material around
  a large piece is spent anyway.
* When a piece opens a new sheet, each of its rotations is tried with the next few pieces
  that fit no open sheet (:data:`LOOKAHEAD`), and the rotation that lets most of their area
  onto the new sheet wins. Two large pieces that interlock only in one pair of rotations
  then share a sheet.
* A piece whose label is engraved on its underside (``Label.underside``) is nested
  mirrored: it is cut face down, so its number reads true on the sheet.

The search is bounded by counts of work (pieces looked ahead, candidate cells), never by
time, so a layout is the same on every machine. The finished layout is checked exactly
with shapely.

Sheet coordinates are millimetres with the origin at the sheet's top-left corner, x to the
right and y down, as in the piece outlines and in SVG.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from tactilemake.core.artifacts import Nesting, Piece, Placement, Sheet, cos_sin

#: Slack, in mm, of the final exact check (floating-point noise of buffers and transforms).
TOL_MM = 1e-6
#: Contact smaller than this, in mm, between a grown piece and a cell does not mark the cell:
#: a piece edge lying on a grid line must not claim the next row of cells.
EPS_MM = 1e-9
#: Pieces tried on a new sheet with each rotation of the piece that opens it.
LOOKAHEAD = 3
#: Most pieces scanned for those LOOKAHEAD (the others fit a sheet already open).
LOOKAHEAD_SCAN = 12
#: Share of a sheet's cells filled since its free cells were ranked that makes them be ranked again.
ROOM_REFRESH = 0.02
#: Longest slide to exact contact, in cells of the raster.
SLIDE_CELLS = 3
#: Most cells (candidates x mask cells) worth testing one by one instead of by FFT.
DIRECT_CELLS = 2_000_000


def _move(geom, deg: float, shift: tuple[float, float] = (0.0, 0.0)):
    """A shapely geometry rotated like :func:`place`, then shifted."""
    import shapely

    c, s = cos_sin(deg)
    dx, dy = shift
    return shapely.transform(
        geom, lambda p: np.column_stack([c * p[:, 0] - s * p[:, 1] + dx, s * p[:, 0] + c * p[:, 1] + dy])
    )


def _geometry(piece: Piece, index: int, mirrored: bool = False):
    """Valid shapely (Multi)Polygon of a piece, x negated if ``mirrored``; ValueError naming a bad one."""
    import shapely
    from shapely.geometry import Polygon

    rings = [np.asarray(piece.outer, dtype=float), *(np.asarray(h, dtype=float) for h in piece.holes)]
    for k, ring in enumerate(rings):
        what = "outer" if k == 0 else f"holes[{k - 1}]"
        if ring.ndim != 2 or ring.shape[1] != 2 or ring.shape[0] < 3:
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} must be (n >= 3, 2), got {ring.shape}")
        if not np.isfinite(ring).all():
            raise ValueError(f"pieces[{index}] ({piece.id!r}): {what} has non-finite coordinates")
    if mirrored:
        rings = [r * np.array([-1.0, 1.0]) for r in rings]
    geom = Polygon(rings[0], rings[1:])
    if not geom.is_valid:
        # Simplified traced outlines can touch themselves; keep the polygonal parts.
        parts = [g for g in shapely.get_parts(shapely.make_valid(geom)) if g.geom_type == "Polygon"]
        geom = shapely.union_all(parts) if parts else Polygon()
    if geom.area <= 0:
        raise ValueError(f"pieces[{index}] ({piece.id!r}): outline has no area")
    return geom


def _edges(geom) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points, (n, 2) float each, of every edge of every ring of a (Multi)Polygon."""
    import shapely

    starts, ends = [], []
    for poly in shapely.get_parts(geom):
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords, dtype=float)  # closed: first point repeated
            starts.append(xy[:-1])
            ends.append(xy[1:])
    return np.concatenate(starts), np.concatenate(ends)


def _centres_inside(p: np.ndarray, q: np.ndarray, xc: np.ndarray, yc: np.ndarray) -> np.ndarray:
    """(len(yc), len(xc)) bool: cell centres inside the rings of edges p -> q, by the even-odd rule.

    A scanline fill: an edge crosses the row of centre y when y lies in [min y, max y) of the
    edge (so a vertex between two edges counts once, or twice at a turn), and each crossing
    toggles the centres from the first one at or right of it.
    """
    h, w = len(yc), len(xc)
    keep = p[:, 1] != q[:, 1]
    p, q = p[keep], q[keep]
    lo_y, hi_y = np.minimum(p[:, 1], q[:, 1]), np.maximum(p[:, 1], q[:, 1])
    lo, hi = np.searchsorted(yc, lo_y, "left"), np.searchsorted(yc, hi_y, "left")
    n = hi - lo
    e = np.repeat(np.arange(len(p)), n)
    rows = lo[e] + np.arange(len(e)) - np.repeat(np.cumsum(n) - n, n)
    y = yc[rows]
    x = p[e, 0] + (y - p[e, 1]) * (q[e, 0] - p[e, 0]) / (q[e, 1] - p[e, 1])
    cols = np.searchsorted(xc, x, "left")  # first centre at or right of the crossing
    toggles = np.bincount(rows * (w + 1) + cols, minlength=h * (w + 1)).reshape(h, w + 1)
    return (np.cumsum(toggles, axis=1) & 1)[:, :w].astype(bool)


def _cells_on_boundary(
    p: np.ndarray, q: np.ndarray, res: float, i0: int, j0: int, h: int, w: int
) -> np.ndarray:
    """(h, w) bool: every cell the edges p -> q pass through, and their 8 neighbours.

    The edges are sampled at most res / 2 apart; a point of an edge is then within res / 4 of
    a sample, so its cell is the sample's cell or a neighbour of it.
    """
    seg = np.hypot(*(q - p).T)
    k = np.ceil(seg / (res / 2)).astype(int) + 1
    e = np.repeat(np.arange(len(p)), k)
    t = (np.arange(len(e)) - np.repeat(np.cumsum(k) - k, k)) / np.maximum(k[e] - 1, 1)
    pts = p[e] + t[:, None] * (q[e] - p[e])
    cols = np.clip(np.floor(pts[:, 0] / res).astype(int) - j0, 0, w - 1)
    rows = np.clip(np.floor(pts[:, 1] / res).astype(int) - i0, 0, h - 1)
    hit = np.zeros((h + 2, w + 2), dtype=bool)
    hit[rows + 1, cols + 1] = True
    band = np.zeros((h, w), dtype=bool)
    for dr in range(3):
        for dc in range(3):
            band |= hit[dr : dr + h, dc : dc + w]
    return band


def _raster(geom, res: float) -> tuple[np.ndarray, int, int]:
    """Cells of the grid of pitch ``res`` (lines at multiples of res) that ``geom`` reaches into.

    Returns the (h, w) bool mask and the (row, col) index of its first cell; cell (i, j)
    covers x in [j*res, (j+1)*res], y in [i*res, (i+1)*res]. A cell is marked when its
    centre is inside ``geom`` or ``geom`` meets the cell shrunk by EPS_MM: a cell whose
    centre is outside can only be reached across ``geom``'s boundary, so only cells the
    boundary passes through get the exact test.
    """
    import shapely

    minx, miny, maxx, maxy = geom.bounds
    j0, i0 = math.floor(minx / res) - 1, math.floor(miny / res) - 1
    w, h = math.ceil(maxx / res) + 1 - j0, math.ceil(maxy / res) + 1 - i0
    xc = (np.arange(w) + j0 + 0.5) * res
    yc = (np.arange(h) + i0 + 0.5) * res
    p, q = _edges(geom)
    mask = _centres_inside(p, q, xc, yc)
    ii, jj = np.nonzero(_cells_on_boundary(p, q, res, i0, j0, h, w) & ~mask)
    x0, y0 = (jj + j0) * res, (ii + i0) * res
    boxes = shapely.box(x0 + EPS_MM, y0 + EPS_MM, x0 + res - EPS_MM, y0 + res - EPS_MM)
    shapely.prepare(geom)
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


@dataclass(eq=False)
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
    spectra: dict[tuple[int, int], np.ndarray] = field(default_factory=dict)  # FFT grid -> FFT of mask

    @cached_property
    def core(self) -> tuple[int, int, int]:
        """(d, row, col): a mask cell of greatest depth (see :func:`_depth`)."""
        depth = _depth(self.mask)
        r, c = np.unravel_index(int(np.argmax(depth)), depth.shape)
        return int(depth[r, c]), int(r), int(c)

    @cached_property
    def cells(self) -> int:
        return int(self.mask.sum())


@dataclass(eq=False)
class _Bin:
    """A sheet being filled: a standard one, or one made to measure for an oversized piece."""

    width_mm: float
    height_mm: float
    occ: np.ndarray  # (rows, cols) bool, occupied cells
    fft_shape: tuple[int, int]
    own: bool = False
    entries: list[tuple[int, float, float, float]] = field(default_factory=list)  # (piece, deg, dx, dy)
    areas_mm2: list[float] = field(default_factory=list)
    used: int = 0  # occupied cells
    spectrum: np.ndarray | None = None  # FFT of occ, None when stale
    # Free cells by depth (see _depth), deepest first, from some earlier state of the sheet:
    # cells only ever fill, so a stale list still holds every cell that is deep enough now.
    # None until a piece fails here.
    room: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # rows, cols, -depths
    room_used: int = 0  # occupied cells when room was taken
    placed: list = field(default_factory=list)  # shapely geometry of each entry, on the sheet
    walls: list = field(default_factory=list)  # each grown by the gap (mitred), with its edges

    def put(
        self, index: int, area: float, deg: float, dx: float, dy: float, mask, row: int, col: int
    ) -> None:
        self.occ[row : row + mask.shape[0], col : col + mask.shape[1]] |= mask
        self.used = int(self.occ.sum())
        self.spectrum = None
        self.entries.append((index, deg, dx, dy))
        self.areas_mm2.append(area)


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
    neg = -_depth(~occ).ravel().astype(np.int64)  # int64: searched with Python ints
    order = np.argsort(neg, kind="stable")
    r, c = np.unravel_index(order, occ.shape)
    return r, c, neg[order]


def _fit_direct(sheet: _Bin, shape: _Shape) -> tuple[int, int] | Literal[False] | None:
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


def _fit(sheet: _Bin, shape: _Shape) -> tuple[int, int] | None:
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
    fft_shape = sheet.fft_shape
    source = shape.half_turn_of or shape
    if sheet.spectrum is None:
        sheet.spectrum = _spectrum(sheet.occ, fft_shape, np.float32)
    if fft_shape not in source.spectra:
        source.spectra[fft_shape] = _spectrum(source.mask, fft_shape, np.float32)
    # float32 FFTs are twice as fast and their rounding (< 0.05 cells even for a sheet-sized
    # piece) stays well under 0.5; the chosen spot is checked exactly all the same, with
    # float64 as the fallback.
    for spectra in (
        lambda: (sheet.spectrum, source.spectra[fft_shape]),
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


def _best_spot(sheet: _Bin, shapes: list[_Shape]):
    """(shape, row, col) of the best rotation's spot on a sheet, or None where none fits."""
    best = None
    for shape in shapes:
        found = _fit(sheet, shape)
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
    angles = []
    for a in rotations:
        if not math.isfinite(a):
            raise ValueError(f"rotations must be finite angles in degrees, got {tuple(rotations)}")
        if float(a) % 360.0 not in [b % 360.0 for b in angles]:
            angles.append(float(a))
    if not angles:
        raise ValueError("rotations must name at least one angle, got ()")
    seen = {}
    for i, p in enumerate(pieces):
        if not isinstance(p.id, str) or not p.id:
            raise ValueError(f"pieces[{i}]: id must be a non-empty string, got {p.id!r}")
        if p.id in seen:
            raise ValueError(f"pieces[{i}]: id {p.id!r} repeats pieces[{seen[p.id]}]")
        seen[p.id] = i
    return angles


def mirrored_on_sheet(piece: Piece) -> bool:
    """Whether nesting places a piece mirrored: its number is engraved on its underside."""
    return piece.label is not None and piece.label.underside


def _overlaps(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]


def _rays(origins: np.ndarray, p: np.ndarray, q: np.ndarray, axis: int, sign: float) -> float:
    """Least t >= 0 at which a point of ``origins`` moved by ``sign * t`` along ``axis`` meets an edge p -> q.

    Edges parallel to the motion are skipped: a point sliding along one meets its end
    points' rays from the other side instead.
    """
    other = 1 - axis
    o = origins[:, None, :]  # (m, 1, 2)
    a, b = p[None, :, :], q[None, :, :]  # (1, n, 2)
    da = b[..., other] - a[..., other]
    lo, hi = np.minimum(a[..., other], b[..., other]), np.maximum(a[..., other], b[..., other])
    on = (o[..., other] >= lo) & (o[..., other] <= hi) & (da != 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = a[..., axis] + (o[..., other] - a[..., other]) * (b[..., axis] - a[..., axis]) / da
    t = (at - o[..., axis]) * sign
    t = np.where(on & (t >= -TOL_MM), t, np.inf)
    return float(max(t.min(), 0.0)) if t.size else math.inf


def _slide(p: np.ndarray, q: np.ndarray, wp: np.ndarray, wq: np.ndarray, axis: int, limit: float) -> float:
    """How far the polygon of edges p -> q can move towards lower ``axis`` before touching the wall wp -> wq.

    Only vertices and edges within reach of the motion (``limit``) take part.
    """
    other = 1 - axis
    lo_o, hi_o = min(p[:, other].min(), q[:, other].min()), max(p[:, other].max(), q[:, other].max())
    lo_a = min(p[:, axis].min(), q[:, axis].min()) - limit
    wall_near = (np.maximum(wp[:, other], wq[:, other]) >= lo_o) & (
        np.minimum(wp[:, other], wq[:, other]) <= hi_o
    )
    wall_near &= np.minimum(wp[:, axis], wq[:, axis]) <= max(p[:, axis].max(), q[:, axis].max())
    wall_near &= np.maximum(wp[:, axis], wq[:, axis]) >= lo_a
    wp, wq = wp[wall_near], wq[wall_near]
    if not len(wp):
        return math.inf
    # The piece's vertices move by -t; the wall's vertices, seen from the piece, by +t.
    pv = p[
        (p[:, other] >= min(wp[:, other].min(), wq[:, other].min()))
        & (p[:, other] <= max(wp[:, other].max(), wq[:, other].max()))
    ]
    t1 = _rays(pv, wp, wq, axis, -1.0) if len(pv) else math.inf
    band = (np.maximum(p[:, other], q[:, other]) >= min(wp[:, other].min(), wq[:, other].min())) & (
        np.minimum(p[:, other], q[:, other]) <= max(wp[:, other].max(), wq[:, other].max())
    )
    t2 = _rays(np.unique(np.concatenate([wp, wq]), axis=0), p[band], q[band], axis, 1.0)
    return min(t1, t2)


class _Nester:
    """State of one nest_pieces call: the sheets so far, and per piece its rasters."""

    def __init__(self, pieces, geoms, angles, *, width, height, gap, margin, res, fill_holes) -> None:
        import scipy.fft as sf

        self.pieces, self.geoms, self.angles = pieces, geoms, angles
        self.width, self.height, self.gap, self.margin, self.res = width, height, gap, margin, res
        self.fill_holes = fill_holes
        self.next_fast_len = sf.next_fast_len
        # The grid of a sheet covers its usable area grown by half the gap, because that is
        # what the rasterised (grown) pieces must stay inside.
        self.origin = margin - gap / 2
        self.grid = self._grid(width, height)
        if self.grid[0] < 1 or self.grid[1] < 1:
            raise ValueError(f"resolution_mm {res} is coarser than the usable part of the sheet")
        self.bins: list[_Bin] = []
        self._shapes: dict[int, list[_Shape]] = {}
        self._grown: dict[int, object] = {}
        self.failed: set[tuple[int, int]] = set()  # (piece, bin): cannot fit, and never will
        # (piece, bin) -> (pieces on the bin when found, spot): still valid while none is added.
        self.found: dict[tuple[int, int], tuple[int, tuple]] = {}

    def _grid(self, width: float, height: float) -> tuple[int, int]:
        rows = math.floor((height - 2 * self.margin + self.gap) / self.res + 1e-9)
        cols = math.floor((width - 2 * self.margin + self.gap) / self.res + 1e-9)
        return rows, cols

    def _new_bin(self, width: float, height: float, own: bool) -> _Bin:
        rows, cols = self.grid if not own else self._grid(width, height)
        fft_shape = (self.next_fast_len(rows, real=True), self.next_fast_len(cols, real=True))
        return _Bin(width, height, np.zeros((rows, cols), dtype=bool), fft_shape, own)

    def grown(self, i: int):
        if i not in self._grown:
            import shapely
            from shapely.geometry import Polygon

            base = self.geoms[i]
            if not self.fill_holes:
                base = shapely.union_all([Polygon(g.exterior) for g in shapely.get_parts(base)])
            # A mitred offset holds the round one (its bevels stand off a full half gap) and
            # keeps straight edges straight, so a rectangle's raster is exactly its cells.
            g = self.gap / 2
            self._grown[i] = base.buffer(g, join_style="mitre", mitre_limit=1.0) if g > 0 else base
        return self._grown[i]

    def shapes(self, i: int) -> list[_Shape]:
        if i not in self._shapes:
            self._shapes[i] = _shapes(self.grown(i), self.angles, self.res)
        return self._shapes[i]

    def forget(self, i: int) -> None:
        """Drop a placed piece's rasters and spectra."""
        self._shapes.pop(i, None)
        self._grown.pop(i, None)

    def fits_standard(self, i: int) -> bool:
        """Whether some allowed rotation of a piece fits the usable area of a standard sheet."""
        w, h = self.width - 2 * self.margin + TOL_MM, self.height - 2 * self.margin + TOL_MM
        for deg in self.angles:
            minx, miny, maxx, maxy = _move(self.geoms[i], deg).bounds
            if maxx - minx <= w and maxy - miny <= h:
                return True
        return False

    def tried(self) -> list[int]:
        """Indices of the bins in the order a piece tries them: standard sheets first, as opened.

        A new sheet is opened only for a piece that fits none, so the order changes no count
        of sheets; the standard sheets' grids are the smaller, hence the cheaper to search.
        """
        return [k for k, b in enumerate(self.bins) if not b.own] + [
            k for k, b in enumerate(self.bins) if b.own
        ]

    def spot(self, i: int, k: int):
        """(shape, row, col) for piece i on bin k, or None; remembers failures and finds."""
        b = self.bins[k]
        if (i, k) in self.failed:
            return None
        memo = self.found.get((i, k))
        if memo is not None and memo[0] == len(b.entries):
            return memo[1]
        shapes = self.shapes(i)
        if b.occ.size - b.used < min(s.cells for s in shapes):
            self.failed.add((i, k))
            return None
        best = _best_spot(b, shapes)
        if best is None:
            self.failed.add((i, k))
            if b.room is None or b.used - b.room_used > ROOM_REFRESH * b.occ.size:
                # The sheet is getting full: from now on try the shortcut of _fit_direct.
                b.room, b.room_used = _room(b.occ), b.used
            return None
        self.found[(i, k)] = (len(b.entries), best)
        return best

    def put(self, b: _Bin, i: int, shape: _Shape, row: int, col: int) -> None:
        """Put piece i where the raster found room, then slide it left and up to exact contact."""
        dx = self.origin + (col - shape.j0) * self.res + shape.shift[0]
        dy = self.origin + (row - shape.i0) * self.res + shape.shift[1]
        moved = self._compact(b, i, shape.rotation_deg, dx, dy)
        if moved == (dx, dy):
            b.put(i, self.geoms[i].area, shape.rotation_deg, dx, dy, shape.mask, row, col)
            self._record(b, i, shape.rotation_deg, dx, dy)
        else:
            self._put_exact(b, i, shape.rotation_deg, *moved)

    def _record(self, b: _Bin, i: int, deg: float, dx: float, dy: float) -> None:
        import shapely

        g = _move(self.geoms[i], deg, (dx, dy))
        b.placed.append(g)
        if self.gap > 0:
            wall = g.buffer(self.gap, join_style="mitre", mitre_limit=1.0)
            b.walls.append((wall, *_edges(wall)))
        else:
            b.walls.append((g, *_edges(g)))
        shapely.prepare(g)

    def _compact(self, b: _Bin, i: int, deg: float, dx: float, dy: float) -> tuple[float, float]:
        """The position after sliding a piece left, then up, as far as the others allow.

        The raster leaves up to two cells between neighbours; each slide goes to exact contact
        with the neighbours grown by the gap (mitred, so straight edges end exactly ``gap``
        apart), by casting rays from the vertices of each polygon onto the edges of the
        other. A slide that the exact distances do not confirm is not made.
        """
        import shapely

        piece = _move(self.geoms[i], deg, (dx, dy))
        for axis in (0, 1):
            lo = piece.bounds[axis]
            # As far as the margin, and no further than the raster can have left free (one
            # cell of each conservative raster, one of the grid's step).
            t = min(lo - self.margin, SLIDE_CELLS * self.res)
            if t <= TOL_MM:
                continue
            minx, miny, maxx, maxy = piece.bounds
            box = (minx - t, miny, maxx, maxy) if axis == 0 else (minx, miny - t, maxx, maxy)
            near = [k for k, w in enumerate(b.walls) if _overlaps(w[0].bounds, box)]
            p, q = _edges(piece)
            for k in near:
                _, wp, wq = b.walls[k]
                t = min(t, _slide(p, q, wp, wq, axis, t))
            if t <= TOL_MM:
                continue
            step = (-t, 0.0) if axis == 0 else (0.0, -t)
            moved = shapely.transform(piece, lambda xy, st=step: xy + st)
            if any(shapely.distance(moved, b.placed[k]) < self.gap - TOL_MM for k in near):
                continue
            piece, dx, dy = moved, dx + step[0], dy + step[1]
        return dx, dy

    def open_own(self, i: int) -> None:
        """A sheet made to measure for an oversized piece, in its rotation with the smallest bounding box."""
        best = None
        for deg in self.angles:
            minx, miny, maxx, maxy = _move(self.geoms[i], deg).bounds
            w, h = maxx - minx + 2 * self.margin, maxy - miny + 2 * self.margin
            if best is None or w * h < best[0] * best[1] - TOL_MM:
                best = (w, h, deg, self.margin - minx, self.margin - miny)
        assert best is not None
        w, h, deg, dx, dy = best
        b = self._new_bin(w, h, own=True)
        self._put_exact(b, i, deg, dx, dy)
        # Around a large piece the free cells are few from the start: rank them now (see _fit).
        b.room, b.room_used = _room(b.occ), b.used
        self.bins.append(b)

    def _put_exact(self, b: _Bin, i: int, deg: float, dx: float, dy: float) -> None:
        """Put a piece at an exact position, marking the cells its grown outline reaches there."""
        cells, i0, j0 = _raster(_move(self.grown(i), deg, (dx - self.origin, dy - self.origin)), self.res)
        rows, cols = b.occ.shape
        r0, c0 = max(i0, 0), max(j0, 0)
        r1, c1 = max(min(i0 + cells.shape[0], rows), r0), max(min(j0 + cells.shape[1], cols), c0)
        b.put(i, self.geoms[i].area, deg, dx, dy, cells[r0 - i0 : r1 - i0, c0 - j0 : c1 - j0], r0, c0)
        self._record(b, i, deg, dx, dy)

    def open_standard(self, i: int, later: Sequence[int]) -> None:
        """A new standard sheet for piece i, in the rotation that lets most of ``later`` follow it.

        ``later`` are the pieces after i in placing order; the first LOOKAHEAD of them that
        fit no open sheet are tried on the new sheet after i, for each rotation of i.
        """
        look: list[int] = []
        for j in later[:LOOKAHEAD_SCAN]:
            if len(look) == LOOKAHEAD:
                break
            if not any(self.spot(j, k) is not None for k in self.tried()):
                look.append(j)
        best = None
        for n, shape in enumerate(self.shapes(i)):
            trial = self._new_bin(self.width, self.height, own=False)
            found = _fit(trial, shape)
            if found is None:
                continue
            row, col = found
            h, w = shape.mask.shape
            self.put(trial, i, shape, row, col)
            area = 0.0
            for j in look:
                spot = _best_spot(trial, self.shapes(j))
                if spot is not None:
                    self.put(trial, j, *spot)
                    area += self.geoms[j].area
            # Most area looked ahead first; then, as _best_spot, least far right, then down.
            key = (-round(area, 6), col + w, row + h, n)
            if best is None or key < best[0]:
                best = (key, shape, row, col)
        b = self._new_bin(self.width, self.height, own=False)
        if best is None:
            # The grown cells overflow an empty sheet, yet the piece fits exactly: put it at
            # the top-left corner of the usable area.
            deg, dx, dy = self._exact_corner(i)
            self._put_exact(b, i, deg, dx, dy)
        else:
            _, shape, row, col = best
            self.put(b, i, shape, row, col)
        self.bins.append(b)

    def _exact_corner(self, i: int) -> tuple[float, float, float]:
        w, h = self.width - 2 * self.margin + TOL_MM, self.height - 2 * self.margin + TOL_MM
        for deg in self.angles:
            minx, miny, maxx, maxy = _move(self.geoms[i], deg).bounds
            if maxx - minx <= w and maxy - miny <= h:
                return deg, self.margin - minx, self.margin - miny
        raise AssertionError("nesting: a piece that fits a standard sheet fits no rotation")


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
        Outlines (n, 2) float mm with holes, in any coordinates; ids must be unique. These
        are the cut paths: the gap and margin are measured to them. A piece whose
        ``label.underside`` is true is placed mirrored (``Placement.mirrored``).
    sheet_width_mm, sheet_height_mm : float, optional
        Size of one standard sheet.
    gap_mm : float, optional
        Least distance between the outlines of two pieces.
    margin_mm : float, optional
        Least distance between an outline and the sheet edge.
    rotations : sequence of float, optional
        Angles in degrees a piece may be turned by; on a tie the first listed wins. Quarter
        turns are exact; other angles work too.
    resolution_mm : float, optional
        Raster pitch. Neighbours end up between ``gap_mm`` and ``gap_mm + 2 *
        resolution_mm`` apart (about ``gap_mm + resolution_mm`` on average); halving it
        packs tighter and takes about 4x the time.
    fill_holes : bool, optional
        Let small pieces go inside the holes of larger ones. The inner piece must then be
        cut before the hole around it; :func:`tactilemake.stages.cutorder.sheet_paths`
        orders cuts so.

    Returns
    -------
    Nesting
        Standard sheets in the order they were opened, then one made-to-measure sheet
        (piece plus margins, in its rotation with the smallest bounding box) per oversized
        piece, largest first; smaller pieces fill the made-to-measure sheets too.

    Raises
    ------
    ValueError
        On a bad parameter, an empty or repeated id, or an outline that is not an
        (n >= 3, 2) finite array with positive area.
    """
    angles = _check_args(pieces, sheet_width_mm, sheet_height_mm, gap_mm, margin_mm, rotations, resolution_mm)
    mirrored = [mirrored_on_sheet(p) for p in pieces]
    geoms = [_geometry(p, i, m) for i, (p, m) in enumerate(zip(pieces, mirrored, strict=True))]
    nester = _Nester(
        pieces,
        geoms,
        angles,
        width=sheet_width_mm,
        height=sheet_height_mm,
        gap=gap_mm,
        margin=margin_mm,
        res=resolution_mm,
        fill_holes=fill_holes,
    )
    # Largest first; equal areas in id order, so the result does not hang on input order.
    order = sorted(range(len(pieces)), key=lambda i: (-round(geoms[i].area, 6), pieces[i].id))
    oversized = [i for i in order if not nester.fits_standard(i)]
    for i in oversized:
        nester.open_own(i)
        nester.forget(i)
    own = set(oversized)
    rest = [i for i in order if i not in own]
    for pos, i in enumerate(rest):
        for k in nester.tried():
            spot = nester.spot(i, k)
            if spot is not None:
                nester.put(nester.bins[k], i, *spot)
                break
        else:
            nester.open_standard(i, rest[pos + 1 :])
        nester.forget(i)

    # Standard sheets first, in the order they were opened, then the made-to-measure ones.
    bins = [b for b in nester.bins if not b.own] + [b for b in nester.bins if b.own]
    sheets = []
    for k, b in enumerate(bins):
        on_sheet = tuple(Placement(pieces[i].id, k, deg, dx, dy, mirrored[i]) for i, deg, dx, dy in b.entries)
        util = math.fsum(b.areas_mm2) / (b.width_mm * b.height_mm)
        sheets.append(Sheet(k, b.width_mm, b.height_mm, on_sheet, util, b.own))
    index = {p.id: i for i, p in enumerate(pieces)}
    placements = [p for s in sheets for p in s.placements]
    _check([geoms[index[p.id]] for p in placements], placements, sheets, gap_mm, margin_mm)
    total = sum(s.width_mm * s.height_mm for s in sheets)
    return Nesting(
        sheets=tuple(sheets),
        # fsum: exact, so the figure does not depend on the order pieces came in.
        utilisation=math.fsum(g.area for g in geoms) / total if total else 0.0,
        oversized=tuple(pieces[i].id for i in oversized),
        gap_mm=gap_mm,
        margin_mm=margin_mm,
    )


def _check(geoms, placements, sheets, gap: float, margin: float) -> None:
    """Exact check of a finished layout; a failure is a bug in this module.

    ``geoms`` are already mirrored where their placement is.
    """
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
