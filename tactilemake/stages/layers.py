"""Layer extraction (Reichinger et al. 2011, section 4.5 and Algorithm 1).

Flat areas are cut from the layers they reach. A bend group (bend areas and the flat
areas they join) is one continuous sheet on its base layer; where the relief rises
above the base the sheet rests on support pieces, and discontinuities on bends add
``b`` more bent sheets on top (the bend thickness). Each layer has a main and a support
part, each a local height map: absent (NaN here, -inf in the paper), 0 where flat,
non-zero where the sheet bends.
"""

from __future__ import annotations

import graphlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tactilemake.core.artifacts import Label, Piece
from tactilemake.core.constants import MIN_CONTACT_MM
from tactilemake.core.errors import RelationProblem
from tactilemake.core.pixels import FOUR
from tactilemake.core.strokefont import text_width
from tactilemake.core.unionfind import UnionFind
from tactilemake.stages.outlines import label_spot, trace_rings, trace_slits

#: Neighbouring pixels whose local heights differ by this many layers are cut apart.
CUT_STEP = 0.5
#: Parts of a piece split off by a height jump smaller than this (mm2) stay joined to it:
#: such slivers arise where a bend meets two very different heights at a corner.
MIN_PART_MM2 = 4.0
#: Heights within this many layers of a sheet's level count as reaching it (float rounding).
LIFT_EPS = 1e-4
MIN_LABEL_FRACTION = 0.4  # narrowest label, relative to the requested size, before none is engraved


@dataclass(frozen=True)
class SheetGroup:
    """A bend group in the sense of section 4.5: bends and the flat areas they join."""

    labels: tuple[int, ...]  # every area label of the group
    base: int  # base layer of its continuous sheet
    candidates: tuple[int, ...]  # possible base layers k = h - b of its flat areas


@dataclass(frozen=True)
class Trim:
    """A fragile feature cut off a piece: where, from which areas, how much (mm2)."""

    piece: str  # id of the piece it was cut from; "" when the whole piece was too narrow
    layer: int
    role: str
    areas: tuple[str, ...]
    area_mm2: float


@dataclass(frozen=True)
class Layers:
    pieces: tuple[Piece, ...]  # by layer, main before support, then number
    groups: tuple[SheetGroup, ...]
    thickness: np.ndarray  # (n_labels + 1,) int: bend thickness b per label
    top: np.ndarray  # (H, W) float32: re-stacked top surface height (layers), for verification
    #: Per layer and role: (level, role, piece number map, local height map), subsampled alike.
    stacks: tuple[tuple[int, str, np.ndarray, np.ndarray], ...]
    #: Largest height difference (layers) across a black border that a piece keeps joined:
    #: the sheet would have to stretch there (see :func:`_stretch`); 0 when every one is cut.
    stretch: float = 0.0
    #: Fragile features removed (see :mod:`tactilemake.stages.features`), and their pixels.
    trims: tuple[Trim, ...] = ()
    trimmed: np.ndarray | None = None  # (H, W) bool


