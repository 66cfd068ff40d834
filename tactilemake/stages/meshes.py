"""Triangle-mesh helpers for parts: weld, closedness, volume, turning an up axis onto +z, and the
spec's part map (merge, rename, drop)."""

from __future__ import annotations

import numpy as np

from tactilemake.core.errors import DrawingProblem

#: Where the axis a file calls up goes: a rotation (proper, det +1) taking it onto +z.
_UP = {
    "z": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    "-z": ((1, 0, 0), (0, -1, 0), (0, 0, -1)),
    # y up (glTF): +y -> +z and the front (+z) -> -y, so a front view looks along +y.
    "y": ((1, 0, 0), (0, 0, -1), (0, 1, 0)),
    "-y": ((1, 0, 0), (0, 0, 1), (0, -1, 0)),
    "x": ((0, 0, -1), (0, 1, 0), (1, 0, 0)),
    "-x": ((0, 0, 1), (0, 1, 0), (-1, 0, 0)),
}


def up_rotation(up: str) -> np.ndarray:
    """(3, 3) rotation that turns the axis ``up`` ("y", "-x", ...) onto +z."""
    return np.asarray(_UP[up], dtype=np.float64)


def weld(
    vertices: np.ndarray, faces: np.ndarray, *, tolerance_mm: float = 1e-6
) -> tuple[np.ndarray, np.ndarray]:
    """Merge vertices closer than about ``tolerance_mm`` (on a grid of that step) and drop the
    faces that collapse.

    Parameters
    ----------
    vertices : (n, 3) float64, mm
    faces : (m, 3) int
    tolerance_mm : grid step of the merge

    Returns
    -------
    (k, 3) float64 vertices, first occurrence of each kept; (m', 3) int64 faces.
    """
    if len(vertices) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    keys = np.round(vertices / tolerance_mm).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    order = np.argsort(first)  # keep the vertices in their first order: stable output
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    f = rank[inverse[np.asarray(faces, dtype=np.int64)]]
    keep = (f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])
    return vertices[first[order]], f[keep]


def is_closed(faces: np.ndarray) -> bool:
    """Every directed edge appears once and its reverse once: a closed, consistently oriented
    surface (of welded vertices)."""
    if len(faces) == 0:
        return False
    f = np.asarray(faces, dtype=np.int64)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    n = int(f.max()) + 1
    code = e[:, 0] * n + e[:, 1]
    rev = e[:, 1] * n + e[:, 0]
    uniq, counts = np.unique(code, return_counts=True)
    if counts.max() > 1:
        return False
    return bool(np.isin(rev, uniq, assume_unique=False).all())


def signed_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Volume enclosed by a closed mesh, mm^3 (positive when faces turn outwards)."""
    t = np.asarray(vertices, dtype=np.float64)[np.asarray(faces, dtype=np.int64)]
    return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)


def map_parts(
    names: list[str],
    groups: list[tuple[str, ...]],
    mapping: dict[str, list[str]],
    *,
    source: str,
) -> list[tuple[str, list[int]]]:
    """Apply a spec's part map: ``drop`` removes parts, every other key takes the parts its
    selectors name (a part's own name or a group it lies in) and merges them under the key.

    Returns ``[(new name, indices of the parts merged into it)]``, in the order of each new
    part's first member; parts the map does not mention keep their names.

    Raises
    ------
    DrawingProblem
        If a selector matches no part (the message lists the parts and groups there are), a
        part is claimed twice, a new name clashes with a part kept as it is, or nothing is left.
    """
    known = list(dict.fromkeys([*names, *(g for gs in groups for g in gs)]))

    def select(sel: str, entry: str) -> list[int]:
        hits = [k for k, (n, gs) in enumerate(zip(names, groups, strict=True)) if sel == n or sel in gs]
        if not hits:
            raise DrawingProblem(
                f"parts.{entry}: {source} has no part {sel!r} (parts: {', '.join(names)}"
                + (
                    f"; groups: {', '.join(g for g in known if g not in names)}"
                    if len(known) > len(names)
                    else ""
                )
                + ")"
            )
        return hits

    owner: dict[int, str] = {}
    for k in (k for sel in mapping.get("drop", []) for k in select(sel, "drop")):
        owner.setdefault(k, "drop")
    members: dict[str, list[int]] = {}
    for new, sels in mapping.items():
        if new == "drop":
            continue
        for sel in sels:
            for k in select(sel, new):
                if owner.get(k, new) != new:
                    raise DrawingProblem(
                        f"parts.{new}: part {names[k]!r} is taken by parts.{owner[k]} already; "
                        "a part goes to one place"
                    )
                owner[k] = new
                members.setdefault(new, [])
                if k not in members[new]:
                    members[new].append(k)
    out: list[tuple[str, list[int]]] = []
    placed: set[str] = set()
    for k, name in enumerate(names):
        to = owner.get(k)
        if to == "drop":
            continue
        if to is None:
            out.append((name, [k]))
        elif to not in placed:
            placed.add(to)
            out.append((to, sorted(members[to])))
    taken = [n for n, ks in out if len(ks) == 1 and owner.get(ks[0]) is None]
    for new in members:
        if new in taken:
            raise DrawingProblem(
                f"parts.{new}: {source} has a part called {new!r} already; choose another name"
            )
    if not out:
        raise DrawingProblem(f"parts: every part of {source} is dropped; keep at least one")
    return out
