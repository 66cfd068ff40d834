"""Write a synthetic tactilemake project: a large edge drawing and a spec with a deep relation DAG.

    python benchmarks/make_synthetic.py DIR [--seed 7] [--width 3000] [--height 4000] [--bends 20]
                                            [--bend-spread 3] [--sites 240] [--blobs 110]

writes ``DIR/specs/synthetic.yaml`` and ``DIR/specs/synthetic/edges.png``.

The drawing is meant to look like a plausible traced picture, not a grid:

* a domain-warped Voronoi diagram whose site density varies across the sheet, so cells range
  from small patches to large background fields and their borders wander;
* smooth random closed curves (polar Fourier blobs) laid over it, a third of them holding a
  nested blob and some of those a third level, like eyes in a face or a window in a house;
* borders 1 px wide, thickened to 2 px where a smooth noise field says so.

Every 4-connected interior of at least ``--min-area-px`` pixels gets a named area whose seed is
the interior's most inward pixel. Layers are assigned from a smooth "scene depth" field plus
nesting, and depth relations are written between neighbouring areas along a fixed random order,
so they form a DAG (push-ups where the later area is higher, pull-ups where it is lower, and a
few ``=`` twins). Areas that no relation places get ``min_layer``; the solved heights then equal
the assigned ones exactly.

With ``--bends N`` (default 20; 0 gives the black-and-white flat-only project), N whole Voronoi
cells become bend areas: their interior is painted cyan and the border pixels they share with
2 (sometimes 3) neighbour cells red, so each bends between those seam neighbours, which are
flat areas on different layers at most ``--bend-spread`` layers apart. Junctions with a third
area stay black (cut). Relations that involve a bend cell are dropped (tactilemake rejects
them) and areas left unplaced get ``min_layer``. Half the bends get ``bend: {t: 2}``; the one
whose surroundings fit a plane best (within 0.4 layers, tactilemake allows 0.5) is
``planar: true``. The bends use a random generator of their own, so the drawing and relations
are otherwise those of the flat-only project.

Everything is deterministic for a given seed and size. Needs numpy, scipy and pillow.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FOUR = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)
SPEC_NAME = "synthetic"
#: Cells made bend areas unless told otherwise (``--bends 0``: the flat-only project).
DEFAULT_BENDS = 20
#: Largest height difference (layers) between the seam neighbours of one bend. tactilemake
#: (5ae753c) cannot yet stack a bend that rises 2 or more layers next to an area of a height
#: in between ("pieces rest on each other in a cycle"); ``--bend-spread 3`` shows it.
DEFAULT_BEND_SPREAD = 3
CYAN, RED = (0, 255, 255), (255, 0, 0)


@dataclass(frozen=True)
class Synthetic:
    """What :func:`write_project` wrote."""

    spec: Path
    edges: Path
    width: int
    height: int
    areas: int  # named areas (one seed each)
    unnamed_px: int  # interior pixels in components too small to name
    relations: int  # relations (each depth entry is one relation here)
    layers: int  # distinct heights, 0 .. max
    blobs: int
    nested_blobs: int
    cells: int
    seconds: float
    #: Per bend area: name, setting, pixels, seam neighbours and their layers, plane misfit.
    bends: list[dict] = field(default_factory=list)


# -- random fields -----------------------------------------------------------------------------------


def smooth_noise(rng: np.random.Generator, shape: tuple[int, int], scale_px: float) -> np.ndarray:
    """Smooth noise in about [-1, 1]: a coarse random grid, blurred, bilinearly upsampled."""
    from scipy import ndimage

    rows, cols = shape
    gr, gc = max(2, math.ceil(rows / scale_px) + 3), max(2, math.ceil(cols / scale_px) + 3)
    coarse = ndimage.gaussian_filter(rng.standard_normal((gr, gc)), 0.8, mode="wrap")
    coarse /= np.abs(coarse).max() + 1e-12
    r = np.linspace(1, gr - 2, rows, dtype=np.float32)
    c = np.linspace(1, gc - 2, cols, dtype=np.float32)
    rr, cc = np.meshgrid(r, c, indexing="ij")
    return ndimage.map_coordinates(coarse.astype(np.float32), [rr, cc], order=1).astype(np.float32)


def _sample_sites(rng: np.random.Generator, n: int, rows: int, cols: int) -> np.ndarray:
    """(n, 2) (row, col) Voronoi sites; density varies smoothly (dense 'figure', sparse sky)."""
    centres = rng.uniform([0.2 * rows, 0.2 * cols], [0.8 * rows, 0.8 * cols], size=(3, 2))
    spread = rng.uniform(0.12, 0.25, size=3) * min(rows, cols)
    sites: list[np.ndarray] = []
    while len(sites) < n:
        p = rng.uniform([0, 0], [rows, cols])
        near = [np.exp(-np.sum((p - c) ** 2) / (2 * s**2)) for c, s in zip(centres, spread, strict=True)]
        density = 0.12 + sum(near)
        if rng.uniform() < min(1.0, density):
            if sites and np.min(np.hypot(*(np.asarray(sites) - p).T)) < 25:
                continue
            sites.append(p)
    return np.asarray(sites)


def _voronoi(rng: np.random.Generator, rows: int, cols: int, n_sites: int) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) int32 cell ids 1..n of a domain-warped Voronoi diagram, and its sites."""
    from scipy.spatial import cKDTree

    sites = _sample_sites(rng, n_sites, rows, cols)
    tree = cKDTree(sites)
    # Broad sweeps plus a finer wobble, like a border traced by hand.
    warp_r = smooth_noise(rng, (rows, cols), 300.0) * 55.0 + smooth_noise(rng, (rows, cols), 70.0) * 7.0
    warp_c = smooth_noise(rng, (rows, cols), 300.0) * 55.0 + smooth_noise(rng, (rows, cols), 70.0) * 7.0
    cell = np.empty((rows, cols), dtype=np.int32)
    band = 500  # rows at a time: keeps the query's temporaries small
    c_idx = np.arange(cols, dtype=np.float32)
    for r0 in range(0, rows, band):
        r1 = min(rows, r0 + band)
        rr = np.arange(r0, r1, dtype=np.float32)[:, None] + warp_r[r0:r1]
        cc = c_idx[None, :] + warp_c[r0:r1]
        _, idx = tree.query(np.column_stack([rr.ravel(), cc.ravel()]), workers=-1)
        cell[r0:r1] = idx.reshape(r1 - r0, cols).astype(np.int32) + 1
    return cell, sites


