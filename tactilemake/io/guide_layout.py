"""Layout of assembly-guide pages: which page each piece goes on, what its entry says, text
metrics, the gluing-order list in columns (continued on further pages when long), the
drawing's scale and place, and where each piece's id goes. Pure: numbers in, positions out.

Page coordinates are millimetres with y pointing down.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from tactilemake.core.artifacts import Piece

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

LEGEND = {
    "below": "Layer below (already glued)",
    "main": "Flat piece",
    "support": "Support under a bent sheet",
    "bent": "Bent sheet over its supports",
    "raised": "Raised part of a bent sheet",
    "bendline": "Bend line: the sheet rises inside it",
    "slit": "Slit, cut through the sheet",
    "flip": "Flip before gluing (number underneath)",
}
#: A drawing on the first page of a layer is drawn at least this share of the scale it would
#: have alone on the page; a list that would shrink it more continues on the next page.
MIN_DRAW_SHARE = 0.6
#: The same for a sheet map, whose drawing is how a piece on a cut sheet is found.
SHEET_DRAW_SHARE = 0.8


def check_pieces(pieces: Sequence[Piece], name: str) -> None:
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


def check_order(pieces: Sequence[Piece], order: Sequence[str]) -> None:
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


def guide_pages(pieces: Sequence[Piece]) -> dict[str, int]:
    """The layer page each piece is shown and listed on: its own layer's, except a support
    under a bent sheet of a lower layer, which goes with that sheet (it is glued before it)."""
    page = {p.id: p.layer for p in pieces}
    for p in pieces:
        for s in p.supports:
            if s in page:
                page[s] = min(page[s], p.layer)
    return page


#: Two pieces rest on each other when their outlines share at least this much area (mm2), or
#: OVERLAP_SHARE of the smaller; outlines that only touch share none.
OVERLAP_MM2 = 1.0
OVERLAP_SHARE = 0.02


def stack_notes(
    pieces: Sequence[Piece], order: Sequence[str], page: Mapping[str, int], flip: set[str] | frozenset[str]
) -> tuple[dict[str, Note], dict[str, BaseGeometry]]:
    """What rests on what, from the outlines: notes for the list, and the raised part of each
    bent sheet (diagram mm) that rises over supports, its own or those of the sheet it rests on.

    A bent sheet without supports rests on the pieces of the page below it that it overlaps; a
    support rests on the supports glued before it on its page that it overlaps.
    """
    import shapely
    from shapely import STRtree
    from shapely.geometry import Polygon
    from shapely.ops import unary_union

    by_id = {p.id: p for p in pieces}
    polys = {p.id: polygon([p.outer, *p.holes]) for p in pieces}
    ids = list(polys)
    tree = STRtree([polys[i] for i in ids])
    pos = {pid: k for k, pid in enumerate(order)}

    def under(pid: str, keep) -> tuple[str, ...]:
        a = polys[pid]
        found = []
        for j in tree.query(a):
            q = ids[int(j)]
            if q == pid or not keep(by_id[q]):
                continue
            shared = a.intersection(polys[q]).area
            if shared >= max(OVERLAP_MM2, OVERLAP_SHARE * min(a.area, polys[q].area)):
                found.append(q)
        return tuple(sorted(found, key=lambda q: pos.get(q, len(pos))))

    notes: dict[str, Note] = {}
    raised: dict[str, BaseGeometry] = {}
    for pid in sorted(by_id, key=lambda q: pos.get(q, len(pos))):  # lower sheets first
        p = by_id[pid]
        rests_on: tuple[str, ...] = ()
        on: tuple[str, ...] = ()
        if p.bent and not p.supports:
            rests_on = under(pid, lambda q, p=p: q.role == "main" and page[q.id] == page[p.id] - 1)
        if p.role == "support":
            on = under(
                pid,
                lambda q, p=p: (
                    q.role == "support" and page[q.id] == page[p.id] and pos.get(q.id, 0) < pos.get(p.id, 0)
                ),
            )
        if p.bent:
            lift = [polys[s] for s in p.supports if s in polys] or [
                raised[q] for q in rests_on if q in raised
            ]
            if lift:
                part = polys[pid].intersection(unary_union(lift))
                kept = [g for g in shapely.get_parts(part) if isinstance(g, Polygon) and g.area > 0.5]
                if kept:
                    raised[pid] = unary_union(kept)
        if rests_on or on or pid in flip:
            notes[pid] = Note(rests_on, on, pid in flip)
    return notes, raised


def _em(ch: str) -> float:
    """Advance of one character, in em, in DejaVu Sans, among the widest sans-serif fonts, rounded up."""
    if ch in ".,:;!|'ijl ":
        return 0.32
    if ch in "frt()*":
        return 0.44
    if ch in "mwMW":
        return 0.98
    if ch.isupper():
        return 0.75
    if ch.isdigit():
        return 0.64
    return 0.62


def text_width(text: str, size_mm: float, *, bold: bool = False) -> float:
    """Advance width of ``text`` (see :func:`_em`)."""
    em = 0.0
    for ch in text:
        em += _em(ch)
    return em * size_mm * (1.12 if bold else 1.0)


def shorten(text: str, size_mm: float, max_mm: float) -> str:
    """``text``, cut short with an ellipsis if it is wider than ``max_mm`` (in linear time)."""
    if text_width(text, size_mm) <= max_mm:
        return text
    em, keep = 0.0, 0
    for k, ch in enumerate(text, start=1):
        em += _em(ch)
        if (em + _em("…")) * size_mm * 1.0 > max_mm:
            break
        keep = k
    return text[:keep].rstrip() + "…"


# ---------------------------------------------------------------------------------------------------
# The gluing-order list and legend, laid out in columns


@dataclass(frozen=True)
class Row:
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


# Marks after an entry: its id is not in the drawing, or only on a detail page. A no-break
# space ties a mark to the entry's last word, so that it never wraps alone.
STAR = "\u00a0*"
NOTE = "* too small to label in the drawing"
SEE = "\u00a0(see\u00a0{})"
SEE_NOTE = "(see D1): its id is on detail page D1"
#: Entries are wrapped as if they carried the widest mark, so any mark fits the room laid out.
WORST = SEE.format("D99")


def see(detail: str) -> str:
    return SEE.format(detail)


@dataclass(frozen=True)
class Note:
    """What an entry says beyond a piece's id and kind, worked out from the whole stack."""

    rests_on: tuple[str, ...] = ()  # a bent sheet without supports: the pieces right under it
    on: tuple[str, ...] = ()  # a support: the supports glued under it before
    flip: bool = False  # cut mirrored, its number engraved on the face glued down


