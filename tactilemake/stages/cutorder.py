"""Cut order of a nested sheet: what the laser engraves and cuts, and in which order.

Every engraving first (a piece must not move between its engraving and its cut), then the
cuts: a piece's slits (open inner cuts), then its holes, then its outline, and a piece lying
in another's hole before that hole, so nothing is cut free before its inner cuts.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from tactilemake.core.artifacts import Nesting, Piece, SheetDrawing, place


def _open_ring(ring: np.ndarray) -> np.ndarray:
    """(n, 2) ring without a repeated closing point: closing is the writer's business."""
    ring = np.asarray(ring, dtype=float)
    return ring[:-1] if len(ring) > 3 and np.array_equal(ring[0], ring[-1]) else ring


Lines = Mapping[str, Sequence[np.ndarray]]  # piece id -> polylines (k, 2) mm, piece frame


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
        Engraving polylines (e.g. piece numbers) in the piece's own mm frame.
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
        placed.append((cuts, [place(line, p) for line in engraved.get(p.id, ())]))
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
    return SheetDrawing(
        chosen,
        tuple(c for i in order for c in placed[i][0]),
        tuple(s for i in order for s in placed[i][1]),
    )
