"""The words of an exhibit's description: what it shows, what lies where, front to back, and
how to explore it by hand, as Markdown that a screen reader reads well (headings and lists,
no tables) and that an audio guide can speak.

Pure text from numbers: area centroids and layers for the kinds made of areas, part boxes
for the kinds made of a 3D object's parts. Positions are said as the visitor sees the
exhibit: picture fractions (0, 0) at the top left, x right, y down; an object seen from its
front (its -y side), x to the visitor's right, z up.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

#: What each standard kind is and how to explore it by hand; a kind not listed gets a general line.
KIND_TEXT: dict[str, str] = {
    "layered-depth-diagram": (
        "A layered depth diagram: the picture's areas are cut from sheets of one thickness and glued "
        "on top of each other, so an area stands one layer higher for each step nearer to the viewer. "
        "Lay both hands flat on it first to find the frame and the highest layers, then follow each "
        "edge with a fingertip: every step up is a step nearer."
    ),
    "textured-relief": (
        "A relief of the picture for milling or casting: each area rises as near as it is to the viewer, "
        "and a fine texture follows the painting's light and dark. Sweep the palms over it for the large "
        "forms, then read the texture with the fingertips."
    ),
    "cnc-relief": (
        "Milling programs that carve the picture as a relief from a solid block: the nearer an area, "
        "the higher it stands. On the carved block, sweep the palms over it for the large forms, then "
        "follow the steps between areas with a fingertip."
    ),
    "flat-layered-bas-relief": (
        "A bas-relief of flat planes: upright surfaces stand out at their own depth, floors and table tops "
        "ramp up towards the viewer, side walls ramp towards the middle. Feel the tilt of each plane "
        "with a flat hand, then the steps between planes with a fingertip."
    ),
    "tactile-outline": (
        "A raised-line drawing of the picture's areas, as a printed relief and a swell-paper page. "
        "Follow each raised line with one fingertip while the other hand keeps a place on the frame."
    ),
    "texturised-pattern": (
        "Raised outlines with a different texture inside each area, so that touching areas never feel "
        "alike, as a printed relief and swell-paper pages with a key. Trace an outline, then rub the "
        "texture inside it and look it up on the key page."
    ),
    "segmentation": (
        "The automatic segmentation of the painting into areas, a working file to check before choosing "
        "an output: it is meant to be seen, not touched."
    ),
    "bas-relief": (
        "A low relief of the object seen from one side, its depth pressed flat, over a flat base. Find "
        "the outline with both hands first, then the highest and nearest parts with the fingertips."
    ),
    "tactile-line-drawing": (
        "A tactile line drawing for swell paper: each part drawn from the side that shows it best, with "
        "raised outlines and lines across it that show its shape in section, the parts apart by a small gap. "
        "Follow an outline round a part, then the section lines across it."
    ),
    "bana-views": (
        "Front and side views of the object on one swell-paper page, each part filled with its own "
        "standard texture and outlined. Explore one view at a time; the same texture in both views is "
        "the same part."
    ),
}

#: Where the picture's thirds are, top row first.
_ROWS = ("upper", "middle", "lower")
_COLS = ("left", "centre", "right")


def spoken_name(name: str, labels: Mapping[str, str]) -> str:
    """The words for an area or part: its label when the spec gives one, else its name with spaces."""
    text = labels.get(name)
    return text if text else name.replace("_", " ")


def place_words(x: float, y: float) -> str:
    """A picture position in words, from fractions of its width and height (0..1, y down):
    the picture in thirds, ``"upper left"``, ``"upper centre"``, ``"centre left"``, ``"centre"``..."""
    col = _COLS[min(2, max(0, int(x * 3)))]
    row = _ROWS[min(2, max(0, int(y * 3)))]
    if row == "middle":
        return "centre" if col == "centre" else f"centre {col}"
    return f"{row} {col}"


def area_centroids(labels: np.ndarray) -> dict[int, tuple[float, float]]:
    """Centroid of every label of an (H, W) label image, as (x, y) fractions of its width and
    height (pixel centres, y down). Label 0 is no area and is left out."""
    rows, cols = labels.shape
    flat = labels.ravel().astype(np.int64)
    count = np.bincount(flat)
    r, c = np.divmod(np.arange(flat.size, dtype=np.int64), cols)
    sum_r = np.bincount(flat, weights=r + 0.5, minlength=count.size)
    sum_c = np.bincount(flat, weights=c + 0.5, minlength=count.size)
    return {
        k: (float(sum_c[k] / count[k] / cols), float(sum_r[k] / count[k] / rows))
        for k in range(1, count.size)
        if count[k]
    }


@dataclass(frozen=True)
class AreaWords:
    """One named area as the description speaks of it."""

    name: str  # the spec's name
    at: tuple[float, float]  # centroid, fractions of the picture (x right, y down)
    area_mm2: float
    bend: bool = False


@dataclass(frozen=True)
class PartBox:
    """One part of a 3D object: its bounding box in mm, object coordinates (front is -y, z up)."""

    name: str
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]


def _cm(mm: float) -> str:
    text = f"{mm / 10:.1f}"
    return text[:-2] if text.endswith(".0") else text


def _join(words: Sequence[str]) -> str:
    if len(words) <= 2:
        return " and ".join(words)
    return ", ".join(words[:-1]) + " and " + words[-1]


def _heading(title: str, artist: str | None, year: int | str | None, kind: str) -> list[str]:
    lines = [f"# {title}", ""]
    said = [f"- Artist: {artist}." if artist else "", f"- Year: {year}." if year is not None else ""]
    if any(said):
        lines += [s for s in said if s] + [""]
    lines += ["## What this is", "", KIND_TEXT.get(kind, f"A tactile exhibit of the kind {kind}."), ""]
    return lines


def _label_lines(names: Sequence[str], labels: Mapping[str, str], what: str) -> list[str]:
    lines = ["## Labels", ""]
    given = [n for n in names if labels.get(n)]
    if given:
        lines += ["The labels the spec gives, as they read on the exhibit:", ""]
        lines += [f"- {labels[n]}" for n in given]
    else:
        lines += [f"The spec gives no labels; the {what} are named as above."]
    return [*lines, ""]


def describe_areas(
    *,
    title: str,
    artist: str | None,
    year: int | str | None,
    kind: str,
    width_mm: float,
    height_mm: float,
    areas: Sequence[AreaWords],
    heights: Mapping[str, int | float] | None = None,
    labels: Mapping[str, str] | None = None,
    unnamed: int = 0,
) -> str:
    """The description of an exhibit made of a picture's named areas.

    Parameters
    ----------
    width_mm, height_mm : float
        The picture's size.
    areas : sequence of AreaWords
        The named areas, with centroids as picture fractions.
    heights : mapping, optional
        Layer of each flat area (higher is nearer); bend areas (``AreaWords.bend``) slope between
        their neighbours and are listed apart. None: the kind has no depth.
    labels : mapping, optional
        Area name -> label text; an area without one is called by its name, ``_`` as spaces.
    unnamed : int
        How many areas have no name (said as a count).

    Returns
    -------
    str
        Markdown, ending in a newline.
    """
    labels = labels or {}
    lines = _heading(title, artist, year, kind)
    lines += [
        "## What lies where",
        "",
        f"The picture is {_cm(width_mm)} cm wide and {_cm(height_mm)} cm high. "
        "Going from the top left to the bottom right, as seen by the viewer:",
        "",
    ]
    by_place: dict[str, list[AreaWords]] = {}
    for a in areas:
        by_place.setdefault(place_words(*a.at), []).append(a)
    order = [place_words((c + 0.5) / 3, (r + 0.5) / 3) for r in range(3) for c in range(3)]
    for place in order:
        here = sorted(by_place.get(place, []), key=lambda a: (-a.area_mm2, a.name))
        if here:
            lines.append(f"- {place.capitalize()}: {_join([spoken_name(a.name, labels) for a in here])}.")
    if unnamed:
        lines.append(f"- {unnamed} smaller unnamed {'area' if unnamed == 1 else 'areas'} besides.")
    lines.append("")
    if heights is not None:
        lines += _front_to_back(areas, heights, labels)
    return "\n".join(lines + _label_lines([a.name for a in areas], labels, "areas")).rstrip("\n") + "\n"


def _front_to_back(
    areas: Sequence[AreaWords], heights: Mapping[str, int | float], labels: Mapping[str, str]
) -> list[str]:
    flat = [a for a in areas if not a.bend and a.name in heights]
    levels = sorted({heights[a.name] for a in flat}, reverse=True)
    if not levels:
        return []
    lines = ["## Front to back", "", "The nearest areas stand highest. From the front to the back:", ""]
    for i, level in enumerate(levels):
        here = sorted((a for a in flat if heights[a.name] == level), key=lambda a: (-a.area_mm2, a.name))
        where = "in front" if i == 0 else "at the back" if i == len(levels) - 1 else "then"
        shown = f"{level:g}"
        step = f"layer {shown}" if float(level).is_integer() else f"height {shown} layers"
        lines.append(
            f"{i + 1}. {where.capitalize()} ({step}): {_join([spoken_name(a.name, labels) for a in here])}."
        )
    bends = sorted((a for a in areas if a.bend), key=lambda a: (-a.area_mm2, a.name))
    if bends:
        lines += [
            "",
            f"Sloping between their neighbours: {_join([spoken_name(a.name, labels) for a in bends])}.",
        ]
    return [*lines, ""]


def _third(value: float, lo: float, hi: float, words: tuple[str, str, str]) -> str:
    t = 0.5 if hi - lo <= 0 else (value - lo) / (hi - lo)
    return words[min(2, max(0, int(t * 3)))]


def describe_parts(
    *,
    title: str,
    artist: str | None,
    year: int | str | None,
    kind: str,
    parts: Sequence[PartBox],
    labels: Mapping[str, str] | None = None,
) -> str:
    """The description of an exhibit made of a 3D object's parts, seen from its front.

    Parameters
    ----------
    parts : sequence of PartBox
        Each part's bounding box, mm, object coordinates: front is -y, x to the viewer's right, z up.
    labels : mapping, optional
        Part name -> label text; a part without one is called by its name, ``_`` as spaces.

    Returns
    -------
    str
        Markdown, ending in a newline.
    """
    labels = labels or {}
    lines = _heading(title, artist, year, kind)
    if not parts:
        return "\n".join(lines).rstrip("\n") + "\n"
    lo = np.min([p.lo for p in parts], axis=0)
    hi = np.max([p.hi for p in parts], axis=0)
    size = hi - lo
    lines += [
        "## The object",
        "",
        f"The object is {_cm(size[0])} cm wide, {_cm(size[1])} cm deep and {_cm(size[2])} cm high, "
        f"in {len(parts)} {'part' if len(parts) == 1 else 'parts'}. Seen from the front, "
        "left and right as the viewer sees them:",
        "",
    ]
    for p in sorted(parts, key=lambda p: (-float(np.prod(np.subtract(p.hi, p.lo))), p.name)):
        c = [(a + b) / 2 for a, b in zip(p.lo, p.hi, strict=True)]
        side = _third(c[0], lo[0], hi[0], ("left", "middle", "right"))
        depth = _third(c[1], lo[1], hi[1], ("front", "middle", "back"))
        level = _third(c[2], lo[2], hi[2], ("bottom", "middle", "top"))
        said = [f"at the {level}", f"at the {depth}", f"on the {side}"]
        where = ", ".join(w for w in said if not w.endswith("middle")) or "in the middle"
        w, d, h = (_cm(b - a) for a, b in zip(p.lo, p.hi, strict=True))
        lines.append(
            f"- {spoken_name(p.name, labels).capitalize()}: {where}; {w} cm wide, {d} cm deep, {h} cm high."
        )
    lines += ["", "## Front to back", "", "The parts nearest the front first:", ""]
    for i, p in enumerate(sorted(parts, key=lambda p: (p.lo[1] + p.hi[1], p.name))):
        lines.append(f"{i + 1}. {spoken_name(p.name, labels).capitalize()}.")
    lines.append("")
    return "\n".join(lines + _label_lines([p.name for p in parts], labels, "parts")).rstrip("\n") + "\n"


def speech_text(markdown: str) -> str:
    """The description as plain sentences for a speech synthesiser: marks of headings and list
    items dropped, a heading and a list item each ending a sentence."""
    out = []
    for line in markdown.splitlines():
        text = line.strip()
        if not text:
            continue
        text = text.lstrip("#").strip()
        if text.startswith("- "):
            text = text[2:]
        head, dot, rest = text.partition(". ")
        if dot and head.isdigit():
            text = rest
        if text and text[-1] not in ".:!?":
            text += "."
        out.append(text)
    return "\n".join(out) + "\n"
