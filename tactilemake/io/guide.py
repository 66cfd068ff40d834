"""Assembly guide for a layered depth diagram: one printable page per layer, as SVG and as PDF.

The workshop glues the cut pieces layer by layer (Reichinger et al. 2011, sec. 4.5). Each page shows
the layer below in grey, this layer's pieces by kind (main, support, bent sheet) with their ids, and
the numbered order to glue them in: supports before the bent sheet that rests on them.
Piece and page coordinates are millimetres with y pointing down, as in the cutting SVGs.
"""

from __future__ import annotations

import heapq
import io
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, NamedTuple
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from tactilemake.io.svg import ring_d

if TYPE_CHECKING:
    from shapely.geometry import Point, Polygon
    from shapely.geometry.base import BaseGeometry

ROLES = ("main", "support")

#: Page margin, mm.
MARGIN_MM = 10.0
#: Text heights on the printed page, mm; nothing is printed smaller than MIN_TEXT_MM.
MIN_TEXT_MM = 3.0
TEXT_MM = 3.2
LABEL_MM = 3.5
SUBTITLE_MM = 3.5
LAYER_MM = 8.0
TITLE_MM = 5.0
HEADING_MM = 4.0
#: Longest line of the gluing-order list before a bent piece's supports wrap, mm.
ENTRY_MAX_MM = 72.0
#: Creation date written into every PDF, so that the same pages give the same bytes.
PDF_DATE = "2000-01-01T00:00:00Z"

INK = "#1a1a1a"
MUTED = "#5c5c5c"
STYLES = {
    # kind: (fill, fill-opacity, stroke, stroke-width mm, dasharray)
    "below": ("#eeeeee", 1.0, "#b0b0b0", 0.25, None),
    "main": ("#cfe2f3", 1.0, "#2f5f8a", 0.35, None),
    "support": ("url(#tm-hatch)", 1.0, "#b35f00", 0.35, None),
    "bent": ("#a8dbb8", 0.6, "#1e7a46", 0.5, "2.4 1.2"),
}
LEGEND = {
    "below": "Layer below (already glued)",
    "main": "Flat piece",
    "support": "Support under a bent sheet",
    "bent": "Bent sheet over its supports",
}


@dataclass(frozen=True, eq=False)
class GuidePiece:
    """One piece as the guide draws it."""

    id: str
    outer: np.ndarray  # (n, 2) float, (x, y) mm
    holes: tuple[np.ndarray, ...] = ()  # each (m, 2) float, (x, y) mm
    role: Literal["main", "support"] = "main"
    bent: bool = False
    supports: tuple[str, ...] = ()  # ids of the pieces that must be glued before this bent piece
    label_xy: tuple[float, float] | None = None  # where to print the id, mm; None: inside the piece

    @property
    def kind(self) -> str:
        return "bent" if self.bent else self.role


def _natural_key(text: str) -> tuple[tuple[int, int, str], ...]:
    """Sort key that puts '2.10' after '2.9'."""
    return tuple((0, int(t), "") if t.isdigit() else (1, 0, t) for t in re.split(r"(\d+)", text) if t)


def _check_pieces(pieces: Sequence[GuidePiece], name: str) -> None:
    seen: set[str] = set()
    for i, p in enumerate(pieces):
        where = f"{name}[{i}] ({p.id!r})"
        if not isinstance(p.id, str) or not p.id:
            raise ValueError(f"{name}[{i}]: id must be a non-empty string, got {p.id!r}")
        if p.id in seen:
            raise ValueError(f"{where}: duplicate id")
        seen.add(p.id)
        if p.role not in ROLES:
            raise ValueError(f"{where}: role must be one of {ROLES}, got {p.role!r}")
        for ring in (p.outer, *p.holes):
            ring = np.asarray(ring)
            if ring.ndim != 2 or ring.shape[1] != 2 or ring.shape[0] < 3:
                raise ValueError(f"{where}: rings must be (n >= 3, 2) arrays, got shape {ring.shape}")
            if not np.isfinite(ring).all():
                raise ValueError(f"{where}: ring has non-finite coordinates")
        if p.supports and not p.bent:
            raise ValueError(f"{where}: only a bent piece has supports, got supports={p.supports}")
        if len(set(p.supports)) != len(p.supports):
            raise ValueError(f"{where}: a support is named twice in supports={p.supports}")
        if p.id in p.supports:
            raise ValueError(f"{where}: a piece cannot support itself, got supports={p.supports}")


