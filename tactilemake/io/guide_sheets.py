"""Assembly-guide pages beyond the layers: a map of every nested sheet, and 1:1 templates.

A **sheet map** draws one sheet of material to scale as the laser cuts it, each piece with its
id, so a piece picked from a cut sheet is known by its place; pieces cut mirrored (their number
engraved on the face glued down) are framed and listed "flip before gluing". A **template**
draws a layer at true scale, tiled over pages of the guide's size: each tile has registration
crosses at the corners of its frame (the same diagram point on every tile that shares the
corner), its row letter and column number, the scale and a 10 mm check bar.
Page coordinates are millimetres with y pointing down.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import NamedTuple
from xml.sax.saxutils import escape

import numpy as np

from tactilemake.core.artifacts import Piece, Sheet, place
from tactilemake.io.guide import (
    DEFS,
    INK,
    MUTED,
    label_svg,
    num,
    panel_svg,
    piece_path,
    scale_text,
    text_svg,
    title_block,
)
from tactilemake.io.guide_layout import (
    MARGIN_MM,
    SHEET_DRAW_SHARE,
    STAR,
    TEXT_MM,
    Row,
    entry_row,
    heading_notes,
    heading_row,
    legend_rows,
    note_row,
    paginate,
    place_labels,
    polygon,
    text_width,
    wrap_entry,
)
from tactilemake.io.svg import ring_d, svg_document


def _page(page_w: float, page_h: float, body: list[str], title: str, metadata: Mapping[str, str]) -> str:
    return svg_document(
        width=num(page_w),
        height=num(page_h),
        title=title,
        metadata=metadata,
        body=[DEFS, f'<rect width="{num(page_w)}" height="{num(page_h)}" fill="#ffffff"/>', *body],
        root_attrs=' font-family="sans-serif"',
    )


# ---------------------------------------------------------------------------------------------------
# Sheet maps


def sheet_map_svgs(
    *,
    title: str,
    sheet: Sheet,
    n_sheets: int,
    pieces: Mapping[str, Piece],
    order: Sequence[str],
    page_of: Mapping[str, int],
    flip: Iterable[str] = (),
    page_mm: tuple[float, float] = (297.0, 210.0),
    metadata: Mapping[str, str] | None = None,
) -> list[str]:
    """The map of one nested sheet: every piece placed as cut, with its id, and a list of the
    pieces on it (in gluing order, with the layer page each is glued on), as SVG pages.

    Parameters
    ----------
    title : str
        Name of the artwork.
    sheet : Sheet
        The sheet, from the Nesting artifact; ``sheet.index`` is 0-based.
    n_sheets : int
        How many sheets the nesting has, for "sheet 2 of 4".
    pieces : mapping of str to Piece
        Every piece by id; each placement must name one.
    order : sequence of str
        The gluing order, which orders the list.
    page_of : mapping of str to int
        The layer page each piece is glued on.
    flip : iterable of str, optional
        Ids of pieces cut mirrored, to be turned over before gluing.
    page_mm : (float, float), optional
        Page width and height.

    Returns
    -------
    list of str
        SVG documents: the map and, for a long list, its continuation.
    """
    from shapely.geometry import box

    page_w, page_h = page_mm
    missing = [pl.id for pl in sheet.placements if pl.id not in pieces]
    if missing:
        raise ValueError(f"sheet {sheet.index + 1}: placements name unknown pieces {missing}")
    flips = set(flip)
    pos = {pid: k for k, pid in enumerate(order)}
    here = sorted(sheet.placements, key=lambda pl: (pos.get(pl.id, len(pos)), pl.id))
    placed = {pl.id: [place(r, pl) for r in (pieces[pl.id].outer, *pieces[pl.id].holes)] for pl in here}
    marked = {pl.id for pl in here if pl.mirrored or pl.id in flips}

    number = sheet.index + 1
    counts = f"{len(here)} piece{'s' * (len(here) != 1)}" + (f", {len(marked)} to flip" if marked else "")
    subtitle = f"{sheet.width_mm:g} × {sheet.height_mm:g} mm · {counts} · as in sheets/sheet-{number:02d}"
    heading = f"Sheet {number}"
    top = title_block(page_w, heading, title, subtitle, "")[1]
    content = (MARGIN_MM, top, page_w - MARGIN_MM, page_h - MARGIN_MM)

    kinds = [k for k in ("main", "support", "bent") if any(pieces[pl.id].kind == k for pl in here)]
    kinds += ["flip"] if marked else []

    def all_rows(marks: Mapping[str, str] | None) -> list[Row]:
        rows = [
            *legend_rows(kinds),
            heading_row("On this sheet", heading_notes(marks, details=False), bool(kinds)),
        ]
        for pl in here:
            p = pieces[pl.id]
            kind = {"main": "", "support": " support", "bent": " bent"}[p.kind]
            text = f"{p.id}{kind}, layer {page_of.get(p.id, p.layer)}"
            text += " · flip before gluing" if p.id in marked else ""
            rows.append(
                entry_row(
                    p.kind, "", p.id, wrap_entry(text, None if marks is None else marks.get(p.id, ""), STAR)
                )
            )
        return rows

    rows = all_rows(None)
    continued = note_row("The list continues on the next page.")
    again = heading_row("On this sheet, continued", heading_notes(None, details=False), False)
    (cols, panel_xy, draw, s, (ox, oy)), more = paginate(
        rows,
        content,
        sheet.width_mm,
        sheet.height_mm,
        prefer_side=page_w >= page_h,
        continued=continued,
        heading=again,
        min_share=SHEET_DRAW_SHARE,
    )

    def to_page(ring: np.ndarray) -> np.ndarray:
        return np.asarray(ring, dtype=float) * s + (ox, oy)

    polys = {pid: polygon([to_page(r) for r in rings]) for pid, rings in placed.items()}
    preferred: dict[str, tuple[float, float] | None] = {}
    for pl in here:
        xy = pieces[pl.id].label_xy
        preferred[pl.id] = None if xy is None else tuple(to_page(place(np.array([xy]), pl))[0])
    labels = place_labels(polys, [pl.id for pl in here], preferred, {}, draw)
    marks = {pl.id: STAR for pl in here if pl.id not in labels}
    printed = {id(a): b for a, b in zip(rows, all_rows(marks), strict=True)}
    printed[id(continued)] = continued
    printed[id(again)] = heading_row("On this sheet, continued", heading_notes(marks, details=False), False)

    def final(page_cols: Sequence[Sequence[Row]]) -> list[list[Row]]:
        return [[printed[id(r)] for r in c] for c in page_cols]

    n_pages = 1 + len(more)
    of = f"page 1 of {n_pages} · " if n_pages > 1 else ""
    sheet_box = box(0, 0, sheet.width_mm, sheet.height_mm)
    right = f"scale {scale_text(s)} · sheet {number} of {n_sheets}"
    block, _ = title_block(page_w, heading, title, of + subtitle, right)
    out = [
        *block,
        '<g id="drawing">',
        f'<path d="{ring_d(to_page(np.asarray(sheet_box.exterior.coords)[:-1]))}" fill="#f7f7f2" '
        'stroke="#8a8a8a" stroke-width="0.35"/>',
        '<g id="pieces">',
    ]
    for pl in here:
        p = pieces[pl.id]
        attrs = f' class="piece {p.kind}{" flip" * (pl.id in marked)}" data-id="{escape(p.id)}"'
        out.append(piece_path([to_page(r) for r in placed[pl.id]], p.kind, attrs))
    out.append("</g>")
    out.append('<g id="labels">')
    for pl in here:
        if pl.id in labels:
            out.extend(label_svg(labels[pl.id], flip=pl.id in marked))
    out.append("</g>")
    out.append("</g>")
    out.extend(panel_svg(final(cols), *panel_xy))
    meta = dict(metadata or {})
    svgs = [_page(page_w, page_h, out, f"{title}: sheet {number}", meta)]
    for k, page_cols in enumerate(more, start=2):
        block, top = title_block(page_w, heading, title, f"page {k} of {n_pages} · pieces on this sheet", "")
        svgs.append(
            _page(page_w, page_h, [*block, *panel_svg(final(page_cols), MARGIN_MM, top)], title, meta)
        )
    return svgs


# ---------------------------------------------------------------------------------------------------
# 1:1 templates

#: Band of neighbouring content drawn around a template tile's frame, mm: the tiles overlap by
#: twice this, so a strip to trim and tape remains on each side.
OVERLAP_MM = 8.0
HEADER_MM = 18.0  # the title block
FOOTER_MM = 13.0  # the check bar and a line of instructions
CROSS_MM = 4.0  # half the length of a registration cross's arms


class Tiling(NamedTuple):
    page_mm: tuple[float, float]
    tile_mm: tuple[float, float]  # step of the tiles in diagram mm: the frame's width and height
    rows: int
    cols: int
    frame_xy: tuple[float, float]  # top-left corner of the frame on the page


def tiling(width_mm: float, height_mm: float, page_mm: tuple[float, float]) -> Tiling:
    """How a diagram tiles over pages at 1:1: the page's orientation (as given, or turned) that
    needs fewer tiles, the frame of each tile and where it sits on the page."""

    def tiles(pw: float, ph: float) -> Tiling:
        tw = pw - 2 * MARGIN_MM - 2 * OVERLAP_MM
        th = ph - 2 * MARGIN_MM - HEADER_MM - FOOTER_MM - 2 * OVERLAP_MM
        rows, cols = math.ceil(height_mm / th - 1e-9), math.ceil(width_mm / tw - 1e-9)
        return Tiling(
            (pw, ph), (tw, th), rows, cols, (MARGIN_MM + OVERLAP_MM, MARGIN_MM + HEADER_MM + OVERLAP_MM)
        )

    given, turned = tiles(*page_mm), tiles(page_mm[1], page_mm[0])
    return turned if turned.rows * turned.cols < given.rows * given.cols else given


def tile_name(row: int, col: int) -> str:
    """ "B3": row letters from A (A..Z, then AA..), column numbers from 1."""
    letters = ""
    r = row + 1
    while r:
        r, k = divmod(r - 1, 26)
        letters = chr(ord("A") + k) + letters
    return f"{letters}{col + 1}"


def _cross(x: float, y: float) -> str:
    a = CROSS_MM
    return (
        f'<g class="registration" data-x="{num(x)}" data-y="{num(y)}">'
        f'<path d="M{num(x - a)},{num(y)} H{num(x + a)} M{num(x)},{num(y - a)} V{num(y + a)}" stroke="{INK}" '
        'stroke-width="0.2" fill="none"/>'
        f'<circle cx="{num(x)}" cy="{num(y)}" r="{num(0.5 * a)}" stroke="{INK}" stroke-width="0.2" '
        'fill="none"/>'
        "</g>"
    )


def _check_bar(x: float, y: float) -> list[str]:
    """A 10 mm bar from (x, y), ticks every 5 mm, labelled: the print is true if it measures 10 mm."""
    return [
        '<g id="check-bar">',
        f'<rect x="{num(x)}" y="{num(y)}" width="10" height="2" fill="{INK}"/>',
        *(
            f'<path d="M{num(x + t)},{num(y - 1.2)} V{num(y + 3.2)}" stroke="{INK}" stroke-width="0.2"/>'
            for t in (0.0, 5.0, 10.0)
        ),
        text_svg(
            x + 13.0,
            y + 2.2,
            "10 mm: if this bar is not 10 mm long, print again at 100 % (actual size)",
            TEXT_MM,
        ),
        "</g>",
    ]


def template_svgs(
    *,
    title: str,
    layer: int,
    width_mm: float,
    height_mm: float,
    below: Sequence[Piece],
    pieces: Sequence[Piece],
    flip: Iterable[str] = (),
    page_mm: tuple[float, float] = (297.0, 210.0),
    metadata: Mapping[str, str] | None = None,
) -> list[tuple[str, str]]:
    """A layer at 1:1, tiled over pages: (tile name, SVG) for each tile that shows a piece.

    Each tile draws its frame (dashed: trim there and tape to the neighbour) and OVERLAP_MM of
    the neighbouring tiles around it, registration crosses on the frame's corners, the
    diagram's edge, the layer below in grey and the layer's pieces with their ids. Tiles that
    hold no piece of the layer are not printed; every page names the tiles that are.
    """
    from shapely.geometry import Point, box

    t = tiling(width_mm, height_mm, page_mm)
    (pw, ph), (tw, th), (fx, fy) = t.page_mm, t.tile_mm, t.frame_xy
    flips = set(flip)
    polys = {p.id: polygon([p.outer, *p.holes]) for p in pieces}
    tiles = [
        (r, c)
        for r in range(t.rows)
        for c in range(t.cols)
        if any(g.intersects(box(c * tw, r * th, (c + 1) * tw, (r + 1) * th)) for g in polys.values())
    ]
    if not tiles:
        return []
    order = [p.id for p in pieces]
    names = ", ".join(tile_name(r, c) for r, c in tiles)
    meta = dict(metadata or {})
    out: list[tuple[str, str]] = []
    for r, c in tiles:
        name = tile_name(r, c)
        dx, dy = fx - c * tw, fy - r * th  # diagram (0, 0) on this page
        window = (fx - OVERLAP_MM, fy - OVERLAP_MM, fx + tw + OVERLAP_MM, fy + th + OVERLAP_MM)
        seen = box(window[0] - dx, window[1] - dy, window[2] - dx, window[3] - dy)  # diagram mm
        frame = box(c * tw, r * th, (c + 1) * tw, (r + 1) * th)  # diagram mm
        # Every tile names the pieces in its frame, wherever else their ids go.
        clipped = {pid: g.intersection(frame) for pid, g in polys.items() if g.intersects(frame)}
        preferred = {
            p.id: p.label_xy if p.label_xy is not None and frame.contains(Point(p.label_xy)) else None
            for p in pieces
            if p.id in clipped
        }
        labels = place_labels(clipped, list(clipped), preferred, {}, frame.bounds)
        heading = f"Layer {layer} · {name}"
        rows_span = f"A–{tile_name(t.rows - 1, 0)[:-1]}" if t.rows > 1 else "A"
        sub = f"1:1 template, row {tile_name(r, 0)[:-1]} of {rows_span}, column {c + 1} of {t.cols}"
        sub += f" · printed tiles: {names}"
        block, _ = title_block(pw, heading, title, sub, "scale 1 : 1")
        body = [
            *block,
            f'<clipPath id="tm-window"><rect x="{num(window[0])}" y="{num(window[1])}" '
            f'width="{num(window[2] - window[0])}" height="{num(window[3] - window[1])}"/></clipPath>',
            '<g id="tile" clip-path="url(#tm-window)">',
            f'<g id="diagram" transform="translate({num(dx)},{num(dy)})">',
            f'<rect x="0" y="0" width="{num(width_mm)}" height="{num(height_mm)}" fill="none" '
            f'stroke="{MUTED}" stroke-width="0.5"/>',
            *(
                piece_path([p.outer, *p.holes], "below")
                for p in below
                if polygon([p.outer, *p.holes]).intersects(seen)
            ),
            *(
                piece_path([p.outer, *p.holes], p.kind, f' class="piece {p.kind}" data-id="{escape(p.id)}"')
                for p in pieces
                if polys[p.id].intersects(seen)
            ),
            *(line for pid in order if pid in labels for line in label_svg(labels[pid], flip=pid in flips)),
            "</g>",
            "</g>",
            f'<rect id="frame" x="{num(fx)}" y="{num(fy)}" width="{num(tw)}" height="{num(th)}" fill="none" '
            f'stroke="{INK}" stroke-width="0.3" stroke-dasharray="2 1.5"/>',
            *(_cross(x, y) for y in (fy, fy + th) for x in (fx, fx + tw)),
        ]
        # Where each neighbour joins, outside the frame in the overlap band.
        joins = [
            (r - 1, c, fx + tw / 2, fy - OVERLAP_MM / 2),
            (r + 1, c, fx + tw / 2, fy + th + OVERLAP_MM / 2),
            (r, c - 1, fx - OVERLAP_MM / 2, fy + th / 2),
            (r, c + 1, fx + tw + OVERLAP_MM / 2, fy + th / 2),
        ]
        for rr, cc, x, y in joins:
            if (rr, cc) in tiles:
                text = f"joins {tile_name(rr, cc)}"
                w = text_width(text, TEXT_MM) + 2.0
                vertical = cc != c
                rot = f' transform="rotate(-90 {num(x)} {num(y)})"' if vertical else ""
                body.append(
                    f'<g class="join"{rot}><rect x="{num(x - w / 2)}" y="{num(y - 2.4)}" width="{num(w)}" '
                    f'height="4.8" rx="0.8" fill="#ffffff" stroke="{MUTED}" stroke-width="0.2"/>'
                    + text_svg(x, y + 1.1, text, TEXT_MM, anchor="middle", fill=INK)
                    + "</g>"
                )
        foot_y = ph - MARGIN_MM - FOOTER_MM + 2.0
        body += _check_bar(MARGIN_MM, foot_y)
        body.append(
            text_svg(
                MARGIN_MM,
                foot_y + 8.0,
                "Trim on the dashed line, lay the tile on its neighbour, crosses on crosses, and tape.",
                TEXT_MM,
                fill=MUTED,
            )
        )
        out.append((name, _page(pw, ph, body, f"{title}: layer {layer}, template {name}", meta)))
    return out