# -- blobs -------------------------------------------------------------------------------------------


@dataclass
class Blob:
    row: float
    col: float
    radius: float
    amps: np.ndarray  # Fourier amplitudes for k = 2..6
    phases: np.ndarray
    depth: int  # 0 top-level, 1 nested, 2 nested twice

    def r_of(self, theta: np.ndarray) -> np.ndarray:
        k = np.arange(2, 2 + len(self.amps))[:, None]
        wobble = (self.amps[:, None] * np.cos(k * theta[None, :] + self.phases[:, None])).sum(axis=0)
        return self.radius * (1.0 + wobble)

    @property
    def r_min(self) -> float:
        return self.radius * (1.0 - float(np.abs(self.amps).sum()))

    @property
    def r_max(self) -> float:
        return self.radius * (1.0 + float(np.abs(self.amps).sum()))

    def mask(self, rows: int, cols: int) -> tuple[tuple[slice, slice], np.ndarray]:
        """Bounding-box slices and the inside mask within them."""
        rm = math.ceil(self.r_max) + 2
        r0, r1 = max(0, int(self.row) - rm), min(rows, int(self.row) + rm + 1)
        c0, c1 = max(0, int(self.col) - rm), min(cols, int(self.col) + rm + 1)
        yy, xx = np.mgrid[r0:r1, c0:c1].astype(np.float32)
        dy, dx = yy - self.row, xx - self.col
        theta = np.arctan2(dy, dx).ravel()
        inside = np.hypot(dy, dx).ravel() <= self.r_of(theta)
        return (slice(r0, r1), slice(c0, c1)), inside.reshape(r1 - r0, c1 - c0)


