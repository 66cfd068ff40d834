"""Assembly guide for a layered depth diagram: printable pages per layer, as SVG.

The workshop glues the cut pieces layer by layer (Reichinger et al. 2011, sec. 4.5). A layer's
page shows the layer below in grey, this layer's pieces by kind (main, support, bent sheet) with
their ids, where each bent sheet rises (its raised part, bend line and slits), and the numbered
order to glue them in: supports before the bent sheet that rests on them. A list too long for
one page continues on the next. The layout is worked out in :mod:`tactilemake.io.guide_layout`;
sheet maps and 1:1 templates are in :mod:`tactilemake.io.guide_sheets`; the pages become one
PDF in :mod:`tactilemake.io.pdf`. Piece and page coordinates are millimetres with y pointing
down, as in the cutting SVGs.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING
from xml.sax.saxutils import escape

import numpy as np

from tactilemake.core.artifacts import Piece
from tactilemake.io.guide_layout import (
    COLUMN_GAP_MM,
    ENTRY_TEXT_X,
    HEADING_MM,
    LAYER_MM,
    LINE_MM,
    MARGIN_MM,
    NUMBER_MM,
    STAR,
    SUBTITLE_MM,
    TEXT_MM,
    TITLE_MM,
    Detail,
    Note,
    PageLabel,
    Row,
    check_order,
    check_pieces,
    detail_tiles,
    heading_notes,
    heading_row,
    label_box,
    note_row,
    paginate,
    panel_rows,
    place_labels,
    polygon,
    see,
    shorten,
    stack_notes,
    text_width,
)
from tactilemake.io.svg import polyline_d, ring_d, svg_document

if TYPE_CHECKING:
    from shapely.geometry.base import BaseGeometry

INK = "#1a1a1a"
MUTED = "#5c5c5c"
STYLES = {
    # kind: (fill, fill-opacity, stroke, stroke-width mm, dasharray)
    "below": ("#eeeeee", 1.0, "#b0b0b0", 0.25, None),
    "main": ("#cfe2f3", 1.0, "#2f5f8a", 0.35, None),
    "support": ("url(#tm-hatch)", 1.0, "#b35f00", 0.35, None),
    "bent": ("#a8dbb8", 0.6, "#1e7a46", 0.5, "2.4 1.2"),
    "raised": ("#1e7a46", 0.3, "none", 0.0, None),
}
FLIP = "#b0127a"  # the frame of a flip-before-gluing id, and its legend swatch
SLIT = "#c0392b"
BENDLINE = ("#0f4d2b", 0.6, "3 1 0.8 1")  # stroke, width mm, dasharray: dash-dot
BENDLINE_ATTRS = (
    f'fill="none" stroke="{BENDLINE[0]}" stroke-width="{BENDLINE[1]}" stroke-dasharray="{BENDLINE[2]}" '
    'stroke-linecap="round"'
)
# cairosvg renders patterns at one pixel per millimetre: a solid translucent fill stays sharp.
RAISED = 'fill="#1e7a46" fill-opacity="0.3" fill-rule="evenodd"'
DEFS = (
    "<defs>"
    '<pattern id="tm-hatch" patternUnits="userSpaceOnUse" width="1.8" height="1.8" '
    'patternTransform="rotate(45)">'
    '<rect width="1.8" height="1.8" fill="#fdebd3"/>'
    '<path d="M0,0 L0,1.8" stroke="#e08a2e" stroke-width="0.6"/>'
    "</pattern></defs>"
)


def num(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def text_svg(
    x: float,
    y: float,
    text: str,
    size_mm: float,
    *,
    anchor: str = "start",
    bold: bool = False,
    fill: str = INK,
) -> str:
    weight = ' font-weight="bold"' if bold else ""
    middle = f' text-anchor="{anchor}"' if anchor != "start" else ""
    return (
        f'<text x="{num(x)}" y="{num(y)}" font-size="{num(size_mm)}"{weight}{middle} fill="{fill}">'
        f"{escape(text)}</text>"
    )


def piece_path(rings: Iterable[np.ndarray], kind: str, attrs: str = "") -> str:
    fill, opacity, stroke, width, dash = STYLES[kind]
    d = "".join(ring_d(r) for r in rings)
    extra = f' fill-opacity="{num(opacity)}"' if opacity < 1 else ""
    extra += f' stroke-dasharray="{dash}"' if dash else ""
    return (
        f'<path{attrs} d="{d}" fill="{fill}"{extra} fill-rule="evenodd" stroke="{stroke}" '
        f'stroke-width="{num(width)}" stroke-linejoin="round"/>'
    )


def _swatch(x: float, y: float, w: float, h: float, kind: str) -> str:
    ring = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])
    if kind == "flip":
        return (
            f'<rect x="{num(x)}" y="{num(y)}" width="{num(w)}" height="{num(h)}" rx="0.8" fill="#ffffff" '
            f'stroke="{FLIP}" stroke-width="0.6"/>'
        )
    if kind == "slit":
        return f'<path d="M{num(x)},{num(y + h / 2)} H{num(x + w)}" stroke="{SLIT}" stroke-width="0.5"/>'
    if kind == "bendline":
        return f'<path d="M{num(x)},{num(y + h / 2)} H{num(x + w)}" {BENDLINE_ATTRS}/>'
    if kind == "raised":
        return piece_path([ring], "bent") + piece_path([ring], "raised")
    return piece_path([ring], kind)


def panel_svg(cols: Sequence[Sequence[Row]], x0: float, y0: float) -> list[str]:
    """The legend and list, column by column, from the top-left corner (x0, y0)."""
    out = ['<g id="panel">']
    x = x0
    for col in cols:
        y = y0
        for r in col:
            if r.kind == "legend":
                out.append(_swatch(x, y, 7.0, 4.2, r.piece_kind))
                out.append(text_svg(x + 10.0, y + 3.4, r.lines[0], TEXT_MM))
            elif r.kind == "heading":
                title, *notes = r.lines
                top = y + r.height - 6.5 - LINE_MM * len(notes)
                out.append(text_svg(x, top + HEADING_MM, title, HEADING_MM, bold=True))
                for k, note in enumerate(notes, start=1):
                    out.append(text_svg(x, top + HEADING_MM + k * LINE_MM, note, TEXT_MM, fill=MUTED))
            elif r.kind == "note":
                out.append(text_svg(x, y + 1.0 + TEXT_MM, r.lines[0], TEXT_MM, fill=MUTED))
            elif r.kind == "entry":
                base = y + TEXT_MM
                out.append(text_svg(x + NUMBER_MM - 1.2, base, r.number, TEXT_MM, anchor="end", fill=MUTED))
                out.append(_swatch(x + NUMBER_MM, base - 2.6, 4.0, 2.9, r.piece_kind))
                rest = r.lines[0][len(r.pid) :]
                tail = f'<tspan font-weight="normal">{escape(rest)}</tspan>' if rest else ""
                out.append(
                    f'<text x="{num(x + ENTRY_TEXT_X)}" y="{num(base)}" font-size="{num(TEXT_MM)}" '
                    f'font-weight="bold" fill="{INK}">{escape(r.pid)}{tail}</text>'
                )
                for k, line in enumerate(r.lines[1:], start=1):
                    out.append(text_svg(x + ENTRY_TEXT_X + 3.0, base + k * LINE_MM, line, TEXT_MM))
            y += r.height
        x += max(r.width for r in col) + COLUMN_GAP_MM
    out.append("</g>")
    return out


def label_svg(lab: PageLabel, *, flip: bool = False) -> list[str]:
    """A piece id in its box; on a leader line when it sits outside the piece; framed in
    FLIP's colour when the piece is flipped before gluing."""
    from shapely.geometry import Point
    from shapely.ops import nearest_points

    b = label_box(lab.x, lab.y, lab.pid, lab.size)
    x0, y0, x1, y1 = b.bounds
    out = []
    if lab.anchor is not None:
        end = nearest_points(b.exterior, Point(*lab.anchor))[0]
        out.append(
            f'<path d="M{num(lab.anchor[0])},{num(lab.anchor[1])} L{num(end.x)},{num(end.y)}" '
            f'stroke="{INK}" stroke-width="0.25" fill="none"/>'
        )
        out.append(f'<circle cx="{num(lab.anchor[0])}" cy="{num(lab.anchor[1])}" r="0.6" fill="{INK}"/>')
    if flip:
        frame = f' class="flip" stroke="{FLIP}" stroke-width="0.6"/>'
    elif lab.anchor is not None:
        frame = ' stroke="#8a8a8a" stroke-width="0.2"/>'
    else:
        frame = "/>"
    opacity = 0.9 if lab.anchor is not None or flip else 0.7
    out.append(
        f'<rect x="{num(x0)}" y="{num(y0)}" width="{num(x1 - x0)}" height="{num(y1 - y0)}" rx="0.8" '
        f'fill="#ffffff" fill-opacity="{num(opacity)}"' + frame
    )
    # Cap height is about 0.72 em: this baseline centres digits on the box.
    out.append(text_svg(lab.x, lab.y + 0.36 * lab.size, lab.pid, lab.size, anchor="middle", bold=True))
    return out