def _layers(v: float) -> str:
    t = f"{v:.1f}".removesuffix(".0")
    return "0" if t == "-0" else t


def rise_text(lo: float, hi: float) -> str:
    """How high a bent sheet rises above its own layer, from its local height range (layers)."""
    unit = "layer" if _layers(hi) == "1" else "layers"
    if abs(lo) < 0.05 and abs(hi) < 0.05:
        return ""
    if lo < -0.05:
        return f"from {_layers(lo)} to {_layers(hi)} {unit}"
    if lo >= 0.05:
        return f"raised {_layers(lo)} to {_layers(hi)} {unit}"
    return f"rises up to {_layers(hi)} {unit}"


def _ids(ids: Sequence[str]) -> str:
    return ", ".join(ids)


def entry_text(p: Piece, carried_by: Sequence[str], note: Note) -> str:
    """The entry of a piece in the gluing-order list, starting with its id."""
    if p.bent:
        under = p.supports or note.rests_on
        clauses = [f"rests on {_ids(under)}"] if under else []
        clauses += [t] if (t := rise_text(*p.local_range)) else []
        text = f"{p.id} bent: " + "; ".join(clauses) if clauses else f"{p.id} bent"
    elif p.role == "support":
        text = f"{p.id} support"
        if carried_by:
            text += f" under {_ids(carried_by)}"
        if note.on:
            text += f", on {_ids(note.on)}"
    elif carried_by:  # a flat piece of a higher layer that a bent sheet rests on
        text = f"{p.id} under {_ids(carried_by)}"
    else:
        text = p.id
    if note.flip:
        text += "; flip before gluing" if p.bent else " flip before gluing"
    return text


def wrap_entry(text: str, mark: str | None, worst: str = WORST) -> tuple[str, ...]:
    """An entry's lines at most ENTRY_MAX_MM wide; ``mark`` None lays out for the widest mark,
    ``worst`` (a list without detail pages has only stars)."""
    lines: list[str] = []
    for w in (text + worst).split(" "):
        if lines and text_width(f"{lines[-1]} {w}", TEXT_MM) <= ENTRY_MAX_MM - ENTRY_TEXT_X:
            lines[-1] = f"{lines[-1]} {w}"
        else:
            lines.append(w)
    if mark is not None:
        lines[-1] = lines[-1].removesuffix(worst) + mark
    return tuple(line.replace("\u00a0", " ") for line in lines)