def _random_blob(rng: np.random.Generator, row: float, col: float, radius: float, depth: int) -> Blob:
    amps = rng.uniform(0.0, 1.0, 5) / np.arange(2, 7) ** 1.3
    amps *= rng.uniform(0.15, 0.4) / amps.sum()  # keep the curve star-shaped and smooth
    return Blob(row, col, radius, amps, rng.uniform(0, 2 * np.pi, 5), depth)


def _blobs(rng: np.random.Generator, rows: int, cols: int, n_top: int) -> list[Blob]:
    """Top-level blobs that do not overlap, each perhaps holding nested ones (parents first)."""
    top: list[Blob] = []
    tries = 0
    while len(top) < n_top and tries < 50 * n_top:
        tries += 1
        radius = float(np.clip(rng.lognormal(np.log(70), 0.55), 18, 320))
        row = rng.uniform(radius * 1.4 + 5, rows - radius * 1.4 - 5)
        col = rng.uniform(radius * 1.4 + 5, cols - radius * 1.4 - 5)
        b = _random_blob(rng, row, col, radius, 0)
        if all(math.hypot(b.row - o.row, b.col - o.col) > b.r_max + o.r_max + 12 for o in top):
            top.append(b)
    out: list[Blob] = []
    for b in top:
        out.append(b)
        parent = b
        while parent.depth < 2 and parent.r_min > 40 and rng.uniform() < (0.6 if parent.depth == 0 else 0.45):
            radius = parent.r_min * rng.uniform(0.3, 0.5)
            child = _random_blob(rng, 0, 0, radius, parent.depth + 1)
            room = parent.r_min - child.r_max - 8
            if room <= 0:
                break
            angle, off = rng.uniform(0, 2 * np.pi), rng.uniform(0, room)
            child.row, child.col = parent.row + off * np.sin(angle), parent.col + off * np.cos(angle)
            out.append(child)
            parent = child
    return out


# -- the drawing -------------------------------------------------------------------------------------


def _region_image(rng: np.random.Generator, rows: int, cols: int, n_sites: int, n_blobs: int):
    """Region ids (cells 1..n, then blobs), the sites, the blobs, and the region under each blob."""
    region, sites = _voronoi(rng, rows, cols, n_sites)
    n_cells = int(region.max())
    blobs = _blobs(rng, rows, cols, n_blobs)
    parent_region: list[int] = []
    for i, blob in enumerate(blobs):
        (rs, cs), inside = blob.mask(rows, cols)
        parent_region.append(int(region[int(blob.row), int(blob.col)]))
        region[rs, cs][inside] = n_cells + 1 + i
    return region, sites, blobs, parent_region


def _borders(rng: np.random.Generator, region: np.ndarray) -> np.ndarray:
    """1 px borders where the region id changes, 2 px where a smooth noise field is high.

    Marking the pixel before each change (right and down) separates every pair of regions:
    two 4-adjacent non-border pixels always share a region.
    """
    border = np.zeros(region.shape, dtype=bool)
    dc = region[:, 1:] != region[:, :-1]
    dr = region[1:, :] != region[:-1, :]
    border[:, :-1] |= dc
    border[:-1, :] |= dr
    thick = smooth_noise(rng, region.shape, 400.0) > 0.15
    border[:, 1:] |= dc & thick[:, 1:]
    border[1:, :] |= dr & thick[1:, :]
    return border