def geom_d(geom: BaseGeometry) -> str:
    """Path data of the polygons in ``geom`` (rings closed) and of its lines (open)."""
    import shapely
    from shapely.geometry import LinearRing, LineString, Polygon

    out: list[str] = []
    for g in shapely.get_parts(geom):
        if isinstance(g, Polygon):
            out.extend(ring_d(np.asarray(r.coords)[:-1]) for r in (g.exterior, *g.interiors))
        elif isinstance(g, LineString | LinearRing) and len(g.coords) >= 2:
            out.append(polyline_d(np.asarray(g.coords)))
        elif hasattr(g, "geoms"):
            out.append(geom_d(g))
    return "".join(out)


# ---------------------------------------------------------------------------------------------------
# The page


def scale_text(s: float) -> str:
    if abs(s - 1) < 5e-4:
        return "1 : 1"
    if s < 1:
        return f"1 : {1 / s:.3g}"
    return f"{s:.3g} : 1"


def title_block(
    page_w: float, heading: str, title: str, subtitle: str, right: str
) -> tuple[list[str], float]:
    """The title block at the top of a page, and the y where the content below it starts."""
    x_left, x_right = MARGIN_MM, page_w - MARGIN_MM
    base1 = MARGIN_MM + LAYER_MM * 0.8
    base2 = base1 + SUBTITLE_MM * 2.0
    rule_y = base2 + 3.0
    title_x = x_left + text_width(heading, LAYER_MM, bold=True) + 4.0
    right_w = text_width(right, SUBTITLE_MM)
    return [
        '<g id="title">',
        text_svg(x_left, base1, heading, LAYER_MM, bold=True),
        text_svg(title_x, base1, shorten(title, TITLE_MM, x_right - title_x), TITLE_MM),
        text_svg(
            x_left,
            base2,
            shorten(subtitle, SUBTITLE_MM, x_right - x_left - right_w - 6.0),
            SUBTITLE_MM,
            fill=MUTED,
        ),
        text_svg(x_right, base2, right, SUBTITLE_MM, anchor="end", fill=MUTED),
        f'<path d="M{num(x_left)},{num(rule_y)} H{num(x_right)}" stroke="#9a9a9a" stroke-width="0.3"/>',
        "</g>",
    ], rule_y + 6.0


