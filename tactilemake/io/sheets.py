"""Cutting files for nested sheets: one SVG or one DXF per sheet of material.

Both carry the same paths in the same order: every engraving first (a piece must not move
between its engraving and its cut), then the cuts: a piece's slits (open inner cuts), then
its holes, then its outline, and a piece lying in another's hole before that hole, so nothing
is cut free before its inner cuts.
SVG keeps the sheet frame (y down); DXF is y up, so y is flipped there (``height - y``) and
both files show the same, unmirrored sheet.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping, Sequence

import numpy as np

from tactilemake.stages.nesting import Nesting, NestPiece, Sheet, place

#: DXF layer names and their AutoCAD colour index (1 red, 5 blue), as lasers expect.
CUT_LAYER, CUT_ACI = "CUT", 1
ENGRAVE_LAYER, ENGRAVE_ACI = "ENGRAVE", 5
# ezdxf's switch for fixed header dates and GUIDs is process-wide; writers take turns.
_EZDXF_FIXED = threading.Lock()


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
    out = {}
    for pid, group in lines.items():
        out[pid] = []
        for k, line in enumerate(group):
            pts = np.asarray(line, dtype=float)
            if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
                raise ValueError(f"{what}[{pid!r}][{k}] must be (k >= 2, 2), got {pts.shape}")
            out[pid].append(pts)
    return out


def _sheet_paths(
    pieces: Sequence[NestPiece], nesting: Nesting, sheet: int, engravings: Lines | None, slits: Lines | None
) -> tuple[Sheet, list[tuple[np.ndarray, bool]], list[np.ndarray]]:
    """The sheet, its cuts ((n, 2), closed) and engraving polylines (k, 2), placed, in order."""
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
    return chosen, [c for i in order for c in placed[i][0]], [s for i in order for s in placed[i][1]]


def sheet_svg(
    pieces: Sequence[NestPiece],
    nesting: Nesting,
    sheet: int,
    *,
    engravings: Lines | None = None,
    slits: Lines | None = None,
    title: str = "",
    metadata: Mapping[str, str] | None = None,
    cut_stroke_mm: float = 0.01,
    engrave_stroke_mm: float = 0.2,
) -> str:
    """SVG of one nested sheet at true mm scale: red hairline cuts, blue engraving.

    Parameters
    ----------
    pieces : sequence of NestPiece
        The pieces that were nested (at least those on this sheet), in their own mm frame.
    nesting : Nesting
        Result of :func:`tactilemake.stages.nesting.nest_pieces`.
    sheet : int
        Index into ``nesting.sheets``.
    engravings : mapping of piece id to sequence of (k, 2) float ndarray, optional
        Engraving polylines (e.g. piece numbers) in the piece's own mm frame.
    slits : mapping of piece id to sequence of (k, 2) float ndarray, optional
        Open inner cuts in the piece's own mm frame, cut before its holes and outline.
    title : str, optional
        Document title; ``"sheet <n>"`` when empty.
    metadata : mapping of str to str, optional
        Extra attributes for the ``tm:build`` metadata element.
    cut_stroke_mm, engrave_stroke_mm : float, optional
        Stroke widths.

    Returns
    -------
    str
        The SVG document.

    Raises
    ------
    ValueError
        A sheet index out of range, a placed piece missing from ``pieces``, an engraving or
        slit for an unknown piece, or a polyline that is not (k >= 2, 2).
    """
    from tactilemake.io.svg import document, polyline_d, ring_d

    chosen, cuts, strokes = _sheet_paths(pieces, nesting, sheet, engravings, slits)
    return document(
        width_mm=chosen.width_mm,
        height_mm=chosen.height_mm,
        title=title or f"sheet {sheet}",
        metadata={
            **(metadata or {}),
            "sheet": str(sheet + 1),  # numbered from 1, as in the file names
            "pieces": str(len(chosen.placements)),
            "utilisation": f"{chosen.utilisation:.4f}",
        },
        cuts=[ring_d(line) if closed else polyline_d(line) for line, closed in cuts],
        engravings=[polyline_d(line) for line in strokes],
        cut_stroke_mm=cut_stroke_mm,
        engrave_stroke_mm=engrave_stroke_mm,
    )


def sheet_dxf(
    pieces: Sequence[NestPiece],
    nesting: Nesting,
    sheet: int,
    *,
    engravings: Lines | None = None,
    slits: Lines | None = None,
    metadata: Mapping[str, str] | None = None,
) -> bytes:
    """DXF (R2010, mm) of one nested sheet; the same input always gives the same bytes.

    Rings are closed LWPOLYLINEs on layer ``CUT`` (red), slits open ones there, engraving
    strokes open LWPOLYLINEs on layer ``ENGRAVE`` (blue); entities carry the layer colour explicitly too,
    for cutters that ignore layers. Points are ``(x, height_mm - y)`` of the sheet frame.
    Header dates are fixed to 2000-01-01 and GUIDs to ezdxf's constant one.

    Parameters
    ----------
    pieces, nesting, sheet, engravings, slits
        As for :func:`sheet_svg`.
    metadata : mapping of str to str, optional
        Written as custom header properties ($CUSTOMPROPERTYTAG / $CUSTOMPROPERTY).

    Returns
    -------
    bytes
        The DXF file (ASCII, UTF-8).

    Raises
    ------
    ValueError
        As for :func:`sheet_svg`.
    """
    import io

    import ezdxf
    from ezdxf import units

    chosen, cuts, strokes = _sheet_paths(pieces, nesting, sheet, engravings, slits)
    flip = np.array([1.0, -1.0])
    lift = np.array([0.0, chosen.height_mm])
    with _EZDXF_FIXED:
        old = ezdxf.options.write_fixed_meta_data_for_testing
        # ezdxf stamps the creation time, a random GUID and its own timestamp at new() and
        # again at write(); this switch makes all of them constants.
        ezdxf.options.write_fixed_meta_data_for_testing = True
        try:
            doc = ezdxf.new("R2010", setup=False)
            doc.units = units.MM
            doc.header["$INSUNITS"] = units.MM
            doc.header["$MEASUREMENT"] = 1  # metric
            for key, value in (metadata or {}).items():  # e.g. spec name and inputs hash
                doc.header.custom_vars.append(key, value)
            doc.layers.add(CUT_LAYER, color=CUT_ACI)
            doc.layers.add(ENGRAVE_LAYER, color=ENGRAVE_ACI)
            msp = doc.modelspace()
            msp.dxf.extmin = msp.dxf.limmin = (0.0, 0.0, 0.0)
            msp.dxf.extmax = msp.dxf.limmax = (chosen.width_mm, chosen.height_mm, 0.0)
            for line in strokes:
                msp.add_lwpolyline(
                    (line * flip + lift).tolist(),
                    format="xy",
                    dxfattribs={"layer": ENGRAVE_LAYER, "color": ENGRAVE_ACI},
                )
            for line, closed in cuts:
                msp.add_lwpolyline(
                    (line * flip + lift).tolist(),
                    format="xy",
                    close=closed,
                    dxfattribs={"layer": CUT_LAYER, "color": CUT_ACI},
                )
            # write() registers a CLASS per entity type in use, in set order, which varies
            # with the string hash seed; registering them sorted first fixes the order.
            for dxftype in sorted(doc.entitydb.dxf_types_in_use()):
                doc.classes.add_class(dxftype)
            stream = io.StringIO()
            doc.write(stream)
        finally:
            ezdxf.options.write_fixed_meta_data_for_testing = old
    return doc.encode(stream.getvalue())
