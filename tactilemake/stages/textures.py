"""Tactile textures: repeating raised patterns built to the guideline numbers, as rasters and shapes.

Furferi et al. (2014), section 2 (after Levi and Rolli 1994): a raised element is hard to
feel when narrower than 0.5 mm, and raised elements need about 2 mm between them. Every
texture here keeps its elements at least :data:`MIN_ELEMENT_MM` wide and at least
:data:`MIN_GAP_MM` apart, with some room to spare for rasterising and smoothing.

A texture is one function of the plane: its signed distance (mm, negative inside a raised
element) at any point ``(x, y)`` in mm, y pointing down as in SVG. Both forms come from the
same numbers:

- :meth:`Texture.coverage` samples it on pixels (0..1, the part of each pixel that is raised,
  for height maps);
- :meth:`Texture.shapes` builds the raised elements as shapely polygons over a box (for SVG
  and PDF), and :func:`texture_in` clips them to a region, dropping slivers thinner than the
  minimum width.

Texture names are identifiers (``lines_45``), so a spec can name them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

#: A raised line narrower than this is hard to feel (Furferi et al. 2014, section 2, criterion 4).
MIN_ELEMENT_MM = 0.5
#: Raised elements closer than this merge under the finger (section 2, criterion 5).
MIN_GAP_MM = 2.0
#: Most distinct textures a reader tells apart in one diagram (the AFB's advice, as the paper cites it).
MAX_DISTINCT = 5


@dataclass(frozen=True)
class Texture:
    """One pattern: its name, what it looks like, and its element width and spacing (mm)."""

    name: str
    doc: str
    kind: str  # "dots", "lines", "grid", "basket", "waves", "solid"
    width_mm: float  # line width or dot diameter
    pitch_mm: float  # centre-to-centre spacing of neighbouring elements (cell size for basket)
    angle_deg: float = 0.0  # lines: direction on the page, counter-clockwise from +x as seen
    amplitude_mm: float = 0.0  # waves
    wavelength_mm: float = 0.0  # waves

    @property
    def gap_mm(self) -> float:
        """Least free distance between two of its elements."""
        if self.kind == "solid":
            return math.inf
        if self.kind == "basket":
            return min(
                self.pitch_mm / 2 - self.width_mm, _BASKET_END_GAP + self.pitch_mm / 4 - self.width_mm / 2
            )
        if self.kind == "waves":
            slope = 2 * math.pi * self.amplitude_mm / self.wavelength_mm
            return self.pitch_mm / math.hypot(1.0, slope) - self.width_mm
        return self.pitch_mm - self.width_mm

    def distance(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Signed distance (mm) to the nearest element's edge: negative inside. ``x``, ``y`` in mm."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        half = self.width_mm / 2
        if self.kind == "solid":
            return np.full(np.broadcast(x, y).shape, -np.inf)
        if self.kind == "dots":
            return _hex_distance(x, y, self.pitch_mm) - half
        if self.kind == "lines":
            return _stripe_distance(x, y, self.pitch_mm, self.angle_deg) - half
        if self.kind == "grid":
            return (
                np.minimum(
                    _stripe_distance(x, y, self.pitch_mm, 0.0), _stripe_distance(x, y, self.pitch_mm, 90.0)
                )
                - half
            )
        if self.kind == "basket":
            return _basket_distance(x, y, self.pitch_mm, self.width_mm)
        if self.kind == "waves":
            k = 2 * math.pi / self.wavelength_mm
            v = y - self.amplitude_mm * np.sin(k * x)
            slope = self.amplitude_mm * k * np.cos(k * x)
            off = np.abs(np.mod(v + self.pitch_mm / 2, self.pitch_mm) - self.pitch_mm / 2)
            return off / np.sqrt(1 + slope * slope) - half
        raise ValueError(f"unknown texture kind {self.kind!r}")

    def coverage(self, x: np.ndarray, y: np.ndarray, pixel_mm: float) -> np.ndarray:
        """Raised part (0..1) of the pixels centred on ``x``, ``y`` (mm), ``pixel_mm`` wide, float32."""
        if pixel_mm <= 0:
            raise ValueError(f"pixel_mm must be greater than 0, got {pixel_mm!r}")
        if self.kind == "solid":
            return np.ones(np.broadcast(np.asarray(x), np.asarray(y)).shape, dtype=np.float32)
        return np.clip(0.5 - self.distance(x, y) / pixel_mm, 0.0, 1.0).astype(np.float32)

    def shapes(self, box: tuple[float, float, float, float]) -> Any:
        """The raised elements over ``box`` = (xmin, ymin, xmax, ymax) mm, as one shapely geometry.

        Elements may reach past the box; clip with :func:`texture_in`.
        """
        import shapely

        x0, y0, x1, y1 = box
        if self.kind == "solid":
            return shapely.box(x0, y0, x1, y1)
        half = self.width_mm / 2
        pad = self.pitch_mm + self.width_mm
        if self.kind == "dots":
            row_step = self.pitch_mm * math.sqrt(3) / 2
            rows = np.arange(math.floor((y0 - pad) / row_step), math.ceil((y1 + pad) / row_step) + 1)
            centres = []
            for j in rows.tolist():
                shift = self.pitch_mm / 2 if j % 2 else 0.0
                cols = np.arange(
                    math.floor((x0 - pad) / self.pitch_mm), math.ceil((x1 + pad) / self.pitch_mm) + 1
                )
                centres.append(
                    np.column_stack([cols * self.pitch_mm + shift, np.full(len(cols), j * row_step)])
                )
            pts = np.vstack(centres)
            return shapely.multipolygons(shapely.buffer(shapely.points(pts), half, quad_segs=8))
        if self.kind in ("lines", "grid"):
            angles = (self.angle_deg,) if self.kind == "lines" else (0.0, 90.0)
            return shapely.union_all([_stripes(box, self.pitch_mm, a, half) for a in angles])
        if self.kind == "basket":
            return _basket_shapes(box, self.pitch_mm, self.width_mm)
        if self.kind == "waves":
            k = 2 * math.pi / self.wavelength_mm
            xs = np.arange(x0 - pad, x1 + pad + 0.25, 0.25)
            lines = []
            for j in range(math.floor((y0 - pad) / self.pitch_mm), math.ceil((y1 + pad) / self.pitch_mm) + 1):
                ys = j * self.pitch_mm + self.amplitude_mm * np.sin(k * xs)
                lines.append(shapely.linestrings(np.column_stack([xs, ys])))
            return shapely.multipolygons(shapely.buffer(lines, half, cap_style="flat", join_style="round"))
        raise ValueError(f"unknown texture kind {self.kind!r}")


#: Free distance between the end of a basket-weave bar and the edge of its cell (so 2 mm and more
#: to the bars of the neighbouring cells, which run the other way).
_BASKET_END_GAP = 1.0


def _hex_distance(x: np.ndarray, y: np.ndarray, pitch: float) -> np.ndarray:
    """Distance to the nearest point of a hexagonal lattice (rows ``pitch * sqrt(3) / 2`` apart)."""
    h = pitch * math.sqrt(3)  # the lattice is two rectangular lattices pitch x h, one shifted

    def rect(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        dx = np.abs(np.mod(px + pitch / 2, pitch) - pitch / 2)
        dy = np.abs(np.mod(py + h / 2, h) - h / 2)
        return np.hypot(dx, dy)

    return np.minimum(rect(x, y), rect(x - pitch / 2, y - h / 2))


def _stripe_distance(x: np.ndarray, y: np.ndarray, pitch: float, angle_deg: float) -> np.ndarray:
    """Distance to the nearest centre line of parallel lines ``pitch`` apart, through the origin.

    ``angle_deg`` is the lines' direction as seen on the page (y down): 45 rises to the right.
    """
    a = math.radians(angle_deg)
    t = x * math.sin(a) + y * math.cos(a)  # along the normal of direction (cos a, -sin a)
    return np.abs(np.mod(t + pitch / 2, pitch) - pitch / 2)


def _stripes(box: tuple[float, float, float, float], pitch: float, angle_deg: float, half: float) -> Any:
    import shapely

    x0, y0, x1, y1 = box
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    reach = math.hypot(x1 - x0, y1 - y0) / 2 + pitch + half
    a = math.radians(angle_deg)
    d = np.array([math.cos(a), -math.sin(a)])  # along the lines
    n = np.array([math.sin(a), math.cos(a)])  # across them
    t0 = cx * n[0] + cy * n[1]
    ks = np.arange(math.floor((t0 - reach) / pitch), math.ceil((t0 + reach) / pitch) + 1)
    segs = []
    for k in ks.tolist():
        # The point of line k nearest the box centre, and the line through it.
        p = np.array([cx, cy]) + (k * pitch - t0) * n
        segs.append(shapely.linestrings(np.array([p - reach * d, p + reach * d])))
    return shapely.multipolygons(shapely.buffer(segs, half, cap_style="flat"))


def _basket_cell(x: np.ndarray, y: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local (u, v) in the cell and whether its bars run along x (checkerboard)."""
    i, j = np.floor(x / cell), np.floor(y / cell)
    along_x = np.mod(i + j, 2) == 0
    return x - i * cell, y - j * cell, along_x


