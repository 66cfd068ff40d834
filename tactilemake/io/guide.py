"""Assembly guide for a layered depth diagram: one printable page per layer, as SVG.

The workshop glues the cut pieces layer by layer (Reichinger et al. 2011, sec. 4.5). Each page shows
the layer below in grey, this layer's pieces by kind (main, support, bent sheet) with their ids, and
the numbered order to glue them in: supports before the bent sheet that rests on them. The layout
is worked out in :mod:`tactilemake.io.guide_layout`; the pages become one PDF in :mod:`tactilemake.io.pdf`.
Piece and page coordinates are millimetres with y pointing down, as in the cutting SVGs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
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
    SUBTITLE_MM,
    TEXT_MM,
    TITLE_MM,
    PageLabel,
    Row,
    check_order,
    check_pieces,
    label_box,
    layout,
    panel_rows,
    place_labels,
    polygon,
    shorten,
    text_width,
)
from tactilemake.io.svg import ring_d, svg_document

INK = "#1a1a1a"
MUTED = "#5c5c5c"
STYLES = {
    # kind: (fill, fill-opacity, stroke, stroke-width mm, dasharray)
    "below": ("#eeeeee", 1.0, "#b0b0b0", 0.25, None),
    "main": ("#cfe2f3", 1.0, "#2f5f8a", 0.35, None),
    "support": ("url(#tm-hatch)", 1.0, "#b35f00", 0.35, None),
    "bent": ("#a8dbb8", 0.6, "#1e7a46", 0.5, "2.4 1.2"),
}


def _f(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _text(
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
        f'<text x="{_f(x)}" y="{_f(y)}" font-size="{_f(size_mm)}"{weight}{middle} fill="{fill}">'
        f"{escape(text)}</text>"
    )


def _piece_path(rings: Iterable[np.ndarray], kind: str, attrs: str = "") -> str:
    fill, opacity, stroke, width, dash = STYLES[kind]
    d = "".join(ring_d(r) for r in rings)
    extra = f' fill-opacity="{_f(opacity)}"' if opacity < 1 else ""
    extra += f' stroke-dasharray="{dash}"' if dash else ""
    return (
        f'<path{attrs} d="{d}" fill="{fill}"{extra} fill-rule="evenodd" stroke="{stroke}" '
        f'stroke-width="{_f(width)}" stroke-linejoin="round"/>'
    )


def _swatch(x: float, y: float, w: float, h: float, kind: str) -> str:
    ring = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])
    return _piece_path([ring], kind)


def _panel_svg(cols: Sequence[Sequence[Row]], x0: float, y0: float) -> list[str]:
    out = ['<g id="panel">']
    x = x0
    for col in cols:
        y = y0
        for r in col:
            if r.kind == "legend":
                out.append(_swatch(x, y, 7.0, 4.2, r.piece_kind))
                out.append(_text(x + 10.0, y + 3.4, r.lines[0], TEXT_MM))
            elif r.kind == "heading":
                top = y + r.height - 6.5 - (LINE_MM if r.lines[0] else 0.0)
                out.append(_text(x, top + HEADING_MM, "Gluing order", HEADING_MM, bold=True))
                if r.lines[0]:
                    out.append(_text(x, top + HEADING_MM + LINE_MM, r.lines[0], TEXT_MM, fill=MUTED))
            elif r.kind == "entry":
                base = y + TEXT_MM
                out.append(_text(x + NUMBER_MM - 1.2, base, r.number, TEXT_MM, anchor="end", fill=MUTED))
                out.append(_swatch(x + NUMBER_MM, base - 2.6, 4.0, 2.9, r.piece_kind))
                rest = r.lines[0][len(r.pid) :]
                tail = f'<tspan font-weight="normal">{escape(rest)}</tspan>' if rest else ""
                out.append(
                    f'<text x="{_f(x + ENTRY_TEXT_X)}" y="{_f(base)}" font-size="{_f(TEXT_MM)}" '
                    f'font-weight="bold" fill="{INK}">{escape(r.pid)}{tail}</text>'
                )
                for k, line in enumerate(r.lines[1:], start=1):
                    out.append(_text(x + ENTRY_TEXT_X + 3.0, base + k * LINE_MM, line, TEXT_MM))
            y += r.height
        x += max(r.width for r in col) + COLUMN_GAP_MM
    out.append("</g>")
    return out


def _label_svg(lab: PageLabel) -> list[str]:
    from shapely.geometry import Point
    from shapely.ops import nearest_points

    b = label_box(lab.x, lab.y, lab.pid, lab.size)
    x0, y0, x1, y1 = b.bounds
    out = []
    if lab.anchor is not None:
        end = nearest_points(b.exterior, Point(*lab.anchor))[0]
        out.append(
            f'<path d="M{_f(lab.anchor[0])},{_f(lab.anchor[1])} L{_f(end.x)},{_f(end.y)}" '
            f'stroke="{INK}" stroke-width="0.25" fill="none"/>'
        )
        out.append(f'<circle cx="{_f(lab.anchor[0])}" cy="{_f(lab.anchor[1])}" r="0.6" fill="{INK}"/>')
    out.append(
        f'<rect x="{_f(x0)}" y="{_f(y0)}" width="{_f(x1 - x0)}" height="{_f(y1 - y0)}" rx="0.8" '
        f'fill="#ffffff" fill-opacity="{0.9 if lab.anchor is not None else 0.7}"'
        + (' stroke="#8a8a8a" stroke-width="0.2"/>' if lab.anchor is not None else "/>")
    )
    # Cap height is about 0.72 em: this baseline centres digits on the box.
    out.append(_text(lab.x, lab.y + 0.36 * lab.size, lab.pid, lab.size, anchor="middle", bold=True))
    return out


# ---------------------------------------------------------------------------------------------------
# The page


def _scale_text(s: float) -> str:
    if s < 1:
        return f"1 : {1 / s:.3g}"
    return f"{s:.3g} : 1"


def guide_page_svg(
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
) -> str:
    """One printable page of the assembly guide, for one layer, as SVG text in true millimetres.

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
        This layer's pieces, ids unique. A bent piece's supports are usually among them; one that
        is not is taken to be on an earlier layer (named in the list, not ordered).
    order : list of str
        Every id of ``pieces`` once, in gluing order, each bent piece after its supports
        (see :func:`gluing_order`).
    page_mm : (float, float), optional
        Page width and height; A4 landscape by default. The list goes beside the drawing or
        below it, whichever lets the drawing be larger.

    Returns
    -------
    str
        A standalone SVG document.

    Raises
    ------
    ValueError
        On malformed pieces, an ``order`` that is not a valid gluing order, or a page too small.
    """
    page_w, page_h = page_mm
    if not (width_mm > 0 and height_mm > 0):
        raise ValueError(f"diagram size must be positive, got {width_mm} x {height_mm} mm")
    if not (page_w > 2 * MARGIN_MM + 60 and page_h > 2 * MARGIN_MM + 60):
        raise ValueError(f"page_mm too small for a guide page, got {page_mm}")
    check_pieces(below, "below")
    check_pieces(pieces, "pieces")
    check_order(pieces, order)
    from shapely.ops import unary_union

    # Title block.
    x_left, x_right = MARGIN_MM, page_w - MARGIN_MM
    base1 = MARGIN_MM + LAYER_MM * 0.8
    base2 = base1 + SUBTITLE_MM * 2.0
    rule_y = base2 + 3.0
    top = rule_y + 6.0
    bottom = page_h - MARGIN_MM
    layer_text = f"Layer {layer}"
    title_x = x_left + text_width(layer_text, LAYER_MM, bold=True) + 4.0
    n_sup = sum(p.role == "support" for p in pieces)
    n_bent = sum(p.bent for p in pieces)
    counts = [f"{len(pieces)} piece{'s' * (len(pieces) != 1)}"]
    if n_sup:
        counts.append(f"{n_sup} support{'s' * (n_sup != 1)}")
    if n_bent:
        counts.append(f"{n_bent} bent")
    where = f"glue onto layer {layer - 1}" if below else ("base sheet" if layer == 0 else "")
    subtitle = " · ".join([s for s in (where, ", ".join(counts)) if s])

    # The list is laid out before the labels with room for the worst case, so one layout serves.
    present = {p.kind for p in pieces} | ({"below"} if below else set())
    kinds = [k for k in ("below", "main", "support", "bent") if k in present]
    rows = panel_rows(pieces, order, kinds, None)
    lay = layout(rows, (x_left, top, x_right, bottom), width_mm, height_mm, prefer_side=page_w >= page_h)
    if lay is None:
        raise ValueError(
            f"page_mm {page_mm} leaves no room for the drawing beside a list of {len(order)} pieces"
        )
    cols, panel_xy, draw, s, (ox, oy) = lay

    def page(ring: np.ndarray) -> np.ndarray:
        return np.asarray(ring, dtype=float) * s + (ox, oy)  # (n, 2) page mm

    polys = {p.id: polygon([page(r) for r in (p.outer, *p.holes)]) for p in pieces}
    preferred = {p.id: None if p.label_xy is None else tuple(page(np.array([p.label_xy]))[0]) for p in pieces}
    covers = {
        p.id: unary_union([polys[t] for t in p.supports if t in polys])
        for p in pieces
        if p.bent and p.supports
    }
    labels = place_labels(polys, order, preferred, covers, draw)
    final = iter(panel_rows(pieces, order, kinds, {pid for pid in order if pid not in labels}))
    cols = [[next(final) for _ in col] for col in cols]

    out = [
        "<defs>"
        '<pattern id="tm-hatch" patternUnits="userSpaceOnUse" width="1.8" height="1.8" '
        'patternTransform="rotate(45)">'
        '<rect width="1.8" height="1.8" fill="#fdebd3"/>'
        '<path d="M0,0 L0,1.8" stroke="#e08a2e" stroke-width="0.6"/>'
        "</pattern></defs>",
        f'<rect width="{_f(page_w)}" height="{_f(page_h)}" fill="#ffffff"/>',
        '<g id="title">',
        _text(x_left, base1, layer_text, LAYER_MM, bold=True),
        _text(title_x, base1, shorten(title, TITLE_MM, x_right - title_x), TITLE_MM),
        _text(x_left, base2, subtitle, SUBTITLE_MM, fill=MUTED),
        _text(
            x_right,
            base2,
            f"scale {_scale_text(s)} · diagram {width_mm:.0f} × {height_mm:.0f} mm",
            SUBTITLE_MM,
            anchor="end",
            fill=MUTED,
        ),
        f'<path d="M{_f(x_left)},{_f(rule_y)} H{_f(x_right)}" stroke="#9a9a9a" stroke-width="0.3"/>',
        "</g>",
        '<g id="drawing">',
        f'<rect x="{_f(ox)}" y="{_f(oy)}" width="{_f(s * width_mm)}" height="{_f(s * height_mm)}" '
        'fill="none" stroke="#cccccc" stroke-width="0.25" stroke-dasharray="1 1"/>',
        '<g id="below">',
        *(_piece_path([page(r) for r in (p.outer, *p.holes)], "below") for p in below),
        "</g>",
        '<g id="pieces">',
    ]
    # Supports under flat pieces under bent sheets: a translucent sheet shows what it rests on.
    for kind in ("support", "main", "bent"):
        for p in pieces:
            if p.kind == kind:
                rings = [page(r) for r in (p.outer, *p.holes)]
                out.append(_piece_path(rings, kind, f' class="piece {kind}" data-id="{escape(p.id)}"'))
    # A support's outline again, over the sheet that hides it.
    stroke, width = STYLES["support"][2:4]
    out.extend(
        f'<path d="{"".join(ring_d(page(r)) for r in (p.outer, *p.holes))}" fill="none" '
        f'stroke="{stroke}" stroke-width="{_f(width)}"/>'
        for p in pieces
        if p.role == "support" and not p.bent
    )
    out.append("</g>")
    out.append('<g id="labels">')
    for pid in order:
        if pid in labels:
            out.extend(_label_svg(labels[pid]))
    out.append("</g>")
    out.append("</g>")
    out.extend(_panel_svg(cols, *panel_xy))
    return svg_document(
        width=_f(page_w),
        height=_f(page_h),
        title=f"{title}: layer {layer}",
        metadata=metadata or {},
        body=out,
        root_attrs=' font-family="sans-serif"',
    )