def _entry_span(cols: Sequence[Sequence[Row]]) -> str:
    numbers = [r.number.rstrip(".") for c in cols for r in c if r.kind == "entry"]
    return f"{numbers[0]}–{numbers[-1]}" if numbers else ""


def guide_layer_svgs(
    *,
    title: str,
    layer: int,
    width_mm: float,
    height_mm: float,
    below: list[Piece],
    pieces: list[Piece],
    order: list[str],
    page_mm: tuple[float, float] = (297.0, 210.0),
    metadata: dict[str, str] | None = None,
    flip: Iterable[str] = (),
    earlier: Sequence[Piece] = (),
    notes: Mapping[str, Note] | None = None,
    raised: Mapping[str, BaseGeometry] | None = None,
) -> list[str]:
    """The printable pages of the assembly guide for one layer, as SVG texts in true millimetres.

    The first page holds the drawing and as much of the gluing-order list as leaves the drawing
    at least ``MIN_DRAW_SHARE`` of the scale it would have alone; the list continues on further
    pages. A layer never fails for lack of room.

    Parameters
    ----------
    title : str
        Name of the artwork, printed in the title block.
    layer : int
        Index of the layer (0 is the base sheet).
    width_mm, height_mm : float
        Size of the whole diagram; the drawing is scaled to fit the page.
    below : list of Piece
        Pieces of the layer underneath, drawn as grey outlines (empty for layer 0).
    pieces : list of Piece
        The pieces glued on this page, ids unique. A bent piece's supports are usually among
        them; one that is not is taken to be glued earlier (named in the list, not ordered).
    order : list of str
        Every id of ``pieces`` once, in gluing order, each bent piece after its supports.
    page_mm : (float, float), optional
        Page width and height; A4 landscape by default. The list goes beside the drawing or
        below it, whichever lets the drawing be larger.
    flip : iterable of str, optional
        Ids of pieces cut mirrored, their number engraved on the face glued down: marked
        "flip before gluing" in the list and framed in the drawing.
    earlier : sequence of Piece, optional
        Supports of this page's bent sheets glued on an earlier page: drawn, not listed.
    notes, raised : mapping, optional
        What each entry says beyond its kind, and each bent sheet's raised part (diagram mm),
        from :func:`~tactilemake.io.guide_layout.stack_notes` over the whole stack; worked out
        from ``below``, ``earlier`` and ``pieces`` when not given.

    Returns
    -------
    list of str
        Standalone SVG documents, the first with the drawing.

    Raises
    ------
    ValueError
        On malformed pieces, an ``order`` that is not a valid gluing order, or a page too small
        for a title and a drawing (less than 80 x 80 mm inside the margins).
    """
    page_w, page_h = page_mm
    if not (width_mm > 0 and height_mm > 0):
        raise ValueError(f"diagram size must be positive, got {width_mm} x {height_mm} mm")
    if not (page_w > 2 * MARGIN_MM + 60 and page_h > 2 * MARGIN_MM + 60):
        raise ValueError(f"page_mm too small for a guide page, got {page_mm}")
    check_pieces(below, "below")
    check_pieces(pieces, "pieces")
    check_order(pieces, order)
    from shapely.affinity import affine_transform
    from shapely.ops import unary_union

    flips = {pid for pid in flip if any(p.id == pid for p in pieces)}
    if notes is None or raised is None:
        everything = [*below, *earlier, *pieces]
        page = {p.id: layer - 1 for p in [*below, *earlier]} | {p.id: layer for p in pieces}
        notes, raised = stack_notes(everything, [p.id for p in [*below, *earlier]] + order, page, flips)
    on_page = {p.id for p in pieces}
    raised = {pid: g for pid, g in raised.items() if pid in on_page}
    polys_mm = {p.id: polygon([p.outer, *p.holes]) for p in pieces}
    bendlines = {
        pid: line
        for pid, g in raised.items()
        if not (line := g.boundary.intersection(polys_mm[pid].buffer(-0.3))).is_empty
    }

    n_sup = sum(p.role == "support" for p in pieces)
    n_bent = sum(p.bent for p in pieces)
    counts = [f"{len(pieces)} piece{'s' * (len(pieces) != 1)}"]
    if n_sup:
        counts.append(f"{n_sup} support{'s' * (n_sup != 1)}")
    if n_bent:
        counts.append(f"{n_bent} bent")
    if flips:
        counts.append(f"{len(flips)} to flip")
    where = f"glue onto layer {layer - 1}" if below else ("base sheet" if layer == 0 else "")
    subtitle = " · ".join([s for s in (where, ", ".join(counts)) if s])
    top = title_block(page_w, f"Layer {layer}", title, subtitle, "")[1]
    content = (MARGIN_MM, top, page_w - MARGIN_MM, page_h - MARGIN_MM)

    # The list is laid out before the labels with room for the worst case, so one layout serves.
    present = {p.kind for p in pieces} | ({"below"} if below else set())
    present |= {"raised"} if raised else set()
    present |= {"bendline"} if bendlines else set()
    present |= {"slit"} if any(p.slits for p in pieces) else set()
    present |= {"flip"} if flips else set()
    kinds = [
        k for k in ("below", "main", "support", "bent", "raised", "bendline", "slit", "flip") if k in present
    ]
    rows = panel_rows(pieces, order, kinds, None, notes)
    continued = note_row("The list continues on the next page.")
    again = heading_row("Gluing order, continued", heading_notes(None), False)
    first, more = paginate(
        rows, content, width_mm, height_mm, prefer_side=page_w >= page_h, continued=continued, heading=again
    )
    cols, panel_xy, draw, s, (ox, oy) = first

    def to_page(ring: np.ndarray) -> np.ndarray:
        return np.asarray(ring, dtype=float) * s + (ox, oy)  # (n, 2) page mm

    def geom_page(g: BaseGeometry) -> BaseGeometry:
        return affine_transform(g, [s, 0.0, 0.0, s, ox, oy])

    polys = {pid: geom_page(g) for pid, g in polys_mm.items()}
    preferred = {
        p.id: None if p.label_xy is None else tuple(to_page(np.array([p.label_xy]))[0]) for p in pieces
    }
    # A bent sheet's id goes where no support shows through it, a support's where no support
    # stacked on it hides it.
    covers = {
        p.id: unary_union([polys[t] for t in p.supports if t in polys])
        for p in pieces
        if p.bent and p.supports
    }
    for pid, note in notes.items():
        for t in note.on:
            if t in polys and pid in polys:
                covers[t] = unary_union([covers[t], polys[pid]]) if t in covers else polys[pid]
    labels = place_labels(polys, order, preferred, covers, draw)
    # Ids with no room in the drawing go on detail pages, the layer drawn larger in tiles.
    missing = [pid for pid in order if pid not in labels]
    spots_mm = {p.id: p.label_xy for p in pieces}
    details = detail_tiles(polys_mm, order, missing, s, content, spots_mm) if missing else []
    marks = {pid: STAR for pid in missing}
    for d in details:
        marks.update({pid: see(d.name) for pid in d.labels if pid in marks})
    final = iter(panel_rows(pieces, order, kinds, marks, notes))
    # The rows as laid out, by identity, to the rows as printed.
    printed = {id(r): next(final) for r in rows}
    printed[id(continued)] = continued
    printed[id(again)] = heading_row("Gluing order, continued", heading_notes(marks), False)

    def final_cols(page_cols: Sequence[Sequence[Row]]) -> list[list[Row]]:
        return [[printed[id(r)] for r in c] for c in page_cols]

    n_pages = 1 + len(more) + len(details)
    of = f"page 1 of {n_pages} · " if n_pages > 1 else ""
    right = f"scale {scale_text(s)} · diagram {width_mm:.0f} × {height_mm:.0f} mm"
    block, _ = title_block(page_w, f"Layer {layer}", title, of + subtitle, right)
    out = [
        DEFS,
        f'<rect width="{num(page_w)}" height="{num(page_h)}" fill="#ffffff"/>',
        *block,
        '<g id="drawing">',
        f'<rect x="{num(ox)}" y="{num(oy)}" width="{num(s * width_mm)}" height="{num(s * height_mm)}" '
        'fill="none" stroke="#cccccc" stroke-width="0.25" stroke-dasharray="1 1"/>',
        *_pieces_svg(below, earlier, pieces, to_page),
    ]
    out.append('<g id="bends">')
    for pid in order:
        if pid in raised:
            path = geom_d(geom_page(raised[pid]))
            out.append(f'<path class="raised" data-id="{escape(pid)}" d="{path}" {RAISED}/>')
    for pid in order:
        if pid in bendlines:
            path = geom_d(geom_page(bendlines[pid]))
            out.append(f'<path class="bendline" data-id="{escape(pid)}" d="{path}" {BENDLINE_ATTRS}/>')
    for p in pieces:
        for slit in p.slits:
            out.append(
                f'<path class="slit" data-id="{escape(p.id)}" d="{polyline_d(to_page(slit))}" fill="none" '
                f'stroke="{SLIT}" stroke-width="0.5" stroke-linejoin="round"/>'
            )
    out.append("</g>")
    out.append('<g id="labels">')
    for pid in order:
        if pid in labels:
            out.extend(label_svg(labels[pid], flip=pid in flips))
    out.append("</g>")
    out.append('<g id="details">')
    for d in details:  # where each detail page lies
        x0, y0 = to_page(np.array([d.window[:2]]))[0]
        x1, y1 = to_page(np.array([d.window[2:]]))[0]
        out.append(
            f'<rect x="{num(x0)}" y="{num(y0)}" width="{num(x1 - x0)}" height="{num(y1 - y0)}" fill="none" '
            f'stroke="{INK}" stroke-width="0.35" stroke-dasharray="3 1.5"/>'
        )
        out.extend(label_svg(PageLabel(d.name, x0 + 4.0, y0 + 3.0, TEXT_MM)))
    out.append("</g>")
    out.append("</g>")
    out.extend(panel_svg(final_cols(cols), *panel_xy))
    meta = metadata or {}
    svgs = [
        svg_document(
            width=num(page_w),
            height=num(page_h),
            title=f"{title}: layer {layer}",
            metadata=meta,
            body=out,
            root_attrs=' font-family="sans-serif"',
        )
    ]
    for k, page_cols in enumerate(more, start=2):
        cont = final_cols(page_cols)
        sub = f"page {k} of {n_pages} · gluing order, entries {_entry_span(cont)}"
        block, top = title_block(page_w, f"Layer {layer}", title, sub, "")
        svgs.append(
            svg_document(
                width=num(page_w),
                height=num(page_h),
                title=f"{title}: layer {layer}, page {k}",
                metadata=meta,
                body=[
                    DEFS,
                    f'<rect width="{num(page_w)}" height="{num(page_h)}" fill="#ffffff"/>',
                    *block,
                    *panel_svg(cont, MARGIN_MM, top),
                ],
                root_attrs=' font-family="sans-serif"',
            )
        )
    for k, d in enumerate(details, start=2 + len(more)):
        svgs.append(
            _detail_svg(
                d,
                title=title,
                layer=layer,
                page_mm=page_mm,
                sub=f"page {k} of {n_pages} · detail {d.name[1:]} of {len(details)}: "
                "the ids that had no room on page 1",
                below=below,
                earlier=earlier,
                pieces=pieces,
                flips=flips,
                metadata=meta,
            )
        )
    return svgs


