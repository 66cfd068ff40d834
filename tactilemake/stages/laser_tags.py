"""Braille tags for a laser-cut layered depth diagram: where each goes, and its geometry.

A tag is a plate with rounded corners carrying a braille block, glued on the top piece over
its area. It goes where the plate fits on that piece, over the area, at least ``clearance_mm``
from the piece's edges, from the pieces glued above it and from the tags placed before it
(larger areas first); a label that fits nowhere wrapped to any width gets a key tag (a letter)
and its full text on the key plate. Laser: the plate is cut, and its face rastered away
around the dots, which stay raised. Printer: the plate with domed dots, as a height field.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from tactilemake.core.artifacts import AreaMap, LayerSet, Piece
from tactilemake.core.tags import Tag, TagSet
from tactilemake.stages.braille_cells import Cells, dot_centres, key_names, wrap


def cells_of(tags: TagSet) -> Cells:
    return Cells(
        tags.dot_base_mm, tags.dot_height_mm, tags.dot_pitch_mm, tags.cell_pitch_mm, tags.line_pitch_mm
    )


def plate_size(lines: Sequence[str], cells: Cells, pad_mm: float) -> tuple[float, float]:
    w, h = cells.size(list(lines))
    return (round(w + 2 * pad_mm, 3), round(h + 2 * pad_mm, 3))


def rounded_rect(x: float, y: float, w: float, h: float, r: float, per_corner: int = 8) -> np.ndarray:
    """(n, 2) closed ring (first point not repeated), clockwise on screen, of a w x h rectangle
    at top-left (x, y) with corners of radius r."""
    r = min(r, w / 2, h / 2)
    out: list[tuple[float, float]] = []
    corners = (
        (x + w - r, y + r, -90.0),
        (x + w - r, y + h - r, 0.0),
        (x + r, y + h - r, 90.0),
        (x + r, y + r, 180.0),
    )
    for cx, cy, start in corners:
        for k in range(per_corner + 1):
            a = np.radians(start + 90.0 * k / per_corner)
            out.append((cx + r * np.cos(a), cy + r * np.sin(a)))
    return np.round(np.asarray(out, dtype=float), 4)


def outline(tag: Tag, corner_mm: float) -> np.ndarray:
    return rounded_rect(tag.at_mm[0], tag.at_mm[1], tag.size_mm[0], tag.size_mm[1], corner_mm)


def dots(tag: Tag, cells: Cells, pad_mm: float) -> np.ndarray:
    """(N, 2) centres of the tag's raised dots, picture mm."""
    return dot_centres(list(tag.lines), tag.at_mm[0] + pad_mm, tag.at_mm[1] + pad_mm, cells)


def tag_cells(
    tag: Tag, cells: Cells, pad_mm: float
) -> list[tuple[int, int, tuple[float, float], np.ndarray]]:
    """(line, column, dot 1 place, raised dot centres) of every non-blank cell on the tag."""
    r = cells.dot_base_mm / 2
    x0, y0 = tag.at_mm[0] + pad_mm, tag.at_mm[1] + pad_mm
    out = []
    for i, line in enumerate(tag.lines):
        for j, ch in enumerate(line):
            here = dot_centres([ch], x0 + j * cells.cell_pitch_mm, y0 + i * cells.line_pitch_mm, cells)
            if len(here):
                origin = (x0 + r + j * cells.cell_pitch_mm, y0 + r + i * cells.line_pitch_mm)
                out.append((i, j, origin, here))
    return out