def _pairs(labels: np.ndarray, cut: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Unique unordered pairs of 4-adjacent labels, and how many pixel edges each shares.

    With ``cut``, pixel pairs where either pixel is a black border do not count.
    """
    n = int(labels.max()) + 1
    codes = []
    for a, b in ((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1, :], np.s_[1:, :])):
        diff = labels[a] != labels[b]
        if cut is not None:
            diff &= ~(cut[a] | cut[b])
        x, y = labels[a][diff], labels[b][diff]
        codes.append(np.minimum(x, y).astype(np.int64) * n + np.maximum(x, y).astype(np.int64))
    code, counts = np.unique(np.concatenate(codes), return_counts=True)
    return np.column_stack([code // n, code % n]), counts


def _neighbours(labels: np.ndarray, cut: np.ndarray | None = None) -> dict[int, dict[int, int]]:
    pairs, counts = _pairs(labels, cut)
    out: dict[int, dict[int, int]] = {}
    for (p, q), c in zip(pairs.tolist(), counts.tolist(), strict=True):
        out.setdefault(p, {})[q] = c
        out.setdefault(q, {})[p] = c
    return out


def plan_sheets(
    labels: np.ndarray,
    heights: np.ndarray,
    is_bend: np.ndarray,
    group: np.ndarray,
    names=(),
    cut: np.ndarray | None = None,
    min_contact_px: int = 0,
) -> tuple[list[SheetGroup], np.ndarray]:
    """Sheet groups with their base layers, and the bend thickness of every label.

    A bend joins the flat areas it touches directly (not across a black border, ``cut``).
    """
    n = len(heights)
    neighbours = _neighbours(labels)
    contact = _neighbours(labels, cut) if cut is not None else neighbours
    contact = {p: {q: c for q, c in nb.items() if c >= min_contact_px} for p, nb in contact.items()}
    thickness = np.zeros(n, dtype=np.int64)
    groups: list[SheetGroup] = []
    bend_groups = sorted({int(g) for g in group[1:] if g})
    # Flat areas joined by bends, transitively: union-find over bend groups and flat labels.
    joined: UnionFind[int] = UnionFind()
    node_of_group = {g: n + i for i, g in enumerate(bend_groups)}
    touches: dict[int, dict[int, int]] = {g: {} for g in bend_groups}  # bend group -> flat -> offset
    for k in range(1, n):
        if is_bend[k]:
            g = int(group[k])
            joined.union(node_of_group[g], k)
            for q in contact.get(k, {}):
                if not is_bend[q]:
                    touches[g][q] = max(touches[g].get(q, -(10**9)), int(heights[k]))
                    joined.union(node_of_group[g], q)
    # Bend thickness over the flat areas (section 4.5): delta of touching offsets along each bend.
    same: UnionFind[int] = UnionFind()
    root = same.find
    edges: list[tuple[int, int, int]] = []
    for g in bend_groups:
        flats = sorted(touches[g])
        for i, f1 in enumerate(flats):
            for f2 in flats[i + 1 :]:
                delta = touches[g][f2] - touches[g][f1]
                if delta == 0:
                    same.union(f1, f2)
                else:
                    lo, hi = (f1, f2) if delta > 0 else (f2, f1)
                    edges.append((lo, hi, abs(delta)))
    preds: dict[int, list[tuple[int, int]]] = {}
    for lo, hi, d in edges:
        preds.setdefault(root(hi), []).append((root(lo), d))
    sorter = graphlib.TopologicalSorter({k: {p for p, _ in v} for k, v in preds.items()})
    try:
        order = list(sorter.static_order())
    except graphlib.CycleError as exc:
        cyc = ", ".join(names[k - 1] if 0 < k <= len(names) else f"unnamed-{k}" for k in exc.args[1])
        raise RelationProblem(None, f"discontinuities on bends contradict each other around {cyc}") from None
    b_root: dict[int, int] = {}
    for node in order:
        b_root[node] = max((d + b_root.get(p, 0) for p, d in preds.get(node, [])), default=0)
    for k in range(1, n):
        if not is_bend[k]:
            thickness[k] = b_root.get(root(k), 0)
    for k in range(1, n):
        if is_bend[k]:
            flat_nb = [thickness[q] for q in contact.get(k, {}) if not is_bend[q]]
            thickness[k] = max(flat_nb, default=0)

    members: dict[int, list[int]] = {}
    for g in bend_groups:
        members.setdefault(joined.find(node_of_group[g]), [])
    for k in range(1, n):
        r = joined.find(k)
        if r in members:
            members[r].append(k)
    for ks in members.values():
        inside = set(ks)
        flats = [k for k in ks if not is_bend[k]]
        cands = sorted({int(heights[k] - thickness[k]) for k in flats} - {lv for lv in range(-99, 0)})
        if not flats:
            continue
        cands = cands or [0]

        # Shared border with outside areas present (and flat) on a layer: no cut needed there.
        score = {
            lv: sum(
                c
                for k in flats
                if heights[k] - thickness[k] == lv
                for q, c in neighbours.get(k, {}).items()
                if q not in inside and heights[q] >= lv
            )
            for lv in cands
        }
        base = max(cands, key=lambda lv: (score[lv], -lv))
        groups.append(SheetGroup(tuple(sorted(ks)), int(base), tuple(cands)))
    groups.sort(key=lambda s: s.labels)
    return groups, thickness


def _pieces_of(
    present: np.ndarray,
    local: np.ndarray | None,
    min_part_px: int = 0,
    zone: np.ndarray | None = None,
    apart: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, int]:
    """Label pieces: 4-connected present pixels, cut where the local height jumps.

    With ``zone`` (an (H, W) int map), a piece never spans two zones; ``apart`` gives links
    (horizontal (H, W-1) and vertical (H-1, W) bool) that are always cut. Parts smaller than
    ``min_part_px`` that a jump split off a larger piece stay joined to it. Pieces are
    numbered in raster order of their first pixel.
    """
    from scipy import ndimage

    if local is None and zone is None and apart is None:
        return ndimage.label(present, structure=FOUR)
    out = np.zeros(present.shape, dtype=np.int32)
    box = _box(present)
    if box is None:
        return out, 0
    # Everything happens inside the present pixels' bounding box; raster order is kept there.
    (r0, r1), (c0, c1) = box
    p = present[r0:r1, c0:c1]
    link_h = p[:, :-1] & p[:, 1:]
    link_v = p[:-1, :] & p[1:, :]
    if apart is not None:
        link_h &= ~apart[0][r0:r1, c0 : c1 - 1]
        link_v &= ~apart[1][r0 : r1 - 1, c0:c1]
    if zone is not None:
        z = zone[r0:r1, c0:c1]
        link_h &= z[:, :-1] == z[:, 1:]
        link_v &= z[:-1, :] == z[1:, :]
    joined_h, joined_v = link_h, link_v
    if local is not None:
        h = local[r0:r1, c0:c1]
        joined_h = link_h & (np.abs(h[:, :-1] - h[:, 1:]) < CUT_STEP)
        joined_v = link_v & (np.abs(h[:-1, :] - h[1:, :]) < CUT_STEP)
    lab, n = _linked_parts(p, joined_h, joined_v)
    if n and min_part_px > 1 and local is not None:
        lab, n = _merge_small(lab, n, link_h, link_v, min_part_px)
    out[r0:r1, c0:c1] = lab
    return out, n


def _raster_order(first: np.ndarray, root: np.ndarray) -> tuple[np.ndarray, int]:
    """Numbers 1.. for parts joined into groups, in raster order of each group's first pixel.

    ``first`` (m + 1,) gives the flat index of each part's first pixel (entry 0, the
    background, is ignored) and ``root`` (m + 1,) the group of each part, with ``root[0] = 0``.
    Returns the (m + 1,) int32 new number of each part (0 for the background) and the count.
    """
    first_of = np.full(len(root), np.iinfo(np.int64).max, dtype=np.int64)
    np.minimum.at(first_of, root[1:], first[1:])
    groups = np.flatnonzero(first_of < np.iinfo(np.int64).max)
    number = np.zeros(len(root), dtype=np.int32)
    number[groups[np.argsort(first_of[groups], kind="stable")]] = np.arange(1, len(groups) + 1)
    number[0] = 0
    return number[root], len(groups)


def _support_top(base: np.ndarray, sheet: np.ndarray) -> np.ndarray:
    """The highest layer under each pixel's lowest sheet: the floor of its bottom, less 1.

    A support on layer L reaches ``L + 1``; it may stand LIFT_EPS into the sheet, whose bottom
    is ``base + sheet`` as the layers are stacked again (float32, as :func:`plan_assembly`
    sees it). Decided in float64 on that very number: in float32, ``h - b - 1 + LIFT_EPS``
    rounds up to the next layer for a height just over LIFT_EPS under it (5.9998999 + 1e-4
    becomes 6.0), and a support then stands 1.0014e-4 into the sheet, beyond the check's
    STACK_EPS (1e-4). Rows in bands, to keep the float64 copies small.
    """
    out = np.empty(base.shape, dtype=np.float64)
    band = max(1, 1_000_000 // max(1, base.shape[1]))
    for r in range(0, base.shape[0], band):
        rows = slice(r, r + band)
        bottom = (base[rows].astype(np.float32) + sheet[rows]).astype(np.float64)
        np.floor(bottom - 1 + LIFT_EPS, out=out[rows])
    return out


def _box(mask: np.ndarray) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """Row and column ranges [start, stop) of the true pixels of ``mask``, or None."""
    rows = np.flatnonzero(mask.any(axis=1))
    if not len(rows):
        return None
    cols = np.flatnonzero(mask[rows[0] : rows[-1] + 1].any(axis=0))
    return (int(rows[0]), int(rows[-1]) + 1), (int(cols[0]), int(cols[-1]) + 1)


def _first_pixels(lab: np.ndarray) -> np.ndarray:
    """(n + 1,) flat index of the first pixel of each label of ``ndimage.label``'s output.

    scipy numbers components in raster order of their first pixel, so label k first appears
    where the running maximum of the labels in raster order steps up to k.
    """
    peak = np.maximum.accumulate(lab.ravel())
    steps = np.flatnonzero(peak[1:] != peak[:-1]) + 1
    if peak.size and peak[0] > 0:
        steps = np.concatenate([[0], steps])
    return np.concatenate([[0], steps]).astype(np.int64)


def _roots(count: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(count,) smallest node of the connected component of every node 0..count-1, edges a-b.

    Roots hook onto the smaller root across every edge that still joins two trees, then paths
    are halved until every node points at its root; each round merges every tree that has an
    edge with at least one other, so the rounds are logarithmic in the number of nodes.
    """
    parent = np.arange(count, dtype=np.int64)
    while True:
        pa, pb = parent[a], parent[b]
        apart = pa != pb
        if not apart.any():
            return parent
        a, b = a[apart], b[apart]
        np.minimum.at(parent, np.maximum(pa[apart], pb[apart]), np.minimum(pa[apart], pb[apart]))
        while True:
            up = parent[parent]
            if np.array_equal(up, parent):
                break
            parent = up