def _pieces_svg(
    below: Sequence[Piece], earlier: Sequence[Piece], pieces: Sequence[Piece], to_page
) -> list[str]:
    """The layer below in grey, earlier supports, then this page's pieces by kind."""
    out = [
        '<g id="below">',
        *(piece_path([to_page(r) for r in (p.outer, *p.holes)], "below") for p in below),
        *(
            piece_path([to_page(r) for r in (p.outer, *p.holes)], "support", f' data-id="{escape(p.id)}"')
            for p in earlier
        ),
        "</g>",
        '<g id="pieces">',
    ]
    # Supports under flat pieces under bent sheets: a translucent sheet shows what it rests on.
    for kind in ("support", "main", "bent"):
        for p in pieces:
            if p.kind == kind:
                rings = [to_page(r) for r in (p.outer, *p.holes)]
                out.append(piece_path(rings, kind, f' class="piece {kind}" data-id="{escape(p.id)}"'))
    # A support's outline again, over the sheet that hides it.
    stroke, width = STYLES["support"][2:4]
    out.extend(
        f'<path d="{"".join(ring_d(to_page(r)) for r in (p.outer, *p.holes))}" fill="none" '
        f'stroke="{stroke}" stroke-width="{num(width)}"/>'
        for p in pieces
        if p.role == "support" and not p.bent
    )
    out.append("</g>")
    return out