def engrave_region(tag: Tag, cells: Cells, pad_mm: float, corner_mm: float, segments: int = 24) -> Any:
    """The area to raster on a tag: the plate minus a disc of the dot base round every dot
    (shapely polygon with the discs as holes)."""
    from shapely.geometry import Point, Polygon

    plate = Polygon(outline(tag, corner_mm))
    discs = [
        Point(x, y).buffer(cells.dot_base_mm / 2, quad_segs=segments // 4)
        for x, y in dots(tag, cells, pad_mm)
    ]
    for disc in discs:
        plate = plate.difference(disc)
    return plate


def _raster(pieces: Sequence[Piece], shape: tuple[int, int], pixel_mm: float) -> np.ndarray:
    """Bool (H, W): pixel centres inside any of the pieces (holes cut out)."""
    from PIL import Image, ImageDraw

    image = Image.new("1", (shape[1], shape[0]), 0)
    draw = ImageDraw.Draw(image)
    f = 1 / pixel_mm
    for p in pieces:
        draw.polygon([(x * f - 0.5, y * f - 0.5) for x, y in p.outer], fill=1)
        for h in p.holes:
            draw.polygon([(x * f - 0.5, y * f - 0.5) for x, y in h], fill=0)
    return np.asarray(image, dtype=bool)


def _fit(
    free: np.ndarray,
    inside: np.ndarray,
    pixel_mm: float,
    size_mm: tuple[float, float],
    clearance_mm: float,
    near_xy: tuple[float, float],
) -> tuple[float, float] | None:
    """Top-left (x, y) mm of a block of ``size_mm`` lying in ``inside`` with every point at
    least ``clearance_mm`` from anything not ``free``, nearest ``near_xy``; None if none fits."""
    from scipy import ndimage

    rows, cols = free.shape
    w = int(np.ceil(size_mm[0] / pixel_mm)) + 1
    h = int(np.ceil(size_mm[1] / pixel_mm)) + 1
    if w > cols or h > rows:
        return None
    clear = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] * pixel_mm > clearance_mm + pixel_mm
    ok = (clear & inside).astype(np.uint8)
    low = ndimage.minimum_filter(ok, size=(h, w), mode="constant", cval=0)
    fits = low[h // 2 : h // 2 + rows - h + 1, w // 2 : w // 2 + cols - w + 1]
    where = np.argwhere(fits > 0)
    if len(where) == 0:
        return None
    centre_xy = (where[:, ::-1] + np.array([w / 2, h / 2])) * pixel_mm
    best = int(np.argmin(((centre_xy - np.asarray(near_xy)) ** 2).sum(axis=1)))
    r, c = where[best]
    return (float(c * pixel_mm), float(r * pixel_mm))


def _deepest(mask: np.ndarray, pixel_mm: float) -> tuple[float, float]:
    """(x, y) mm of the point of ``mask`` farthest from its edge (the first such pixel)."""
    from scipy import ndimage

    depth = ndimage.distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
    r, c = np.unravel_index(int(np.argmax(depth)), depth.shape)
    return ((c + 0.5) * pixel_mm, (r + 0.5) * pixel_mm)


def place_tags(
    layers: LayerSet,
    areas: AreaMap,
    labels: Sequence[Any],
    *,
    cells: Cells | None = None,
    clearance_mm: float = 3.0,
    pad_mm: float = 2.0,
    corner_mm: float = 1.5,
    plate_mm: float = 1.5,
    max_cells: int = 16,
) -> TagSet:
    """A tag for each of ``labels`` (objects with ``name``, ``text`` and ``braille``) that names
    an area of ``areas``: inline where its braille (wrapped to at most ``max_cells``, else to
    fewer) fits on the area's top piece, else a key tag; larger areas first."""
    cells = Cells() if cells is None else cells
    grid = areas.labels
    shape = (int(grid.shape[0]), int(grid.shape[1]))
    pixel_mm = areas.pixel_mm
    info = {a.name: (k, a) for k, a in enumerate(areas.table, start=1)}
    todo = sorted(
        (lb for lb in labels if lb.name in info), key=lambda lb: (-info[lb.name][1].area_mm2, lb.name)
    )
    placed = np.zeros(shape, dtype=bool)
    keys = iter(key_names(len(todo)))
    tags: list[Tag] = []
    for label in todo:
        k = info[label.name][0]
        covering = [p for p in layers.pieces if label.name in p.areas and p.role == "main"]
        if not covering:
            continue
        top = max(covering, key=lambda p: (p.layer, p.area_mm2))
        above = [p for p in layers.pieces if p.layer > top.layer]
        free = _raster([top], shape, pixel_mm) & ~_raster(above, shape, pixel_mm) & ~placed
        inside = grid == k
        near = _deepest(inside, pixel_mm)
        full = tuple(wrap(label.braille, max_cells))
        chosen: tuple[tuple[str, ...], tuple[float, float]] | None = None
        for width in sorted({max_cells, 12, 8, 6}, reverse=True):
            lines = tuple(wrap(label.braille, min(width, max_cells)))
            if not lines:
                break
            at = _fit(free, inside, pixel_mm, plate_size(lines, cells, pad_mm), clearance_mm, near)
            if at is not None:
                chosen = (lines, at)
                break
        key = ""
        if chosen is None:
            from tactilemake.core.braille import translate

            key = next(keys)
            lines = (translate(key, "ueb-grade1"),)
            size = plate_size(lines, cells, pad_mm)
            at = _fit(free, inside, pixel_mm, size, clearance_mm, near)
            if at is None:  # anywhere on the top piece, still with the clearance
                at = _fit(free, free, pixel_mm, size, clearance_mm, near)
            chosen = (lines, at if at is not None else (0.0, 0.0))
            piece = top.id if at is not None else ""
        else:
            piece = top.id
        lines, at = chosen
        size = plate_size(lines, cells, pad_mm)
        tag = Tag(label.name, label.text, key, lines, full, piece, (round(at[0], 3), round(at[1], 3)), size)
        tags.append(tag)
        if piece:
            r0, c0 = int(at[1] / pixel_mm), int(at[0] / pixel_mm)
            r1, c1 = (
                int(np.ceil((at[1] + size[1]) / pixel_mm)) + 1,
                int(np.ceil((at[0] + size[0]) / pixel_mm)) + 1,
            )
            placed[max(r0, 0) : r1, max(c0, 0) : c1] = True
    key_lines: list[str] = []
    for tag in tags:
        if tag.key:
            from tactilemake.core.braille import BLANK

            key_lines += wrap(tag.lines[0] + BLANK + BLANK.join(tag.full), max_cells + 4)
    return TagSet(
        tuple(tags),
        tuple(key_lines),
        areas.width_mm,
        areas.height_mm,
        pad_mm,
        corner_mm,
        plate_mm,
        cells.dot_base_mm,
        cells.dot_height_mm,
        cells.dot_pitch_mm,
        cells.cell_pitch_mm,
        cells.line_pitch_mm,
    )


def key_plate(tags: TagSet) -> Tag | None:
    """The key plate as a tag at the origin (None when every label is inline)."""
    if not tags.key_lines:
        return None
    size = plate_size(tags.key_lines, cells_of(tags), tags.pad_mm)
    return Tag("key-plate", "key", "", tags.key_lines, tags.key_lines, "", (0.0, 0.0), size)


def layout(tags: Sequence[Tag], gap_mm: float = 4.0, width_mm: float = 300.0) -> list[Tag]:
    """The tags moved to lie in rows, ``gap_mm`` apart, from the origin (a sheet or a bed)."""
    out: list[Tag] = []
    x = y = row_h = 0.0
    for t in tags:
        if x > 0 and x + t.size_mm[0] > width_mm:
            x, y, row_h = 0.0, y + row_h + gap_mm, 0.0
        out.append(
            Tag(t.name, t.text, t.key, t.lines, t.full, t.piece, (round(x, 3), round(y, 3)), t.size_mm)
        )
        x += t.size_mm[0] + gap_mm
        row_h = max(row_h, t.size_mm[1])
    return out


def tag_height(tag: Tag, tags: TagSet, pixel_mm: float = 0.1) -> tuple[np.ndarray, float]:
    """The printed tag as a height field: (H, W) mm, plate ``plate_mm`` thick with domed dots,
    sampled over the plate's bounding box from its top-left corner; and the grid spacing."""
    from tactilemake.stages.braille_cells import domes

    cells = cells_of(tags)
    cols = round(tag.size_mm[0] / pixel_mm) + 1
    rows = round(tag.size_mm[1] / pixel_mm) + 1
    local = Tag(tag.name, tag.text, tag.key, tag.lines, tag.full, tag.piece, (0.0, 0.0), tag.size_mm)
    z = tags.plate_mm + domes((rows, cols), pixel_mm, dots(local, cells, tags.pad_mm), cells)
    return z.astype(np.float32), pixel_mm