def _components(border: np.ndarray, min_area_px: int):
    """Interior components, their sizes and a seed (row, col) deep inside each named one."""
    from scipy import ndimage

    comp, n = ndimage.label(~border, structure=FOUR)
    sizes = np.bincount(comp.ravel(), minlength=n + 1)
    keep = [k for k in range(1, n + 1) if sizes[k] >= min_area_px]
    # Pad with border so seeds keep away from the sheet's edge too.
    dist = ndimage.distance_transform_cdt(np.pad(~border, 1), metric="taxicab")[1:-1, 1:-1]
    seeds: dict[int, tuple[int, int]] = {}
    for k, sl in enumerate(ndimage.find_objects(comp), start=1):
        if sl is None or sizes[k] < min_area_px:
            continue
        d = np.where(comp[sl] == k, dist[sl], -1)
        r, c = np.unravel_index(int(np.argmax(d)), d.shape)
        seeds[k] = (int(r + sl[0].start), int(c + sl[1].start))
    unnamed_px = int(sizes[1:].sum() - sizes[keep].sum())
    return comp, keep, seeds, unnamed_px


def _adjacent_pairs(comp: np.ndarray) -> set[tuple[int, int]]:
    """Pairs of components facing each other across a 1-2 px border."""
    pairs: set[tuple[int, int]] = set()
    for gap in (2, 3):
        for a, b in ((comp[:, :-gap], comp[:, gap:]), (comp[:-gap, :], comp[gap:, :])):
            m = (a != b) & (a > 0) & (b > 0)
            lo, hi = np.minimum(a[m], b[m]), np.maximum(a[m], b[m])
            key = np.unique(lo.astype(np.int64) * (1 << 32) + hi)
            pairs.update(zip((key >> 32).tolist(), (key & 0xFFFFFFFF).tolist(), strict=True))
    return pairs


def _assign_layers(
    rng: np.random.Generator, n_cells: int, blobs: list[Blob], parent_region: list[int], cell_centres
) -> dict[int, int]:
    """Layer per region: cells from a smooth scene-depth field; blobs above what holds them."""
    bumps = [
        (rng.uniform(0.15, 0.85), rng.uniform(0.15, 0.85), rng.uniform(0.15, 0.3), rng.uniform(3, 5))
        for _ in range(3)
    ]
    layer: dict[int, int] = {}
    for cell in range(1, n_cells + 1):
        y, x = cell_centres[cell]
        h = sum(a * math.exp(-((x - bx) ** 2 + (y - by) ** 2) / (2 * s**2)) for bx, by, s, a in bumps)
        layer[cell] = int(min(6, round(h)))
    for i, blob in enumerate(blobs):
        rid = n_cells + 1 + i
        under = layer[parent_region[i]]
        layer[rid] = min(11, under + (int(rng.integers(1, 4)) if blob.depth == 0 else 1))
    return layer


def _relations(
    rng: np.random.Generator,
    names: dict[int, str],
    comp_layer: dict[int, int],
    pairs: set[tuple[int, int]],
) -> list[tuple[str, int, int, bool]]:
    """Depth entries between neighbours, oriented along a random order (so a DAG).

    Returns ``(text, late, early, twin)`` per entry, in spec order: ``late`` is placed
    relative to ``early`` (for a twin ``late = early``, ``late`` is the twin).
    """
    ids = sorted(names)
    neighbours: dict[int, set[int]] = {k: set() for k in ids}
    for a, b in pairs:
        if a in neighbours and b in neighbours:
            neighbours[a].add(b)
            neighbours[b].add(a)
    # A few '=' twins: an area that shares its neighbour's layer and takes part in nothing else.
    twins: dict[int, int] = {}
    for k in rng.permutation(ids).tolist():
        if len(twins) >= 12:
            break
        same = [n for n in sorted(neighbours[k]) if comp_layer[n] == comp_layer[k] and n not in twins]
        if same and k not in twins.values() and all(n not in twins for n in neighbours[k]):
            twins[k] = same[0]
    # Mostly bottom-up order (push-ups), with enough noise that ~1 in 6 relations is a pull-up.
    rank = {k: comp_layer[k] + rng.uniform(-1.2, 1.2) for k in ids}
    entries: list[tuple[str, int, int, bool]] = []
    for a, b in sorted(pairs):
        if a not in names or b not in names or a in twins or b in twins:
            continue
        if comp_layer[a] == comp_layer[b]:
            continue
        early, late = (a, b) if rank[a] < rank[b] else (b, a)
        diff = comp_layer[late] - comp_layer[early]
        d = "" if abs(diff) == 1 else str(abs(diff))
        op = ">" if diff > 0 else "<"
        entries.append((f"{names[late]} {op}{d} {names[early]}", late, early, False))
    for k, other in sorted(twins.items()):
        entries.append((f"{names[k]} = {names[other]}", k, other, True))
    order = rng.permutation(len(entries))
    return [entries[i] for i in order]


