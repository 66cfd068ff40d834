"""Cutting files for nested sheets: one SVG or one DXF per sheet of material.

Both carry the same paths in the same order, the order of
:func:`tactilemake.stages.cutorder.sheet_paths`. SVG keeps the sheet frame (y down); DXF is
y up, so y is flipped there (``height - y``) and both files show the same, unmirrored sheet.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping

import numpy as np

from tactilemake.core.artifacts import SheetDrawing

#: DXF layer names and their AutoCAD colour index (1 red, 5 blue), as lasers expect.
CUT_LAYER, CUT_ACI = "CUT", 1
ENGRAVE_LAYER, ENGRAVE_ACI = "ENGRAVE", 5
# ezdxf's switch for fixed header dates and GUIDs is process-wide; writers take turns.
_EZDXF_FIXED = threading.Lock()


def sheet_svg(
    drawing: SheetDrawing,
    *,
    title: str = "",
    metadata: Mapping[str, str] | None = None,
    cut_stroke_mm: float = 0.01,
    engrave_stroke_mm: float = 0.2,
) -> str:
    """SVG of one nested sheet at true mm scale: red hairline cuts, blue engraving.

    Parameters
    ----------
    drawing : SheetDrawing
        The sheet's paths in cutting order (see :func:`tactilemake.stages.cutorder.sheet_paths`).
    title : str, optional
        Document title; ``"sheet <n>"`` when empty.
    metadata : mapping of str to str, optional
        The artwork and the build (see :func:`tactilemake.io.svg.rdf_metadata`).
    cut_stroke_mm, engrave_stroke_mm : float, optional
        Stroke widths.

    Returns
    -------
    str
        The SVG document.
    """
    from tactilemake.io.svg import laser_document, polyline_d, ring_d

    chosen, cuts, strokes = drawing.sheet, drawing.cuts, drawing.engravings
    sheet = chosen.index
    return laser_document(
        width_mm=chosen.width_mm,
        height_mm=chosen.height_mm,
        title=title or f"sheet {sheet}",
        metadata={
            **(metadata or {}),
            "sheet": str(sheet + 1),  # numbered from 1, as in the file names
            "pieces": str(len(chosen.placements)),
            "utilisation": f"{chosen.utilisation:.4f}",
        },
        cuts=[ring_d(line) if closed else polyline_d(line) for line, closed in cuts],
        engravings=[polyline_d(line) for line in strokes],
        cut_stroke_mm=cut_stroke_mm,
        engrave_stroke_mm=engrave_stroke_mm,
    )


def sheet_dxf(drawing: SheetDrawing, *, metadata: Mapping[str, str] | None = None) -> bytes:
    """DXF (R2010, mm) of one nested sheet; the same input always gives the same bytes.

    Rings are closed LWPOLYLINEs on layer ``CUT`` (red), slits open ones there, engraving
    strokes open LWPOLYLINEs on layer ``ENGRAVE`` (blue); entities carry the layer colour explicitly too,
    for cutters that ignore layers. Points are ``(x, height_mm - y)`` of the sheet frame.
    Header dates are fixed to 2000-01-01 and GUIDs to ezdxf's constant one.

    Parameters
    ----------
    drawing : SheetDrawing
        As for :func:`sheet_svg`.
    metadata : mapping of str to str, optional
        Written as custom drawing properties ($CUSTOMPROPERTYTAG / $CUSTOMPROPERTY in the
        header; ezdxf: ``doc.header.custom_vars``; AutoCAD: DWGPROPS, Custom), in their order:
        ``title``, ``artist`` and ``year`` of the artwork, then the build's keys. A line break
        in a value becomes a space (a DXF value is one line).

    Returns
    -------
    bytes
        The DXF file (ASCII, UTF-8).
    """
    import io

    import ezdxf
    from ezdxf import units

    chosen, cuts, strokes = drawing.sheet, drawing.cuts, drawing.engravings
    flip = np.array([1.0, -1.0])
    lift = np.array([0.0, chosen.height_mm])
    with _EZDXF_FIXED:
        old = ezdxf.options.write_fixed_meta_data_for_testing
        # ezdxf stamps the creation time, a random GUID and its own timestamp at new() and
        # again at write(); this switch makes all of them constants.
        ezdxf.options.write_fixed_meta_data_for_testing = True
        try:
            doc = ezdxf.new("R2010", setup=False)
            doc.units = units.MM
            doc.header["$INSUNITS"] = units.MM
            doc.header["$MEASUREMENT"] = 1  # metric
            for key, value in (metadata or {}).items():  # the artwork, then the build
                doc.header.custom_vars.append(key, " ".join(value.splitlines()))
            doc.layers.add(CUT_LAYER, color=CUT_ACI)
            doc.layers.add(ENGRAVE_LAYER, color=ENGRAVE_ACI)
            msp = doc.modelspace()
            msp.dxf.extmin = msp.dxf.limmin = (0.0, 0.0, 0.0)
            msp.dxf.extmax = msp.dxf.limmax = (chosen.width_mm, chosen.height_mm, 0.0)
            for line in strokes:
                msp.add_lwpolyline(
                    (line * flip + lift).tolist(),
                    format="xy",
                    dxfattribs={"layer": ENGRAVE_LAYER, "color": ENGRAVE_ACI},
                )
            for line, closed in cuts:
                msp.add_lwpolyline(
                    (line * flip + lift).tolist(),
                    format="xy",
                    close=closed,
                    dxfattribs={"layer": CUT_LAYER, "color": CUT_ACI},
                )
            # write() registers a CLASS per entity type in use, in set order, which varies
            # with the string hash seed; registering them sorted first fixes the order.
            for dxftype in sorted(doc.entitydb.dxf_types_in_use()):
                doc.classes.add_class(dxftype)
            stream = io.StringIO()
            doc.write(stream)
        finally:
            ezdxf.options.write_fixed_meta_data_for_testing = old
    return doc.encode(stream.getvalue())
