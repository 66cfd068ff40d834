"""Cutting files for nested sheets: one SVG or one DXF per sheet of material.

Both carry the same paths in the same order, the order of
:func:`tactilemake.stages.cutorder.sheet_paths`. SVG keeps the sheet frame (y down); DXF is
y up, so y is flipped there (``height - y``) and both files show the same, unmirrored sheet.

Every path names its piece. In the SVG, the paths of one piece are a group inside the
``cut`` layer (``id="piece-4.1"``) and one inside the ``engrave`` layer
(``id="piece-4.1-engrave"``), both with ``inkscape:label="4.1"``, so Inkscape's Objects
panel lists pieces by id. In the DXF, each piece's cuts are on layer ``CUT_4.1`` (red) and its
engraving on ``ENGRAVE_4.1`` (blue): LibreCAD's layer list shows and hides single pieces,
ezdxf finds them with ``msp.query('*[layer=="CUT_4.1"]')``, and cutters that map operations
by colour see red and blue as before. Every entity also carries the piece id as XDATA of the
application ``TACTILEMAKE``.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Mapping, Sequence

import numpy as np

from tactilemake.core.artifacts import SheetDrawing

#: DXF layer name prefixes and their AutoCAD colour index (1 red, 5 blue), as lasers expect.
CUT_LAYER, CUT_ACI = "CUT", 1
ENGRAVE_LAYER, ENGRAVE_ACI = "ENGRAVE", 5
#: XDATA application name under which every DXF entity carries its piece id.
XDATA_APP = "TACTILEMAKE"


def _safe(piece_id: str) -> str:
    """A piece id as DXF layer names and XML ids allow: other characters become ``_``."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", piece_id) or "_"


def svg_piece_id(piece_id: str, what: str = "") -> str:
    """SVG ``id`` of a piece's group: ``piece-4.1`` in the cut layer, ``piece-4.1-engrave`` in the other."""
    return f"piece-{_safe(piece_id)}" + (f"-{what}" if what else "")


def dxf_layer(kind: str, piece_id: str) -> str:
    """The DXF layer of a piece's cuts (``kind`` CUT) or engraving (ENGRAVE): ``CUT_4.1``."""
    return f"{kind}_{_safe(piece_id)}"


def _runs(ids: Sequence[str], n: int) -> list[tuple[str, int, int]]:
    """(piece id, start, end) of each run of equal ids; one unnamed run if ``ids`` is empty."""
    if not ids:
        return [("", 0, n)] if n else []
    out: list[tuple[str, int, int]] = []
    for k, pid in enumerate(ids):
        if out and out[-1][0] == pid:
            out[-1] = (pid, out[-1][1], k + 1)
        else:
            out.append((pid, k, k + 1))
    return out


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
    from xml.sax.saxutils import quoteattr

    from tactilemake.io.svg import CUT, ENGRAVE, polyline_d, ring_d, svg_document

    chosen, cuts, strokes = drawing.sheet, drawing.cuts, drawing.engravings
    sheet = chosen.index

    def groups(paths: list[str], ids: Sequence[str], what: str) -> list[str]:
        out = []
        for pid, a, b in _runs(ids, len(paths)):
            body = [f'<path d="{d}"/>' for d in paths[a:b]]
            if not pid:
                out += body
                continue
            out += [f'<g id="{svg_piece_id(pid, what)}" inkscape:label={quoteattr(pid)}>', *body, "</g>"]
        return out

    return svg_document(
        width=_num(chosen.width_mm),
        height=_num(chosen.height_mm),
        title=title or f"sheet {sheet}",
        metadata={
            **(metadata or {}),
            "sheet": str(sheet + 1),  # numbered from 1, as in the file names
            "pieces": str(len(chosen.placements)),
            "utilisation": f"{chosen.utilisation:.4f}",
        },
        namespaces=("inkscape",),
        body=[
            # Engrave first: a piece must not move between its engraving and its cut.
            f'<g id="engrave" inkscape:groupmode="layer" inkscape:label="engrave" fill="none" '
            f'stroke="{ENGRAVE}" stroke-width="{_num(engrave_stroke_mm)}" '
            f'stroke-linecap="round" stroke-linejoin="round">',
            *groups([polyline_d(line) for line in strokes], drawing.engraving_ids, "engrave"),
            "</g>",
            f'<g id="cut" inkscape:groupmode="layer" inkscape:label="cut" fill="none" '
            f'stroke="{CUT}" stroke-width="{_num(cut_stroke_mm)}">',
            *groups(
                [ring_d(line) if closed else polyline_d(line) for line, closed in cuts], drawing.cut_ids, ""
            ),
            "</g>",
        ],
    )


def _num(v: float) -> str:
    """A length with 3 decimals, trailing zeros dropped (as :mod:`tactilemake.io.svg` writes them)."""
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def sheet_dxf(drawing: SheetDrawing, *, metadata: Mapping[str, str] | None = None) -> bytes:
    """DXF (R2010, mm) of one nested sheet; the same input always gives the same bytes.

    Rings are closed LWPOLYLINEs on layer ``CUT_<piece>`` (red), slits open ones there,
    engraving strokes open LWPOLYLINEs on layer ``ENGRAVE_<piece>`` (blue); entities carry the
    layer colour explicitly too, for cutters that ignore layers, and their piece id as XDATA
    (see the module docstring). Points are ``(x, height_mm - y)`` of the sheet frame.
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
            doc.appids.add(XDATA_APP)
            msp = doc.modelspace()
            msp.dxf.extmin = msp.dxf.limmin = (0.0, 0.0, 0.0)
            msp.dxf.extmax = msp.dxf.limmax = (chosen.width_mm, chosen.height_mm, 0.0)
            paths = [
                (line, False, pid, ENGRAVE_LAYER, ENGRAVE_ACI)
                for line, pid in _named(strokes, drawing.engraving_ids)
            ]
            paths += [
                (line, closed, pid, CUT_LAYER, CUT_ACI)
                for (line, closed), pid in _named(cuts, drawing.cut_ids)
            ]
            for line, closed, pid, kind, aci in paths:
                layer = dxf_layer(kind, pid) if pid else kind
                if layer not in doc.layers:
                    doc.layers.add(layer, color=aci)
                e = msp.add_lwpolyline(
                    (line * flip + lift).tolist(),
                    format="xy",
                    close=closed,
                    dxfattribs={"layer": layer, "color": aci},
                )
                if pid:
                    e.set_xdata(XDATA_APP, [(1000, pid)])
            # write() registers a CLASS per entity type in use, in set order, which varies
            # with the string hash seed; registering them sorted first fixes the order.
            for dxftype in sorted(doc.entitydb.dxf_types_in_use()):
                doc.classes.add_class(dxftype)
            stream = io.StringIO()
            doc.write(stream)
        finally:
            ezdxf.options.write_fixed_meta_data_for_testing = old
    return doc.encode(stream.getvalue())


def _named(items: Sequence, ids: Sequence[str]) -> list[tuple]:
    """(item, piece id) pairs; ids "" when the drawing names none."""
    return list(zip(items, ids if ids else [""] * len(items), strict=True))