def _floors(
    names: dict[int, str], comp_layer: dict[int, int], entries: list[tuple[str, int, int, bool]], skip
) -> dict[str, int]:
    """``min_layer`` of the areas no entry places (and that are not in ``skip``, the bends)."""
    placed = {late for _, late, _, twin in entries if not twin}
    twins = {late for _, late, _, twin in entries if twin}
    return {
        names[k]: comp_layer[k]
        for k in sorted(names)
        if k not in placed and k not in twins and k not in skip and comp_layer[k]
    }


# -- bends ------------------------------------------------------------------------------------------

#: Least seam (red pixels) between a bend cell and a seam neighbour, and least contact (pixels
#: of the neighbour next to the seam). tactilemake ignores contacts under 2 mm (10 px at 0.2 mm).
MIN_SEAM_PX = 40
MIN_CONTACT_PX = 30
#: Bend cells are cells of this many pixels (big enough to bend visibly, small enough to be a part).
BEND_CELL_PX = (8_000, 150_000)
#: Most relations a bend cell may take part in (they are dropped): 20 bends keep >= 500 of 569.
BEND_MAX_RELATIONS = 3
#: Largest deviation (layers) of a planar bend's surroundings from their plane; tactilemake allows 0.5.
PLANE_FIT = 0.4
SQUARE5 = np.ones((5, 5), dtype=bool)


@dataclass(frozen=True)
class BendCell:
    comp: int
    seams: tuple[int, ...]  # seam neighbours (components), the longest seam first
    box: tuple[slice, slice]
    cyan: np.ndarray  # (h, w) bool in box: the cell's interior
    red: np.ndarray  # (h, w) bool in box: its seams
    misfit: float  # largest deviation of its surroundings from their best plane (inf: no plane)


def _plane_misfit(ext_rows: np.ndarray, ext_cols: np.ndarray, ground: np.ndarray) -> float:
    """As tactilemake's planar bend check: max |plane - height| of the surrounding pixels."""
    design = np.column_stack([ext_cols, ext_rows, np.ones_like(ext_cols)]).astype(np.float64)
    coef, _, rank, _ = np.linalg.lstsq(design, ground.astype(np.float64), rcond=None)
    return float(np.abs(design @ coef - ground).max()) if rank == 3 else math.inf