def gluing_order(pieces: Sequence[GuidePiece]) -> list[str]:
    """Ids of one layer's pieces in gluing order: supports first, then main pieces, each by id.

    A bent piece always comes after all of its supports (even when a support is itself bent).
    A support that is not among ``pieces`` belongs to an earlier layer, glued already.
    Raises ValueError on supports that depend on each other in a cycle.
    """
    _check_pieces(pieces, "pieces")
    by_id = {p.id: p for p in pieces}
    waiting = {p.id: {s for s in p.supports if s in by_id} for p in pieces}
    carries: dict[str, list[str]] = {p.id: [] for p in pieces}
    for p in pieces:
        for s in waiting[p.id]:
            carries[s].append(p.id)

    def key(pid: str) -> tuple[int, tuple[tuple[int, int, str], ...], str]:
        return (0 if by_id[pid].role == "support" else 1, _natural_key(pid), pid)

    ready = [key(pid) for pid, w in waiting.items() if not w]
    heapq.heapify(ready)
    order: list[str] = []
    while ready:
        pid = heapq.heappop(ready)[2]
        order.append(pid)
        for c in carries[pid]:
            waiting[c].discard(pid)
            if not waiting[c]:
                heapq.heappush(ready, key(c))
    if len(order) != len(pieces):
        stuck = sorted((pid for pid in by_id if pid not in order), key=_natural_key)
        raise ValueError(f"pieces: supports form a cycle among {', '.join(stuck)}")
    return order


def _check_order(pieces: Sequence[GuidePiece], order: Sequence[str]) -> None:
    ids = [p.id for p in pieces]
    missing = [i for i in ids if i not in order]
    extra = [o for o in order if o not in ids]
    if missing or extra or len(order) != len(ids):
        dup = sorted({o for o in order if list(order).count(o) > 1})
        raise ValueError(f"order must list every piece once: missing {missing}, unknown {extra}, twice {dup}")
    pos = {pid: k for k, pid in enumerate(order)}
    for p in pieces:
        for s in p.supports:
            if s in pos and pos[s] > pos[p.id]:
                raise ValueError(f"order: bent piece {p.id!r} comes before its support {s!r}")


# ---------------------------------------------------------------------------------------------------
# Text and SVG helpers


def _f(v: float) -> str:
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _text_width(text: str, size_mm: float, *, bold: bool = False) -> float:
    """Advance width of ``text`` in DejaVu Sans, among the widest sans-serif fonts, rounded up."""
    em = 0.0
    for ch in text:
        if ch in ".,:;!|'ijl ":
            em += 0.32
        elif ch in "frt()*":
            em += 0.44
        elif ch in "mwMW":
            em += 0.98
        elif ch.isupper():
            em += 0.75
        elif ch.isdigit():
            em += 0.64
        else:
            em += 0.62
    return em * size_mm * (1.12 if bold else 1.0)


def _shorten(text: str, size_mm: float, max_mm: float) -> str:
    """``text``, cut short with an ellipsis if it is wider than ``max_mm``."""
    if _text_width(text, size_mm) <= max_mm:
        return text
    while text and _text_width(text + "…", size_mm) > max_mm:
        text = text[:-1]
    return text.rstrip() + "…"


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


# ---------------------------------------------------------------------------------------------------
# The gluing-order list and legend, laid out in columns


@dataclass(frozen=True)
class _Row:
    kind: str  # "legend", "heading" or "entry"
    height: float
    width: float
    piece_kind: str = ""
    number: str = ""
    pid: str = ""
    lines: tuple[str, ...] = ()  # entries: the first line starts with ``pid``, printed bold


LINE_MM = TEXT_MM * 1.5
NUMBER_MM = 7.5  # room for "99." before an entry's swatch
ENTRY_TEXT_X = NUMBER_MM + 5.5