def _basket_distance(x: np.ndarray, y: np.ndarray, cell: float, width: float) -> np.ndarray:
    """Basket weave: square cells in a checkerboard, each with two bars, turning 90 degrees cell to cell.

    Exact inside each cell; across a cell border the nearest bar may lie in the neighbour, so the
    distance is the least over the cell and its four neighbours.
    """
    best = np.full(np.broadcast(x, y).shape, np.inf)
    for dx, dy in ((0, 0), (cell, 0), (-cell, 0), (0, cell), (0, -cell)):
        u, v, along_x = _basket_cell(x + dx, y + dy, cell)
        u, v = u - dx, v - dy  # back into the coordinates of the neighbour cell
        a = np.where(along_x, u, v)  # along the bars
        b = np.where(along_x, v, u)  # across them
        half_len = cell / 2 - _BASKET_END_GAP
        da = np.abs(a - cell / 2) - half_len
        db = np.minimum(np.abs(b - cell / 4), np.abs(b - 3 * cell / 4)) - width / 2
        outside = np.hypot(np.maximum(da, 0), np.maximum(db, 0))
        inside = np.minimum(np.maximum(da, db), 0)
        best = np.minimum(best, outside + inside)
    return best


def _basket_shapes(box: tuple[float, float, float, float], cell: float, width: float) -> Any:
    import shapely

    x0, y0, x1, y1 = box
    bars = []
    half_len = cell / 2 - _BASKET_END_GAP
    for i in range(math.floor(x0 / cell) - 1, math.ceil(x1 / cell) + 1):
        for j in range(math.floor(y0 / cell) - 1, math.ceil(y1 / cell) + 1):
            ox, oy = i * cell, j * cell
            for b in (cell / 4, 3 * cell / 4):
                if (i + j) % 2 == 0:
                    bars.append(
                        shapely.box(
                            ox + cell / 2 - half_len,
                            oy + b - width / 2,
                            ox + cell / 2 + half_len,
                            oy + b + width / 2,
                        )
                    )
                else:
                    bars.append(
                        shapely.box(
                            ox + b - width / 2,
                            oy + cell / 2 - half_len,
                            ox + b + width / 2,
                            oy + cell / 2 + half_len,
                        )
                    )
    return shapely.multipolygons(bars)  # bars never touch: no union needed


