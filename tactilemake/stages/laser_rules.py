"""Design rules of the laser-cut layered depth diagram, measured on the final cut geometry.

Pure: pieces, placements and numbers in, :class:`~tactilemake.core.drc.Violation` records and
measured figures out. Every place is picture mm (x right, y down), the frame the pieces are
drawn in, so the overlay marks them on the picture; a rule measured on a sheet (the gap between
two cuts) names the sheet and its sheet mm in its message and marks the place on the picture
where the first of the two pieces lies.

The rules (numbers from the recipe):

- ``min-feature``: no part of a piece narrower than ``min_feature_mm``. The piece (with its
  slits as edges) is opened by a disc of that diameter (a negative buffer by half, then a
  positive one); what the opening removes, beyond the tip of a corner, is a part a disc cannot
  reach, and a piece that the negative buffer splits has a neck.
- ``min-piece``: a piece's area and the width of its narrowest enclosing rectangle.
- ``engraving-inside``: every engraved stroke (its full stroke width) and every tag lies inside
  its piece, at least ``margin_mm`` from the piece's edges.
- ``kerf-gap``: two cut paths on a sheet are at least kerf + spacing apart.
- ``tag-dots``: the dots on a tag measure to the braille numbers (base, pitch in a cell, cell
  and line pitch) and lie on the tag.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.artifacts import Nesting, Piece, place
from tactilemake.core.drc import Severity, Violation

#: What the opening trims off a corner is no feature: residue pieces up to this many times a
#: right angle's, (1 - pi / 4) r^2, are corner tips (as the layers stage's trim counts them),
#: and so are larger ones that reach less than r beyond the opened piece.
CORNER_TIP = 1.5


def piece_polygon(piece: Piece, slit_mm: float = 0.02) -> Any:
    """The piece as a shapely polygon (holes cut out), its slits cut as ``slit_mm`` wide gaps."""
    from shapely.geometry import LineString, Polygon

    poly = Polygon(piece.outer, [h for h in piece.holes if len(h) >= 3])
    if not poly.is_valid:
        poly = poly.buffer(0)
    for slit in piece.slits:
        if len(slit) >= 2:
            poly = poly.difference(LineString(slit).buffer(slit_mm / 2, cap_style="flat"))
    return poly


def _parts(geom: Any) -> list[Any]:
    """The polygons of a (multi)polygon or collection, largest first then by position."""
    if geom.is_empty:
        return []
    items = list(getattr(geom, "geoms", [geom]))
    polys = [g for g in items if g.geom_type == "Polygon" and not g.is_empty]
    return sorted(polys, key=lambda g: (-round(g.area, 6), round(g.bounds[0], 6), round(g.bounds[1], 6)))


def _xy(point: Any) -> tuple[float, float]:
    return (round(float(point.x), 3), round(float(point.y), 3))


#: Outlines are saved to 1 micrometre and then turned and moved onto sheets: gaps this much
#: short of the rule are rounding, not a violation.
GAP_TOLERANCE_MM = 0.005


@dataclass(frozen=True)
class Check:
    """One rule's number and how the recipe marks it."""

    limit: float
    severity: Severity


def min_feature(pieces: Sequence[Piece], check: Check) -> list[Violation]:
    """Parts of pieces narrower than ``check.limit`` mm, each at a point inside it."""
    r = check.limit / 2
    tip = CORNER_TIP * (1 - math.pi / 4) * r * r
    out: list[Violation] = []
    for piece in pieces:
        poly = piece_polygon(piece)
        if poly.is_empty:
            continue
        eroded = poly.buffer(-r, join_style="round")
        if eroded.is_empty:
            out.append(
                Violation(
                    "min-feature",
                    check.severity,
                    f"piece {piece.id} is narrower than {check.limit:g} mm everywhere; "
                    f"merge its area into a neighbour or lower min_feature_mm",
                    _xy(poly.representative_point()),
                    value=None,
                    limit=check.limit,
                    where=f"piece {piece.id}",
                )
            )
            continue
        before = len(_parts(poly))
        split = len(_parts(eroded)) > before
        opened = eroded.buffer(r, join_style="round")
        residue = _parts(poly.difference(opened))
        # a corner's tip reaches less than r beyond the opened piece (a right angle 0.41 r):
        # only corners sharper than 60 degrees, spikes and necks reach farther
        features = [g for g in residue if g.area > tip and _far(g, opened) > r]
        for g in features:
            width = _width(g, poly)
            what = "a neck" if split and _joins(g, eroded, r) else "a part"
            out.append(
                Violation(
                    "min-feature",
                    check.severity,
                    f"piece {piece.id} has {what} about {width:.2f} mm wide ({g.area:.2f} mm²), narrower "
                    f"than {check.limit:g} mm; it breaks when handled: widen it in the drawing or "
                    f"lower min_feature_mm",
                    _xy(g.representative_point()),
                    value=round(width, 3),
                    limit=check.limit,
                    where=f"piece {piece.id}",
                )
            )
    return out


