"""Braille cells on a page or a relief: dot positions, domed dots, and where a label fits.

Numbers (BANA / NLS specification 800): dot base 1.44 mm, dot height 0.48 mm, dot pitch within a
cell 2.34-2.54 mm (2.5 here), cell pitch 6.2 mm, line pitch 10 mm. Page coordinates are mm with
y pointing down (SVG); a block of braille is placed by the top-left corner of its first cell's
bounding box, the box being a cell's dots plus half a dot base all round.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactilemake.core.braille import BLANK, dots_of


@dataclass(frozen=True)
class Cells:
    """Braille dimensions, mm."""

    dot_base_mm: float = 1.44
    dot_height_mm: float = 0.48
    dot_pitch_mm: float = 2.5
    cell_pitch_mm: float = 6.2
    line_pitch_mm: float = 10.0

    def size(self, lines: list[str]) -> tuple[float, float]:
        """(width, height) of a block of braille lines, dots' edges included."""
        longest = max((len(line) for line in lines), default=0)
        if longest == 0:
            return (0.0, 0.0)
        width = (longest - 1) * self.cell_pitch_mm + self.dot_pitch_mm + self.dot_base_mm
        height = (len(lines) - 1) * self.line_pitch_mm + 2 * self.dot_pitch_mm + self.dot_base_mm
        return (width, height)


#: Where the dots of a cell sit, in units of the dot pitch: dot n -> (column, row).
DOT_PLACES = {1: (0, 0), 2: (0, 1), 3: (0, 2), 4: (1, 0), 5: (1, 1), 6: (1, 2), 7: (0, 3), 8: (1, 3)}


def dot_centres(lines: list[str], x_mm: float, y_mm: float, cells: Cells = Cells()) -> np.ndarray:
    """(N, 2) centres (x, y down) of the raised dots of ``lines`` placed at top-left (x_mm, y_mm)."""
    r = cells.dot_base_mm / 2
    out: list[tuple[float, float]] = []
    for i, line in enumerate(lines):
        for j, ch in enumerate(line):
            if ch == BLANK or ch == " ":
                continue
            for dot in dots_of(ch):
                col, row = DOT_PLACES[dot]
                out.append(
                    (
                        x_mm + r + j * cells.cell_pitch_mm + col * cells.dot_pitch_mm,
                        y_mm + r + i * cells.line_pitch_mm + row * cells.dot_pitch_mm,
                    )
                )
    return np.asarray(out, dtype=np.float64).reshape(-1, 2)


def wrap(text: str, max_cells: int) -> list[str]:
    """Braille ``text`` broken at blank cells into lines of at most ``max_cells`` cells (a word
    longer than a line is cut, as a braille transcriber would hyphenate it)."""
    if max_cells < 1:
        return []
    lines: list[str] = []
    current = ""
    for word in text.split(BLANK):
        while len(word) > max_cells:
            if current:
                lines.append(current)
                current = ""
            lines.append(word[:max_cells])
            word = word[max_cells:]
        if not current:
            current = word
        elif len(current) + 1 + len(word) <= max_cells:
            current += BLANK + word
        else:
            lines.append(current)
            current = word
    if current:
        lines.append(current)
    return lines


def domes(
    shape: tuple[int, int], pixel_mm: float, centres_rc_mm: np.ndarray, cells: Cells = Cells()
) -> np.ndarray:
    """Heights (mm, float32) of domed dots on flat ground: a spherical cap of base ``dot_base_mm``
    and height ``dot_height_mm`` at each centre, given as (x, y) mm from the grid's top-left
    sample, y down (row = y / pixel_mm)."""
    a, h = cells.dot_base_mm / 2, cells.dot_height_mm
    radius = (a * a + h * h) / (2 * h)  # the sphere whose cap it is
    out = np.zeros(shape, dtype=np.float32)
    reach = int(np.ceil(a / pixel_mm)) + 1
    offsets = np.arange(-reach, reach + 1)
    for x, y in np.asarray(centres_rc_mm, dtype=np.float64).reshape(-1, 2):
        r0, c0 = round(y / pixel_mm), round(x / pixel_mm)
        rr = np.clip(r0 + offsets, 0, shape[0] - 1)
        cc = np.clip(c0 + offsets, 0, shape[1] - 1)
        dy = rr[:, None] * pixel_mm - y
        dx = cc[None, :] * pixel_mm - x
        d2 = dx * dx + dy * dy
        cap = np.where(d2 < a * a, np.sqrt(np.maximum(radius * radius - d2, 0)) - (radius - h), 0.0)
        block = out[np.ix_(rr, cc)]
        out[np.ix_(rr, cc)] = np.maximum(block, cap.astype(np.float32))
    return out


def fit_block(
    free: np.ndarray,
    pixel_mm: float,
    size_mm: tuple[float, float],
    clearance_mm: float,
    near_rc: tuple[int, int],
) -> tuple[float, float] | None:
    """Where a block of ``size_mm`` (width, height) fits inside ``free`` (bool, (row, col) grid;
    True where nothing is drawn) with ``clearance_mm`` from everything that is not free: the
    top-left corner (x, y) mm nearest ``near_rc``, or None if it fits nowhere."""
    from scipy import ndimage

    rows, cols = free.shape
    w = int(np.ceil(size_mm[0] / pixel_mm)) + 1
    h = int(np.ceil(size_mm[1] / pixel_mm)) + 1
    if w > cols or h > rows:
        return None
    clear = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] * pixel_mm > clearance_mm
    # minimum over each h x w window; the window of output (r, c) starts at (r - h//2, c - w//2)
    low = ndimage.minimum_filter(clear.astype(np.uint8), size=(h, w), mode="constant", cval=0)
    fits = low[h // 2 : h // 2 + rows - h + 1, w // 2 : w // 2 + cols - w + 1]  # by top-left corner
    where = np.argwhere(fits > 0)
    if len(where) == 0:
        return None
    centre = where + np.array([h // 2, w // 2])
    best = int(np.argmin(((centre - np.asarray(near_rc)) ** 2).sum(axis=1)))
    r, c = where[best]
    return (float(c * pixel_mm), float(r * pixel_mm))


def key_names(count: int) -> list[str]:
    """Short keys for labels that do not fit: a, b, ..., z, aa, ab, ... (print letters; the
    braille of a key is the grade 1 letter)."""
    names: list[str] = []
    for k in range(count):
        name = ""
        k += 1
        while k:
            k, rest = divmod(k - 1, 26)
            name = chr(97 + rest) + name
        names.append(name)
    return names
