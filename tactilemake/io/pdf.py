"""PDF from SVG pages: one document, a page per SVG at its own size, the same pages the same bytes."""

from __future__ import annotations

import io

#: Creation date written into every PDF, so that the same pages give the same bytes.
PDF_DATE = "2000-01-01T00:00:00Z"


def pages_pdf(pages_svg: list[str], *, title: str = "", author: str = "", subject: str = "") -> bytes:
    """One PDF with a page per SVG, each at the SVG's own size; the same pages give the same bytes.

    Every page is drawn by CairoSVG into one shared cairo PDF surface (so fonts are embedded once)
    rather than merged from single-page PDFs. cairo stamps the current time as /CreationDate unless
    told otherwise, so the date is fixed to PDF_DATE; PDF 1.4 keeps every object in plain view
    (no object streams) for old RIPs and for tests. ``title``, ``author`` (the artist) and
    ``subject`` go into the document information dictionary when given; Creator is tactilemake.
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
    if author:
        target.set_metadata(cairocffi.PDF_METADATA_AUTHOR, author)
    if subject:  # e.g. the artwork, the spec name and the hash of the inputs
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
