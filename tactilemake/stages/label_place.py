"""Where labels go: inside their area when the braille fits, else a short key with a lead line.

BANA's guidelines for tactile graphics: a label sits at least 3 mm from any line; when it does
not fit, a key (a letter in braille) stands in for it and the full text goes on a key page. Each
label is tried inside its area as a block of braille lines, widest first, as close as it fits to
the area's most inward point; then its key inside the area; then the key in the nearest free
place of the frame, joined to the area by a lead line. Every placed block and lead line blocks
the labels after it, so no two overlap. Larger areas are labelled first; ties go by name, so the
result depends on nothing but the inputs.

Coordinates are frame mm (a page, or the picture of a relief): x = col * mm_per_px to the right,
y = row * mm_per_px down; a block is placed by its top-left corner (braille_cells' convention).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from tactilemake.core.braille import ueb_grade1
from tactilemake.core.labelset import LabelText
from tactilemake.stages.braille_cells import Cells, fit_block, key_names, wrap

#: BANA's braille numbers (braille_cells.Cells' defaults).
BANA = Cells()

#: Width of a lead line as it blocks later labels (a raised line >= 0.5 mm; drawn 1 mm wide).
LEAD_MM = 1.0


@dataclass(frozen=True)
class Placed:
    """One label as placed."""

    name: str  # the area or part
    text: str  # print text
    braille: tuple[str, ...]  # the braille lines drawn at at_mm: the label's own, or its key's
    full: tuple[str, ...]  # the label's own braille lines, for a key page
    key: str  # "" when the label is inline; else its print key: "a", "b", ...
    at_mm: tuple[float, float]  # top-left corner of the block
    size_mm: tuple[float, float]  # (width, height) of the block
    anchor_mm: tuple[float, float]  # a point well inside the area
    lead_mm: tuple[tuple[float, float], ...] = ()  # from the block's edge to the anchor

    @property
    def inline(self) -> bool:
        return not self.key

    @property
    def drawn(self) -> bool:
        """False for a key that found no free place at all: it is on the key page only."""
        return bool(self.braille)


def _fit(free: np.ndarray, box: tuple[int, int, int, int], mm_per_px: float, size, clearance, near):
    """fit_block inside the crop ``box`` (r0, r1, c0, c1) of ``free``, in whole-grid mm."""
    r0, r1, c0, c1 = box
    at = fit_block(free[r0:r1, c0:c1], mm_per_px, size, clearance, (near[0] - r0, near[1] - c0))
    return None if at is None else (round(at[0] + c0 * mm_per_px, 3), round(at[1] + r0 * mm_per_px, 3))


#: A key outside its area is looked for this far around the area first, then anywhere.
NEAR_MM = 40.0


def _outside(free: np.ndarray, mm_per_px: float, size, clearance, near):
    """Where a key block fits in ``free`` nearest ``near``: within NEAR_MM first (cheap), else
    anywhere."""
    reach = int(np.ceil(NEAR_MM / mm_per_px))
    h, w = free.shape
    box = (max(near[0] - reach, 0), min(near[0] + reach, h), max(near[1] - reach, 0), min(near[1] + reach, w))
    at = _fit(free, box, mm_per_px, size, clearance, near)
    if at is None and box != (0, h, 0, w):
        at = _fit(free, (0, h, 0, w), mm_per_px, size, clearance, near)
    return at


def _crop(mask: np.ndarray, pad: int) -> tuple[int, int, int, int]:
    rows = np.flatnonzero(mask.any(axis=1))
    cols = np.flatnonzero(mask.any(axis=0))
    h, w = mask.shape
    return (
        max(int(rows[0]) - pad, 0),
        min(int(rows[-1]) + 1 + pad, h),
        max(int(cols[0]) - pad, 0),
        min(int(cols[-1]) + 1 + pad, w),
    )


def _block_rc(at_mm, size_mm, mm_per_px, shape) -> tuple[slice, slice]:
    r0, c0 = int(np.floor(at_mm[1] / mm_per_px)), int(np.floor(at_mm[0] / mm_per_px))
    r1 = int(np.ceil((at_mm[1] + size_mm[1]) / mm_per_px)) + 1
    c1 = int(np.ceil((at_mm[0] + size_mm[0]) / mm_per_px)) + 1
    return slice(max(r0, 0), min(r1, shape[0])), slice(max(c0, 0), min(c1, shape[1]))


def _lead(at_mm, size_mm, anchor_mm) -> tuple[tuple[float, float], tuple[float, float]]:
    """From the point of the block's outline nearest the anchor, to the anchor."""
    x = min(max(anchor_mm[0], at_mm[0]), at_mm[0] + size_mm[0])
    y = min(max(anchor_mm[1], at_mm[1]), at_mm[1] + size_mm[1])
    return ((round(x, 3), round(y, 3)), (round(anchor_mm[0], 3), round(anchor_mm[1], 3)))


