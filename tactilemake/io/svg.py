"""SVG files for laser cutters: true millimetre scale, red hairline cuts, blue engraving.

Inkscape reads the ``inkscape:groupmode`` layers; LightBurn maps colours to its layers
(red 'cut', blue 'engrave'). Coordinates are written with 3 decimals (1 micrometre).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from xml.sax.saxutils import escape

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
    "dc": "http://purl.org/dc/elements/1.1/",
    "cc": "http://creativecommons.org/ns#",
    "rdf": "http://www.w3.org/1999/02/22-rdf-syntax-ns#",
    "tm": "https://tactilemake.org/ns/1",
}
#: The namespaces of the metadata every SVG carries (see :func:`rdf_metadata`).
METADATA_NAMESPACES = ("dc", "cc", "rdf", "tm")
#: Metadata keys that describe the artwork (Dublin Core); the others describe the build.
WORK_KEYS = ("title", "artist", "year")
_XML_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")


def rdf_metadata(metadata: Mapping[str, str]) -> str:
    """The ``<metadata>`` element, in the form Inkscape writes itself.

    An RDF ``cc:Work`` holds the artwork in Dublin Core: ``title`` as ``dc:title``, ``artist``
    as the ``dc:title`` of a ``cc:Agent`` in ``dc:creator``, ``year`` as ``dc:date``, each left
    out when absent (Inkscape's Document Properties > Metadata shows them). Every other key
    (the build: spec, task, generator, inputs-sha256, ...) is a ``tm:<key>`` property of the
    same work. Inkscape does not build objects inside ``rdf:RDF``, so it does not warn about
    them as it does about an unknown element directly in ``<metadata>``.
    """
    work = [
        '<cc:Work rdf:about="">',
        "<dc:format>image/svg+xml</dc:format>",
        '<dc:type rdf:resource="http://purl.org/dc/dcmitype/StillImage"/>',
    ]
    if metadata.get("title"):
        work.append(f"<dc:title>{escape(metadata['title'])}</dc:title>")
    if metadata.get("year"):
        work.append(f"<dc:date>{escape(metadata['year'])}</dc:date>")
    if metadata.get("artist"):
        work.append(
            f"<dc:creator><cc:Agent><dc:title>{escape(metadata['artist'])}</dc:title></cc:Agent></dc:creator>"
        )
    for key, value in metadata.items():
        if key in WORK_KEYS:
            continue
        if not _XML_NAME.fullmatch(key):
            raise ValueError(f"metadata key {key!r} is not an XML name")
        work.append(f"<tm:{key}>{escape(value)}</tm:{key}>")
    return "\n".join(["<metadata>", "<rdf:RDF>", *work, "</cc:Work>", "</rdf:RDF>", "</metadata>"])


def read_metadata(svg: str | bytes) -> dict[str, str]:
    """The metadata :func:`rdf_metadata` wrote, as the mapping it was given."""
    import xml.etree.ElementTree as ET

    ns = {k: NAMESPACES[k] for k in METADATA_NAMESPACES}
    work = ET.fromstring(svg).find("{http://www.w3.org/2000/svg}metadata/rdf:RDF/cc:Work", ns)
    if work is None:
        return {}
    found = {
        "title": work.findtext("dc:title", None, ns),
        "year": work.findtext("dc:date", None, ns),
        "artist": work.findtext("dc:creator/cc:Agent/dc:title", None, ns),
    }
    prefix = "{" + NAMESPACES["tm"] + "}"
    out = {k: v for k, v in found.items() if v is not None}
    out.update({e.tag.removeprefix(prefix): e.text or "" for e in work if e.tag.startswith(prefix)})
    return out


def svg_document(
    *,
    width: str,
    height: str,
    title: str,
    metadata: Mapping[str, str],
    body: Iterable[str],
    namespaces: Sequence[str] = (),
    root_attrs: str = "",
) -> str:
    """A complete SVG at true millimetre scale: the one skeleton every SVG writer fills.

    ``width`` and ``height`` are the page size in mm, as formatted numbers (the viewBox is
    the same numbers, so user units are mm); ``title`` is the document's ``<title>``;
    ``metadata`` goes into RDF (see :func:`rdf_metadata`); ``body`` holds the elements, one per
    line, in the default namespace and those of ``namespaces``.
    """
    used = dict.fromkeys([*namespaces, *METADATA_NAMESPACES])
    ns = "".join(f' xmlns:{k}="{NAMESPACES[k]}"' for k in used)
    return "\n".join(
        [
            '<?xml version="1.0" encoding="UTF-8"?>',
            f'<svg xmlns="http://www.w3.org/2000/svg"{ns} '
            f'width="{width}mm" height="{height}mm" viewBox="0 0 {width} {height}"{root_attrs}>',
            f"<title>{escape(title)}</title>",
            rdf_metadata(metadata),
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
        namespaces=("inkscape",),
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
