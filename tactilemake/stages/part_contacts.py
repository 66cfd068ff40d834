"""Where parts touch (Panotopoulou et al. 2020, 4.5 and 4.6): the contact regions between
adjacent parts, a connection point for each (the contact region's centroid), and the tree of
connections the compositing follows.

Two parts are adjacent where their surfaces come within ``contact_mm`` of each other: the
contact region is every surface sample of either part within that distance of the other's
samples, so surfaces that touch (a leg under a seat) and surfaces that pass into each other (a
rail's end inside a leg: the samples along the curve where the surfaces cross) both count. The
strength of a contact is the area its samples stand for.

Parts that touch nothing are joined to the nearest part (the closest pair of samples, the
connection point midway), so the drawing stays in one piece; such links are marked ``near``.
The paper assumes the part graph is a tree; here a cycle (a chair's seat, two legs and the rail
between them) is broken by dropping its weakest contact: the tree is the maximum spanning tree
by strength (Kruskal), and the dropped contacts are reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactilemake.core.unionfind import UnionFind


@dataclass(frozen=True)
class Contact:
    a: int  # part index, a < b
    b: int
    point: np.ndarray  # (3,) mm, the connection point
    area_mm2: float  # strength: surface area of the contact region (0 for a ``near`` link)
    gap_mm: float  # 0 where the parts touch, the distance bridged for a ``near`` link
    near: bool  # a link to the nearest part, not a contact
    in_tree: bool  # the compositing follows it (False: dropped to break a cycle)


def find_contacts(
    samples: list[np.ndarray],
    sample_area_mm2: list[float],
    *,
    contact_mm: float,
) -> list[Contact]:
    """Contacts between parts, and the tree that joins them all.

    Parameters
    ----------
    samples : per part, (n_k, 3) float64 surface samples, mm
    sample_area_mm2 : per part, the surface area one of its samples stands for
    contact_mm : surfaces closer than this touch

    Returns
    -------
    Contacts sorted by (a, b); the ``in_tree`` ones form a spanning tree over all parts.
    """
    from scipy.spatial import cKDTree

    if contact_mm <= 0:
        raise ValueError(f"contact_mm must be greater than 0, got {contact_mm!r}")
    n = len(samples)
    trees = [cKDTree(s) for s in samples]
    lo = [s.min(axis=0) for s in samples]
    hi = [s.max(axis=0) for s in samples]
    found: list[Contact] = []
    for i in range(n):
        for j in range(i + 1, n):
            if np.any(lo[i] - hi[j] > contact_mm) or np.any(lo[j] - hi[i] > contact_mm):
                continue
            di, _ = trees[j].query(samples[i], distance_upper_bound=contact_mm)
            dj, _ = trees[i].query(samples[j], distance_upper_bound=contact_mm)
            pi, pj = samples[i][np.isfinite(di)], samples[j][np.isfinite(dj)]
            if len(pi) + len(pj) < 3:
                continue
            area = len(pi) * sample_area_mm2[i] + len(pj) * sample_area_mm2[j]
            w = np.concatenate([np.full(len(pi), sample_area_mm2[i]), np.full(len(pj), sample_area_mm2[j])])
            point = np.average(np.concatenate([pi, pj]), axis=0, weights=w)
            found.append(Contact(i, j, point, float(area), 0.0, False, False))
    found += _bridges(samples, trees, found)
    return _tree(found, n)


def _bridges(samples: list[np.ndarray], trees: list, found: list[Contact]) -> list[Contact]:
    """Links joining the groups of touching parts, nearest first, until all are one group."""
    n = len(samples)
    groups = UnionFind(range(n), rank=lambda k: k)
    for c in found:
        groups.union(c.a, c.b)
    links: list[Contact] = []
    while len({groups.find(k) for k in range(n)}) > 1:
        best: tuple[float, int, int, np.ndarray] | None = None
        for i in range(n):
            for j in range(i + 1, n):
                if groups.find(i) == groups.find(j):
                    continue
                d, k = trees[j].query(samples[i])
                m = int(np.argmin(d))
                if best is None or d[m] < best[0] - 1e-12:
                    best = (float(d[m]), i, j, (samples[i][m] + samples[j][k[m]]) / 2)
        assert best is not None
        gap, i, j, point = best
        links.append(Contact(i, j, point, 0.0, gap, True, False))
        groups.union(i, j)
    return links


def _tree(contacts: list[Contact], n: int) -> list[Contact]:
    """Mark the maximum spanning tree by strength (bridging links last, nearest first)."""
    order = sorted(
        range(len(contacts)),
        key=lambda k: (
            contacts[k].near,
            -contacts[k].area_mm2,
            contacts[k].gap_mm,
            contacts[k].a,
            contacts[k].b,
        ),
    )
    joined = UnionFind(range(n), rank=lambda k: k)
    keep = set()
    for k in order:
        c = contacts[k]
        if joined.find(c.a) != joined.find(c.b):
            joined.union(c.a, c.b)
            keep.add(k)
    out = [
        Contact(c.a, c.b, c.point, c.area_mm2, c.gap_mm, c.near, k in keep) for k, c in enumerate(contacts)
    ]
    return sorted(out, key=lambda c: (c.a, c.b))
