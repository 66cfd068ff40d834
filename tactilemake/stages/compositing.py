"""Compositing the part views into one picture (Panotopoulou et al. 2020, 4.6).

Depth: a part's distance from the master camera to the farthest corner of its bounding box in
the master's frame; parts are layered farthest first (a spec may give its own order). Starting
from the farthest part, the tree of connections is walked breadth first; crossing the edge from
part ``j`` to part ``i`` translates ``i``'s view so that the connection point ``a_ij`` falls on
the same place in both: ``t_i = t_j + proj_j(a) - proj_i(a)``.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PartView:
    """How one part's camera image maps object points to the picture (x right, y up, mm)."""

    right: np.ndarray  # (3,)
    up: np.ndarray  # (3,)
    origin: np.ndarray  # (3,) the point at the view's centre (the part's centroid)
    offset: np.ndarray  # (2,) the translation found by the compositing

    def project(self, points: np.ndarray) -> np.ndarray:
        """(n, 3) object mm -> (n, 2) picture mm."""
        q = np.asarray(points, dtype=np.float64).reshape(-1, 3) - self.origin
        return np.column_stack([q @ self.right, q @ self.up]) + self.offset


def depth_order(vertices: list[np.ndarray], master_direction: np.ndarray) -> list[int]:
    """Part indices farthest from the master camera first (ties: the part listed first)."""
    d = np.asarray(master_direction, dtype=np.float64)
    depth = [float((np.asarray(v) @ d).max()) for v in vertices]
    return sorted(range(len(vertices)), key=lambda k: (-round(depth[k], 9), k))


def compose(
    views: list[PartView],
    tree: list[tuple[int, int, np.ndarray]],
    root: int,
) -> list[PartView]:
    """The views translated so that the connections of ``tree`` coincide.

    Parameters
    ----------
    views : one per part, offsets zero
    tree : (a, b, connection point (3,)) edges forming a spanning tree
    root : the part that stays where it is (the farthest)
    """
    n = len(views)
    nbrs: dict[int, list[tuple[int, np.ndarray]]] = {k: [] for k in range(n)}
    for a, b, p in tree:
        nbrs[a].append((b, p))
        nbrs[b].append((a, p))
    offsets: dict[int, np.ndarray] = {root: np.zeros(2)}
    queue = deque([root])
    while queue:
        j = queue.popleft()
        for i, p in sorted(nbrs[j], key=lambda e: e[0]):
            if i in offsets:
                continue
            here = _placed(views[j], offsets[j]).project(p)[0]
            there = _placed(views[i], np.zeros(2)).project(p)[0]
            offsets[i] = here - there
            queue.append(i)
    if len(offsets) != n:
        missing = sorted(set(range(n)) - set(offsets))
        raise ValueError(f"the tree does not reach parts {missing}")
    return [_placed(views[k], offsets[k]) for k in range(n)]


def _placed(view: PartView, offset: np.ndarray) -> PartView:
    return PartView(view.right, view.up, view.origin, np.asarray(offset, dtype=np.float64))
