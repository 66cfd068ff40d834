"""Swell-paper pages of the tactile diagrams: the picture scaled to fit a page, its outlines and
textures as filled shapes at true page size (black swells, so every shape here is raised).

The picture is scaled to fit inside the margins; line widths, texture elements and gaps are
then measured on the page, not on the picture, so they keep the guideline numbers whatever
the scale. Lengths mm, (x, y) with y down.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Paper sizes, portrait (width, height) mm: ISO A4 and A3, and 11 x 11.5 inch braille paper.
PAGES: dict[str, tuple[float, float]] = {
    "a4": (210.0, 297.0),
    "a3": (297.0, 420.0),
    "braille": (279.4, 292.1),
}


@dataclass(frozen=True)
class PageFit:
    """A picture ``width_mm`` x ``height_mm`` placed on a page: page = offset + scale * picture."""

    page_mm: tuple[float, float]  # (width, height) of the page as laid out (landscape if turned)
    scale: float
    offset_mm: tuple[float, float]

    def place(self, xy: np.ndarray) -> np.ndarray:
        """(n, 2) picture mm -> page mm."""
        return np.asarray(xy, dtype=float) * self.scale + np.asarray(self.offset_mm)


def fit_page(width_mm: float, height_mm: float, *, page: str, margin_mm: float) -> PageFit:
    """The largest scale at which the picture fits inside the margins, portrait or landscape
    (whichever gives the larger scale; portrait on a tie), centred on the page."""
    if page not in PAGES:
        raise ValueError(f"unknown page {page!r} (known: {', '.join(PAGES)})")
    if not (width_mm > 0 and height_mm > 0):
        raise ValueError(f"the picture must have a size, got {width_mm!r} x {height_mm!r} mm")
    w, h = PAGES[page]
    best: PageFit | None = None
    for pw, ph in ((w, h), (h, w)):
        aw, ah = pw - 2 * margin_mm, ph - 2 * margin_mm
        if aw <= 0 or ah <= 0:
            raise ValueError(f"margin_mm {margin_mm:g} leaves no room on a {w:g} x {h:g} mm page")
        s = min(aw / width_mm, ah / height_mm)
        fit = PageFit((pw, ph), s, ((pw - s * width_mm) / 2, (ph - s * height_mm) / 2))
        if best is None or s > best.scale + 1e-12:
            best = fit
    assert best is not None
    return best


def outline_shapes(
    lines: Sequence[np.ndarray],
    fit: PageFit,
    *,
    width_mm: float,
    height_mm: float,
    line_mm: float,
    frame: bool,
) -> Any:
    """The raised outline on the page: every border line ``line_mm`` wide, and the frame.

    ``lines`` are polylines in picture mm; the frame runs along the inside of the picture's
    edge, as :func:`tactilemake.stages.tactile_relief.outline_surface` raises it.
    """
    import shapely

    parts = [
        shapely.buffer(shapely.linestrings(fit.place(line)), line_mm / 2, quad_segs=8)
        for line in lines
        if len(line) >= 2
    ]
    if frame:
        x0, y0 = fit.offset_mm
        box = shapely.box(x0, y0, x0 + fit.scale * width_mm, y0 + fit.scale * height_mm)
        parts.append(box.difference(box.buffer(-line_mm, join_style="mitre")))
    return shapely.union_all(parts) if parts else shapely.Polygon()


def outline_page(
    labels: np.ndarray,
    pixel_mm: float,
    *,
    page: str,
    margin_mm: float,
    line_mm: float,
    frame: bool,
    simplify_mm: float,
) -> tuple[PageFit, Any]:
    """The picture of ``labels`` fitted to ``page`` and its raised outline there: the borders
    between areas traced within ``simplify_mm`` (see :func:`outline_shapes`)."""
    from tactilemake.stages.boundaries import border_lines

    height_mm, width_mm = labels.shape[0] * pixel_mm, labels.shape[1] * pixel_mm
    fit = fit_page(width_mm, height_mm, page=page, margin_mm=margin_mm)
    lines = border_lines(labels, pixel_mm, tolerance_mm=simplify_mm)
    shapes = outline_shapes(lines, fit, width_mm=width_mm, height_mm=height_mm, line_mm=line_mm, frame=frame)
    return fit, shapes


def pattern_shapes(
    areas: Mapping[int, Any],
    textures: Sequence[str],
    outline: Any,
    fit: PageFit,
    *,
    gap_mm: float,
    min_width_mm: float,
    keep_out: Any = None,
) -> dict[int, Any]:
    """Label -> the raised texture of that area on the page.

    ``areas`` are the area shapes in picture mm; each is placed on the page and loses what
    lies within ``gap_mm`` of the ``outline`` (page shapes), so the texture keeps that gap to
    the outlines exactly; elements cut thinner than ``min_width_mm`` are dropped. A texture
    runs nowhere in ``keep_out`` either (page shapes: the labels and their clearance).
    """
    import shapely
    from shapely import affinity

    from tactilemake.stages.textures import texture, texture_in

    keep_off = outline.buffer(gap_mm, quad_segs=8)
    if keep_out is not None and not keep_out.is_empty:
        keep_off = shapely.union(keep_off, keep_out)
    out: dict[int, Any] = {}
    for k in sorted(areas):
        placed = affinity.affine_transform(areas[k], [fit.scale, 0, 0, fit.scale, *fit.offset_mm])
        near = shapely.clip_by_rect(keep_off, *placed.buffer(gap_mm).bounds)
        region = placed.difference(near)
        if region.is_empty:
            continue
        shapes = texture_in(texture(textures[k - 1]), region, min_width_mm=min_width_mm)
        if not shapes.is_empty:
            out[k] = shapes
    return out


#: Swatch size on the key page (mm): large enough for a finger to read two cells of any texture.
SWATCH_MM = (40.0, 24.0)


def key_layout(
    entries: Sequence[tuple[str, Sequence[str]]],
    page_mm: tuple[float, float],
    *,
    margin_mm: float,
    line_mm: float,
    gap_mm: float,
    min_width_mm: float,
) -> tuple[list[tuple[str, Any]], list[tuple[float, float, float, str]]]:
    """The key page: one row per texture, a framed swatch of it (``swatch-<texture>`` the frame,
    ``texture:swatch-<texture>`` the texture in it) and the names of its areas.

    ``entries`` are (texture, area names). Returns the raised shapes (id, geometry) and the
    text lines (x, y, size, text), all in page mm; names that do not fit end in "and N more".
    """
    import shapely

    from tactilemake.stages.textures import texture, texture_in

    pw, ph = page_mm
    size = 4.0
    top = margin_mm + 8.0
    sw, sh = SWATCH_MM
    row = min(sh + 6.0, (ph - margin_mm - top) / max(len(entries), 1))
    sh = min(sh, row - 4.0)
    shapes: list[tuple[str, Any]] = []
    texts: list[tuple[float, float, float, str]] = [
        (margin_mm, margin_mm + size, size, "Key: texture and areas")
    ]
    x0 = margin_mm
    text_x = x0 + sw + 6.0
    per_line = max(10, int((pw - margin_mm - text_x) / (0.62 * size * 1.4)))
    lines_per_row = max(1, int((row - 2.0) / (size * 1.6)))
    for i, (name, areas) in enumerate(entries):
        y0 = top + i * row
        box = shapely.box(x0, y0, x0 + sw, y0 + sh)
        frame = box.difference(box.buffer(-line_mm, join_style="mitre"))
        inner = box.buffer(-(line_mm + gap_mm), join_style="mitre")
        shapes.append((f"swatch-{name}", frame))
        shapes.append((f"texture:swatch-{name}", texture_in(texture(name), inner, min_width_mm=min_width_mm)))
        words = [f"{name}:", *[f"{a}," for a in areas[:-1]], *areas[-1:]]
        lines: list[str] = []
        current = ""
        for j, word in enumerate(words):
            if current and len(current) + 1 + len(word) > per_line:
                if len(lines) + 1 == lines_per_row:
                    current += f" and {len(words) - j} more"
                    break
                lines.append(current)
                current = word
            else:
                current = f"{current} {word}" if current else word
        lines.append(current)
        for j, text in enumerate(lines):
            texts.append((text_x, y0 + size + j * size * 1.6, size, text))
    return shapes, texts