STAR = " *"  # after the entry of a piece whose id is not in the drawing
NOTE = "* too small to label in the drawing"


def _entry_lines(p: GuidePiece, carried_by: list[str], unlabelled: bool) -> tuple[str, ...]:
    if p.bent and p.supports:
        words = [f"{p.id} bent over"] + [f"{s}," for s in p.supports[:-1]] + [p.supports[-1]]
    elif p.bent:
        words = [f"{p.id} bent"]
    elif p.role == "support" and carried_by:
        words = [f"{p.id} support under"] + [f"{c}," for c in carried_by[:-1]] + [carried_by[-1]]
    elif p.role == "support":
        words = [f"{p.id} support"]
    else:
        words = [p.id]
    # Wrapped as if starred, so that an entry takes the same room with or without its star.
    words[-1] += STAR
    lines: list[str] = []
    for w in words:
        if lines and _text_width(f"{lines[-1]} {w}", TEXT_MM) <= ENTRY_MAX_MM - ENTRY_TEXT_X:
            lines[-1] = f"{lines[-1]} {w}"
        else:
            lines.append(w)
    if not unlabelled:
        lines[-1] = lines[-1].removesuffix(STAR)
    return tuple(lines)


def _panel_rows(
    pieces: Sequence[GuidePiece], order: Sequence[str], kinds: Sequence[str], unlabelled: set[str] | None
) -> list[_Row]:
    """Legend, heading and one entry per piece.

    ``unlabelled`` None lays out for the worst case: the sizes are never smaller than for any set
    of ids left out of the drawing, so a layout made with None fits the final rows.
    """
    rows = [
        _Row("legend", 6.0, 10.0 + _text_width(LEGEND[k], TEXT_MM), piece_kind=k, lines=(LEGEND[k],))
        for k in kinds
    ]
    # Under the heading, a line explains the stars. The layout has room for it; it goes, and
    # the column grows shorter, when every id is in the drawing.
    note = NOTE if unlabelled is None or unlabelled else ""
    head_w = max(_text_width("Gluing order", HEADING_MM, bold=True), _text_width(NOTE, TEXT_MM))
    head_h = (9.0 if rows else 6.5) + (LINE_MM if note else 0.0)
    rows.append(_Row("heading", head_h, head_w, lines=(note,)))
    by_id = {p.id: p for p in pieces}
    carried_by: dict[str, list[str]] = {pid: [] for pid in order}
    for pid in order:
        for s in by_id[pid].supports:
            if s in carried_by:
                carried_by[s].append(pid)
    for n, pid in enumerate(order, start=1):
        p = by_id[pid]
        lines = _entry_lines(p, carried_by[pid], unlabelled is not None and pid in unlabelled)
        starred = (*lines[:-1], lines[-1].removesuffix(STAR) + STAR)
        width = ENTRY_TEXT_X + max(_text_width(t, TEXT_MM, bold=(i == 0)) for i, t in enumerate(starred))
        rows.append(_Row("entry", LINE_MM * len(lines), width, p.kind, f"{n}.", pid, lines))
    return rows


def _columns(rows: Sequence[_Row], max_h: float) -> list[list[_Row]]:
    """Rows flowed into columns at most ``max_h`` tall; a heading stays with the row after it."""
    cols: list[list[_Row]] = [[]]
    used = 0.0
    for i, r in enumerate(rows):
        need = r.height + (rows[i + 1].height if r.kind == "heading" and i + 1 < len(rows) else 0.0)
        if cols[-1] and used + need > max_h:
            cols.append([])
            used = 0.0
        cols[-1].append(r)
        used += r.height
    return cols


COLUMN_GAP_MM = 6.0


def _columns_width(cols: Sequence[Sequence[_Row]]) -> float:
    return sum(max(r.width for r in c) for c in cols) + COLUMN_GAP_MM * (len(cols) - 1)


def _panel_svg(cols: Sequence[Sequence[_Row]], x0: float, y0: float) -> list[str]:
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