def legend_rows(kinds: Sequence[str]) -> list[Row]:
    return [
        Row("legend", 6.0, 10.0 + text_width(LEGEND[k], TEXT_MM), piece_kind=k, lines=(LEGEND[k],))
        for k in kinds
    ]


def heading_row(title: str, notes: Sequence[str], after_legend: bool) -> Row:
    """A list's heading, with a muted line under it for each note."""
    width = max([text_width(title, HEADING_MM, bold=True), *(text_width(n, TEXT_MM) for n in notes)])
    height = (9.0 if after_legend else 6.5) + LINE_MM * len(notes)
    return Row("heading", height, width, lines=(title, *notes))


def heading_notes(marks: Mapping[str, str] | None, *, details: bool = True) -> tuple[str, ...]:
    """The notes that explain the marks in a list (all of them, for the widest layout)."""
    if marks is None:
        return (NOTE, SEE_NOTE) if details else (NOTE,)
    star = STAR.replace("\u00a0", " ")
    return (NOTE,) * (star in marks.values() or STAR in marks.values()) + (SEE_NOTE,) * any(
        "(see" in m for m in marks.values()
    )


def note_row(text: str) -> Row:
    return Row("note", LINE_MM + 1.0, text_width(text, TEXT_MM), lines=(text,))


def panel_rows(
    pieces: Sequence[Piece],
    order: Sequence[str],
    kinds: Sequence[str],
    marks: Mapping[str, str] | None,
    notes: Mapping[str, Note] | None = None,
) -> list[Row]:
    """Legend, heading and one entry per piece.

    ``marks`` (id -> STAR or ``see(detail)``, none for an id in the drawing) None lays out for
    the worst case: the sizes are never smaller than for any marks, so a layout made with None
    fits the final rows.
    """
    rows = legend_rows(kinds)
    # Under the heading, lines explain the marks. The layout has room for them; they go, and
    # the column grows shorter, when every id is in the drawing.
    rows.append(heading_row("Gluing order", heading_notes(marks), bool(rows)))
    by_id = {p.id: p for p in pieces}
    carried_by: dict[str, list[str]] = {pid: [] for pid in order}
    for pid in order:
        for s in by_id[pid].supports:
            if s in carried_by:
                carried_by[s].append(pid)
    notes = notes or {}
    for n, pid in enumerate(order, start=1):
        p = by_id[pid]
        mark = None if marks is None else marks.get(pid, "")
        lines = wrap_entry(entry_text(p, carried_by[pid], notes.get(pid, Note())), mark)
        rows.append(entry_row(p.kind, f"{n}.", pid, lines))
    return rows


def entry_row(piece_kind: str, number: str, pid: str, lines: tuple[str, ...]) -> Row:
    width = ENTRY_TEXT_X + max(text_width(t, TEXT_MM, bold=(i == 0)) for i, t in enumerate(lines))
    return Row("entry", LINE_MM * len(lines), width, piece_kind, number, pid, lines)


def columns(rows: Sequence[Row], max_h: float) -> list[list[Row]]:
    """Rows flowed into columns at most ``max_h`` tall; a heading stays with the row after it."""
    cols: list[list[Row]] = [[]]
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


def columns_width(cols: Sequence[Sequence[Row]]) -> float:
    return sum(max(r.width for r in c) for c in cols) + COLUMN_GAP_MM * (len(cols) - 1)


class Layout(NamedTuple):
    cols: list[list[Row]]
    panel_xy: tuple[float, float]  # top-left corner of the list, page mm
    draw: tuple[float, float, float, float]  # box the drawing may use: x0, y0, x1, y1
    scale: float  # page mm per diagram mm
    origin: tuple[float, float]  # where the diagram's (0, 0) goes on the page


