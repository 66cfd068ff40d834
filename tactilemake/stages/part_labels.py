"""Part labels on a swell-paper page: each label placed by ``stages.label_place.place_labels``
inside its part as drawn, or as a key with a lead line; the braille as black discs (swell paper
raises the printed disc), print text for the sighted helper just above the braille, and a key
page with each key in braille, then the full label in braille and in print.

Page mm, x right, y down. Shape ids: ``braille:<part>`` (a label's dots), ``key:<part>`` (a key's
dots), ``lead:<part>`` (its lead line); the key page's ``key:<part>`` holds the key and its label.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tactilemake.core.braille import BLANK
from tactilemake.core.labelset import LabelText
from tactilemake.stages.braille_cells import Cells, dot_centres

#: Raster spacing of the placement grid (page mm per pixel).
GRID_MM = 0.2
#: Print text: its cap height, and the free space between it and the braille below it.
PRINT_MM = 2.0
PRINT_GAP_MM = 0.5
#: Width of a lead line from a key to its part (a raised line: at least 0.5 mm).
LEAD_MM = 0.75


@dataclass(frozen=True)
class PageLabels:
    """What the labels add to a page and its key page."""

    shapes: list[tuple[str, Any]]  # (id, shapely geometry) on the page
    texts: list[tuple[float, float, float, str]]  # print on the page: (x, y baseline, size, text)
    key_shapes: list[tuple[str, Any]]
    key_texts: list[tuple[float, float, float, str]]
    inline: list[str] = field(default_factory=list)  # parts labelled in place
    keyed: list[str] = field(default_factory=list)  # parts given a key (drawn or on the key page only)
    unplaced: list[str] = field(default_factory=list)  # keys that found no place on the page
    blocks: list[Any] = field(default_factory=list)  # the placed blocks and lead lines (shapely)


def rasterise(geometries: Sequence[Any], shape: tuple[int, int], mm_per_px: float) -> np.ndarray:
    """(H, W) bool: pixels whose centre lies in any of ``geometries`` (page mm), or that a
    boundary passes through (a line is never lost however thin)."""
    import shapely
    from PIL import Image, ImageDraw

    h, w = shape
    image = Image.new("1", (w, h), 0)
    draw = ImageDraw.Draw(image)
    for g in geometries:
        if g is None or g.is_empty:
            continue
        polys = sorted(
            (p for p in shapely.get_parts(g).tolist() if p.geom_type == "Polygon" and not p.is_empty),
            key=lambda p: -p.area,
        )
        for poly in polys:
            layer = Image.new("1", (w, h), 0)
            ld = ImageDraw.Draw(layer)
            ld.polygon(_pixels(poly.exterior, mm_per_px), fill=1, outline=1)
            for hole in poly.interiors:
                ld.polygon(_pixels(hole, mm_per_px), fill=0, outline=1)
            image.paste(1, mask=layer)
    del draw
    return np.asarray(image, dtype=bool)


def text_box(text: tuple[float, float, float, str]) -> Any:
    """The box a print text (x, y baseline, cap height, text) covers on the page, about: the
    writers set it in DejaVu Sans at 1.4 x the cap height, 0.6 em a character."""
    import shapely

    x, y, size, t = text
    return shapely.box(x, y - size * 1.4, x + 0.6 * 1.4 * size * len(t), y + 0.3 * size)


def _pixels(ring: Any, mm_per_px: float) -> list[tuple[float, float]]:
    xy = np.asarray(ring.coords) / mm_per_px - 0.5  # PIL's integer coordinates are pixel centres
    return [(float(x), float(y)) for x, y in xy]


def _discs(lines: Sequence[str], at_mm: tuple[float, float], cells: Cells) -> Any:
    import shapely

    centres = dot_centres(list(lines), at_mm[0], at_mm[1], cells)
    if not len(centres):
        return shapely.MultiPolygon()
    return shapely.multipolygons(shapely.buffer(shapely.points(centres), cells.dot_base_mm / 2, quad_segs=8))


def label_page(
    page_mm: tuple[float, float],
    regions: Sequence[tuple[str, Any]],
    drawn: Sequence[Any],
    labels: Sequence[LabelText],
    *,
    braille: bool,
    show_print: bool,
    margin_mm: float,
    clearance_mm: float = 3.0,
    cells: Cells | None = None,
    max_cells: int = 20,
) -> PageLabels:
    """Place the labels of the parts in ``regions`` on a page.

    Parameters
    ----------
    page_mm : (width, height) of the page
    regions : (part name, shapely geometry in page mm): what is seen of each part; a part whose
        name no label has gets none
    drawn : every raised shape already on the page (outlines, textures): labels keep
        ``clearance_mm`` from them, and from each other
    labels : the labels (``core.labelset.LabelText``)
    braille, show_print : draw the braille dots; write the print text (for a sighted helper)
    margin_mm : nothing is placed nearer the page's edge than this
    cells : braille dimensions (dot base, pitches)
    max_cells : the widest line of braille tried before wrapping further

    Returns
    -------
    PageLabels; the print text of a label sits just above its braille block, inside its clearance.
    """
    import shapely

    from tactilemake.core.braille import ueb_grade1
    from tactilemake.stages.label_place import place_labels

    cells = cells or Cells()

    if margin_mm < 0 or clearance_mm < 0:
        raise ValueError(f"margin_mm and clearance_mm must not be negative, got {margin_mm}, {clearance_mm}")
    w, h = page_mm
    shape = (int(np.ceil(h / GRID_MM)), int(np.ceil(w / GRID_MM)))
    wanted = {lb.name for lb in labels if lb.braille}
    grid = np.zeros(shape, dtype=np.int32)
    names: dict[int, str] = {}
    for k, (name, geometry) in enumerate(regions, start=1):
        if name not in wanted or geometry is None or geometry.is_empty:
            continue
        grid[rasterise([geometry], shape, GRID_MM)] = k
        names[k] = name
    blocked = rasterise(list(drawn), shape, GRID_MM)
    edge = max(margin_mm - clearance_mm, 0.0)
    frame = (edge, edge, w - edge, h - edge)
    # The grid is GRID_MM coarse: a pixel more of clearance keeps the true distance above it.
    placed = place_labels(
        grid, names, list(labels), GRID_MM, blocked, cells=cells, clearance_mm=clearance_mm + GRID_MM,
        max_cells=max_cells, frame_mm=frame,
    )  # fmt: skip
    out = PageLabels([], [], [], [])
    pieces = shapely.get_parts(shapely.union_all(list(drawn))) if drawn else np.array([])
    for p in placed:
        (out.inline if p.inline else out.keyed).append(p.name)
        lead = shapely.LineString(p.lead_mm).buffer(LEAD_MM / 2, quad_segs=4) if p.lead_mm else None
        if lead is not None and len(pieces):
            # A lead line passing close by a line it does not cross would read as touching it.
            d = shapely.distance(pieces, lead)
            if bool(((d > 0) & (d < clearance_mm)).any()):
                out.unplaced.append(p.name)
                continue
        if not p.drawn:
            out.unplaced.append(p.name)
            continue
        if braille:
            out.shapes.append(
                (f"{'braille' if p.inline else 'key'}:{p.name}", _discs(p.braille, p.at_mm, cells))
            )
        x, y = p.at_mm
        out.blocks.append(shapely.box(x, y, x + p.size_mm[0], y + p.size_mm[1]))
        if p.lead_mm:
            out.blocks.append(shapely.LineString(p.lead_mm))
            out.shapes.append(
                (f"lead:{p.name}", shapely.LineString(p.lead_mm).buffer(LEAD_MM / 2, quad_segs=4))
            )
        if show_print:
            out.texts.append((p.at_mm[0], p.at_mm[1] - PRINT_GAP_MM, PRINT_MM, p.text if p.inline else p.key))
    # The key page: each key in braille, a blank cell, the label's own braille; its print below.
    y = margin_mm
    for p in placed:
        if p.inline:
            continue
        lines = [ueb_grade1(p.key) + BLANK + (p.full[0] if p.full else "")]
        lines += [BLANK * 2 + line for line in p.full[1:]]
        if braille:
            out.key_shapes.append((f"key:{p.name}", _discs(lines, (margin_mm, y), cells)))
            y += cells.size(lines)[1] + PRINT_GAP_MM
        if show_print:
            y += PRINT_MM * 1.4
            out.key_texts.append((margin_mm, round(y, 3), PRINT_MM * 1.5, f"{p.key}: {p.text}"))
        y += cells.line_pitch_mm - cells.size([BLANK])[1] + clearance_mm
    return out
