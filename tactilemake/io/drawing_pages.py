"""A tactile drawing's swell-paper files: the page, its key page when it has one, and the PDF
holding both (the page first), as every writer of a :class:`~tactilemake.core.drawing.TactileDrawing`
makes them."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from tactilemake.core.drawing import TactileDrawing


@dataclass(frozen=True)
class DrawingPages:
    """The SVG of the page, the SVG of the key page (None when the drawing has none), the PDF."""

    page_svg: str
    key_svg: str | None
    pdf: bytes


def drawing_pages(
    drawing: TactileDrawing,
    *,
    title: str,
    key_title: str,
    metadata: Mapping[str, str],
    author: str,
    subject: str,
) -> DrawingPages:
    """The files of ``drawing``: black shapes at true size, print texts, and the key page
    (``key_shapes``, ``key_texts``) as a second SVG and the PDF's second page."""
    from tactilemake.io.pdf import pages_pdf
    from tactilemake.io.swell import swell_svg

    page = swell_svg(
        page_mm=drawing.page_mm,
        title=title,
        metadata=metadata,
        shapes=drawing.geometries(),
        texts=drawing.texts,
    )
    key = None
    if drawing.key_shapes or drawing.key_texts:
        key = swell_svg(
            page_mm=drawing.page_mm,
            title=key_title,
            metadata=metadata,
            shapes=drawing.key_geometries(),
            texts=drawing.key_texts,
        )
    pdf = pages_pdf([page] if key is None else [page, key], title=title, author=author, subject=subject)
    return DrawingPages(page, key, pdf)