class _Layout(NamedTuple):
    cols: list[list[_Row]]
    panel_xy: tuple[float, float]  # top-left corner of the list, page mm
    draw: tuple[float, float, float, float]  # box the drawing may use: x0, y0, x1, y1
    scale: float  # page mm per diagram mm
    origin: tuple[float, float]  # where the diagram's (0, 0) goes on the page


def _layout(
    rows: Sequence[_Row],
    content: tuple[float, float, float, float],
    width_mm: float,
    height_mm: float,
    *,
    prefer_side: bool,
) -> _Layout | None:
    """The list beside or below the drawing, whichever draws the diagram larger.

    Returns the columns, the list's top-left corner, the drawing's box, its scale and its
    top-left corner on the page; None when the list leaves no room to draw.
    """
    x0, y0, x1, y1 = content
    gap = 8.0
    options: list[tuple[bool, list[list[_Row]]]] = [(True, _columns(rows, y1 - y0))]
    # Below the drawing, the first column holds at least the legend, the heading and one entry.
    first = next((i for i, r in enumerate(rows) if r.kind == "entry"), len(rows) - 1)
    max_h = max(max(r.height for r in rows), sum(r.height for r in rows[: first + 1]))
    while max_h <= 0.75 * (y1 - y0):
        cols = _columns(rows, max_h)
        if _columns_width(cols) <= x1 - x0:
            options.append((False, cols))
        max_h += 5.0
    options.sort(key=lambda o: o[0] != prefer_side)  # stable: ties go to the preferred side
    best: _Layout | None = None
    for side, cols in options:
        # Beside: the list at the right margin. Below: right under the drawing (placed later).
        panel_w = _columns_width(cols) if side else 0.0
        panel_h = 0.0 if side else max(sum(r.height for r in c) for c in cols)
        draw = (x0, y0, x1 - panel_w - gap * side, y1 - panel_h - gap * (not side))
        dw, dh = draw[2] - draw[0], draw[3] - draw[1]
        if dw < 40 or dh < 40:
            continue
        s = min(dw / width_mm, dh / height_mm)
        if best is not None and s <= best.scale * 1.02:  # only a clearly larger drawing wins
            continue
        ox, oy = draw[0] + 0.5 * (dw - s * width_mm), draw[1]
        panel_xy = (x1 - panel_w, y0) if side else (x0, oy + s * height_mm + gap)
        best = _Layout(cols, panel_xy, draw, s, (ox, oy))
    return best


# ---------------------------------------------------------------------------------------------------
# Piece labels: inside the piece when the id fits, else beside it on a leader line


def _polygon(rings: Sequence[np.ndarray]) -> BaseGeometry:
    import shapely
    from shapely.geometry import Polygon

    poly = Polygon(rings[0], list(rings[1:]))
    return poly if poly.is_valid else shapely.make_valid(poly)


def _largest_polygon(geom: BaseGeometry) -> Polygon | None:
    from shapely.geometry import Polygon

    if isinstance(geom, Polygon):
        return geom if not geom.is_empty else None
    polys = [g for g in getattr(geom, "geoms", ()) if isinstance(g, Polygon) and not g.is_empty]
    if not polys:
        subs = [_largest_polygon(g) for g in getattr(geom, "geoms", ())]
        polys = [p for p in subs if p is not None]
    return max(polys, key=lambda g: g.area) if polys else None


def _label_box(cx: float, cy: float, text: str, size: float) -> BaseGeometry:
    from shapely.geometry import box

    half_w = 0.5 * _text_width(text, size, bold=True) + 0.5
    half_h = 0.5 * size + 0.45
    return box(cx - half_w, cy - half_h, cx + half_w, cy + half_h)


@dataclass(frozen=True)
class _Label:
    pid: str
    x: float
    y: float  # centre of the text box, page mm
    size: float
    anchor: tuple[float, float] | None = None  # start of the leader line, inside the piece