def _detail_svg(
    d: Detail,
    *,
    title: str,
    layer: int,
    page_mm: tuple[float, float],
    sub: str,
    below: Sequence[Piece],
    earlier: Sequence[Piece],
    pieces: Sequence[Piece],
    flips: set[str],
    metadata: Mapping[str, str],
) -> str:
    """One detail page: the window of the layer at the detail's scale, clipped to the page."""
    from shapely.geometry import box

    page_w, page_h = page_mm
    (wx0, wy0, wx1, wy1), sd, (x0, y0) = d.window, d.scale, d.origin

    def to_page(ring: np.ndarray) -> np.ndarray:
        return (np.asarray(ring, dtype=float) - (wx0, wy0)) * sd + (x0, y0)

    seen = box(*d.window)

    def shown(ps: Sequence[Piece]) -> list[Piece]:
        return [p for p in ps if polygon([p.outer, *p.holes]).intersects(seen)]

    block, _ = title_block(page_w, f"Layer {layer} · {d.name}", title, sub, f"scale {scale_text(sd)}")
    w, h = (wx1 - wx0) * sd, (wy1 - wy0) * sd
    body = [
        DEFS,
        f'<rect width="{num(page_w)}" height="{num(page_h)}" fill="#ffffff"/>',
        *block,
        f'<clipPath id="tm-detail"><rect x="{num(x0)}" y="{num(y0)}" width="{num(w)}" height="{num(h)}"/>'
        "</clipPath>",
        '<g id="drawing">',
        '<g clip-path="url(#tm-detail)">',
        *_pieces_svg(shown(below), shown(earlier), shown(pieces), to_page),
        "</g>",
        f'<rect x="{num(x0)}" y="{num(y0)}" width="{num(w)}" height="{num(h)}" fill="none" stroke="{INK}" '
        'stroke-width="0.35" stroke-dasharray="3 1.5"/>',
        '<g id="labels">',
        *(line for pid, lab in d.labels.items() for line in label_svg(lab, flip=pid in flips)),
        "</g>",
        "</g>",
    ]
    return svg_document(
        width=num(page_w),
        height=num(page_h),
        title=f"{title}: layer {layer}, {d.name}",
        metadata=metadata,
        body=body,
        root_attrs=' font-family="sans-serif"',
    )