def layout(
    rows: Sequence[Row],
    content: tuple[float, float, float, float],
    width_mm: float,
    height_mm: float,
    *,
    prefer_side: bool,
) -> Layout | None:
    """The list beside or below the drawing, whichever draws the diagram larger.

    Returns the columns, the list's top-left corner, the drawing's box, its scale and its
    top-left corner on the page; None when the list leaves no room to draw.
    """
    x0, y0, x1, y1 = content
    gap = 8.0
    options: list[tuple[bool, list[list[Row]]]] = [(True, columns(rows, y1 - y0))]
    # Below the drawing, the first column holds at least the legend, the heading and one entry.
    first = next((i for i, r in enumerate(rows) if r.kind == "entry"), len(rows) - 1)
    max_h = max(max(r.height for r in rows), sum(r.height for r in rows[: first + 1]))
    while max_h <= 0.75 * (y1 - y0):
        cols = columns(rows, max_h)
        if columns_width(cols) <= x1 - x0:
            options.append((False, cols))
        max_h += 5.0
    options.sort(key=lambda o: o[0] != prefer_side)  # stable: ties go to the preferred side
    best: Layout | None = None
    for side, cols in options:
        # Beside: the list at the right margin. Below: right under the drawing (placed later).
        panel_w = columns_width(cols) if side else 0.0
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
        best = Layout(cols, panel_xy, draw, s, (ox, oy))
    return best


class Pages(NamedTuple):
    first: Layout  # the drawing and the start of the list
    more: list[list[list[Row]]]  # further pages of the list, each a list of columns


def _alone(content: tuple[float, float, float, float], width_mm: float, height_mm: float) -> Layout:
    """The drawing on the whole content box, centred across it, with no list beside it."""
    x0, y0, x1, y1 = content
    s = min((x1 - x0) / width_mm, (y1 - y0) / height_mm)
    return Layout([], (x1, y0), content, s, (x0 + 0.5 * (x1 - x0 - s * width_mm), y0))


def paginate(
    rows: Sequence[Row],
    content: tuple[float, float, float, float],
    width_mm: float,
    height_mm: float,
    *,
    prefer_side: bool,
    continued: Row,
    heading: Row,
    min_share: float = MIN_DRAW_SHARE,
) -> Pages:
    """The drawing with as much of the list as leaves it at least ``min_share`` of its
    scale alone on the page; the rest of the list on further pages, in columns.

    ``continued`` ends the first page's list when entries are left over; ``heading`` starts
    each further page. Never fails: at worst the first page holds the drawing alone.
    """
    x0, y0, x1, y1 = content
    alone = _alone(content, width_mm, height_mm)
    entries = [i for i, r in enumerate(rows) if r.kind == "entry"]
    legend = next((i for i, r in enumerate(rows) if r.kind != "legend"), len(rows))

    def part(k: int) -> list[Row]:
        """The first page's rows with ``k`` entries: with none, the legend alone."""
        if k == len(entries):
            return list(rows)
        return [*(rows[: entries[k - 1] + 1] if k else rows[:legend]), continued]

    def first(k: int) -> Layout | None:
        lay = layout(part(k), content, width_mm, height_mm, prefer_side=prefer_side)
        return lay if lay is not None and lay.scale >= min_share * alone.scale else None

    k, best = len(entries), first(len(entries))
    if best is None:
        lo, hi = -1, len(entries) - 1  # first(lo) fits (-1: the drawing alone); first(hi + 1) does not
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if first(mid) is not None:
                lo = mid
            else:
                hi = mid - 1
        k = lo
        best = first(k) if k >= 0 else alone
    assert best is not None  # first(lo) fits once the search ends
    if k == len(entries):
        rest: list[Row] = []
    elif k > 0:
        rest = [heading, *rows[entries[k - 1] + 1 :]]
    else:
        rest = list(rows[legend:] if k == 0 else rows)
    more: list[list[list[Row]]] = []
    for col in columns(rest, y1 - y0) if rest else []:
        if not more or columns_width([*more[-1], col]) > x1 - x0:
            more.append([])
        more[-1].append(col)
    return Pages(best, more)


# ---------------------------------------------------------------------------------------------------
# Piece labels: inside the piece when the id fits, else beside it on a leader line


def polygon(rings: Sequence[np.ndarray]) -> BaseGeometry:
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


def label_box(cx: float, cy: float, text: str, size: float) -> BaseGeometry:
    from shapely.geometry import box

    half_w = 0.5 * text_width(text, size, bold=True) + 0.5
    half_h = 0.5 * size + 0.45
    return box(cx - half_w, cy - half_h, cx + half_w, cy + half_h)