def _linked_parts(p: np.ndarray, joined_h: np.ndarray, joined_v: np.ndarray) -> tuple[np.ndarray, int]:
    """Components of the graph of present pixels ``p`` and the links kept between them.

    The components of ``p`` alone are right except around a link that is cut: the pixels at
    either end of one become nodes of their own, the rest keep the labels of the components
    they form, and the kept links at those nodes join them into the pieces. Numbered in raster
    order of their first pixel, as a labelling of the pixel graph on a grid twice as fine.
    """
    from scipy import ndimage

    ends = np.zeros(p.shape, dtype=bool)  # pixels at either end of a cut link
    cut_h = p[:, :-1] & p[:, 1:] & ~joined_h
    cut_v = p[:-1, :] & p[1:, :] & ~joined_v
    ends[:, :-1] |= cut_h
    ends[:, 1:] |= cut_h
    ends[:-1, :] |= cut_v
    ends[1:, :] |= cut_v
    if not ends.any():
        lab, n = ndimage.label(p, structure=FOUR)
        return lab, int(n)
    node, m = ndimage.label(p & ~ends, structure=FOUR)
    at = np.flatnonzero(ends)  # the end pixels, nodes m + 1 .. m + len(at)
    first = np.concatenate([_first_pixels(node), at])
    node.ravel()[at] = np.arange(m + 1, m + 1 + len(at), dtype=node.dtype)
    # Kept links with an end pixel on one side; the others lie inside one of the m components.
    near_h = joined_h & (ends[:, :-1] | ends[:, 1:])
    near_v = joined_v & (ends[:-1, :] | ends[1:, :])
    a = np.concatenate([node[:, :-1][near_h], node[:-1, :][near_v]]).astype(np.int64)
    b = np.concatenate([node[:, 1:][near_h], node[1:, :][near_v]]).astype(np.int64)
    number, n = _raster_order(first, _roots(m + 1 + len(at), a, b))
    return number[node], n


