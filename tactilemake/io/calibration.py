"""Legends of calibration sheets: what is where, as a true-scale SVG and as a PNG picture.

A legend is boxes (an id such as ``b3`` and its (xmin, ymin, xmax, ymax) in mm, y down from the
sheet's far or top edge) and headings (x, y, text), over the sheet's outline.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from xml.sax.saxutils import escape

import numpy as np

from tactilemake.io.svg import _num, svg_document

Box = tuple[str, tuple[float, float, float, float]]


def legend_svg(
    *,
    size_mm: tuple[float, float],
    title: str,
    metadata: Mapping[str, str],
    boxes: Sequence[Box],
    headings: Sequence[tuple[float, float, str]],
) -> str:
    """The sheet's outline, each sample's box outlined and named, and each row's heading."""
    w, h = size_mm
    body = [
        '<rect width="100%" height="100%" fill="#ffffff"/>',
        f'<rect id="sheet" x="0" y="0" width="{_num(w)}" height="{_num(h)}" fill="none" '
        'stroke="#000000" stroke-width="0.3"/>',
        '<g id="samples" fill="none" stroke="#0055aa" stroke-width="0.15">',
    ]
    for ident, (x0, y0, x1, y1) in boxes:
        body.append(
            f'<rect id="{escape(ident)}" x="{_num(x0)}" y="{_num(y0)}" '
            f'width="{_num(x1 - x0)}" height="{_num(y1 - y0)}"/>'
        )
    body.append("</g>")
    body.append('<g fill="#000000" font-family="DejaVu Sans, Arial, sans-serif" font-size="2.2">')
    for ident, (x0, y0, _x1, _y1) in boxes:
        body.append(f'<text x="{_num(x0)}" y="{_num(y0 - 0.4)}">{escape(ident)}</text>')
    for x, y, text in headings:
        body.append(f'<text x="{_num(x)}" y="{_num(y)}" font-size="2.6">{escape(text)}</text>')
    body.append("</g>")
    return svg_document(width=_num(w), height=_num(h), title=title, metadata=metadata, body=body)


def legend_picture(shade: np.ndarray, pixel_mm: float, boxes: Sequence[Box]) -> np.ndarray:
    """(H, W) uint8: a shaded picture of the sheet (``shade`` in [0, 1], ``pixel_mm`` a pixel)
    with each sample's box drawn black and its id written above it."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(np.clip(np.asarray(shade) * 255.0 + 0.5, 0, 255).astype(np.uint8))
    draw = ImageDraw.Draw(image)
    for ident, (x0, y0, x1, y1) in boxes:
        box = [round(v / pixel_mm) for v in (x0, y0, x1, y1)]
        draw.rectangle(box, outline=0, width=1)
        draw.text((box[0], max(box[1] - 11, 0)), ident, fill=0)
    return np.asarray(image)