#: The library. Element widths and spacings keep 0.3 mm and more above the guideline numbers.
TEXTURES: dict[str, Texture] = {
    t.name: t
    for t in (
        Texture("dots", "raised dots 1 mm across, hexagonal, 3.2 mm apart", "dots", 1.0, 3.2),
        Texture("lines_45", "parallel lines rising to the right", "lines", 0.8, 3.0, angle_deg=45.0),
        Texture("grid", "square grid of lines, 4 mm cells", "grid", 0.8, 4.0),
        Texture("basket", "basket weave: pairs of bars turning 90 degrees cell to cell", "basket", 0.8, 6.0),
        Texture("waves", "wavy horizontal lines", "waves", 0.8, 4.0, amplitude_mm=1.0, wavelength_mm=8.0),
        Texture("lines_135", "parallel lines falling to the right", "lines", 0.8, 3.0, angle_deg=135.0),
        Texture("solid", "the whole area raised", "solid", 0.0, 0.0),
        Texture("lines_0", "horizontal parallel lines", "lines", 0.8, 3.0, angle_deg=0.0),
        Texture("lines_90", "vertical parallel lines", "lines", 0.8, 3.0, angle_deg=90.0),
    )
}
#: The order textures are handed out in when a spec gives none: the most distinct first.
PALETTE: tuple[str, ...] = tuple(TEXTURES)


def texture(name: str) -> Texture:
    """The texture called ``name``; an unknown name lists the known ones."""
    try:
        return TEXTURES[name]
    except KeyError:
        raise ValueError(f"unknown texture {name!r} (known: {', '.join(TEXTURES)})") from None


def texture_in(tex: Texture, region: Any, *, min_width_mm: float = MIN_ELEMENT_MM) -> Any:
    """The raised elements of ``tex`` inside the shapely ``region``, without parts narrower than
    ``min_width_mm`` (an element the region's edge cuts to a sliver is dropped or trimmed)."""
    import shapely

    if region.is_empty:
        return region
    if tex.kind == "dots":  # whole dots only: a dot's centre at least its radius inside
        elements = shapely.get_parts(tex.shapes(region.bounds))
        centres = shapely.get_coordinates(shapely.centroid(elements))
        keep = shapely.contains_xy(region.buffer(-tex.width_mm / 2), centres[:, 0], centres[:, 1])
        return shapely.multipolygons(elements[keep])
    inside = tex.shapes(region.bounds).intersection(region)
    if tex.kind == "solid" or inside.is_empty:
        return inside
    # An opening: what a disc of the least width cannot reach goes.
    return inside.buffer(-min_width_mm / 2, quad_segs=2).buffer(min_width_mm / 2, quad_segs=2)