def _width(part: Any, poly: Any) -> float:
    """About how wide a residue part is: twice the largest distance from a point of it to the
    piece's edge (the widest disc centred in it), to 0.01 mm."""
    from shapely import maximum_inscribed_circle

    try:
        circle = maximum_inscribed_circle(poly.intersection(part.buffer(1e-6)), tolerance=0.005)
        return 2 * float(circle.length)
    except Exception:  # an empty or degenerate sliver
        return 0.0


def _joins(part: Any, eroded: Any, r: float) -> bool:
    """Whether a residue part reaches two separate parts of the eroded piece (a neck)."""
    return sum(1 for g in _parts(eroded) if g.distance(part) <= 1.01 * r + 1e-3) >= 2


def min_piece(pieces: Sequence[Piece], area: Check, width: Check) -> tuple[list[Violation], dict[str, float]]:
    """Pieces smaller than ``area.limit`` mm² or narrower than ``width.limit`` mm across."""
    out: list[Violation] = []
    smallest, narrowest = math.inf, math.inf
    for piece in pieces:
        poly = piece_polygon(piece)
        if poly.is_empty:
            continue
        rect = poly.minimum_rotated_rectangle
        xs, ys = np.asarray(rect.exterior.coords).T if rect.geom_type == "Polygon" else ([0.0], [0.0])
        sides = np.hypot(np.diff(xs), np.diff(ys))
        across = float(sides.min()) if len(sides) else 0.0
        smallest, narrowest = min(smallest, poly.area), min(narrowest, across)
        at = _xy(poly.representative_point())
        if poly.area < area.limit:
            out.append(
                Violation(
                    "min-piece-area",
                    area.severity,
                    f"piece {piece.id} is {poly.area:.2f} mm², smaller than {area.limit:g} mm²; "
                    f"a piece this small gets lost or glued wrongly: merge its area or raise merge_below_mm2",
                    at,
                    value=round(poly.area, 3),
                    limit=area.limit,
                    where=f"piece {piece.id}",
                )
            )
        if across < width.limit:
            out.append(
                Violation(
                    "min-piece-width",
                    width.severity,
                    f"piece {piece.id} is {across:.2f} mm across, narrower than {width.limit:g} mm",
                    at,
                    value=round(across, 3),
                    limit=width.limit,
                    where=f"piece {piece.id}",
                )
            )
    figures = {"smallest_piece_mm2": smallest, "narrowest_piece_mm": narrowest} if pieces else {}
    return out, figures


def engraving_inside(
    pieces: Sequence[Piece],
    strokes: Mapping[str, Sequence[np.ndarray]],
    stroke_mm: float,
    margin: Check,
    tags: Mapping[str, Sequence[np.ndarray]] | None = None,
) -> tuple[list[Violation], float]:
    """Engraved strokes (``strokes``: piece id -> (n, 2) polylines, drawn ``stroke_mm`` wide) and
    tags (``tags``: piece id -> closed outlines) that come closer than ``margin.limit`` mm to
    their piece's edge or cross it. Also the least clearance found (mm; negative: outside)."""
    from shapely.geometry import LineString, Point, Polygon

    out: list[Violation] = []
    least = math.inf
    by_id = {p.id: p for p in pieces}
    items: list[tuple[str, str, Any]] = []
    for pid in sorted(strokes):
        for line in strokes[pid]:
            pts = np.asarray(line, dtype=float).reshape(-1, 2)
            geom = Point(pts[0]) if len(pts) < 2 else LineString(pts)
            items.append((pid, "engraved stroke", geom.buffer(stroke_mm / 2)))
    for pid in sorted(tags or {}):
        for ring in (tags or {})[pid]:
            items.append((pid, "tag", Polygon(np.asarray(ring, dtype=float))))
    polys: dict[str, Any] = {}
    for pid, what, shape in items:
        if pid not in by_id:
            continue
        poly = polys.setdefault(pid, piece_polygon(by_id[pid]))
        boundary = poly.boundary
        outside = shape.difference(poly)
        if not outside.is_empty and outside.area > 1e-6:
            clearance = -float(_far(outside, poly))
            at = _xy(outside.representative_point())
        else:
            clearance = float(shape.distance(boundary))
            at = _xy(_nearest_on(shape, boundary))
        least = min(least, clearance)
        if clearance < margin.limit:
            how = (
                f"crosses its edge by {-clearance:.2f} mm"
                if clearance < 0
                else f"is {clearance:.2f} mm from its edge"
            )
            out.append(
                Violation(
                    "engraving-inside",
                    margin.severity,
                    f"{'an' if what[0] in 'aeiou' else 'a'} {what} on piece {pid} {how}, "
                    f"closer than {margin.limit:g} mm; "
                    f"move it inside or lower label_mm",
                    at,
                    value=round(clearance, 3),
                    limit=margin.limit,
                    where=f"piece {pid}",
                )
            )
    return out, (least if items else 0.0)


