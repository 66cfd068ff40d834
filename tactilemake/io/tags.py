"""Braille tags and the key plate as files: an SVG for the laser (red hairline cuts round each
plate, the plate's face minus the dots filled in the engrave colour, so rastering it leaves the
dots raised) and, through tactilemake.io.mesh, STL/3MF of the printed plates."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from xml.sax.saxutils import quoteattr

import numpy as np

from tactilemake.io.svg import CUT, ENGRAVE, ring_d, svg_document


def _num(v: float) -> str:
    s = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def tags_svg(
    plates: Sequence[tuple[str, np.ndarray, Sequence[np.ndarray]]],
    *,
    width_mm: float,
    height_mm: float,
    title: str,
    metadata: Mapping[str, str],
    cut_stroke_mm: float = 0.01,
) -> str:
    """``plates``: (name, outline ring, rings of the engrave region: its outer ring then the dot
    holes), mm on the sheet. Each plate's engraving (one path, even-odd fill) comes before its cut."""
    engrave, cut = [], []
    for name, ring, region in plates:
        d = " ".join(ring_d(r) for r in region)
        engrave.append(f'<path id={quoteattr("tag-" + name + "-engrave")} d="{d}"/>')
        cut.append(f'<path id={quoteattr("tag-" + name)} d="{ring_d(ring)}"/>')
    return svg_document(
        width=_num(width_mm),
        height=_num(height_mm),
        title=title,
        metadata=metadata,
        namespaces=("inkscape",),
        body=[
            f'<g id="engrave" inkscape:groupmode="layer" inkscape:label="engrave" fill="{ENGRAVE}" '
            f'fill-rule="evenodd" stroke="none">',
            *engrave,
            "</g>",
            f'<g id="cut" inkscape:groupmode="layer" inkscape:label="cut" fill="none" '
            f'stroke="{CUT}" stroke-width="{_num(cut_stroke_mm)}">',
            *cut,
            "</g>",
        ],
    )