def _bend_cell(rng, k, box, comp, border, comp_layer, neighbours, spread: int) -> BendCell | None:
    """Cell ``k`` as a bend with seams to 2 (or 3) of ``neighbours``, or None.

    The first seam is the longest; the second the longest to a neighbour on another layer,
    at most ``spread`` layers away; half the time a third, keeping within ``spread``.
    """
    from scipy import ndimage

    sub, edge = comp[box], border[box]
    cyan = sub == k
    near = ndimage.binary_dilation(cyan, SQUARE5)
    seams: list[tuple[int, int, np.ndarray]] = []  # (-length, neighbour, seam pixels)
    for n in sorted(neighbours):
        mine = sub == n
        others = (sub > 0) & ~cyan & ~mine
        # Border pixels between the two cells only: junctions with a third area stay black.
        seam = (
            edge & near & ndimage.binary_dilation(mine, SQUARE5) & ~ndimage.binary_dilation(others, SQUARE5)
        )
        contact = int((mine & ndimage.binary_dilation(seam, FOUR)).sum())
        if int(seam.sum()) >= MIN_SEAM_PX and contact >= MIN_CONTACT_PX:
            seams.append((-int(seam.sum()), n, seam))
    seams.sort(key=lambda x: x[:2])
    if not seams:
        return None

    def fits(levels: list[int], new: int) -> bool:
        return max(*levels, new) - min(*levels, new) <= spread

    chosen = [seams[0]]
    first = comp_layer[seams[0][1]]
    second = next((x for x in seams if comp_layer[x[1]] != first and fits([first], comp_layer[x[1]])), None)
    if second is None:
        return None
    chosen.append(second)
    if rng.uniform() < 0.5:
        levels = [first, comp_layer[second[1]]]
        third = next((x for x in seams if x not in chosen and fits(levels, comp_layer[x[1]])), None)
        if third is not None:
            chosen.append(third)
    red = np.zeros_like(cyan)
    for x in chosen:
        red |= x[2]
    # The plane through the pixels the seams join (tactilemake's 'surroundings' of the bend).
    ext = np.zeros(cyan.shape, dtype=np.int64)
    grown = ndimage.binary_dilation(red, FOUR)
    for x in chosen:
        ext[(sub == x[1]) & grown] = comp_layer[x[1]] + 1
    er, ec = np.nonzero(ext)
    misfit = _plane_misfit(er + box[0].start, ec + box[1].start, ext[er, ec] - 1)
    return BendCell(k, tuple(x[1] for x in chosen), box, cyan, red, misfit)


def _choose_bends(
    rng: np.random.Generator,
    count: int,
    comp: np.ndarray,
    border: np.ndarray,
    cells: list[int],
    comp_layer: dict[int, int],
    pairs: set[tuple[int, int]],
    relation_count: dict[int, int],
    spread: int,
) -> list[BendCell]:
    """``count`` cells, in a random order, that bend between 2-3 neighbours at different heights.

    ``cells`` are the named components that are whole Voronoi cells. A bend cell is of
    BEND_CELL_PX pixels, takes part in at most BEND_MAX_RELATIONS relations, has no holes
    and touches no other bend cell, and its seam neighbours are named flat areas that are
    no other bend's seam neighbours: so every bend group is one bend and 2-3 flat areas.
    """
    from scipy import ndimage

    neighbours: dict[int, set[int]] = {}
    for a, b in pairs:
        if a in comp_layer and b in comp_layer:
            neighbours.setdefault(a, set()).add(b)
            neighbours.setdefault(b, set()).add(a)
    sizes = np.bincount(comp.ravel())
    boxes = ndimage.find_objects(comp)
    chosen: list[BendCell] = []
    bend_ids: set[int] = set()
    seam_ids: set[int] = set()
    for k in rng.permutation(sorted(cells)).tolist():
        if len(chosen) == count:
            break
        if (
            not BEND_CELL_PX[0] <= sizes[k] <= BEND_CELL_PX[1]
            or relation_count.get(k, 0) > BEND_MAX_RELATIONS
        ):
            continue
        if k in seam_ids or neighbours.get(k, set()) & bend_ids:
            continue
        sl = boxes[k - 1]
        box = tuple(
            slice(max(0, s.start - 6), min(n, s.stop + 6)) for s, n in zip(sl, comp.shape, strict=True)
        )
        inside = comp[box] == k
        if not np.array_equal(ndimage.binary_fill_holes(inside), inside):
            continue  # holds a blob: keep bends simple
        free = neighbours.get(k, set()) - seam_ids
        bend = _bend_cell(rng, k, box, comp, border, comp_layer, free, spread)
        if bend is None:
            continue
        chosen.append(bend)
        bend_ids.add(k)
        seam_ids.update(bend.seams)
    return chosen