def _far(part: Any, poly: Any, step_mm: float = 0.1) -> float:
    """How far a shape reaches beyond ``poly``: the largest distance from a point of its edge
    (sampled every ``step_mm``) to ``poly``."""
    import shapely

    pts = shapely.get_coordinates(shapely.segmentize(part, step_mm))
    if len(pts) == 0:
        return 0.0
    return float(shapely.distance(shapely.points(pts), poly).max())


def _nearest_on(shape: Any, boundary: Any) -> Any:
    from shapely.ops import nearest_points

    return nearest_points(boundary, shape)[0]


def kerf_gap(
    pieces: Sequence[Piece], nesting: Nesting, spacing_mm: float, check: Check
) -> tuple[list[Violation], float]:
    """Two pieces on a sheet whose outlines come closer than kerf + ``spacing_mm``. Also the
    least gap measured on any sheet (mm)."""
    from shapely import STRtree
    from shapely.geometry import Polygon
    from shapely.ops import nearest_points

    need = nesting.kerf_mm + spacing_mm
    by_id = {p.id: p for p in pieces}
    out: list[Violation] = []
    least = math.inf
    for sheet in nesting.sheets:
        placed = [pl for pl in sheet.placements if pl.id in by_id]
        shapes = [Polygon(place(by_id[pl.id].outer, pl)).buffer(0) for pl in placed]
        tree = STRtree(shapes)
        for i, a in enumerate(shapes):
            for j in sorted(int(k) for k in tree.query(a, predicate="dwithin", distance=need + 1.0)):
                if j <= i:
                    continue
                d = float(a.distance(shapes[j]))
                least = min(least, d)
                if d >= need - GAP_TOLERANCE_MM:
                    continue
                pa, _pb = nearest_points(a, shapes[j])
                # back to the first piece's picture frame: undo its placement
                at = _unplace((float(pa.x), float(pa.y)), placed[i])
                out.append(
                    Violation(
                        "kerf-gap",
                        check.severity,
                        f"pieces {placed[i].id} and {placed[j].id} are {d:.2f} mm apart on sheet "
                        f"{sheet.index + 1} at ({pa.x:.1f}, {pa.y:.1f}) sheet mm, less than kerf "
                        f"{nesting.kerf_mm:g} + spacing {spacing_mm:g} mm; raise the nest's spacing_mm",
                        at,
                        value=round(d, 3),
                        limit=need,
                        where=f"piece {placed[i].id}",
                    )
                )
    return out, (least if math.isfinite(least) else 0.0)


def _unplace(xy: tuple[float, float], placement: Any) -> tuple[float, float]:
    """A sheet point back in piece (picture) coordinates: the inverse of :func:`place`."""
    from tactilemake.core.artifacts import cos_sin

    c, s = cos_sin(placement.rotation_deg)
    x, y = xy[0] - placement.dx_mm, xy[1] - placement.dy_mm
    px, py = c * x + s * y, -s * x + c * y
    if placement.mirrored:
        px = -px
    return (round(px, 3), round(py, 3))


@dataclass(frozen=True)
class TagCell:
    """One braille cell on a tag: its line and place in the line, the centre of its dot 1 place
    (where dot 1 sits, raised or not), and the centres of its raised dots, picture mm."""

    line: int
    column: int
    origin: tuple[float, float]
    dots: np.ndarray  # (k, 2)


@dataclass(frozen=True)
class TagDots:
    """A tag as the rule sees it: its outline, its cells, the dot diameter drawn, picture mm."""

    name: str
    outline: np.ndarray  # (n, 2) closed ring
    cells: tuple[TagCell, ...]
    dot_mm: float


