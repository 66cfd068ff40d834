"""A single-stroke engraving font for piece numbers: a laser traces each stroke once.

Glyphs are polylines on a grid 4 units wide and 6 high (y up, baseline 0).
"""

from __future__ import annotations

_G: dict[str, list[list[tuple[float, float]]]] = {
    "0": [[(0, 1), (0, 5), (1, 6), (3, 6), (4, 5), (4, 1), (3, 0), (1, 0), (0, 1)]],
    "1": [[(1, 5), (2, 6), (2, 0)], [(1, 0), (3, 0)]],
    "2": [[(0, 5), (1, 6), (3, 6), (4, 5), (4, 4), (0, 0), (4, 0)]],
    "3": [
        [(0, 5), (1, 6), (3, 6), (4, 5), (4, 4), (3, 3), (4, 2), (4, 1), (3, 0), (1, 0), (0, 1)],
        [(1.5, 3), (3, 3)],
    ],
    "4": [[(3, 0), (3, 6), (0, 2), (4, 2)]],
    "5": [[(4, 6), (0, 6), (0, 3.5), (3, 3.5), (4, 2.5), (4, 1), (3, 0), (1, 0), (0, 1)]],
    "6": [[(4, 5), (3, 6), (1, 6), (0, 5), (0, 1), (1, 0), (3, 0), (4, 1), (4, 2.5), (3, 3.5), (0, 3.5)]],
    "7": [[(0, 6), (4, 6), (1.5, 0)]],
    "8": [
        [
            (1, 3),
            (0, 4),
            (0, 5),
            (1, 6),
            (3, 6),
            (4, 5),
            (4, 4),
            (3, 3),
            (1, 3),
            (0, 2),
            (0, 1),
            (1, 0),
            (3, 0),
            (4, 1),
            (4, 2),
            (3, 3),
        ]
    ],
    "9": [[(0, 1), (1, 0), (3, 0), (4, 1), (4, 5), (3, 6), (1, 6), (0, 5), (0, 3.5), (1, 2.5), (4, 2.5)]],
    ".": [[(1.7, 0), (2.3, 0), (2.3, 0.6), (1.7, 0.6), (1.7, 0)]],
    "-": [[(0.5, 3), (3.5, 3)]],
    "L": [[(0, 6), (0, 0), (4, 0)]],
    "s": [
        [
            (3.5, 3.5),
            (2.5, 4),
            (1, 4),
            (0.3, 3.4),
            (0.5, 2.6),
            (3.5, 1.4),
            (3.7, 0.6),
            (3, 0),
            (1.5, 0),
            (0.5, 0.5),
        ]
    ],
}
ADVANCE = 5.5  # grid units from one glyph's origin to the next
GRID_HEIGHT = 6.0


def text_width(text: str, height: float) -> float:
    """Width of ``text`` at cap height ``height``."""
    return (len(text) * ADVANCE - (ADVANCE - 4)) * height / GRID_HEIGHT if text else 0.0


def text_strokes(text: str, centre: tuple[float, float], height: float) -> list[list[tuple[float, float]]]:
    """Polylines (x, y) in y-down mm coordinates drawing ``text`` centred on ``centre``."""
    k = height / GRID_HEIGHT
    x0 = centre[0] - text_width(text, height) / 2
    y0 = centre[1] + height / 2  # baseline, y down
    strokes = []
    for i, ch in enumerate(text):
        if ch not in _G:
            raise ValueError(f"the engraving font has no glyph for {ch!r}")
        for line in _G[ch]:
            strokes.append([(x0 + (i * ADVANCE + gx) * k, y0 - gy * k) for gx, gy in line])
    return strokes


def label_strokes(label) -> list[list[tuple[float, float]]]:
    """The engraving of a piece's :class:`~tactilemake.core.artifacts.Label` (none for None)."""
    if label is None:
        return []
    return text_strokes(label.text, (label.x_mm, label.y_mm), label.height_mm)