def _merge_small(
    lab: np.ndarray, n: int, link_h: np.ndarray, link_v: np.ndarray, min_part_px: int
) -> tuple[np.ndarray, int]:
    """Join every part under ``min_part_px`` pixels to the larger part it shares the longest
    linked border with (the lowest-numbered on a tie); parts renumbered in raster order."""
    sizes = np.bincount(lab.ravel(), minlength=n + 1)
    small = sizes < min_part_px
    small[0] = False
    if not small.any():
        return lab, n
    # Only links touching a small part count.
    tiny = small[lab]
    near_h = link_h & (tiny[:, :-1] | tiny[:, 1:])
    near_v = link_v & (tiny[:-1, :] | tiny[1:, :])
    a = np.concatenate([lab[:, :-1][near_h], lab[:-1, :][near_v]]).astype(np.int64)
    b = np.concatenate([lab[:, 1:][near_h], lab[1:, :][near_v]]).astype(np.int64)
    a, b = np.concatenate([a, b]), np.concatenate([b, a])
    pick = small[a] & ~small[b]
    if not pick.any():
        return lab, n
    code, count = np.unique(a[pick] * (n + 1) + b[pick], return_counts=True)
    target = np.arange(n + 1)
    best: dict[int, tuple[int, int]] = {}
    for c, k in zip(code.tolist(), count.tolist(), strict=True):
        src, dst = divmod(c, n + 1)
        if src not in best or k > best[src][0]:
            best[src] = (k, dst)
    for src, (_, dst) in best.items():
        target[src] = dst
    # Parts are numbered in raster order, so a group's first pixel is that of its lowest part.
    number, groups = _raster_order(np.arange(n + 1, dtype=np.int64), target)
    return number[lab], groups


#: One part of a layer: (role, present (H, W) bool, local height or None, zones or None).
Part = tuple[str, np.ndarray, np.ndarray | None, np.ndarray | None]


