"""Swell-paper SVG pages: filled black shapes at true millimetre scale (black swells in the fuser,
white stays flat), and plain text for the sighted helper (a key page's area names)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any
from xml.sax.saxutils import escape

from tactilemake.io.svg import _num, svg_document


def shape_d(geometry: Any) -> str:
    """Path data of a shapely (Multi)Polygon or collection: each ring closed, holes by even-odd."""
    import shapely

    parts = []
    for poly in shapely.get_parts(geometry).tolist():
        if poly.geom_type == "MultiPolygon" or poly.geom_type == "GeometryCollection":
            parts.append(shape_d(poly))
            continue
        if poly.geom_type != "Polygon" or poly.is_empty:
            continue
        for ring in (poly.exterior, *poly.interiors):
            xy = shapely.get_coordinates(ring)[:-1]
            if len(xy) >= 3:
                parts.append("M" + " ".join(f"{_num(x)},{_num(y)}" for x, y in xy) + "Z")
    return "".join(parts)


def swell_svg(
    *,
    page_mm: tuple[float, float],
    title: str,
    metadata: Mapping[str, str],
    shapes: Iterable[tuple[str, Any]],
    texts: Sequence[tuple[float, float, float, str]] = (),
) -> str:
    """One page: ``shapes`` are (id, shapely geometry in page mm) filled black; ``texts`` are
    (x, y, size, text), the baseline's left end at (x, y), cap height about ``size`` mm."""
    body = [
        '<rect width="100%" height="100%" fill="#ffffff"/>',
        '<g fill="#000000" fill-rule="evenodd" stroke="none">',
    ]
    for ident, geometry in shapes:
        d = shape_d(geometry)
        if d:
            body.append(f'<path id="{escape(ident)}" d="{d}"/>')
    body.append("</g>")
    if texts:
        body.append('<g fill="#000000" font-family="DejaVu Sans, Arial, sans-serif">')
        for x, y, size, text in texts:
            body.append(
                f'<text x="{_num(x)}" y="{_num(y)}" font-size="{_num(size * 1.4)}">{escape(text)}</text>'
            )
        body.append("</g>")
    return svg_document(
        width=_num(page_mm[0]), height=_num(page_mm[1]), title=title, metadata=metadata, body=body
    )
