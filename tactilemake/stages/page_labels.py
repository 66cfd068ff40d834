"""Labels on a swell-paper page of a painting: the areas as a grid in page mm for the placement
(``stages.label_place``), the raised outlines as the grid's blocked cells, and what the placed
labels draw: braille dots as black discs, lead lines, print text, and the key page's entries.

Page mm, (x, y) with y down. A grid cell (row, col) covers x in origin_x + [col, col + 1] *
grid_mm, y likewise; its centre stands for it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from tactilemake.stages.braille_cells import Cells, dot_centres
from tactilemake.stages.swell_page import PageFit


def page_regions(
    labels: np.ndarray, pixel_mm: float, fit: PageFit, grid_mm: float
) -> tuple[np.ndarray, tuple[float, float]]:
    """The area map resampled onto a grid of ``grid_mm`` over the picture as it sits on the page:
    (H, W) area labels (the area under each cell's centre) and the grid's top-left in page mm."""
    rows, cols = labels.shape
    w_mm, h_mm = cols * pixel_mm * fit.scale, rows * pixel_mm * fit.scale
    height, width = max(1, math.ceil(h_mm / grid_mm - 1e-9)), max(1, math.ceil(w_mm / grid_mm - 1e-9))
    step = grid_mm / (fit.scale * pixel_mm)  # picture pixels per grid cell
    r = np.minimum(((np.arange(height) + 0.5) * step).astype(np.int64), rows - 1)
    c = np.minimum(((np.arange(width) + 0.5) * step).astype(np.int64), cols - 1)
    return np.ascontiguousarray(labels[np.ix_(r, c)]), (float(fit.offset_mm[0]), float(fit.offset_mm[1]))


def raster_shapes(
    geometry: Any, shape: tuple[int, int], origin_mm: tuple[float, float], grid_mm: float
) -> np.ndarray:
    """(H, W) bool, True on every cell that ``geometry`` (shapely polygons, page mm) reaches:
    the shapes are grown by one cell before they are filled, so no covered cell is missed."""
    import shapely
    from PIL import Image, ImageDraw

    height, width = shape
    grown = shapely.buffer(geometry, grid_mm, quad_segs=4) if not geometry.is_empty else geometry
    parts = [p for p in shapely.get_parts(grown).tolist() if p.geom_type == "Polygon" and not p.is_empty]
    parts.sort(key=lambda p: -shapely.area(shapely.Polygon(p.exterior)))  # outer shapes before nested ones
    image = Image.new("L", (width, height), 0)
    draw = ImageDraw.Draw(image)
    x0, y0 = origin_mm

    def cells(ring: Any) -> list[tuple[float, float]]:
        xy = shapely.get_coordinates(ring)
        return [((x - x0) / grid_mm - 0.5, (y - y0) / grid_mm - 0.5) for x, y in xy]

    for poly in parts:
        draw.polygon(cells(poly.exterior), fill=1)
        for hole in poly.interiors:
            draw.polygon(cells(hole), fill=0)
    return np.asarray(image, dtype=np.uint8) > 0


def _at(placed: Any, origin_mm: tuple[float, float]) -> tuple[float, float]:
    return (origin_mm[0] + placed.at_mm[0], origin_mm[1] + placed.at_mm[1])


def dots_shape(lines: Sequence[str], x_mm: float, y_mm: float, cells: Cells) -> Any:
    """The raised dots of braille ``lines`` placed at top-left (x_mm, y_mm): discs of the dot base."""
    import shapely

    centres = dot_centres(list(lines), x_mm, y_mm, cells)
    if len(centres) == 0:
        return shapely.Polygon()
    return shapely.union_all(shapely.buffer(shapely.points(centres), cells.dot_base_mm / 2, quad_segs=16))


def label_marks(
    placed: Sequence[Any], origin_mm: tuple[float, float], *, cells: Cells, lead_mm: float, braille: bool
) -> list[tuple[str, Any]]:
    """The raised marks of the placed labels on the page: ``braille:<area>`` (a label's own dots)
    or ``key:<area>`` (its key's dots) when ``braille``, and ``lead:<area>``, a line ``lead_mm``
    wide from the key to a point inside its area."""
    import shapely

    out: list[tuple[str, Any]] = []
    for p in placed:
        if not p.braille:  # a key that found no place on the page: on the key page only
            continue
        if braille:
            out.append(
                (
                    f"{'braille' if p.inline else 'key'}:{p.name}",
                    dots_shape(p.braille, *_at(p, origin_mm), cells),
                )
            )
        if p.lead_mm:
            line = shapely.linestrings(np.asarray(p.lead_mm, dtype=float) + np.asarray(origin_mm))
            out.append((f"lead:{p.name}", shapely.buffer(line, lead_mm / 2, quad_segs=8)))
    return out


def keep_out(
    placed: Sequence[Any],
    origin_mm: tuple[float, float],
    *,
    clearance_mm: float,
    lead_mm: float,
    gap_mm: float,
) -> Any:
    """Where nothing else may be raised: each label's block grown by ``clearance_mm``, each lead
    line grown by ``gap_mm`` beyond its edge (page mm)."""
    import shapely

    parts = []
    for p in placed:
        if not p.braille:
            continue
        x, y = _at(p, origin_mm)
        w, h = p.size_mm
        parts.append(shapely.box(x, y, x + w, y + h).buffer(clearance_mm, quad_segs=8))
        if p.lead_mm:
            line = shapely.linestrings(np.asarray(p.lead_mm, dtype=float) + np.asarray(origin_mm))
            parts.append(shapely.buffer(line, lead_mm / 2 + gap_mm, quad_segs=8))
    return shapely.union_all(parts) if parts else shapely.Polygon()


def label_texts(
    placed: Sequence[Any], origin_mm: tuple[float, float], *, text_mm: float, braille: bool
) -> list[tuple[float, float, float, str]]:
    """Print for the sighted helper, (x, y, size, text) baselines: just under a label's braille
    block, in the free paper around it (or in the block's place when no braille is shown), its
    text, or for a key the key letter."""
    out = []
    for p in placed:
        if not p.braille:
            continue
        x, y = _at(p, origin_mm)
        below = p.size_mm[1] + 0.5 if braille else 0.0
        out.append((x, y + below + text_mm, text_mm, p.text if p.inline else p.key))
    return out


def key_entries(
    keyed: Sequence[Any],
    page_mm: tuple[float, float],
    *,
    top_mm: float,
    margin_mm: float,
    cells: Cells,
    text_mm: float,
    braille: bool,
    printed: bool,
) -> tuple[list[tuple[str, Any]], list[tuple[float, float, float, str]], list[str]]:
    """The key page's label entries from ``top_mm`` down, in columns: each key in braille, then
    the full label in braille beside it, and under them ``key: text`` in print.

    Returns the raised shapes (``key:<area>`` and ``braille:<area>``), the texts, and the names
    of the labels that found no room on the page."""
    shapes: list[tuple[str, Any]] = []
    texts: list[tuple[float, float, float, str]] = []
    left: list[str] = []
    pw, ph = page_mm
    bottom = ph - margin_mm
    x, y = margin_mm, top_mm
    column_mm = 0.0
    for p in keyed:
        kw, kh = cells.size(list(p.braille)) if braille else (0.0, 0.0)
        fw, fh = cells.size(list(p.full)) if braille else (0.0, 0.0)
        gap = 2 * cells.cell_pitch_mm if braille else 0.0
        caption = f"{p.key}: {p.text}"
        text_w = 0.62 * text_mm * 1.4 * len(caption) if printed else 0.0
        width = max(kw + gap + fw, text_w)
        height = max(kh, fh) + ((1.0 if braille else 0.0) + text_mm + 1.0 if printed else 0.0)
        if y + height > bottom and y > top_mm:  # the next column
            x, y = x + column_mm + cells.line_pitch_mm, top_mm
            column_mm = 0.0
        if y + height > bottom or x + width > pw - margin_mm:
            left.append(p.name)
            continue
        if braille:
            shapes.append((f"key:{p.name}", dots_shape(p.braille, x, y, cells)))
            shapes.append((f"braille:{p.name}", dots_shape(p.full, x + kw + gap, y, cells)))
        if printed:
            below = max(kh, fh) + 1.0 if braille else 0.0
            texts.append((x, y + below + text_mm, text_mm, caption))
        column_mm = max(column_mm, width)
        y += height + cells.line_pitch_mm
    return shapes, texts, left


def content_bottom(
    shapes: Sequence[tuple[str, Any]], texts: Sequence[tuple[float, float, float, str]]
) -> float:
    """The lowest y of the raised shapes and of the text baselines (0 when there are none)."""
    ys = [float(g.bounds[3]) for _, g in shapes if not g.is_empty] + [y for _, y, _, _ in texts]
    return max(ys, default=0.0)
