"""SVG files for laser cutters: true millimetre scale, red hairline cuts, blue engraving.

Inkscape reads the ``inkscape:groupmode`` layers; LightBurn maps colours to its layers
(red 'cut', blue 'engrave'). Coordinates are written with 3 decimals (1 micrometre).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from xml.sax.saxutils import escape, quoteattr

import numpy as np

CUT = "#ff0000"
ENGRAVE = "#0000ff"


def _num(v: float) -> str:
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def ring_d(ring: np.ndarray) -> str:
    """Closed path data for an (n, 2) ring in mm."""
    pts = " ".join(f"{_num(x)},{_num(y)}" for x, y in ring)
    return f"M{pts}Z"


def polyline_d(points: Sequence[tuple[float, float]] | np.ndarray) -> str:
    return "M" + " ".join(f"{_num(x)},{_num(y)}" for x, y in points)


NAMESPACES = {
    "inkscape": "http://www.inkscape.org/namespaces/inkscape",
    "tm": "https://tactilemake.org/ns/1",
}


def svg_document(
    *,
    width: str,
    height: str,
    title: str,
    metadata: Mapping[str, str],
    body: Iterable[str],
    namespaces: Sequence[str] = ("tm",),
    root_attrs: str = "",
) -> str:
    """A complete SVG at true millimetre scale: the one skeleton every SVG writer fills.

    ``width`` and ``height`` are the page size in mm, as formatted numbers (the viewBox is
    the same numbers, so user units are mm); ``metadata`` goes into a ``tm:build`` element;
    ``body`` holds the elements, one per line.
    """
    ns = "".join(f' xmlns:{k}="{NAMESPACES[k]}"' for k in namespaces)
    meta = " ".join(f"{k}={quoteattr(v)}" for k, v in metadata.items())
    return "\n".join(
        [
            '<?xml version="1.0" encoding="UTF-8"?>',
            f'<svg xmlns="http://www.w3.org/2000/svg"{ns} '
            f'width="{width}mm" height="{height}mm" viewBox="0 0 {width} {height}"{root_attrs}>',
            f"<title>{escape(title)}</title>",
            f"<metadata><tm:build {meta}/></metadata>",
            *body,
            "</svg>",
            "",
        ]
    )


def laser_document(
    *,
    width_mm: float,
    height_mm: float,
    title: str,
    metadata: Mapping[str, str],
    cuts: Iterable[str],
    engravings: Iterable[str],
    cut_stroke_mm: float,
    engrave_stroke_mm: float,
) -> str:
    """An SVG for the laser: ``cuts`` and ``engravings`` are path data strings, in cutting order."""
    return svg_document(
        width=_num(width_mm),
        height=_num(height_mm),
        title=title,
        metadata=metadata,
        namespaces=("inkscape", "tm"),
        body=[
            # Engrave first: a piece must not move between its engraving and its cut.
            f'<g id="engrave" inkscape:groupmode="layer" inkscape:label="engrave" fill="none" '
            f'stroke="{ENGRAVE}" stroke-width="{_num(engrave_stroke_mm)}" '
            f'stroke-linecap="round" stroke-linejoin="round">',
            *(f'<path d="{d}"/>' for d in engravings),
            "</g>",
            f'<g id="cut" inkscape:groupmode="layer" inkscape:label="cut" fill="none" '
            f'stroke="{CUT}" stroke-width="{_num(cut_stroke_mm)}">',
            *(f'<path d="{d}"/>' for d in cuts),
            "</g>",
        ],
    )