def tag_dots(
    tags: Sequence[TagDots],
    *,
    base: tuple[float, float],
    dot_pitch: tuple[float, float],
    cell_pitch: tuple[float, float],
    line_pitch: tuple[float, float],
    edge_mm: float,
    severity: Severity,
) -> tuple[list[Violation], dict[str, float]]:
    """Braille dots that do not measure to the numbers: a dot base outside ``base`` (lo, hi) mm,
    a dot off its cell's grid of a dot pitch in ``dot_pitch``, cells of a line or lines of a
    block whose pitch lies outside ``cell_pitch`` or ``line_pitch``, and a dot's edge closer
    than ``edge_mm`` to its tag's edge. Also the pitches measured (least and largest)."""
    from shapely.geometry import Point, Polygon

    out: list[Violation] = []
    seen: dict[str, list[float]] = {"dot": [], "cell": [], "line": []}

    def bad(tag: TagDots, at: Sequence[float], message: str, value: float, limit: float) -> None:
        place = (round(float(at[0]), 3), round(float(at[1]), 3))
        out.append(
            Violation(
                "tag-dots",
                severity,
                message,
                place,
                value=round(value, 3),
                limit=limit,
                where=f"tag {tag.name}",
            )
        )

    def within(value: float, span: tuple[float, float]) -> bool:
        return span[0] - 1e-6 <= value <= span[1] + 1e-6

    for tag in tags:
        first = tag.cells[0].origin if tag.cells else tuple(tag.outline[0])
        if not within(tag.dot_mm, base):
            bad(
                tag,
                first,
                f"the dots of tag {tag.name} are {tag.dot_mm:g} mm across, outside "
                f"{base[0]:g}-{base[1]:g} mm",
                tag.dot_mm,
                base[0],
            )
        ring = Polygon(tag.outline)
        for cell in tag.cells:
            for x, y in np.asarray(cell.dots, dtype=float).reshape(-1, 2):
                clear = float(ring.exterior.distance(Point(x, y))) - tag.dot_mm / 2
                if not ring.contains(Point(x, y)) or clear < edge_mm - 1e-6:
                    bad(
                        tag,
                        (x, y),
                        f"a dot of tag {tag.name} is {clear:.2f} mm from the tag's edge, "
                        f"less than {edge_mm:g} mm",
                        clear,
                        edge_mm,
                    )
                # on the cell's grid: 0 or 1 pitch across, 0, 1 or 2 pitches down
                for offset, steps in ((x - cell.origin[0], (1,)), (y - cell.origin[1], (1, 2))):
                    if abs(offset) < 1e-6:
                        continue
                    pitch = min((abs(offset) / n for n in steps), key=lambda v: abs(v - sum(dot_pitch) / 2))
                    seen["dot"].append(pitch)
                    if not within(pitch, dot_pitch):
                        bad(
                            tag,
                            (x, y),
                            f"a dot of tag {tag.name} lies {abs(offset):.2f} mm from its "
                            f"cell's first dot, off a dot pitch of {dot_pitch[0]:g}-{dot_pitch[1]:g} mm",
                            pitch,
                            dot_pitch[0],
                        )
        by_place = {(c.line, c.column): c.origin for c in tag.cells}
        for (line, column), (x, y) in sorted(by_place.items()):
            right = by_place.get((line, column + 1))
            if right is not None:
                seen["cell"].append(right[0] - x)
                if not within(right[0] - x, cell_pitch):
                    bad(
                        tag,
                        (x, y),
                        f"cells of tag {tag.name} are {right[0] - x:.2f} mm apart, outside "
                        f"{cell_pitch[0]:g}-{cell_pitch[1]:g} mm",
                        right[0] - x,
                        cell_pitch[0],
                    )
            down = by_place.get((line + 1, 0))
            if column == 0 and down is not None:
                seen["line"].append(down[1] - y)
                if not within(down[1] - y, line_pitch):
                    bad(
                        tag,
                        (x, y),
                        f"braille lines of tag {tag.name} are {down[1] - y:.2f} mm apart, "
                        f"outside {line_pitch[0]:g}-{line_pitch[1]:g} mm",
                        down[1] - y,
                        line_pitch[0],
                    )
    figures: dict[str, float] = {}
    for name, values in seen.items():
        if values:
            figures[f"tag_{name}_pitch_min_mm"] = min(values)
            figures[f"tag_{name}_pitch_max_mm"] = max(values)
    return out, figures
