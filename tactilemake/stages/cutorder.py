"""Cut order of a nested sheet: what the laser engraves and cuts, and in which order.

Every engraving first (a piece must not move between its engraving and its cut), then the
cuts: a piece's slits (open inner cuts), then its holes, then its outline, and a piece lying
in another's hole before that hole, so nothing is cut free before its inner cuts.

A piece placed mirrored (``Placement.mirrored``: its number belongs on the face glued down)
is cut face down. Its outline is mirrored on the sheet, but its engravings must read true on
the face up on the laser bed: they go where the mirrored engraving would be, unmirrored.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence

import numpy as np

from tactilemake.core.artifacts import Nesting, Piece, Placement, SheetDrawing, place


def _open_ring(ring: np.ndarray) -> np.ndarray:
    """(n, 2) ring without a repeated closing point: closing is the writer's business."""
    ring = np.asarray(ring, dtype=float)
    return ring[:-1] if len(ring) > 3 and np.array_equal(ring[0], ring[-1]) else ring


Lines = Mapping[str, Sequence[np.ndarray]]  # piece id -> polylines (k, 2) mm, piece frame

#: Mitre limit of kerf offsets: corners keep their drawn point unless sharper than about 23 degrees.
KERF_MITRE_LIMIT = 5.0


def offset_cuts(piece: Piece, offset_mm: float) -> Piece:
    """The piece with its outline moved ``offset_mm`` outward and its holes as far inward.

    A laser burns half its kerf on each side of the path it follows; cutting the offset
    rings gives a piece of the drawn size. Corners stay sharp (mitred offsets). Slits,
    labels and everything else stay as drawn. A hole narrower than twice the offset keeps
    its drawn ring (the beam then burns it out whole), and a hole that the offset splits
    becomes several.

    Parameters
    ----------
    piece : Piece
        Outline and holes (n, 2) float mm.
    offset_mm : float
        Half the kerf, mm; 0 returns ``piece`` itself.

    Returns
    -------
    Piece

    Raises
    ------
    ValueError
        A negative or non-finite ``offset_mm``.
    """
    import shapely
    from shapely.geometry import Polygon

    if not (np.isfinite(offset_mm) and offset_mm >= 0):
        raise ValueError(f"offset_mm must be >= 0, got {offset_mm}")
    if offset_mm == 0:
        return piece

    def rings(ring: np.ndarray, d: float) -> list[np.ndarray]:
        grown = shapely.make_valid(Polygon(ring)).buffer(d, join_style="mitre", mitre_limit=KERF_MITRE_LIMIT)
        parts = [g for g in shapely.get_parts(grown) if g.geom_type == "Polygon" and not g.is_empty]
        # Largest first, so an outline that grows into one keeps a single ring.
        parts.sort(key=lambda g: -g.area)
        return [_open_ring(np.asarray(g.exterior.coords)) for g in parts]

    outer = rings(piece.outer, offset_mm)
    holes: list[np.ndarray] = []
    for h in piece.holes:
        holes += rings(h, -offset_mm) or [np.asarray(h, dtype=float)]
    return dataclasses.replace(piece, outer=outer[0] if outer else piece.outer, holes=tuple(holes))


def _true_reading(lines: list[np.ndarray], p: Placement) -> list[np.ndarray]:
    """Engraving polylines placed so that they read true on the sheet, also on a mirrored piece.

    For a mirrored placement the polylines are first reflected about the vertical line through
    the centre of their joint bounding box: the engraving then covers the very region the
    mirrored one would (inside the mirrored piece), but reads true.
    """
    if not p.mirrored or not lines:
        return [place(line, p) for line in lines]
    xs = np.concatenate([line[:, 0] for line in lines])
    mid = (xs.min() + xs.max()) / 2
    flip = np.array([-1.0, 1.0])
    return [place(line * flip + [2 * mid, 0.0], p) for line in lines]


