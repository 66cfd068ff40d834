"""Where labels go (stand-in for the lead's "labels core"; main's version replaces this file at
the merge)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactilemake.core.braille import LETTERS
from tactilemake.stages.braille_cells import Cells, fit_block, key_names, wrap

#: The BANA cell the labels use (dot base 1.44 mm, height 0.48 mm, pitches 2.5 / 6.2 / 10 mm).
BANA = Cells()


@dataclass(frozen=True)
class Placed:
    name: str
    text: str
    braille: tuple[str, ...]
    full: tuple[str, ...]
    key: str
    at_mm: tuple[float, float]
    size_mm: tuple[float, float]
    anchor_mm: tuple[float, float]
    lead_mm: tuple[tuple[float, float], ...] = ()

    @property
    def inline(self) -> bool:
        return not self.key


def place_labels(
    regions: np.ndarray,
    names: Mapping[int, str],
    labels: Sequence[Any],
    mm_per_px: float,
    blocked: np.ndarray | None = None,
    *,
    cells: Cells = BANA,
    clearance_mm: float = 3.0,
    max_cells: int = 20,
    frame_mm: Any = None,
) -> tuple[Placed, ...]:
    from scipy import ndimage

    ids = {n: k for k, n in names.items()}
    taken = np.zeros(regions.shape, dtype=bool) if blocked is None else blocked.copy()
    todo = [t for t in labels if t.name in ids]
    todo.sort(key=lambda t: (-int((regions == ids[t.name]).sum()), t.name))
    keys = iter(key_names(len(todo)))
    out: list[Placed] = []
    for t in todo:
        inside = regions == ids[t.name]
        dist = ndimage.distance_transform_edt(np.pad(inside, 1))[1:-1, 1:-1]
        r, c = np.unravel_index(int(np.argmax(dist)), dist.shape)
        anchor = (float(c * mm_per_px), float(r * mm_per_px))
        full = tuple(wrap(t.braille, max_cells))
        lead: tuple[tuple[float, float], ...] = ()
        size = cells.size(list(full))
        at = fit_block(inside & ~taken, mm_per_px, size, clearance_mm, (int(r), int(c)))
        key, lines = "", full
        if at is None:
            key = next(keys)
            lines = (LETTERS[key[0]],)
            size = cells.size(list(lines))
            at = fit_block(inside & ~taken, mm_per_px, size, clearance_mm, (int(r), int(c)))
            if at is None:
                at = fit_block(~taken, mm_per_px, size, clearance_mm, (int(r), int(c)))
                if at is None:
                    continue
                lead = ((at[0] + size[0] / 2, at[1] + size[1] / 2), anchor)
        r0, c0 = int(at[1] / mm_per_px), int(at[0] / mm_per_px)
        taken[r0 : r0 + int(size[1] / mm_per_px) + 2, c0 : c0 + int(size[0] / mm_per_px) + 2] = True
        out.append(Placed(t.name, t.text, lines, full, key, at, size, anchor, lead))
    return tuple(out)