def _spec_text(
    title: str,
    seeds: dict[str, tuple[int, int]],
    floors: dict[str, int],
    depth: list[str],
    bends: dict[str, str] | None = None,
):
    lines = [
        f"# Generated by benchmarks/make_synthetic.py ({title}). Do not edit.",
        f"name: {SPEC_NAME}",
        "title: Synthetic benchmark drawing",
        "artist: benchmarks/make_synthetic.py",
        "source: {edges: synthetic/edges.png}",
        "pixel_mm: 0.2",
        "areas:",
    ]
    bends = bends or {}
    for name, (r, c) in seeds.items():
        if name in floors:
            lines.append(f"  {name}: {{seed: [{c}, {r}], min_layer: {floors[name]}}}")
        elif bends.get(name):
            lines.append(f"  {name}: {{seed: [{c}, {r}], bend: {bends[name]}}}")
        else:
            lines.append(f"  {name}: [{c}, {r}]")
    lines.append("depth:")
    lines += [f'  - "{d}"' for d in depth]
    lines += ["outputs:", "  - kind: layered-depth-diagram", ""]
    return "\n".join(lines)


def write_project(
    folder: Path,
    *,
    seed: int = 7,
    width: int = 3000,
    height: int = 4000,
    n_sites: int = 240,
    n_blobs: int = 110,
    min_area_px: int = 80,
    bends: int = DEFAULT_BENDS,
    bend_spread: int = DEFAULT_BEND_SPREAD,
) -> Synthetic:
    """Generate the drawing and spec into ``folder`` (a tactilemake project directory).

    ``bends`` cells become bend areas (see the module docstring); with 0 the drawing is
    black and white, byte for byte the flat-only project of earlier versions.
    """
    from PIL import Image

    t0 = time.perf_counter()
    rng = np.random.default_rng(seed)
    rows, cols = height, width
    region, sites, blobs, parent_region = _region_image(rng, rows, cols, n_sites, n_blobs)
    n_cells = len(sites)
    border = _borders(rng, region)

    comp, keep, seeds_px, unnamed_px = _components(border, min_area_px)
    # Each component inherits the layer of the region it lies in.
    cell_centres = {i + 1: (r / rows, c / cols) for i, (r, c) in enumerate(sites)}
    region_layer = _assign_layers(rng, n_cells, blobs, parent_region, cell_centres)
    names: dict[int, str] = {}
    comp_layer: dict[int, int] = {}
    per_region: dict[int, int] = {}
    region_of: dict[int, int] = {}  # component -> the region (cell or blob) it lies in
    for k in keep:
        r, c = seeds_px[k]
        rid = int(region[r, c])
        region_of[k] = rid
        per_region[rid] = per_region.get(rid, 0) + 1
        kind = f"cell{rid:03d}" if rid <= n_cells else f"blob{rid - n_cells:03d}"
        names[k] = kind if per_region[rid] == 1 else f"{kind}_{per_region[rid]}"
        comp_layer[k] = region_layer[rid]
    pairs = _adjacent_pairs(comp)
    entries = _relations(rng, names, comp_layer, pairs)

    chosen: list[BendCell] = []
    if bends:
        # A generator of its own, so the drawing and relations above stay those of the flat project.
        bend_rng = np.random.default_rng([seed, 1])
        relation_count: dict[int, int] = {}
        for _, late, early, _ in entries:
            for k in (late, early):
                relation_count[k] = relation_count.get(k, 0) + 1
        # Whole Voronoi cells: the only named part of their cell. By region id, not by parsing
        # the name: "cell1234" has four digits.
        cells = [k for k in names if region_of[k] <= n_cells and per_region[region_of[k]] == 1]
        chosen = _choose_bends(
            bend_rng, bends, comp, border, cells, comp_layer, pairs, relation_count, bend_spread
        )
        if len(chosen) < bends:
            raise ValueError(f"only {len(chosen)} cells can be bends, {bends} asked for")
    bend_ids = {b.comp for b in chosen}
    # Relations may not involve bend areas (they take their height from their neighbours).
    entries = [e for e in entries if e[1] not in bend_ids and e[2] not in bend_ids]
    floors = _floors(names, comp_layer, entries, bend_ids)
    depth = [text for text, *_ in entries]
    # Half the bends blend with C1 seams (t: 2), half linearly (the default); the one whose
    # surroundings fit a plane best is planar, if they fit one well within tactilemake's limit.
    settings = {names[b.comp]: "{t: 2}" if i % 2 == 0 else "" for i, b in enumerate(chosen)}
    planar = min(chosen, key=lambda b: (b.misfit, b.comp), default=None)
    if planar is not None and planar.misfit <= PLANE_FIT:
        settings[names[planar.comp]] = "{planar: true}"
    else:
        planar = None

    specs = folder / "specs"
    (specs / SPEC_NAME).mkdir(parents=True, exist_ok=True)
    edges = specs / SPEC_NAME / "edges.png"
    grey = np.where(border, 0, 255).astype(np.uint8)
    if chosen:
        from scipy import ndimage

        rgb = np.repeat(grey[:, :, None], 3, axis=2)
        bent = np.zeros(grey.shape, dtype=bool)
        for b in chosen:
            view = rgb[b.box]
            view[b.cyan] = CYAN
            view[b.red] = RED
            bent[b.box] |= b.cyan | b.red
        # Every bend a group of its own: its cyan and red pixels touch no other bend's.
        groups = ndimage.label(bent, structure=FOUR)[1]
        assert groups == len(chosen), f"{len(chosen)} bends make {groups} bend groups"
        Image.fromarray(rgb).save(edges, optimize=False, compress_level=6)
    else:
        Image.fromarray(grey).save(edges, optimize=False, compress_level=6)
    seeds = {names[k]: seeds_px[k] for k in keep}
    spec = specs / f"{SPEC_NAME}.yaml"
    spec.write_text(_spec_text(f"seed {seed}, {cols} x {rows}", seeds, floors, depth, settings))
    flat_layers = [v for k, v in comp_layer.items() if k not in bend_ids]
    return Synthetic(
        spec=spec,
        edges=edges,
        width=cols,
        height=rows,
        areas=len(seeds),
        unnamed_px=unnamed_px,
        relations=len(depth),
        layers=max(flat_layers) + 1,
        blobs=len(blobs),
        nested_blobs=sum(1 for b in blobs if b.depth > 0),
        cells=n_cells,
        seconds=time.perf_counter() - t0,
        bends=[
            {
                "name": names[b.comp],
                "setting": settings[names[b.comp]] or "default",
                "px": int(b.cyan.sum()),
                "seams": {names[n]: comp_layer[n] for n in b.seams},
                "plane_misfit": round(b.misfit, 3),
            }
            for b in chosen
        ],
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder", type=Path, help="project directory to write specs/ into")
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--width", type=int, default=3000, help="columns (default 3000)")
    p.add_argument("--height", type=int, default=4000, help="rows (default 4000)")
    p.add_argument(
        "--bends",
        type=int,
        default=DEFAULT_BENDS,
        help=f"cells made bend areas (default {DEFAULT_BENDS}; 0: the flat-only project)",
    )
    p.add_argument("--sites", type=int, default=240, help="Voronoi cells (default 240)")
    p.add_argument("--blobs", type=int, default=110, help="top-level blobs (default 110)")
    p.add_argument(
        "--bend-spread",
        type=int,
        default=DEFAULT_BEND_SPREAD,
        help=f"most layers between the seam neighbours of a bend (default {DEFAULT_BEND_SPREAD})",
    )
    args = p.parse_args(argv)
    made = write_project(
        args.folder,
        seed=args.seed,
        width=args.width,
        height=args.height,
        n_sites=args.sites,
        n_blobs=args.blobs,
        bends=args.bends,
        bend_spread=args.bend_spread,
    )
    info = {k: (str(v) if isinstance(v, Path) else v) for k, v in made.__dict__.items()}
    print(json.dumps(info, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