def _lines(what: str, lines: Lines | None, known: set[str]) -> dict[str, list[np.ndarray]]:
    """Polylines per piece as float arrays; ValueError naming a bad one."""
    lines = lines or {}
    unknown = sorted(set(lines) - known)
    if unknown:
        raise ValueError(f"{what} name unknown pieces: {', '.join(map(repr, unknown))}")
    out: dict[str, list[np.ndarray]] = {}
    for pid, group in lines.items():
        out[pid] = []
        for k, line in enumerate(group):
            pts = np.asarray(line, dtype=float)
            if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
                raise ValueError(f"{what}[{pid!r}][{k}] must be (k >= 2, 2), got {pts.shape}")
            out[pid].append(pts)
    return out


def sheet_paths(
    pieces: Sequence[Piece],
    nesting: Nesting,
    sheet: int,
    *,
    engravings: Lines | None = None,
    slits: Lines | None = None,
) -> SheetDrawing:
    """The paths of one nested sheet, placed, in the order the laser must follow.

    Parameters
    ----------
    pieces : sequence of Piece
        The pieces that were nested (at least those on this sheet), in their own mm frame.
    nesting : Nesting
        Result of :func:`tactilemake.stages.nesting.nest_pieces`.
    sheet : int
        Index into ``nesting.sheets``.
    engravings : mapping of piece id to sequence of (k, 2) float ndarray, optional
        Engraving polylines (e.g. piece numbers) in the piece's own mm frame; on a mirrored
        piece they read true (see the module docstring).
    slits : mapping of piece id to sequence of (k, 2) float ndarray, optional
        Open inner cuts in the piece's own mm frame, cut before its holes and outline.

    Returns
    -------
    SheetDrawing

    Raises
    ------
    ValueError
        A sheet index out of range, a placed piece missing from ``pieces``, an engraving or
        slit for an unknown piece, or a polyline that is not (k >= 2, 2).
    """
    import shapely
    from shapely.geometry import Polygon

    if not 0 <= sheet < len(nesting.sheets):
        raise ValueError(f"sheet must be in 0..{len(nesting.sheets) - 1}, got {sheet}")
    by_id = {p.id: p for p in pieces}
    engraved = _lines("engravings", engravings, set(by_id))
    slit = _lines("slits", slits, set(by_id))
    chosen = nesting.sheets[sheet]
    missing = [p.id for p in chosen.placements if p.id not in by_id]
    if missing:
        raise ValueError(f"sheet {sheet} places pieces not given: {', '.join(map(repr, missing))}")
    placed = []  # (cuts, strokes) per placement, on the sheet; the outline is the last cut
    for p in chosen.placements:
        piece = by_id[p.id]
        cuts = [(place(line, p), False) for line in slit.get(p.id, ())]
        cuts += [(place(_open_ring(h), p), True) for h in piece.holes]
        cuts.append((place(_open_ring(piece.outer), p), True))
        placed.append((cuts, _true_reading(engraved.get(p.id, []), p)))
    # A piece sits in a hole of each piece whose outline (holes ignored) surrounds it; the
    # most deeply nested are cut first.
    shells = [shapely.make_valid(Polygon(cuts[-1][0])) for cuts, _ in placed]
    tree = shapely.STRtree(shells)
    inside = [shapely.Point(cuts[-1][0][0]) for cuts, _ in placed]
    depth = np.zeros(len(placed), dtype=int)
    for a, b in tree.query(inside, predicate="within").T:
        if a != b:
            depth[a] += 1
    order = sorted(range(len(placed)), key=lambda i: (-depth[i], i))
    ids = [p.id for p in chosen.placements]
    return SheetDrawing(
        chosen,
        tuple(c for i in order for c in placed[i][0]),
        tuple(s for i in order for s in placed[i][1]),
        tuple(ids[i] for i in order for _ in placed[i][0]),
        tuple(ids[i] for i in order for _ in placed[i][1]),
    )