def _place_labels(
    polys: dict[str, BaseGeometry],
    order: Sequence[str],
    preferred: dict[str, tuple[float, float] | None],
    covers: dict[str, BaseGeometry],
    area: tuple[float, float, float, float],
) -> dict[str, _Label]:
    """Where each id goes; a piece left out has no room in it or anywhere near it.

    Ids go inside their pieces first; only then do the pieces too small for theirs get a label
    outside, on a leader line, in the emptiest spot nearby.
    """
    import shapely
    from shapely.geometry import LineString, Point, box
    from shapely.ops import nearest_points, polylabel, unary_union

    placed: list[BaseGeometry] = []
    labels: dict[str, _Label] = {}
    centres: dict[str, Point] = {}
    for pid in order:
        geom = polys[pid]
        main = _largest_polygon(geom)
        if main is None:
            continue
        centres[pid] = polylabel(main, tolerance=0.05)
        spots: list[Point] = [main.centroid, centres[pid], main.representative_point()]
        free = _largest_polygon(geom.difference(covers[pid])) if pid in covers else None
        if free is not None:  # a bent sheet's id goes where no support shows through
            spots = [polylabel(free, tolerance=0.05), free.centroid, *spots]
        if preferred[pid] is not None:
            spots.insert(0, Point(*preferred[pid]))
        fits = (
            (spot, size, b)
            for size in (LABEL_MM, MIN_TEXT_MM)
            for spot in spots
            if geom.contains(b := _label_box(spot.x, spot.y, pid, size))
            and not any(b.intersects(o) for o in placed)
        )
        if (fit := next(fits, None)) is not None:
            labels[pid] = _Label(pid, fit[0].x, fit[0].y, fit[1])
            placed.append(fit[2])

    layer = unary_union(list(polys.values()))
    bounds = box(*area)
    leaders: list[BaseGeometry] = []
    for pid in order:
        if pid in labels or pid not in centres:
            continue
        centre = centres[pid]
        reach = math.sqrt(polys[pid].area / math.pi)
        best: tuple[float, float, float, BaseGeometry, BaseGeometry] | None = None
        for r in (6.0, 10.0, 15.0, 22.0):
            for k in range(16):
                a = math.tau * k / 16
                cx, cy = centre.x + (reach + r) * math.cos(a), centre.y + (reach + r) * math.sin(a)
                b = _label_box(cx, cy, pid, LABEL_MM)
                if not bounds.contains(b) or any(b.intersects(o) for o in placed):
                    continue
                line = LineString([centre, nearest_points(b.exterior, centre)[0]])
                if any(line.intersects(o) for o in placed) or any(line.intersects(o) for o in leaders):
                    continue  # a leader that crosses a label or another leader misleads
                # Covering other pieces costs more than a longer leader line.
                # clip_by_rect is far cheaper than a general intersection for a box.
                cost = shapely.clip_by_rect(layer, *b.bounds).area / b.area * 50.0 + r
                if best is None or cost < best[0]:
                    best = (cost, cx, cy, b, line)
        if best is not None:
            labels[pid] = _Label(pid, best[1], best[2], LABEL_MM, anchor=(centre.x, centre.y))
            placed.append(best[3])
            leaders.append(best[4])
    return labels