def layer_maps(
    relief: np.ndarray, labels: np.ndarray, groups: list[SheetGroup], thickness: np.ndarray
) -> tuple[int, Callable[[int], list[Part]]]:
    """Number of layers and a function giving the parts of layer L (Algorithm 1).

    The function returns ``[(role, present, local, zone)]``: the pixels of the main and support
    part, their local height (None where the part is flat everywhere) and zones that no piece
    may span (None: no such limit).
    """
    n = int(labels.max()) + 1
    base_of = np.full(n, -1, dtype=np.int64)
    sheet_of = np.zeros(n, dtype=np.int32)
    for i, s in enumerate(groups, start=1):
        base_of[list(s.labels)] = s.base
        sheet_of[list(s.labels)] = i
    # Flat areas outside bend groups: integer heights, compared as integers.
    flat_h = np.floor(relief + LIFT_EPS).astype(np.int32)
    box = None
    if groups:
        # Layers fit 16 bits (unless the heights are absurd).
        span = max(int(flat_h.max()), -int(flat_h.min()), int(base_of.max() + thickness.max())) + 2
        small = np.int16 if span < np.iinfo(np.int16).max else np.int32
        (r0, r1), (c0, c1) = _box((base_of >= 0)[labels]) or ((0, 0), (0, 0))
        box = (slice(r0, r1), slice(c0, c1))
        lab = labels[box]
        g_in = base_of[lab] >= 0
        flat_h[box][g_in] = -1
        # Per pixel of the groups' box, as integers: the sheets lie on layers first..last
        # (base .. base + b), and need support up to layer lift. Outside the groups, first and
        # last lie above every layer, lift below.
        first = base_of[lab].astype(small)
        b = thickness[lab].astype(small)
        h = relief[box]
        sheet = h - first.astype(np.float32) - b.astype(np.float32)  # local height of the bent sheets
        del h
        lift: np.ndarray = _support_top(first, sheet).astype(small)
        last = first + b
        del b
        never = np.iinfo(small).max
        first[~g_in] = never
        last[~g_in] = never
        lift[~g_in] = -1
        del g_in
        top_index = max(
            int(flat_h.max()), int(max(s.base for s in groups) + thickness.max()), int(lift.max())
        )
        gid = sheet_of[lab]
        del lab
    else:
        top_index = int(flat_h.max())

    def maps(level: int) -> list[Part]:
        main = flat_h >= level
        if box is None:
            return [("main", main, None, None)]
        within = (first <= level) & (level <= last)
        lifted = lift >= level
        main[box] |= within | lifted
        support = np.zeros(main.shape, dtype=bool)
        support[box] = within & lifted
        rise = sheet[within]
        local = None
        if rise.size and np.abs(rise).max() > 1e-6:
            local = np.zeros(main.shape, dtype=np.float32)
            local[box][within] = rise
        del rise
        # Above its base layer, a group's flat parts lie under its raised sheet, which may cover
        # areas outside the group on its base layer: joined to those, a piece would interlock.
        above = last < level
        zone = None
        if above.any():
            zone = np.zeros(main.shape, dtype=np.int32)
            zone[box] = np.where(above, gid, 0)
        return [("main", main, local, zone), ("support", support, None, None)]

    return top_index + 1, maps