@dataclass(frozen=True)
class PageLabel:
    pid: str
    x: float
    y: float  # centre of the text box, page mm
    size: float
    anchor: tuple[float, float] | None = None  # start of the leader line, inside the piece


class _Boxes:
    """Axis-aligned boxes placed so far, tested against a new box all at once."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float, float, float]] = []
        self.geoms: list[BaseGeometry] = []
        self._arr = np.zeros((0, 4))

    def add(self, b: BaseGeometry) -> None:
        self.rows.append(b.bounds)
        self.geoms.append(b)
        self._arr = np.asarray(self.rows)

    def near(self, bounds: tuple[float, float, float, float]) -> np.ndarray:
        """Indices of the boxes whose bounds touch ``bounds`` (closed, as shapely's intersects)."""
        a = self._arr
        x0, y0, x1, y1 = bounds
        return np.flatnonzero((a[:, 0] <= x1) & (a[:, 2] >= x0) & (a[:, 1] <= y1) & (a[:, 3] >= y0))

    def hit(self, g: BaseGeometry) -> bool:
        """Whether ``g`` intersects any box: bounds first, shapely only for those near."""
        return any(g.intersects(self.geoms[i]) for i in self.near(g.bounds))


def place_labels(
    polys: dict[str, BaseGeometry],
    order: Sequence[str],
    preferred: dict[str, tuple[float, float] | None],
    covers: dict[str, BaseGeometry],
    area: tuple[float, float, float, float],
) -> dict[str, PageLabel]:
    """Where each id goes; a piece left out has no room in it or anywhere near it.

    Ids go inside their pieces first; only then do the pieces too small for theirs get a label
    outside, on a leader line, in the emptiest spot nearby.
    """
    import shapely
    from shapely.geometry import LineString, Point, box
    from shapely.ops import nearest_points, polylabel, unary_union

    placed = _Boxes()
    labels: dict[str, PageLabel] = {}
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
            spots.insert(0, Point(*preferred[pid]))  # type: ignore[misc]
        fits = (
            (spot, size, b)
            for size in (LABEL_MM, MIN_TEXT_MM)
            for spot in spots
            if geom.contains(b := label_box(spot.x, spot.y, pid, size)) and not placed.hit(b)
        )
        if (fit := next(fits, None)) is not None:
            labels[pid] = PageLabel(pid, fit[0].x, fit[0].y, fit[1])
            placed.add(fit[2])

    layer = unary_union(list(polys.values()))
    bounds = box(*area)
    leaders: list[BaseGeometry] = []
    tree_of_leaders = _Boxes()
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
                b = label_box(cx, cy, pid, LABEL_MM)
                if not bounds.contains(b) or placed.hit(b):
                    continue
                line = LineString([centre, nearest_points(b.exterior, centre)[0]])
                if placed.hit(line) or any(
                    line.intersects(leaders[i]) for i in tree_of_leaders.near(line.bounds)
                ):
                    continue  # a leader that crosses a label or another leader misleads
                # Covering other pieces costs more than a longer leader line.
                # clip_by_rect is far cheaper than a general intersection for a box.
                cost = shapely.clip_by_rect(layer, *b.bounds).area / b.area * 50.0 + r
                if best is None or cost < best[0]:
                    best = (cost, cx, cy, b, line)
        if best is not None:
            labels[pid] = PageLabel(pid, best[1], best[2], LABEL_MM, anchor=(centre.x, centre.y))
            placed.add(best[3])
            leaders.append(best[4])
            tree_of_leaders.add(best[4])
    return labels


# ---------------------------------------------------------------------------------------------------
# Detail pages: a crowded layer drawn larger, in tiles, for the ids the overview had no room for

#: Details are drawn at least DETAIL_ZOOM times the overview's scale, and larger where the
#: missing ids need it to fit inside their pieces, but never larger than MAX_DETAIL_SCALE (page
#: mm per diagram mm); ids that still do not fit go on leader lines or keep their star.
DETAIL_ZOOM = 2.0
MAX_DETAIL_SCALE = 4.0


@dataclass(frozen=True)
class Detail:
    name: str  # "D1", ...
    window: tuple[float, float, float, float]  # diagram mm: x0, y0, x1, y1
    scale: float  # page mm per diagram mm
    origin: tuple[float, float]  # where the window's top-left corner goes on the page
    labels: dict[str, PageLabel]  # ids of the pieces whose centre lies in the window


def detail_tiles(
    polys: Mapping[str, BaseGeometry],
    order: Sequence[str],
    missing: Sequence[str],
    scale: float,
    content: tuple[float, float, float, float],
    preferred: Mapping[str, tuple[float, float] | None],
) -> list[Detail]:
    """Tiles of the diagram (mm) at a larger scale, each a page's ``content`` box, that label
    the ``missing`` ids: the smallest zoom that labels them all, or else the one that labels
    the most. Only tiles holding a missing piece's centre are kept; each names every piece
    whose centre it holds.
    """
    from shapely.affinity import affine_transform
    from shapely.geometry import box
    from shapely.ops import polylabel

    x0, y0, x1, y1 = content
    centre = {}
    for pid in order:
        main = _largest_polygon(polys[pid])
        if main is not None:
            centre[pid] = polylabel(main, tolerance=0.05)
    lost = [pid for pid in missing if pid in centre]
    if not lost:
        return []
    # The grid starts at the pieces' top-left corner, so that its first row and column cut none.
    bx0 = min(polys[pid].bounds[0] for pid in centre) - 1.0
    by0 = min(polys[pid].bounds[1] for pid in centre) - 1.0
    bx1 = max(polys[pid].bounds[2] for pid in centre) + 1.0
    by1 = max(polys[pid].bounds[3] for pid in centre) + 1.0
    lost_set = set(lost)
    # The scale at which each missing id's box (label_box, and 10 % to spare) fits across its
    # piece's widest inscribed circle.
    wanted = max(
        1.1
        * (text_width(pid, MIN_TEXT_MM, bold=True) + 1.0)
        / (2 * max(_inscribed(polys[pid], centre[pid]), 1e-3))
        for pid in lost
    )
    sd = min(max(scale * DETAIL_ZOOM, wanted), max(MAX_DETAIL_SCALE, scale * DETAIL_ZOOM))
    # Tiles step by their core and show a band around it, wide enough that a piece whose centre
    # is in the core is whole in the window.
    big = max(max(g.bounds[2] - g.bounds[0], g.bounds[3] - g.bounds[1]) for g in polys.values())
    band = min(0.5 * big + 1.0, 0.2 * min(x1 - x0, y1 - y0) / sd)
    tw, th = (x1 - x0) / sd - 2 * band, (y1 - y0) / sd - 2 * band
    cols, rows = max(1, math.ceil((bx1 - bx0) / tw)), max(1, math.ceil((by1 - by0) / th))
    cells: dict[tuple[int, int], list[str]] = {}
    for pid, pt in centre.items():
        r, c = math.floor((pt.y - by0) / th), math.floor((pt.x - bx0) / tw)
        if 0 <= r < rows and 0 <= c < cols:
            cells.setdefault((r, c), []).append(pid)
    tiles: list[Detail] = []
    for (r, c), ids in sorted(cells.items()):
        if lost_set.isdisjoint(ids):
            continue
        # Windows end where the pieces end: a detail draws no empty page margin.
        window = (
            max(bx0 + c * tw - band, bx0),
            max(by0 + r * th - band, by0),
            min(bx0 + (c + 1) * tw + band, bx1),
            min(by0 + (r + 1) * th + band, by1),
        )
        frame = box(*window)
        m = [sd, 0.0, 0.0, sd, x0 - window[0] * sd, y0 - window[1] * sd]
        here = {pid: affine_transform(polys[pid].intersection(frame), m) for pid in ids}
        spots = {
            pid: None if (q := preferred.get(pid)) is None else _moved(q, window, sd, x0, y0) for pid in ids
        }
        labels = place_labels(here, ids, spots, {}, content)
        tiles.append(Detail(f"D{len(tiles) + 1}", window, sd, (x0, y0), labels))
    return tiles


def _moved(
    q: tuple[float, float], window: tuple[float, ...], sd: float, x0: float, y0: float
) -> tuple[float, float]:
    return (x0 + (q[0] - window[0]) * sd, y0 + (q[1] - window[1]) * sd)


def _inscribed(geom: BaseGeometry, centre: Point) -> float:
    """Radius of the circle about ``centre`` (a pole of inaccessibility) inside ``geom``."""
    main = _largest_polygon(geom)
    return (
        0.0
        if main is None
        else float(main.exterior.distance(centre))
        if not main.interiors
        else float(main.boundary.distance(centre))
    )