def _label_svg(lab: _Label) -> list[str]:
    from shapely.geometry import Point
    from shapely.ops import nearest_points

    b = _label_box(lab.x, lab.y, lab.pid, lab.size)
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
    below: list[GuidePiece],
    pieces: list[GuidePiece],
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
    below : list of GuidePiece
        Pieces of the layer underneath, drawn as grey outlines (empty for layer 0).
    pieces : list of GuidePiece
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
    _check_pieces(below, "below")
    _check_pieces(pieces, "pieces")
    _check_order(pieces, order)
    from shapely.ops import unary_union

    # Title block.
    x_left, x_right = MARGIN_MM, page_w - MARGIN_MM
    base1 = MARGIN_MM + LAYER_MM * 0.8
    base2 = base1 + SUBTITLE_MM * 2.0
    rule_y = base2 + 3.0
    top = rule_y + 6.0
    bottom = page_h - MARGIN_MM
    layer_text = f"Layer {layer}"
    title_x = x_left + _text_width(layer_text, LAYER_MM, bold=True) + 4.0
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
    rows = _panel_rows(pieces, order, kinds, None)
    lay = _layout(rows, (x_left, top, x_right, bottom), width_mm, height_mm, prefer_side=page_w >= page_h)
    if lay is None:
        raise ValueError(
            f"page_mm {page_mm} leaves no room for the drawing beside a list of {len(order)} pieces"
        )
    cols, panel_xy, draw, s, (ox, oy) = lay

    def page(ring: np.ndarray) -> np.ndarray:
        return np.asarray(ring, dtype=float) * s + (ox, oy)  # (n, 2) page mm

    polys = {p.id: _polygon([page(r) for r in (p.outer, *p.holes)]) for p in pieces}
    preferred = {p.id: None if p.label_xy is None else tuple(page(np.array([p.label_xy]))[0]) for p in pieces}
    covers = {
        p.id: unary_union([polys[t] for t in p.supports if t in polys])
        for p in pieces
        if p.bent and p.supports
    }
    labels = _place_labels(polys, order, preferred, covers, draw)
    final = iter(_panel_rows(pieces, order, kinds, {pid for pid in order if pid not in labels}))
    cols = [[next(final) for _ in col] for col in cols]

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:tm="https://tactilemake.org/ns/1" '
        f'width="{_f(page_w)}mm" height="{_f(page_h)}mm" '
        f'viewBox="0 0 {_f(page_w)} {_f(page_h)}" font-family="sans-serif">',
        f"<title>{escape(f'{title}: layer {layer}')}</title>",
        "<metadata><tm:build "
        + " ".join(f"{k}={quoteattr(v)}" for k, v in (metadata or {}).items())
        + "/></metadata>",
        "<defs>"
        '<pattern id="tm-hatch" patternUnits="userSpaceOnUse" width="1.8" height="1.8" '
        'patternTransform="rotate(45)">'
        '<rect width="1.8" height="1.8" fill="#fdebd3"/>'
        '<path d="M0,0 L0,1.8" stroke="#e08a2e" stroke-width="0.6"/>'
        "</pattern></defs>",
        f'<rect width="{_f(page_w)}" height="{_f(page_h)}" fill="#ffffff"/>',
        '<g id="title">',
        _text(x_left, base1, layer_text, LAYER_MM, bold=True),
        _text(title_x, base1, _shorten(title, TITLE_MM, x_right - title_x), TITLE_MM),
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
    out.append("</svg>")
    out.append("")
    return "\n".join(out)


def guide_pdf(pages_svg: list[str], *, title: str = "", subject: str = "") -> bytes:
    """One PDF with a page per SVG, each at the SVG's own size; the same pages give the same bytes.

    Every page is drawn by CairoSVG into one shared cairo PDF surface (so fonts are embedded once)
    rather than merged from single-page PDFs. cairo stamps the current time as /CreationDate unless
    told otherwise, so the date is fixed to PDF_DATE; PDF 1.4 keeps every object in plain view
    (no object streams) for old RIPs and for tests.
    """
    import cairocffi
    from cairosvg.parser import Tree
    from cairosvg.surface import PDFSurface

    if not pages_svg:
        raise ValueError("pages_svg must hold at least one page, got none")
    out = io.BytesIO()
    target = cairocffi.PDFSurface(out, 1, 1)
    target.restrict_to_version(cairocffi.PDF_VERSION_1_4)
    target.set_metadata(cairocffi.PDF_METADATA_CREATE_DATE, PDF_DATE)
    target.set_metadata(cairocffi.PDF_METADATA_CREATOR, "tactilemake")
    if title:
        target.set_metadata(cairocffi.PDF_METADATA_TITLE, title)
    if subject:  # e.g. the spec name and the hash of the inputs
        target.set_metadata(cairocffi.PDF_METADATA_SUBJECT, subject)

    class _PageSurface(PDFSurface):  # type: ignore[misc]
        """CairoSVG surface that draws onto the next page of ``target``."""

        def _create_surface(self, width: float, height: float) -> tuple[object, float, float]:
            target.set_size(width, height)
            return target, width, height

    for svg in pages_svg:
        _PageSurface(Tree(bytestring=svg.encode("utf-8")), None, 96)
        target.show_page()
    target.finish()
    return out.getvalue()