def extract_layers(
    labels: np.ndarray,
    relief: np.ndarray,
    heights: np.ndarray,
    *,
    is_bend: np.ndarray | None = None,
    group: np.ndarray | None = None,
    cut: np.ndarray | None = None,
    pixel_mm: float,
    simplify_mm: float = 0.05,
    label_mm: float = 4.0,
    min_feature_mm: float = 0.0,
    names=(),
) -> Layers:
    """Main and support layers of a layered depth diagram, as pieces to cut.

    Parameters
    ----------
    labels : (H, W) int ndarray
        Area label per pixel, borders filled.
    relief : (H, W) float ndarray
        Height in layers of the top surface (see :func:`interpolate_bends`).
    heights : (n_labels + 1,) int ndarray
        Height of each flat area, relative height of each bend area.
    is_bend, group : (n_labels + 1,) ndarrays, optional
        Bend areas and their bend groups; none when omitted.
    cut : (H, W) bool ndarray, optional
        Black border pixels; a bend joins only the flat areas it meets elsewhere.
    pixel_mm : float
        Pixel size.
    simplify_mm : float, optional
        Tolerance of the cut paths.
    label_mm : float, optional
        Height of engraved piece numbers, smaller in narrow pieces.
    min_feature_mm : float, optional
        Parts of a piece narrower than this are cut off (0: none); on a main layer, nothing
        above rests on them either. See :attr:`Layers.trims`.

    Returns
    -------
    Layers
    """
    if labels.shape != relief.shape:
        raise ValueError(f"labels {labels.shape} and relief {relief.shape} differ in shape")
    if pixel_mm <= 0:
        raise ValueError(f"pixel_mm must be positive, got {pixel_mm}")
    n = int(labels.max()) + 1
    if heights.shape[0] < n:
        raise ValueError(f"heights needs one value per label, got shape {heights.shape}")
    is_bend = np.zeros(n, dtype=bool) if is_bend is None else is_bend
    group = np.zeros(n, dtype=np.int32) if group is None else group
    groups, thickness = plan_sheets(
        labels, heights, is_bend, group, names, cut, min_contact_px=int(np.ceil(MIN_CONTACT_MM / pixel_mm))
    )
    count, maps = layer_maps(relief.astype(np.float32), labels, groups, thickness)
    # Every black border that touches a bend is a cut, whatever the heights on either side:
    # between a bend area and any other area, and within one bend area (the walls between the
    # turns of a spiral). Inside a bend, only red borders keep the sheet whole.
    bend_px = is_bend[labels]
    apart = None
    if cut is not None and bend_px.any():
        apart = _black_cuts(labels, cut, bend_px)
    top = np.full(relief.shape, -np.inf, dtype=np.float32)
    step = 4 if labels.size > 1_000_000 else 1
    min_part = int(MIN_PART_MM2 / pixel_mm**2)
    radius_px = 0.5 * min_feature_mm / pixel_mm
    if radius_px >= 1 and groups:
        # Inside a bend group the pieces above the base layer under the raised sheet hold it
        # up: only the sheets themselves and areas outside the groups are trimmed.
        base_of = np.full(len(thickness), -1, dtype=np.int16)
        for g in groups:
            base_of[list(g.labels)] = g.base
        base_px = base_of[labels]
        top_px = base_px + thickness.astype(np.int16)[labels]
    pieces: list[Piece] = []
    stacks = []
    stretch = 0.0
    trims: list[Trim] = []
    trimmed = np.zeros(labels.shape, dtype=bool)
    dropped = np.zeros(labels.shape, dtype=bool)  # trimmed from a main part: nothing above rests there
    parts = maps(0)
    for level in range(count):
        above = maps(level + 1) if level + 1 < count else None
        above_main = above[0][1] if above else np.zeros(labels.shape, dtype=bool)
        newly = np.zeros(labels.shape, dtype=bool)
        for role, present, local, zone in parts:
            # Numbers go where the next sheet covers them: a support under its own layer's sheet.
            covered = parts[0][1] if role == "support" else above_main
            present = present & ~dropped
            if not present.any():
                continue
            near_bend = apart if apart is not None and (present & bend_px).any() else None
            plab, _ = _pieces_of(present, local, min_part, zone, near_bend)
            # Supports stay whole: they lie glued under a sheet, which would hang in the air
            # where one was cut away.
            if radius_px >= 1 and role == "main":
                removed = _fragile(plab, local, near_bend, radius_px)
                if groups:
                    removed &= (base_px < 0) | ((base_px <= level) & (level <= top_px))
                if removed.any():
                    present &= ~removed
                    old = plab
                    plab, _ = _pieces_of(present, local, min_part, zone, near_bend)
                    trims += _trims(old, plab, removed, labels, level, role, pixel_mm, names)
                    trimmed |= removed
                    newly |= removed
            if local is None:
                np.maximum(top, level + 1, out=top, where=present)
            else:
                np.maximum(top, level + local + 1, out=top, where=present)
            coarse_local = (
                local[::step, ::step]
                if local is not None
                else np.zeros(plab[::step, ::step].shape, dtype=np.float32)
            )
            stacks.append((level, role, plab[::step, ::step].copy(), coarse_local.copy()))
            if local is not None or near_bend is not None:
                stretch = max(stretch, _stretch(plab, local, near_bend, cut))
            pieces += _cut(
                plab, local, near_bend, labels, covered, level, role, pixel_mm, simplify_mm, label_mm, names
            )
        dropped |= newly
        parts = above or []
    return Layers(
        tuple(pieces),
        tuple(groups),
        thickness.astype(np.int32),
        top,
        tuple(stacks),
        stretch,
        tuple(trims),
        trimmed,
    )


