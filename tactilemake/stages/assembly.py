"""Assembly: which piece rests on which, the gluing order, and a check of the stack.

Every piece occupies one sheet thickness above its local height; at each point the
pieces present are stacked by height. A piece must be glued after the pieces
directly under it, and the supports of a bent piece are those under it that belong
to its own layer or above (the lower layers are glued anyway).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

#: Tolerance on heights (layers) when checking that pieces neither overlap nor float.
from tactilemake.core.constants import STACK_EPS as EPS

__all__ = ["EPS", "Assembly", "plan_assembly"]


@dataclass(frozen=True)
class Assembly:
    order: tuple[str, ...]  # piece ids, in gluing order
    supports: dict[str, tuple[str, ...]]  # bent piece id -> ids of its supports
    max_gap: float  # largest empty space (layers) under any piece, < 1 when every sheet is supported
    max_overlap: float  # largest overlap of two pieces (layers), 0 in a buildable stack


def plan_assembly(pieces, stacks) -> Assembly:
    """Gluing order and supports from the (coarse) piece maps of every layer.

    Parameters
    ----------
    pieces : sequence of Piece
        As from :func:`extract_layers`.
    stacks : sequence of (level, role, piece map, local map)
        Piece number (0 absent) and local height per pixel, for each layer and role.
    """
    index = {(p.layer, p.role, p.number): i for i, p in enumerate(pieces)}
    if not stacks:
        return Assembly((), {}, 0.0, 0.0)
    luts = []
    for level, role, plab, _ in stacks:
        lut = np.full(int(plab.max()) + 1, -1, dtype=np.int32)
        for num in range(1, len(lut)):
            lut[num] = index.get((level, role, num), -1)
        luts.append(lut)
    rows, cols = stacks[0][2].shape
    # A band of rows at a time: the sort over all layers of a big drawing would take GBs.
    band = max(1, CHUNK_CELLS // max(1, len(stacks) * cols))
    bands = [_stack_band(stacks, luts, slice(r0, r0 + band), len(pieces)) for r0 in range(0, rows, band)]
    highs = [b[0] for b in bands if b[0] is not None]
    lows = [b[1] for b in bands if b[1] is not None]
    floors = [b[2] for b in bands if b[2] is not None]
    max_overlap = max(0.0, -min(lows)) if lows else 0.0
    max_gap = max(max(highs) if highs else 0.0, max(floors) if floors else 0.0)
    codes = [b[3] for b in bands]
    preds: dict[int, set[int]] = {i: set() for i in range(len(pieces))}
    for c in np.unique(np.concatenate(codes)).tolist():
        preds[c % len(pieces)].add(c // len(pieces))

    def rank(i: int):
        p = pieces[i]
        return (p.layer, p.role != "support", p.bent, p.number)

    indeg = {i: len(v) for i, v in preds.items()}
    succ: dict[int, list[int]] = {i: [] for i in preds}
    for i, v in preds.items():
        for q in v:
            succ[q].append(i)
    heap = [(rank(i), i) for i, d in indeg.items() if d == 0]
    heapq.heapify(heap)
    out = []
    while heap:
        _, i = heapq.heappop(heap)
        out.append(i)
        for s in succ[i]:
            indeg[s] -= 1
            if indeg[s] == 0:
                heapq.heappush(heap, (rank(s), s))
    if len(out) != len(pieces):  # a cycle would mean pieces interlock: not buildable
        raise ValueError("pieces rest on each other in a cycle; the layer stack is inconsistent")
    supports = {}
    for i, p in enumerate(pieces):
        if p.bent:
            under = [pieces[q] for q in preds[i] if pieces[q].layer >= p.layer or pieces[q].role == "support"]
            supports[p.id] = tuple(q.id for q in sorted(under, key=lambda q: (q.layer, q.role, q.number)))
    return Assembly(tuple(pieces[i].id for i in out), supports, max_gap, max_overlap)


#: Cells (layers x pixels) of the stacks sorted at once by :func:`_stack_band`.
CHUNK_CELLS = 4_000_000


def _stack_band(stacks, luts, rows: slice, count: int):
    """Over a band of rows of the stacks: the largest and smallest gap between two pieces
    stacked directly (layers), the highest bottom of a lowest piece (None where there is no
    such pair or piece), and which piece lies directly on which, as codes ``lower * count +
    upper``."""
    first = stacks[0][2][rows]
    bottom = np.full((len(stacks), *first.shape), np.inf, dtype=np.float32)
    gid = np.full((len(stacks), *first.shape), -1, dtype=np.int32)
    for j, (level, _, plab, local) in enumerate(stacks):
        band = plab[rows]
        present = band > 0
        bottom[j][present] = level + local[rows][present]
        gid[j] = luts[j][band]
    order = np.argsort(bottom, axis=0, kind="stable")
    bottom = np.take_along_axis(bottom, order, axis=0)
    gid = np.take_along_axis(gid, order, axis=0)
    del order
    lower, upper = gid[:-1], gid[1:]
    both = (lower >= 0) & (upper >= 0)
    with np.errstate(invalid="ignore"):  # absent pieces sit at +inf
        gap = bottom[1:] - (bottom[:-1] + 1)
    high = low = floor = None
    if both.any():
        high, low = float(gap[both].max()), float(gap[both].min())
    on_floor = gid[0] >= 0
    if on_floor.any():
        floor = float(bottom[0][on_floor].max())
    return high, low, floor, np.unique(lower[both].astype(np.int64) * count + upper[both])