def _block_line(blocked: np.ndarray, lead, mm_per_px: float) -> None:
    """Mark the lead line's pixels, LEAD_MM wide, as blocked."""
    (x0, y0), (x1, y1) = lead
    length = float(np.hypot(x1 - x0, y1 - y0))
    n = max(int(np.ceil(length / (mm_per_px / 2))), 1) + 1
    t = np.linspace(0.0, 1.0, n)
    half = max(int(np.ceil(LEAD_MM / 2 / mm_per_px)), 1)
    rows = np.rint((y0 + t * (y1 - y0)) / mm_per_px).astype(int)
    cols = np.rint((x0 + t * (x1 - x0)) / mm_per_px).astype(int)
    h, w = blocked.shape
    for dr in range(-half, half + 1):
        for dc in range(-half, half + 1):
            rr, cc = rows + dr, cols + dc
            ok = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
            blocked[rr[ok], cc[ok]] = True


def place_labels(
    regions: np.ndarray,
    names: Mapping[int, str],
    labels: Sequence[LabelText],
    mm_per_px: float,
    blocked: np.ndarray | None = None,
    *,
    cells: Cells = BANA,
    clearance_mm: float = 3.0,
    max_cells: int = 20,
    frame_mm: tuple[float, float, float, float] | None = None,
) -> tuple[Placed, ...]:
    """Place the braille of ``labels`` (those whose name is in ``names`` and whose area has a
    sample on the grid; the caller sends the others to its key page) on the grid of
    ``regions`` (0: no area), keeping ``clearance_mm`` from whatever ``blocked`` marks, from the
    edge of the area and from each other. ``frame_mm`` (x0, y0, x1, y1) bounds where a key
    outside its area may go (default: the whole grid). See the module docstring."""
    from scipy import ndimage

    regions = np.asarray(regions)
    taken = np.zeros(regions.shape, bool) if blocked is None else np.array(blocked, dtype=bool)
    ids = {name: rid for rid, name in names.items()}
    present = set(np.unique(regions).tolist())
    # a label whose area has no sample on this grid (a part the view does not see) is not placed
    todo = [lb for lb in labels if lb.name in ids and ids[lb.name] in present and lb.braille]
    sizes = ndimage.sum_labels(np.ones(regions.shape), regions, [ids[lb.name] for lb in todo]) if todo else []
    order = sorted(range(len(todo)), key=lambda i: (-float(sizes[i]), todo[i].name))
    pad = int(np.ceil(clearance_mm / mm_per_px)) + 2
    placed: list[Placed] = []
    keys = iter(key_names(len(todo)))
    outside = np.ones(regions.shape, bool)
    if frame_mm is not None:
        x0, y0, x1, y1 = (round(v / mm_per_px) for v in frame_mm)
        outside[:] = False
        outside[max(y0, 0) : y1 + 1, max(x0, 0) : x1 + 1] = True
    for i in order:
        label = todo[i]
        mask = regions == ids[label.name]
        box = _crop(mask, pad)
        inner = ndimage.distance_transform_edt(np.pad(mask[box[0] : box[1], box[2] : box[3]], 1))[1:-1, 1:-1]
        r, c = np.unravel_index(int(np.argmax(inner)), inner.shape)
        near = (int(r) + box[0], int(c) + box[2])
        anchor = (round(near[1] * mm_per_px, 3), round(near[0] * mm_per_px, 3))
        free = mask & ~taken
        longest = max(len(word) for word in label.braille.split("\u2800"))
        full = tuple(wrap(label.braille, max(max_cells, longest)))
        result = None
        for width in range(max(max_cells, longest), max(longest, 1) - 1, -1):
            lines = tuple(wrap(label.braille, width))
            if width < max(max_cells, longest) and max(len(line) for line in lines) < width:
                continue  # the same wrapping as a narrower width gives
            at = _fit(free, box, mm_per_px, cells.size(list(lines)), clearance_mm, near)
            if at is not None:
                result = Placed(label.name, label.text, lines, full, "", at, cells.size(list(lines)), anchor)
                break
        if result is None:
            key = next(keys)
            key_cells = (ueb_grade1(key),)
            size = cells.size(list(key_cells))
            at = _fit(free, box, mm_per_px, size, clearance_mm, near)
            lead: tuple[tuple[float, float], ...] = ()
            if at is None:
                at = _outside(~taken & outside & ~mask, mm_per_px, size, clearance_mm, near)
                if at is not None:
                    lead = _lead(at, size, anchor)
            if at is None:
                result = Placed(label.name, label.text, (), full, key, anchor, (0.0, 0.0), anchor)
            else:
                result = Placed(label.name, label.text, key_cells, full, key, at, size, anchor, lead)
        if result.drawn:
            taken[_block_rc(result.at_mm, result.size_mm, mm_per_px, taken.shape)] = True
            if result.lead_mm:
                _block_line(taken, result.lead_mm, mm_per_px)
        placed.append(result)
    return tuple(sorted(placed, key=lambda p: p.name))