def _black_cuts(labels: np.ndarray, cut: np.ndarray, bend_px: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Links (horizontal (H, W-1), vertical (H-1, W) bool) across a black border at a bend.

    Between two areas the cut runs where the area labels change (borders take the label of
    the nearest area). Within one bend area it runs along the middle of the black border:
    where two neighbouring pixels have their nearest open (not black) pixels on opposite
    sides of it, as far apart as the border is wide.
    """
    from scipy import ndimage

    def across(a: tuple, b: tuple) -> np.ndarray:
        return (cut[a] | cut[b]) & (labels[a] != labels[b]) & (bend_px[a] | bend_px[b])

    links = [across(np.s_[:, :-1], np.s_[:, 1:]), across(np.s_[:-1, :], np.s_[1:, :])]
    walls = cut & bend_px
    if not walls.any():
        return links[0], links[1]
    rows, cols = ndimage.find_objects(walls.astype(np.uint8))[0]
    pad = 64  # open pixels beside the widest border considered (13 mm at 0.2 mm/px)
    box = (
        slice(max(rows.start - pad, 0), rows.stop + pad),
        slice(max(cols.start - pad, 0), cols.stop + pad),
    )
    black, lab, bend = cut[box], labels[box], bend_px[box]
    depth, (ir, ic) = ndimage.distance_transform_edt(black, return_indices=True)
    # Both sides of the border belong to the area itself (not a tie with a neighbour's side).
    own = lab[ir, ic] == lab
    for i, (a, b) in enumerate(((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1, :], np.s_[1:, :]))):
        gap2 = (ir[a] - ir[b]).astype(np.float64) ** 2 + (ic[a] - ic[b]).astype(np.float64) ** 2
        width = 0.75 * (depth[a] + depth[b] + 1)
        middle = (black[a] | black[b]) & (lab[a] == lab[b]) & bend[a] & own[a] & own[b]
        middle &= (gap2 >= 4) & (gap2 >= width**2)
        links[i][box[0], box[1]][: middle.shape[0], : middle.shape[1]] |= middle
    return links[0], links[1]


def _inner_cuts(inside, local, apart, rs, cs):
    """Cut links inside one piece (its bounding box ``rs, cs``): height jumps and black borders.

    Returns (cut_h, cut_v, black_h, black_v), the last two the black-border links alone.
    """
    h_pair = inside[:, :-1] & inside[:, 1:]
    v_pair = inside[:-1, :] & inside[1:, :]
    if apart is not None:
        black_h = h_pair & apart[0][rs, cs][:, : h_pair.shape[1]]
        black_v = v_pair & apart[1][rs, cs][: v_pair.shape[0], :]
    else:
        black_h, black_v = np.zeros_like(h_pair), np.zeros_like(v_pair)
    cut_h, cut_v = black_h.copy(), black_v.copy()
    if local is not None:
        lc = local[rs, cs]
        cut_h |= h_pair & (np.abs(lc[:, :-1] - lc[:, 1:]) >= CUT_STEP)
        cut_v |= v_pair & (np.abs(lc[:-1, :] - lc[1:, :]) >= CUT_STEP)
    return cut_h, cut_v, black_h, black_v


#: Engraving stays this far inside its piece's cuts (mm), strokes included.
LABEL_CLEARANCE_MM = 0.5
#: Half the width of an engraved stroke, allowed for around the text (mm).
STROKE_HALF_MM = 0.1


def _place_label(text, free, covered, origin, pixel_mm, simplify_mm, label_mm) -> Label | None:
    """Where and how big a piece's number goes, or None when there is no room for it anywhere.

    On top where the layer above will hide it; otherwise on the face that is glued down
    (``underside``). The disc that holds the text, its strokes and ``LABEL_CLEARANCE_MM`` lies
    inside the piece, clear of its inner cuts, after the outline's smoothing and simplifying.
    """
    # Half the text's diagonal per mm of cap height: the text fits in a disc of that radius.
    half_diag = 0.5 * float(np.hypot(text_width(text, 1.0), 1.0))
    slack = LABEL_CLEARANCE_MM + STROKE_HALF_MM + simplify_mm + pixel_mm  # the pixel edge and rounding
    need = (half_diag * label_mm + slack) / pixel_mm
    for region, underside in ((free & covered, False), (free, True)):
        spot, radius = label_spot(free, region, need)
        if spot is None:
            continue
        size = min(label_mm, (radius * pixel_mm - slack) / half_diag)
        if size >= MIN_LABEL_FRACTION * label_mm:
            x = (spot[1] + origin[1] + 0.5) * pixel_mm
            y = (spot[0] + origin[0] + 0.5) * pixel_mm
            size = size if size == label_mm else float(np.floor(size * 100) / 100)
            return Label(text, x, y, size, underside)
    return None


#: Height differences (layers) across a joined black border below this need no stretching.
STRETCH_EPS = 0.1


def _stretch(plab: np.ndarray, local: np.ndarray | None, apart, cut: np.ndarray | None) -> float:
    """Largest height difference across a black border that a piece keeps joined.

    The check behind the cut rule of :func:`_black_cuts`, from the result: two neighbouring
    pixels of one piece whose link is not cut, one of them black, whose nearest open pixels
    lie apart (on two sides of the border) and whose local heights differ by more than
    ``STRETCH_EPS``: a sheet joined there would have to stretch to take both heights.
    """
    from scipy import ndimage

    if local is None or cut is None or not cut.any():
        return 0.0
    # Candidates first (no distance transform): joined links at a black pixel that step.
    links = ((np.s_[:, :-1], np.s_[:, 1:]), (np.s_[:-1, :], np.s_[1:, :]))
    candidates = []
    for i, (a, b) in enumerate(links):
        jump = np.abs(local[a] - local[b])
        bad = (
            (plab[a] == plab[b])
            & (plab[a] > 0)
            & (cut[a] | cut[b])
            & (jump > STRETCH_EPS)
            & (jump < CUT_STEP)
        )
        if apart is not None:
            bad &= ~apart[i]
        candidates.append(bad)
    if not (candidates[0].any() or candidates[1].any()):
        return 0.0
    # Only those whose two pixels' nearest open pixels lie apart (two sides of the border).
    rows, cols = ndimage.find_objects(
        (np.pad(candidates[0], ((0, 0), (0, 1))) | np.pad(candidates[1], ((0, 1), (0, 0)))).astype(np.uint8)
    )[0]
    sl = (slice(max(rows.start - 64, 0), rows.stop + 65), slice(max(cols.start - 64, 0), cols.stop + 65))
    _, (ir, ic) = ndimage.distance_transform_edt(cut[sl], return_indices=True)
    h = local[sl]
    worst = 0.0
    for i, (a, b) in enumerate(links):
        bad = candidates[i][sl][: ir[a].shape[0], : ir[a].shape[1]]
        bad = bad & (np.maximum(np.abs(ir[a] - ir[b]), np.abs(ic[a] - ic[b])) >= 2)
        if bad.any():
            worst = max(worst, float(np.abs(h[a] - h[b])[bad].max()))
    return worst


def _fragile(plab: np.ndarray, local, apart, radius_px: float) -> np.ndarray:
    """(H, W) bool: the pixels of every piece that lie in a feature narrower than 2 radius_px."""
    from scipy import ndimage

    from tactilemake.stages.features import fragile_parts

    removed = np.zeros(plab.shape, dtype=bool)
    for k, sl in enumerate(ndimage.find_objects(plab), start=1):
        if sl is None:
            continue
        rs = slice(max(sl[0].start - 1, 0), sl[0].stop + 1)
        cs = slice(max(sl[1].start - 1, 0), sl[1].stop + 1)
        inside = plab[rs, cs] == k
        cut_h, cut_v, _, _ = _inner_cuts(inside, local, apart, rs, cs)
        removed[rs, cs] |= fragile_parts(inside, radius_px, cut_h, cut_v)
    return removed


def _trims(old, new, removed, labels, level, role, pixel_mm, names) -> list[Trim]:
    """What was cut off each piece of ``old``, named by the piece of ``new`` it was cut from."""
    from scipy import ndimage

    prefix = f"{level}" if role == "main" else f"{level}s"
    out = []
    for k, sl in enumerate(ndimage.find_objects(old), start=1):
        if sl is None:
            continue
        inside = old[sl] == k
        cut_off = inside & removed[sl]
        if not cut_off.any():
            continue
        rest = np.bincount(new[sl][inside & ~cut_off], minlength=1)
        rest[0] = 0
        piece = f"{prefix}.{int(np.argmax(rest))}" if rest.any() else ""
        area_names = tuple(
            names[int(a) - 1] if 0 < a <= len(names) else str(int(a)) for a in np.unique(labels[sl][cut_off])
        )
        out.append(Trim(piece, level, role, area_names, round(float(cut_off.sum()) * pixel_mm**2, 3)))
    return out


def _cut(
    plab, local, apart, labels, covered, level, role, pixel_mm, simplify_mm, label_mm, names
) -> list[Piece]:
    from scipy import ndimage

    out = []
    prefix = f"{level}" if role == "main" else f"{level}s"
    for k, sl in enumerate(ndimage.find_objects(plab), start=1):
        if sl is None:
            continue
        rs = slice(max(sl[0].start - 1, 0), sl[0].stop + 1)
        cs = slice(max(sl[1].start - 1, 0), sl[1].stop + 1)
        inside = plab[rs, cs] == k
        outer, holes = trace_rings(
            np.pad(inside, 1),
            pixel_mm=pixel_mm,
            origin=(rs.start - 1, cs.start - 1),
            tolerance_mm=simplify_mm,
        )
        vals = local[rs, cs][inside] if local is not None else np.zeros(1, dtype=np.float32)
        cut_h, cut_v, black_h, black_v = _inner_cuts(inside, local, apart, rs, cs)
        slits = tuple(
            trace_slits(
                cut_h,
                cut_v,
                keep_h=black_h,
                keep_v=black_v,
                inside=inside,
                pixel_mm=pixel_mm,
                origin=(rs.start, cs.start),
                tolerance_mm=simplify_mm,
            )
        )
        text = f"{prefix}.{k}"
        # Never on a cut: pixels beside an inner cut count as outside the piece for the number.
        free = inside.copy()
        for links, axis in ((cut_h, 1), (cut_v, 0)):
            if links.any():
                pad = [(0, 0), (0, 0)]
                pad[axis] = (0, 1)
                free &= ~np.pad(links, pad)
                pad[axis] = (1, 0)
                free &= ~np.pad(links, pad)
        label = _place_label(
            text, free, covered[rs, cs], (rs.start, cs.start), pixel_mm, simplify_mm, label_mm
        )
        area_names = tuple(
            names[int(a) - 1] if 0 < a <= len(names) else str(int(a))
            for a in np.unique(labels[rs, cs][inside])
        )
        out.append(
            Piece(
                id=text,
                outer=outer,
                holes=tuple(holes),
                slits=slits,
                layer=level,
                role=role,
                number=k,
                areas=area_names,
                area_mm2=float(inside.sum()) * pixel_mm**2,
                bent=bool(np.abs(vals).max() > 1e-6),
                local_range=(float(vals.min()), float(vals.max())),
                label=label,
            )
        )
    return out
